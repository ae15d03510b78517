//! Figures as files: one panel or all of them stacked, their [`Size`]
//! checked, as SVG (feature `svg`: plotters' SVG backend) or PNG (feature
//! `native`: its bitmap backend, encoded by the `png` crate). Natively the
//! text is measured and drawn with the bundled DejaVu Sans, so a machine
//! without fonts gives the same figure. (The page has its own backend for
//! both, `forcetrack-web`'s `PageBackend`, and uses [`Size`] only.)

use plotters::prelude::*;

use crate::panels::{draw_panel, Frame, Panel, Scratch, SegmentDasher};
use crate::style::Look;
#[cfg(feature = "svg")]
use crate::style::Theme;

/// The most device pixels a figure may have (150 MB as an RGB bitmap; a
/// 4K slide is 8.3 million).
pub const MAX_PIXELS: u64 = 50_000_000;

/// A figure's size: CSS px per panel, and device pixels per CSS px (2 for
/// slides).
#[derive(Debug, Clone, Copy)]
pub struct Size {
    pub width: u32,
    pub panel_height: u32,
    pub scale: f64,
}

impl Size {
    /// A report's: 900 × 300 per panel.
    pub const REPORT: Size = Size {
        width: 900,
        panel_height: 300,
        scale: 1.0,
    };

    /// Checks the size, and returns the image's size in device pixels for
    /// `panels` panels stacked.
    pub fn pixels(self, panels: usize) -> Result<(u32, u32), String> {
        if !(100..=8000).contains(&self.width) {
            return Err(format!(
                "figure width {} px is out of range: 100 to 8000",
                self.width
            ));
        }
        if !(80..=4000).contains(&self.panel_height) {
            return Err(format!(
                "panel height {} px is out of range: 80 to 4000",
                self.panel_height
            ));
        }
        if !(self.scale.is_finite() && (0.5..=4.0).contains(&self.scale)) {
            return Err(format!("scale {} is out of range: 0.5 to 4", self.scale));
        }
        let width = (f64::from(self.width) * self.scale).round() as u32;
        let height =
            (f64::from(self.panel_height) * self.scale).round() as u64 * panels.max(1) as u64;
        // An RGB bitmap of this size is allocated at once: bounded, so an
        // absurd size is refused instead of exhausting memory.
        let pixels = u64::from(width) * height;
        if pixels > MAX_PIXELS || height > u64::from(u32::MAX) {
            return Err(format!(
                "a figure of {width} × {height} px is too large: at most {} million pixels (lower the width, the panel height or the scale)",
                MAX_PIXELS / 1_000_000
            ));
        }
        Ok((width, height as u32))
    }
}

/// Draws `panels` of `frame` stacked from top to bottom on `root`.
pub fn draw_stacked<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    frame: Frame<'_>,
    panels: &[Panel],
    look: Look,
) -> Result<(), String> {
    let mut scratch = Scratch::default();
    for (area, &panel) in root
        .split_evenly((panels.len().max(1), 1))
        .iter()
        .zip(panels)
    {
        draw_panel(area, panel, look, frame, &mut scratch, &mut SegmentDasher)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// The figure as an SVG document.
#[cfg(feature = "svg")]
pub fn svg(frame: Frame<'_>, panels: &[Panel], theme: Theme, size: Size) -> Result<String, String> {
    let pixels = size.pixels(panels.len())?;
    register_font()?;
    let mut document = String::new();
    {
        let root = SVGBackend::with_string(&mut document, pixels).into_drawing_area();
        draw_stacked(&root, frame, panels, Look::new(size.scale, theme))?;
    }
    Ok(document)
}

/// The figure as a PNG file's bytes (8-bit RGB).
#[cfg(feature = "native")]
pub fn png(
    frame: Frame<'_>,
    panels: &[Panel],
    theme: Theme,
    size: Size,
) -> Result<Vec<u8>, String> {
    let (width, height) = size.pixels(panels.len())?;
    register_font()?;
    let mut pixels = vec![0_u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        let look = Look {
            hand_marks: true,
            ..Look::new(size.scale, theme)
        };
        draw_stacked(&root, frame, panels, look)?;
    }
    let mut file = Vec::new();
    let mut encoder = png::Encoder::new(&mut file, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer
        .write_image_data(&pixels)
        .map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(file)
}

/// Registers the bundled DejaVu Sans as plotters' "sans-serif" (once).
#[cfg(feature = "native")]
fn register_font() -> Result<(), String> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let registered = REGISTERED.get_or_init(|| {
        plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../fonts/DejaVuSans.ttf"),
        )
        .is_ok()
    });
    if *registered {
        Ok(())
    } else {
        Err("the bundled font fonts/DejaVuSans.ttf could not be read".to_owned())
    }
}

/// In the browser the page's own fonts measure the text.
#[cfg(all(feature = "svg", not(feature = "native")))]
fn register_font() -> Result<(), String> {
    Ok(())
}
