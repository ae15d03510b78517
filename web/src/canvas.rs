//! The page's plotters backend: a canvas (drawn through [`CanvasPen`]) or
//! an SVG document (plotters' `SVGBackend`, for the page's export), both
//! measuring text with a canvas's own `measureText`.
//!
//! - plotters measures text on wasm32 by appending a `<span>` to the document
//!   and reading its `offsetWidth`, a forced page layout per label (tens per
//!   frame); `measureText` needs no layout, and its widths are kept
//!   ([`TextCache`]): the legends and most tick labels are the same from one
//!   frame to the next.
//! - The canvas is drawn by [`CanvasPen`], not plotters-canvas's
//!   `CanvasBackend`, which sets the stroke style, line width, font, fill and
//!   alignment from a freshly formatted CSS string before every path and
//!   label: each is a string copied out of wasm and parsed by the browser,
//!   about 40 % of a frame's drawing when profiled. The pen sets a
//!   value only when it changes, and joins lines round, so that curves
//!   thinned to a few vertices ([`forcetrack_plot::Dasher::joins_round`])
//!   draw no miter spikes past their values.
//! - One backend type for both targets: the panels' drawing code (generic
//!   over the backend) is compiled once for it, not once per target (a
//!   second copy cost about 90 KB of wasm).

use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;
use std::rc::Rc;

use js_sys::JsString;
use plotters::prelude::{DrawingBackend, SVGBackend};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontFamily,
    FontTransform,
};
use wasm_bindgen::prelude::wasm_bindgen;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, ContextAttributes2d, HtmlCanvasElement};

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
    Canvas(HtmlCanvasElement),
    Svg(SVGBackend<'a>),
}

/// What the labels drawn so far left to reuse, kept from one frame to the
/// next (a [`crate::figure::Figure`] owns one): their widths, by font and
/// text, and each label's and font's text as a JS string, so that drawing
/// it again copies nothing out of wasm's memory (decoding the strings of a
/// frame's ~150 labels and fonts was ~10 % of its drawing, profiled 15 Dec
/// 2026). A frame's legends and most of its tick labels are the frame
/// before's. Each map is emptied when it holds [`TEXT_KEPT`] entries, as
/// tick labels change while a slider moves the axes.
#[derive(Debug, Default)]
pub struct TextCache {
    widths: RefCell<HashMap<String, u32>>,
    strings: RefCell<HashMap<String, JsString>>,
}

/// At most this many widths, and as many strings, are kept (a frame draws
/// about 80 labels).
const TEXT_KEPT: usize = 2048;

impl TextCache {
    /// `text` as a JS string, made once.
    fn js(&self, text: &str) -> JsString {
        if let Some(known) = self.strings.borrow().get(text) {
            return known.clone();
        }
        let made = JsString::from(text);
        keep(
            &mut self.strings.borrow_mut(),
            text.to_owned(),
            made.clone(),
        );
        made
    }
}

/// Inserts into one of a [`TextCache`]'s maps, emptied first once full.
fn keep<V>(map: &mut HashMap<String, V>, key: String, value: V) {
    if map.len() >= TEXT_KEPT {
        map.clear();
    }
    map.insert(key, value);
}

#[wasm_bindgen]
extern "C" {
    /// A 2D context seen through the two calls made with JS strings (web-sys
    /// takes `&str` there, copied out of wasm's memory at every call).
    type StringContext;
    #[wasm_bindgen(method, catch, js_name = fillText)]
    fn fill_text(this: &StringContext, text: &JsString, x: f64, y: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, setter = font)]
    fn set_font(this: &StringContext, font: &JsString);
}

/// A colour as the pen last set it: red, green, blue and the alpha's bits.
type Rgba = (u8, u8, u8, u64);

fn rgba(colour: BackendColor) -> Rgba {
    let (red, green, blue) = colour.rgb;
    (red, green, blue, colour.alpha.to_bits())
}

/// What the pen last set on its context (`None`, empty: not known).
#[derive(Debug, Default)]
struct PenState {
    stroke: Option<Rgba>,
    fill: Option<Rgba>,
    line_width: Option<f64>,
    font: String,
    anchor: Option<(&'static str, &'static str)>,
}

