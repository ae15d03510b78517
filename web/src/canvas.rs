//! The page's plotters backend: a canvas (plotters-canvas's `CanvasBackend`)
//! or an SVG document (plotters' `SVGBackend`, for the page's export), both
//! measuring text with a canvas's own `measureText`.
//!
//! - plotters measures text on wasm32 by appending a `<span>` to the document
//!   and reading its `offsetWidth`, a forced page layout per label (tens per
//!   frame); `measureText` needs no layout.
//! - One backend type for both targets: the panels' drawing code (generic
//!   over the backend) is compiled once for it, not once per target (a
//!   second copy cost about 90 KB of wasm).

use std::fmt;

use plotters::prelude::{DrawingBackend, SVGBackend};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// A drawing failure of either target, as text.
#[derive(Debug)]
pub struct BackendError(String);

impl fmt::Display for BackendError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BackendError {}

type Failure = DrawingErrorKind<BackendError>;

fn failure<E: std::error::Error + Send + Sync>(error: DrawingErrorKind<E>) -> Failure {
    match error {
        DrawingErrorKind::DrawingError(e) => {
            DrawingErrorKind::DrawingError(BackendError(e.to_string()))
        }
        DrawingErrorKind::FontError(e) => DrawingErrorKind::FontError(e),
    }
}

enum Target<'a> {
    Canvas(CanvasBackend),
    Svg(SVGBackend<'a>),
}

/// A canvas or an SVG document whose `estimate_text_size` uses a canvas's
/// `measureText`. (No `Debug`: `CanvasBackend` has none.)
pub struct PageBackend<'a> {
    target: Target<'a>,
    context: CanvasRenderingContext2d,
}

fn context_of(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas
        .get_context("2d")
        .ok()??
        .dyn_into::<CanvasRenderingContext2d>()
        .ok()
}

impl PageBackend<'static> {
    /// Draws on `canvas`; `None` if it has no 2D context.
    pub fn canvas(canvas: &HtmlCanvasElement) -> Option<Self> {
        let context = context_of(canvas)?;
        let inner = CanvasBackend::with_canvas_object(canvas.clone())?;
        Some(PageBackend {
            target: Target::Canvas(inner),
            context,
        })
    }
}

impl<'a> PageBackend<'a> {
    /// Writes an SVG document of `size` px into `document`, measuring text
    /// with `measure`'s context (a canvas need not be on the page for that).
    pub fn svg(
        document: &'a mut String,
        size: (u32, u32),
        measure: &HtmlCanvasElement,
    ) -> Option<Self> {
        Some(PageBackend {
            target: Target::Svg(SVGBackend::with_string(document, size)),
            context: context_of(measure)?,
        })
    }

    /// The canvas's 2D context (the one plotters draws with on a canvas),
    /// for state plotters does not set, like a line dash.
    pub fn context(&self) -> &CanvasRenderingContext2d {
        &self.context
    }

    /// Whether this draws on a canvas (its context strokes the dashes).
    pub fn is_canvas(&self) -> bool {
        matches!(self.target, Target::Canvas(_))
    }
}

/// Forwards a call to the target, its error turned into a [`BackendError`].
macro_rules! forward {
    ($self:ident, $backend:ident => $call:expr) => {
        match &mut $self.target {
            Target::Canvas($backend) => $call.map_err(failure),
            Target::Svg($backend) => $call.map_err(failure),
        }
    };
}

impl DrawingBackend for PageBackend<'_> {
    type ErrorType = BackendError;

    fn get_size(&self) -> (u32, u32) {
        match &self.target {
            Target::Canvas(backend) => backend.get_size(),
            Target::Svg(backend) => backend.get_size(),
        }
    }

    fn ensure_prepared(&mut self) -> Result<(), Failure> {
        forward!(self, backend => backend.ensure_prepared())
    }

    fn present(&mut self) -> Result<(), Failure> {
        forward!(self, backend => backend.present())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Failure> {
        forward!(self, backend => backend.draw_pixel(point, color))
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.draw_line(from, to, style))
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.draw_rect(upper_left, bottom_right, style, fill))
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.draw_path(path, style))
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.draw_circle(center, radius, style, fill))
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vertices: I,
        style: &S,
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.fill_polygon(vertices, style))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.draw_text(text, style, pos))
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), Failure> {
        // The same font string CanvasBackend::draw_text sets before drawing.
        self.context.set_font(&format!(
            "{} {}px {}",
            style.style().as_str(),
            style.size(),
            style.family().as_str(),
        ));
        let width = self
            .context
            .measure_text(text)
            .map(|metrics| metrics.width())
            .unwrap_or(0.0);
        // Line height of the usual sans-serif fonts, as the span would report.
        let height = style.size() * 1.15;
        Ok((width.ceil() as u32, height.ceil() as u32))
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Failure> {
        forward!(self, backend => backend.blit_bitmap(pos, size, src))
    }
}
