//! Figures as files: one panel or all of them stacked, their [`Size`]
//! checked, as SVG (feature `svg`: plotters' SVG backend) or PNG (feature
//! `native`: its bitmap backend, encoded by the `png` crate). Natively the
//! text is measured and drawn with the bundled DejaVu Sans, so a machine
//! without fonts gives the same figure. (The page has its own backend for
//! both, `forcetrack-web`'s `PageBackend`, and uses [`Size`] only.)

use plotters::prelude::*;

use crate::panels::{draw_panel, Dasher, Frame, Panel, Scratch, SegmentDasher};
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
    draw_stacked_with(root, frame, panels, look, &mut SegmentDasher)
}

/// [`draw_stacked`] with the strokes through `dasher`.
fn draw_stacked_with<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    frame: Frame<'_>,
    panels: &[Panel],
    look: Look,
    dasher: &mut D,
) -> Result<(), String> {
    let mut scratch = Scratch::default();
    for (area, &panel) in root
        .split_evenly((panels.len().max(1), 1))
        .iter()
        .zip(panels)
    {
        draw_panel(area, panel, look, frame, &mut scratch, dasher)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// [`SegmentDasher`] for plotters' bitmap backend, with each path split at
/// its sharp turns ([`split_at_sharp_turns`]).
#[cfg(feature = "native")]
struct BitmapDasher;

#[cfg(feature = "native")]
impl Dasher for BitmapDasher {
    fn stroke<DB: DrawingBackend>(
        &mut self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        path: &[(f64, f64)],
        colour: RGBColor,
        width: u32,
        pattern: &[f64],
    ) -> Result<(), String> {
        for piece in split_at_sharp_turns(path) {
            SegmentDasher.stroke(root, piece, colour, width, pattern)?;
        }
        Ok(())
    }
}

/// The pieces of `path` between its vertices where it turns sharper than
/// [`SHARP_TURN_COS`], each piece ending where the next begins. Why:
/// plotters' bitmap backend joins a wide path's segments by mitre, capped
/// only on the outer side of a turn; on the inner side of a near reversal
/// the mitre point runs far from the line (a spike of F_in drawn with its
/// reach reached past its panel into the title). Split there, the two
/// sides meet with plain ends. (The page's canvas joins round; an SVG
/// renderer limits its mitres.)
#[cfg(feature = "native")]
fn split_at_sharp_turns(path: &[(f64, f64)]) -> Vec<&[(f64, f64)]> {
    let mut pieces = Vec::new();
    let mut start = 0;
    for i in 1..path.len().saturating_sub(1) {
        let (a, b, c) = (path[i - 1], path[i], path[i + 1]);
        let back = (a.0 - b.0, a.1 - b.1);
        let on = (c.0 - b.0, c.1 - b.1);
        let dot = back.0 * on.0 + back.1 * on.1;
        if dot > SHARP_TURN_COS * back.0.hypot(back.1) * on.0.hypot(on.1) {
            pieces.push(&path[start..=i]);
            start = i;
        }
    }
    pieces.push(&path[start..]);
    pieces
}

/// The cosine of the widest angle between a vertex's two segments at which
/// [`split_at_sharp_turns`] splits a path: 30°, where the inner mitre point
/// lies under four half-widths from the vertex (½w / sin 15°).
#[cfg(feature = "native")]
const SHARP_TURN_COS: f64 = 0.866;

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
        draw_stacked_with(&root, frame, panels, look, &mut BitmapDasher)?;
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

#[cfg(all(test, feature = "native"))]
mod tests {
    use super::*;

    /// A path splits at its turns sharper than 30° (a spike's tip), each
    /// piece ending where the next begins, and not at gentler ones.
    #[test]
    fn paths_split_at_sharp_turns_only() {
        let spike = [
            (0.0, 100.0),
            (10.0, 100.0),
            (11.0, 0.0),
            (12.0, 100.0),
            (30.0, 100.0),
        ];
        assert_eq!(split_at_sharp_turns(&spike), [&spike[..3], &spike[2..]]);
        let gentle = [
            (0.0, 0.0),
            (10.0, 0.0),
            (20.0, 5.0),
            (30.0, 15.0),
            (31.0, 30.0),
        ];
        assert_eq!(split_at_sharp_turns(&gentle), [&gentle[..]]);
        assert_eq!(split_at_sharp_turns(&[(1.0, 1.0)]), [&[(1.0, 1.0)][..]]);
    }

    /// The actuator panel's curve: up to 1,742 N with `F_in`'s reach at
    /// 60 s and α = 1e-10 (the rows alone stay under 90 N), and the rows'
    /// curve, not none, for a result without a reach.
    #[test]
    fn the_actuator_panel_draws_the_reach_or_else_the_rows() {
        use forcetrack_core::{simulate, Params, Preset, SimConfig};
        let params = Params {
            alpha: 1e-10,
            t_end: 60.0,
            ..Params::preset(Preset::TrialB)
        };
        let config = SimConfig {
            dt: 0.012,
            ..SimConfig::default()
        };
        let mut result = simulate(&params, &config).unwrap();
        // The y tick labels of the actuator panel alone, and the run's
        // curve (its colour, 0072B2) as SVG polylines' points.
        let panel = |result: &forcetrack_core::SimResult| {
            let frame = Frame::single(result, &params);
            svg(frame, &[Panel::Actuator], Theme::LIGHT, Size::REPORT).unwrap()
        };
        let curve_points = |svg: &str| -> usize {
            svg.split("<polyline")
                .filter(|element| element.contains("stroke=\"#0072B2\""))
                .map(|element| {
                    element.split("points=\"").nth(1).map_or(0, |p| {
                        p.split('"').next().unwrap_or("").split_whitespace().count()
                    })
                })
                .sum()
        };
        let with_reach = panel(&result);
        assert!(with_reach.contains("\n1500\n"), "an axis up to the spike");
        assert!(curve_points(&with_reach) > 100);
        result.f_in_reach = Default::default();
        let rows_only = panel(&result);
        assert!(
            !rows_only.contains("\n1500\n"),
            "the rows' axis, under 90 N"
        );
        assert!(curve_points(&rows_only) > 100);
    }
}