/// A canvas's 2D context and what was last set on it through this pen:
/// styles, widths and fonts are set only when they change (each is a CSS
/// string the browser parses). Clones share the state, so everything that
/// draws on the context goes through one pen (the backend and its dasher).
#[derive(Debug, Clone)]
pub struct CanvasPen {
    context: CanvasRenderingContext2d,
    state: Rc<RefCell<PenState>>,
}

impl CanvasPen {
    fn new(context: CanvasRenderingContext2d) -> Self {
        // Round joins: a curve thinned to few vertices turns sharply at a
        // kink, where a miter would reach far past the value.
        context.set_line_join("round");
        CanvasPen {
            context,
            state: Rc::default(),
        }
    }

    /// The context, for what the pen does not set (a line dash, a path).
    pub fn context(&self) -> &CanvasRenderingContext2d {
        &self.context
    }

    /// Sets the stroke colour and the line width (px) if they changed.
    pub fn stroke(&self, colour: BackendColor, width: f64) {
        let mut state = self.state.borrow_mut();
        let key = rgba(colour);
        if state.stroke != Some(key) {
            self.context.set_stroke_style_str(&css_colour(colour));
            state.stroke = Some(key);
        }
        if state.line_width != Some(width) {
            self.context.set_line_width(width);
            state.line_width = Some(width);
        }
    }

    fn fill(&self, colour: BackendColor) {
        let mut state = self.state.borrow_mut();
        let key = rgba(colour);
        if state.fill != Some(key) {
            self.context.set_fill_style_str(&css_colour(colour));
            state.fill = Some(key);
        }
    }

    fn font(&self, font: &str, text: &TextCache) {
        let mut state = self.state.borrow_mut();
        if state.font != font {
            self.context
                .unchecked_ref::<StringContext>()
                .set_font(&text.js(font));
            state.font.clear();
            state.font.push_str(font);
        }
    }

    fn anchor(&self, align: &'static str, baseline: &'static str) {
        let mut state = self.state.borrow_mut();
        if state.anchor != Some((align, baseline)) {
            self.context.set_text_align(align);
            self.context.set_text_baseline(baseline);
            state.anchor = Some((align, baseline));
        }
    }

    /// After a `restore()`, nothing set since the `save()` is known.
    fn forget(&self) {
        *self.state.borrow_mut() = PenState::default();
    }
}

fn css_colour(colour: BackendColor) -> String {
    let (red, green, blue) = colour.rgb;
    format!("rgba({red},{green},{blue},{})", colour.alpha)
}

/// The CSS font of a plotters text style (as plotters-canvas writes it),
/// with plotters' `sans-serif` written as the page's own font list
/// (style.css; the map's and the schematic's canvases use it too): the
/// plots' text in the page's font, and no second family for the browser to
/// look up (a new tab's first draw looked up Arial, Times New Roman, then
/// fallback fonts for some of the labels' characters: about 2 ms).
fn font_of<S: BackendTextStyle>(style: &S) -> String {
    let family = style.family();
    let family = match family {
        FontFamily::SansSerif => "system-ui, sans-serif",
        _ => family.as_str(),
    };
    format!("{} {}px {family}", style.style().as_str(), style.size())
}

fn js_failure(error: JsValue) -> Failure {
    DrawingErrorKind::DrawingError(BackendError(format!("the canvas refused: {error:?}")))
}

/// Moves a horizontal or vertical line onto the pixel centres so that a
/// 1 px line is not blurred over two (as plotters-canvas does).
fn on_pixel_centres(from: BackendCoord, to: BackendCoord) -> ((f64, f64), (f64, f64)) {
    let (mut from, mut to) = (
        (f64::from(from.0), f64::from(from.1)),
        (f64::from(to.0), f64::from(to.1)),
    );
    if from.0 == to.0 {
        from.0 -= 0.5;
        to.0 -= 0.5;
    }
    if from.1 == to.1 {
        from.1 -= 0.5;
        to.1 -= 0.5;
    }
    (from, to)
}

/// A canvas or an SVG document whose `estimate_text_size` uses a canvas's
/// `measureText`.
pub struct PageBackend<'a> {
    target: Target<'a>,
    /// Draws on the canvas target, measures text for both.
    pen: CanvasPen,
    text: &'a TextCache,
}

