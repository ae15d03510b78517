//! [`Figure`]: the five panel canvases and everything about drawing on them.
//! Drawing never simulates: a resize redraws the Run already there, with the
//! overlays (pinned runs, the frozen-estimate baseline) set on the Figure.

use forcetrack_plot::export::Size;
use forcetrack_plot::{
    Frame, Look, Overlay, Panel, PlotArea, Scratch, Theme, OVERLAY_SLOTS, OVERLAY_STYLES,
};
use js_sys::{Array, Object};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

use crate::canvas::{PageBackend, TextCache};
use crate::js::{now_ms, put};
use crate::plot;
use crate::run::Run;

/// The five panels (position, stiffness estimate, contact force, actuator
/// force, Lyapunov function with σ: the paper's figs. 2/3 and F_in), drawn
/// from a [`Run`] by `forcetrack-plot`, and up to [`Figure::overlay_slots`]
/// other runs drawn over it: the main curve of each panel (`x`, `k̂_e`,
/// `F_e`, `F_in`, `V`), each slot in its own colour and dash
/// ([`Figure::overlay_styles`]).
#[wasm_bindgen]
#[derive(Debug)]
pub struct Figure {
    /// One canvas per panel, in `Panel::ALL`'s order.
    canvases: [HtmlCanvasElement; Panel::ALL.len()],
    /// Device pixel ratio the canvases were last fitted at; `None` until the
    /// first fit and after [`Figure::invalidate_layout`]. Reading the CSS size
    /// forces a page layout, so it is done only when the layout changed.
    fitted_scale: Option<f64>,
    scratch: Scratch,
    /// Label widths and strings of earlier draws.
    text: TextCache,
    /// Slot `i` is drawn in `OVERLAY_STYLES[i]`.
    overlays: [Overlay; OVERLAY_SLOTS],
    /// Each slot's name in an exported figure's key ([`Figure::set_overlay_label`]).
    overlay_labels: [String; OVERLAY_SLOTS],
    theme: Theme,
    /// Where each panel's data went at the last draw, in device px, and the
    /// device pixel ratio then.
    areas: Vec<(Panel, PlotArea)>,
    drawn_scale: f64,
}

#[wasm_bindgen]
impl Figure {
    /// Binds to the five panel canvases by element id.
    #[wasm_bindgen(constructor)]
    pub fn new(
        position_id: &str,
        stiffness_id: &str,
        force_id: &str,
        actuator_id: &str,
        energy_id: &str,
    ) -> Result<Figure, JsError> {
        Ok(Figure {
            canvases: [
                canvas_by_id(position_id)?,
                canvas_by_id(stiffness_id)?,
                canvas_by_id(force_id)?,
                canvas_by_id(actuator_id)?,
                canvas_by_id(energy_id)?,
            ],
            fitted_scale: None,
            scratch: Scratch::default(),
            text: TextCache::default(),
            overlays: Default::default(),
            overlay_labels: std::array::from_fn(|slot| {
                // The last slot is the frozen-estimate baseline's.
                if slot == OVERLAY_SLOTS - 1 {
                    "frozen estimates".to_owned()
                } else {
                    String::new()
                }
            }),
            theme: Theme::LIGHT,
            areas: Vec::with_capacity(Panel::ALL.len()),
            drawn_scale: 1.0,
        })
    }

    /// Draws `run` on all five panels, and over it the overlays set with
    /// [`Figure::set_overlay`]; the time axis spans the longest horizon of
    /// them all. Returns the drawing time in ms. Throws when `run` is empty
    /// or a canvas fails.
    pub fn draw(&mut self, run: &Run) -> Result<f64, JsError> {
        if !run.is_filled() {
            return Err(JsError::new("nothing to draw: the run holds no result"));
        }
        let started = now_ms();
        let scale = match self.fitted_scale {
            Some(scale) => scale,
            None => {
                let scale = self.fit_canvases();
                self.fitted_scale = Some(scale);
                scale
            }
        };
        let frame = frame_of(&self.overlays, run);
        let look = Look::new(scale, self.theme);
        self.areas.clear();
        for (canvas, panel) in self.canvases.iter().zip(Panel::ALL) {
            let mut areas = plot::draw_on_canvas(
                canvas,
                &self.text,
                &[panel],
                look,
                frame,
                &mut self.scratch,
                None,
            )
            .map_err(|e| JsError::new(&format!("drawing failed: {e}")))?;
            if let Some(area) = areas.pop() {
                self.areas.push((panel, area));
            }
        }
        self.drawn_scale = scale;
        Ok(now_ms() - started)
    }

