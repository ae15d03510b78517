//! [`Figure`]: the four panel canvases and everything about drawing on them.
//! Drawing never simulates: a resize redraws the Run already there.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

use crate::js::now_ms;
use crate::plot::{self, Frame, Look, Panels, Scratch};
use crate::run::Run;

/// The four panels of the paper's figs. 2/3 (position, stiffness estimate,
/// force, Lyapunov function with σ), drawn from a [`Run`] with plotters.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Figure {
    panels: Panels,
    /// Device pixel ratio the canvases were last fitted at; `None` until the
    /// first fit and after [`Figure::invalidate_layout`]. Reading the CSS size
    /// forces a page layout, so it is done only when the layout changed.
    fitted_scale: Option<f64>,
    scratch: Scratch,
}

#[wasm_bindgen]
impl Figure {
    /// Binds to the four panel canvases by element id.
    #[wasm_bindgen(constructor)]
    pub fn new(
        position_id: &str,
        stiffness_id: &str,
        force_id: &str,
        energy_id: &str,
    ) -> Result<Figure, JsError> {
        Ok(Figure {
            panels: Panels {
                position: canvas_by_id(position_id)?,
                stiffness: canvas_by_id(stiffness_id)?,
                force: canvas_by_id(force_id)?,
                energy: canvas_by_id(energy_id)?,
            },
            fitted_scale: None,
            scratch: Scratch::default(),
        })
    }

    /// Draws `run` on all four panels. Returns the drawing time in ms.
    /// Throws when `run` is empty or a canvas fails.
    pub fn draw(&mut self, run: &Run) -> Result<f64, JsError> {
        self.draw_runs(run, None)
    }

    /// Draws `run` with `baseline` (a frozen-estimate Run, see
    /// [`crate::Model::simulate_baseline_into`]) overlaid on the force panel;
    /// an empty `baseline` is left out. Returns the drawing time in ms.
    pub fn draw_with_baseline(&mut self, run: &Run, baseline: &Run) -> Result<f64, JsError> {
        self.draw_runs(run, Some(baseline))
    }

    /// Tells the Figure that the canvases' CSS size or the device pixel
    /// ratio may have changed (call it from a resize observer, then
    /// [`Figure::draw`] the Run on screen again); the next draw re-reads them.
    pub fn invalidate_layout(&mut self) {
        self.fitted_scale = None;
    }
}

impl Figure {
    fn draw_runs(&mut self, run: &Run, baseline: Option<&Run>) -> Result<f64, JsError> {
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
        let frame = Frame {
            result: &run.result,
            baseline: baseline.filter(|b| b.is_filled()).map(|b| &b.result),
            params: &run.params,
            t_end: run.params.t_end,
        };
        plot::draw_all(&self.panels, Look { scale }, frame, &mut self.scratch)
            .map_err(|e| JsError::new(&format!("drawing failed: {e}")))?;
        Ok(now_ms() - started)
    }

    /// Sizes every canvas's backing store to its CSS size times the device
    /// pixel ratio (crisp on hi-DPI), and returns that ratio. A canvas that is
    /// not laid out keeps its size and is drawn at ratio 1.
    fn fit_canvases(&self) -> f64 {
        let ratio = web_sys::window()
            .map(|window| window.device_pixel_ratio())
            .filter(|ratio| ratio.is_finite() && *ratio > 0.0)
            .unwrap_or(1.0);
        let panels = [
            &self.panels.position,
            &self.panels.stiffness,
            &self.panels.force,
            &self.panels.energy,
        ];
        let mut laid_out = true;
        for canvas in panels {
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

fn canvas_by_id(id: &str) -> Result<HtmlCanvasElement, JsError> {
    web_sys::window()
        .and_then(|window| window.document())
        .and_then(|document| document.get_element_by_id(id))
        .ok_or_else(|| JsError::new(&format!("no element with id '{id}' on the page")))?
        .dyn_into::<HtmlCanvasElement>()
        .map_err(|_| JsError::new(&format!("element '{id}' is not a <canvas>")))
}