/// The canvas's 2D context, opaque (`alpha: false`) if this call creates it:
/// every panel fills its whole canvas with the theme's background first
/// (`plot::panels`), and without a GPU an opaque canvas is cheaper for the
/// browser to composite (docs/design.md, "A redraw at once"). A context
/// made before (by the page's JS) keeps its own attributes.
fn context_of(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    let options = ContextAttributes2d::new();
    options.set_alpha(false);
    canvas
        .get_context_with_context_options("2d", &options)
        .ok()??
        .dyn_into::<CanvasRenderingContext2d>()
        .ok()
}

impl<'a> PageBackend<'a> {
    /// Draws on `canvas`, keeping what its labels leave to reuse in `text`;
    /// `None` if it has no 2D context.
    pub fn canvas(canvas: &HtmlCanvasElement, text: &'a TextCache) -> Option<Self> {
        Some(PageBackend {
            target: Target::Canvas(canvas.clone()),
            pen: CanvasPen::new(context_of(canvas)?),
            text,
        })
    }

    /// Writes an SVG document of `size` px into `document`, measuring text
    /// with `measure`'s context (a canvas need not be on the page for that).
    pub fn svg(
        document: &'a mut String,
        size: (u32, u32),
        measure: &HtmlCanvasElement,
        text: &'a TextCache,
    ) -> Option<Self> {
        Some(PageBackend {
            target: Target::Svg(SVGBackend::with_string(document, size)),
            pen: CanvasPen::new(context_of(measure)?),
            text,
        })
    }

    /// The pen of the canvas target, for what plotters does not draw (a
    /// dashed curve); `None` for SVG.
    pub fn pen(&self) -> Option<CanvasPen> {
        match self.target {
            Target::Canvas(_) => Some(self.pen.clone()),
            Target::Svg(_) => None,
        }
    }

    /// A path through `points` (at least one), not yet stroked or filled.
    fn trace<I: IntoIterator<Item = BackendCoord>>(&self, points: I) -> bool {
        let context = &self.pen.context;
        let mut points = points.into_iter();
        context.begin_path();
        let Some(start) = points.next() else {
            return false;
        };
        context.move_to(f64::from(start.0), f64::from(start.1));
        for next in points {
            context.line_to(f64::from(next.0), f64::from(next.1));
        }
        true
    }
}

/// Calls `$canvas` on the canvas target (`$canvas_element` bound to it) or
/// forwards the call to the SVG backend, its error turned into a
/// [`BackendError`].
macro_rules! per_target {
    ($self:ident, $element:ident => $canvas:expr, $svg:ident => $call:expr) => {
        match &mut $self.target {
            Target::Canvas($element) => $canvas,
            Target::Svg($svg) => $call.map_err(failure),
        }
    };
}