    /// Where each panel's data went at the last [`Figure::draw`], for a
    /// time cursor or a crosshair drawn over it: an array of `{panel, left,
    /// top, width, height, t0, t1}`, the rectangle in CSS px from the
    /// canvas's top left, `t0`…`t1` the time it spans (s), left to right.
    pub fn plot_areas(&self) -> Array {
        let css = |px: i32| f64::from(px) / self.drawn_scale;
        self.areas
            .iter()
            .map(|(panel, area)| {
                let object = Object::new();
                put(&object, "panel", panel.name().into());
                put(&object, "left", css(area.x.start).into());
                put(&object, "top", css(area.y.start).into());
                put(&object, "width", css(area.x.end - area.x.start).into());
                put(&object, "height", css(area.y.end - area.y.start).into());
                put(&object, "t0", area.t.start.into());
                put(&object, "t1", area.t.end.into());
                JsValue::from(object)
            })
            .collect()
    }

    /// Chooses how the panels look from the next [`Figure::draw`] on:
    /// `light`, `dark` or `projector` (lines at least 3 px, text at least
    /// 16 px). Throws, naming the choices, for anything else.
    pub fn set_theme(&mut self, name: &str) -> Result<(), JsError> {
        self.theme = Theme::named(name).map_err(|e| JsError::new(&e))?;
        Ok(())
    }

    /// The theme's name.
    pub fn theme(&self) -> String {
        self.theme.name.to_owned()
    }

    /// `run` (with the overlays, in the current theme) as an SVG document:
    /// `panel` one panel's name (`position`, `stiffness`, `force`,
    /// `actuator`, `energy`) or `all` (stacked), `width` × `panel_height`
    /// CSS px per panel. The same drawing code as the canvases and as
    /// `forcetrack plot --output FIG.svg`.
    pub fn svg(
        &mut self,
        run: &Run,
        panel: &str,
        width: u32,
        panel_height: u32,
    ) -> Result<String, JsError> {
        let panels = panels_named(panel)?;
        let size = Size {
            width,
            panel_height,
            scale: 1.0,
        };
        let pixels = size
            .pixels(panels.len())
            .map_err(|e: String| JsError::new(&e))?;
        self.filled(run)?;
        let mut document = String::new();
        // Text is measured on a panel's canvas (fonts as on screen).
        let backend = PageBackend::svg(&mut document, pixels, &self.canvases[0], &self.text)
            .ok_or_else(|| JsError::new("the canvas has no 2D context to measure text"))?;
        let frame = frame_of(&self.overlays, run);
        let look = Look::new(1.0, self.theme);
        let header = export_header(run, &self.overlay_labels);
        plot::draw_stacked(
            backend,
            &panels,
            look,
            frame,
            &mut self.scratch,
            Some(&header),
        )
        .map_err(|e| JsError::new(&format!("drawing failed: {e}")))?;
        Ok(document)
    }

    /// Draws `run` (with the overlays, in the current theme) on `canvas`,
    /// sized here to `width` × `panel_height` CSS px per panel at `scale`
    /// device px per CSS px (2 for a PNG for slides): `panel` as for
    /// [`Figure::svg`]. The page turns the canvas into a PNG.
    pub fn draw_export(
        &mut self,
        canvas: &HtmlCanvasElement,
        run: &Run,
        panel: &str,
        width: u32,
        panel_height: u32,
        scale: f64,
    ) -> Result<(), JsError> {
        let panels = panels_named(panel)?;
        let size = Size {
            width,
            panel_height,
            scale,
        };
        let (pixels_wide, pixels_high) = size
            .pixels(panels.len())
            .map_err(|e: String| JsError::new(&e))?;
        self.filled(run)?;
        canvas.set_width(pixels_wide);
        canvas.set_height(pixels_high);
        let frame = frame_of(&self.overlays, run);
        let look = Look::new(scale, self.theme);
        let header = export_header(run, &self.overlay_labels);
        plot::draw_on_canvas(
            canvas,
            &self.text,
            &panels,
            look,
            frame,
            &mut self.scratch,
            Some(&header),
        )
        .map(drop)
        .map_err(|e| JsError::new(&format!("drawing failed: {e}")))
    }

    /// Draws `run` over the current run from the next [`Figure::draw`] on,
    /// in slot `slot`'s colour and dash, until the slot is cleared or set
    /// again. The Figure keeps a copy of the curves it draws (reusing the
    /// slot's buffers), not the Run: the Run can change or be freed after.
    /// Throws when `run` is empty or `slot` is not below
    /// [`Figure::overlay_slots`].
    pub fn set_overlay(&mut self, slot: u32, run: &Run) -> Result<(), JsError> {
        if !run.is_filled() {
            return Err(JsError::new("nothing to overlay: the run holds no result"));
        }
        self.overlay_slot(slot)?
            .copy_from(&run.result, run.params.t_end);
        Ok(())
    }

    /// Names slot `slot` in the key of an exported figure (SVG, PNG): on
    /// screen the page's legend names the overlays, outside the canvases.
    /// The page names a pinned run by what differs from the current one, so
    /// it renames them as the current run changes. Throws for a bad slot.
    pub fn set_overlay_label(&mut self, slot: u32, label: &str) -> Result<(), JsError> {
        self.overlay_slot(slot)?;
        self.overlay_labels[slot as usize] = label.to_owned();
        Ok(())
    }

