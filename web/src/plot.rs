//! The page's panels drawn by `forcetrack-plot` on a [`PageBackend`]: the
//! canvases on screen, a canvas for a PNG, an SVG document. On a canvas the
//! overlays' dashes are stroked with its own `setLineDash` (one path per
//! curve, the dashes running on along it); in SVG they are cut into paths.

use forcetrack_plot::{draw_panel, Dasher, Frame, Look, Panel, PlotArea, Scratch, SegmentDasher};
use js_sys::Array;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::BackendColor;
use wasm_bindgen::JsValue;
use web_sys::HtmlCanvasElement;

use crate::canvas::{CanvasPen, PageBackend, TextCache};

/// Sub-pixels a canvas vertex is placed to (a power of two: the scale and
/// the products are exact).
const SUBPIXELS: f64 = 16.0;

/// Strokes dashed polylines on a canvas's 2D context, or cuts them into
/// paths on an SVG document.
enum PageDasher {
    Context(CanvasPen),
    Segments,
}

impl Dasher for PageDasher {
    fn stroke<DB: DrawingBackend>(
        &mut self,
        root: &DrawingArea<DB, Shift>,
        path: &[(f64, f64)],
        colour: RGBColor,
        width: u32,
        pattern: &[f64],
    ) -> Result<(), String> {
        let pen = match self {
            PageDasher::Segments => {
                return SegmentDasher.stroke(root, path, colour, width, pattern)
            }
            PageDasher::Context(pen) => pen,
        };
        let Some((&(x, y), rest)) = path.split_first() else {
            return Ok(());
        };
        let RGBColor(red, green, blue) = colour;
        pen.stroke(
            BackendColor {
                alpha: 1.0,
                rgb: (red, green, blue),
            },
            f64::from(width),
        );
        // The vertices as whole numbers of 1/16 px, through a 1/16 scale: a
        // whole number crosses from wasm to JS as a small integer, a fraction
        // as a new heap number, and these paths' fractions were ~1,700 heap
        // numbers a frame, half of the page's garbage (docs/design.md,
        // "A redraw at once"). 1/16 px is finer than the curves' sub-pixel
        // placement needs (thinned within 0.1 px). `restore` gives back the
        // pen's width and the solid line.
        let context = pen.context();
        context.save();
        let scaled = context
            .scale(1.0 / SUBPIXELS, 1.0 / SUBPIXELS)
            .map_err(|_| "the canvas refused a scale");
        let stroked = scaled.and_then(|()| {
            context.set_line_width(f64::from(width) * SUBPIXELS);
            if !pattern.is_empty() {
                let segments: Array = pattern
                    .iter()
                    .map(|&length| JsValue::from_f64(length * SUBPIXELS))
                    .collect();
                context
                    .set_line_dash(&segments)
                    .map_err(|_| "the canvas refused a line dash")?;
            }
            let whole = |value: f64| (value * SUBPIXELS).round();
            context.begin_path();
            context.move_to(whole(x), whole(y));
            for &(x, y) in rest {
                context.line_to(whole(x), whole(y));
            }
            context.stroke();
            Ok(())
        });
        context.restore();
        stroked?;
        Ok(())
    }

    fn joins_round(&self) -> bool {
        matches!(self, PageDasher::Context(_))
    }
}

/// What an exported figure says above its panels (`forcetrack_plot::export_header`):
/// the inputs of the run, and the name of each overlay slot.
pub struct ExportHeader<'a> {
    pub caption: String,
    pub labels: &'a [String],
}

/// Draws `panels` of `frame` stacked top to bottom on `backend` (one panel
/// fills it), below `header` when given (an export); returns each panel's
/// plot area in the backend's pixels.
pub fn draw_stacked(
    backend: PageBackend<'_>,
    panels: &[Panel],
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    header: Option<&ExportHeader<'_>>,
) -> Result<Vec<PlotArea>, String> {
    let mut dasher = match backend.pen() {
        Some(pen) => PageDasher::Context(pen),
        None => PageDasher::Segments,
    };
    let root = backend.into_drawing_area();
    let body = match header {
        Some(header) => {
            forcetrack_plot::export_header(&root, look, &header.caption, frame, header.labels)?
        }
        None => root.clone(),
    };
    let mut areas = Vec::with_capacity(panels.len());
    for (area, &panel) in body
        .split_evenly((panels.len().max(1), 1))
        .iter()
        .zip(panels)
    {
        areas.push(draw_panel(area, panel, look, frame, scratch, &mut dasher)?);
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(areas)
}

/// [`draw_stacked`] on a canvas, what its labels leave to reuse kept in `text`.
pub fn draw_on_canvas(
    canvas: &HtmlCanvasElement,
    text: &TextCache,
    panels: &[Panel],
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    header: Option<&ExportHeader<'_>>,
) -> Result<Vec<PlotArea>, String> {
    let backend = PageBackend::canvas(canvas, text).ok_or("the canvas has no 2D context")?;
    draw_stacked(backend, panels, look, frame, scratch, header)
}