impl DrawingBackend for PageBackend<'_> {
    type ErrorType = BackendError;

    fn get_size(&self) -> (u32, u32) {
        match &self.target {
            Target::Canvas(canvas) => (canvas.width(), canvas.height()),
            Target::Svg(backend) => backend.get_size(),
        }
    }

    fn ensure_prepared(&mut self) -> Result<(), Failure> {
        per_target!(self, _canvas => Ok(()), backend => backend.ensure_prepared())
    }

    fn present(&mut self) -> Result<(), Failure> {
        per_target!(self, _canvas => Ok(()), backend => backend.present())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            if color.alpha > 0.0 {
                self.pen.fill(color);
                self.pen.context.fill_rect(f64::from(point.0), f64::from(point.1), 1.0, 1.0);
            }
            Ok(())
        }, backend => backend.draw_pixel(point, color))
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            if style.color().alpha > 0.0 {
                let (from, to) = on_pixel_centres(from, to);
                self.pen.stroke(style.color(), f64::from(style.stroke_width()));
                let context = &self.pen.context;
                context.begin_path();
                context.move_to(from.0, from.1);
                context.line_to(to.0, to.1);
                context.stroke();
            }
            Ok(())
        }, backend => backend.draw_line(from, to, style))
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            if style.color().alpha > 0.0 {
                let (x, y) = (f64::from(upper_left.0), f64::from(upper_left.1));
                let width = f64::from(bottom_right.0 - upper_left.0);
                let height = f64::from(bottom_right.1 - upper_left.1);
                if fill {
                    self.pen.fill(style.color());
                    self.pen.context.fill_rect(x, y, width, height);
                } else {
                    self.pen.stroke(style.color(), f64::from(style.stroke_width()));
                    self.pen.context.stroke_rect(x, y, width, height);
                }
            }
            Ok(())
        }, backend => backend.draw_rect(upper_left, bottom_right, style, fill))
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            if style.color().alpha > 0.0 {
                self.pen.stroke(style.color(), f64::from(style.stroke_width()));
                if self.trace(path) {
                    self.pen.context.stroke();
                }
            }
            Ok(())
        }, backend => backend.draw_path(path, style))
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            if style.color().alpha > 0.0 {
                if fill {
                    self.pen.fill(style.color());
                } else {
                    self.pen.stroke(style.color(), f64::from(style.stroke_width()));
                }
                let context = &self.pen.context;
                context.begin_path();
                context
                    .arc(
                        f64::from(center.0),
                        f64::from(center.1),
                        f64::from(radius),
                        0.0,
                        std::f64::consts::TAU,
                    )
                    .map_err(js_failure)?;
                if fill {
                    context.fill();
                } else {
                    context.stroke();
                }
            }
            Ok(())
        }, backend => backend.draw_circle(center, radius, style, fill))
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vertices: I,
        style: &S,
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            if style.color().alpha > 0.0 {
                self.pen.fill(style.color());
                if self.trace(vertices) {
                    self.pen.context.close_path();
                    self.pen.context.fill();
                }
            }
            Ok(())
        }, backend => backend.fill_polygon(vertices, style))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            let colour = style.color();
            if colour.alpha == 0.0 {
                return Ok(());
            }
            let turn = match style.transform() {
                FontTransform::None => 0.0,
                FontTransform::Rotate90 => 0.25,
                FontTransform::Rotate180 => 0.5,
                FontTransform::Rotate270 => 0.75,
            };
            let context = &self.pen.context;
            let (mut x, mut y) = (f64::from(pos.0), f64::from(pos.1));
            if turn != 0.0 {
                context.save();
                context.translate(x, y).map_err(js_failure)?;
                context.rotate(turn * std::f64::consts::TAU).map_err(js_failure)?;
                (x, y) = (0.0, 0.0);
            }
            let anchor = style.anchor();
            let align = match anchor.h_pos {
                HPos::Left => "start",
                HPos::Right => "end",
                HPos::Center => "center",
            };
            let baseline = match anchor.v_pos {
                VPos::Top => "top",
                VPos::Center => "middle",
                VPos::Bottom => "bottom",
            };
            self.pen.anchor(align, baseline);
            self.pen.fill(colour);
            self.pen.font(&font_of(style), self.text);
            let drawn = context
                .unchecked_ref::<StringContext>()
                .fill_text(&self.text.js(text), x, y)
                .map_err(js_failure);
            if turn != 0.0 {
                context.restore();
                self.pen.forget();
            }
            drawn
        }, backend => backend.draw_text(text, style, pos))
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), Failure> {
        let font = font_of(style);
        let mut key = String::with_capacity(font.len() + 1 + text.len());
        key.push_str(&font);
        key.push('\n');
        key.push_str(text);
        let known = self.text.widths.borrow().get(&key).copied();
        let width = match known {
            Some(width) => width,
            None => {
                self.pen.font(&font, self.text);
                let width = self
                    .pen
                    .context
                    .measure_text(text)
                    .map(|metrics| metrics.width())
                    .unwrap_or(0.0)
                    .ceil() as u32;
                keep(&mut self.text.widths.borrow_mut(), key, width);
                width
            }
        };
        // Line height of the usual sans-serif fonts, as the span would report.
        let height = style.size() * 1.15;
        Ok((width, height.ceil() as u32))
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Failure> {
        per_target!(self, _canvas => {
            // plotters' own fallback: a pixel at a time (nothing of the
            // panels draws a bitmap).
            let (width, height) = self.get_size();
            for dx in 0..size.0 {
                for dy in 0..size.1 {
                    let (x, y) = (pos.0 + dx as i32, pos.1 + dy as i32);
                    let at = (dx + dy * size.0) as usize * 3;
                    if x >= width as i32 || y >= height as i32 || at + 2 >= src.len() {
                        continue;
                    }
                    let rgb = (src[at], src[at + 1], src[at + 2]);
                    self.draw_pixel((x, y), BackendColor { alpha: 1.0, rgb })?;
                }
            }
            Ok(())
        }, backend => backend.blit_bitmap(pos, size, src))
    }
}