    /// Stops drawing slot `slot` (from the next [`Figure::draw`] on).
    pub fn clear_overlay(&mut self, slot: u32) -> Result<(), JsError> {
        self.overlay_slot(slot)?.clear();
        Ok(())
    }

    /// Stops drawing every overlay.
    pub fn clear_overlays(&mut self) {
        self.overlays.iter_mut().for_each(Overlay::clear);
    }

    /// How many overlay slots a Figure has (6: five pinned runs and the
    /// frozen-estimate baseline).
    pub fn overlay_slots() -> u32 {
        OVERLAY_SLOTS as u32
    }

    /// How each overlay slot is drawn, for a legend drawn outside the
    /// canvases: an array, one `{colour, colour_on_dark, dash}` per slot,
    /// the colours CSS colours (`#882255`; the second on the dark theme),
    /// `dash` the on/off lengths in CSS px.
    pub fn overlay_styles() -> Array {
        OVERLAY_STYLES
            .iter()
            .map(|style| {
                let object = Object::new();
                put(&object, "colour", style.colour.into());
                put(&object, "colour_on_dark", style.colour_on_dark.into());
                let dash: Array = style
                    .dash
                    .iter()
                    .map(|&length| JsValue::from(length))
                    .collect();
                put(&object, "dash", dash.into());
                JsValue::from(object)
            })
            .collect()
    }

    /// Tells the Figure that the canvases' CSS size or the device pixel
    /// ratio may have changed (call it from a resize observer, then
    /// [`Figure::draw`] the Run on screen again); the next draw re-reads them.
    pub fn invalidate_layout(&mut self) {
        self.fitted_scale = None;
    }
}

impl Figure {
    fn filled(&self, run: &Run) -> Result<(), JsError> {
        if run.is_filled() {
            Ok(())
        } else {
            Err(JsError::new("nothing to draw: the run holds no result"))
        }
    }
}

/// What an export says above its panels: the command that makes `run`
/// (exact, and already in the wasm) and the overlays' names.
fn export_header<'a>(run: &Run, labels: &'a [String]) -> plot::ExportHeader<'a> {
    plot::ExportHeader {
        caption: run.cli_command(),
        labels,
    }
}

/// `run` and the overlays shown; the time axis spans the longest horizon.
fn frame_of<'a>(overlays: &'a [Overlay], run: &'a Run) -> Frame<'a> {
    let t_end = overlays
        .iter()
        .filter(|overlay| overlay.shown)
        .map(|overlay| overlay.t_end)
        .fold(run.params.t_end, f64::max);
    Frame {
        result: &run.result,
        params: &run.params,
        overlays,
        t_end,
    }
}

impl Figure {
    fn overlay_slot(&mut self, slot: u32) -> Result<&mut Overlay, JsError> {
        self.overlays.get_mut(slot as usize).ok_or_else(|| {
            JsError::new(&format!(
                "no overlay slot {slot}: the slots are 0 to {}",
                OVERLAY_SLOTS - 1
            ))
        })
    }

    /// Sizes every canvas's backing store to its CSS size times the device
    /// pixel ratio (crisp on hi-DPI), and returns that ratio. A canvas that is
    /// not laid out keeps its size and is drawn at ratio 1.
    fn fit_canvases(&self) -> f64 {
        let ratio = web_sys::window()
            .map(|window| window.device_pixel_ratio())
            .filter(|ratio| ratio.is_finite() && *ratio > 0.0)
            .unwrap_or(1.0);
        let mut laid_out = true;
        for canvas in &self.canvases {
            let (css_width, css_height) = (canvas.client_width(), canvas.client_height());
            if css_width <= 0 || css_height <= 0 {
                laid_out = false;
                continue;
            }
            let width = (f64::from(css_width) * ratio).round() as u32;
            let height = (f64::from(css_height) * ratio).round() as u32;
            // Assigning the size clears the canvas and costs a reallocation:
            // only do it when the size really changed.
            if canvas.width() != width {
                canvas.set_width(width);
            }
            if canvas.height() != height {
                canvas.set_height(height);
            }
        }
        if laid_out {
            ratio
        } else {
            1.0
        }
    }
}

/// `all` → every panel; a panel's name → that one.
fn panels_named(name: &str) -> Result<Vec<Panel>, JsError> {
    if name == "all" {
        return Ok(Panel::ALL.to_vec());
    }
    Panel::named(name)
        .map(|panel| vec![panel])
        .map_err(|e| JsError::new(&format!("{e}, or all")))
}

fn canvas_by_id(id: &str) -> Result<HtmlCanvasElement, JsError> {
    web_sys::window()
        .and_then(|window| window.document())
        .and_then(|document| document.get_element_by_id(id))
        .ok_or_else(|| JsError::new(&format!("no element with id '{id}' on the page")))?
        .dyn_into::<HtmlCanvasElement>()
        .map_err(|_| JsError::new(&format!("element '{id}' is not a <canvas>")))
}
