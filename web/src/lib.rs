//! # forcetrack-web
//!
//! The browser front of forcetrack: a thin wasm-bindgen layer over
//! `forcetrack-core`. It keeps the parameters, the simulation settings and the
//! result buffers in wasm memory behind one opaque [`App`] handle, re-runs the
//! core's simulation on request and draws the four panels of the paper's
//! figs. 2/3 with plotters on canvases. JavaScript only ever receives small
//! results (metrics and timings), never the traces.
//!
//! No physics lives here: every number plotted comes from
//! [`forcetrack_core::simulate_into`].
//!
//! ## Why it is built this way (measured in headless Chromium, see `e2e/bench.mjs`)
//! - **Two result buffers, swapped on success**: a failed run (bad input,
//!   divergence) leaves the last good plots and metrics in place, and no
//!   buffer is ever reallocated once warm, so wasm memory stays flat.
//! - **At most 5,001 output rows**: 1 ms at the paper's 5 s horizon (the
//!   CLI's resolution), coarser beyond 5 s; the baseline overlay uses 1,001.
//! - **Min/max decimation to the plot's pixel columns** keeps one-sample
//!   peaks and the ode45 wiggles while capping canvas calls at about two per
//!   pixel column and series.
//! - **Text measured with the canvas's `measureText`** (`src/canvas.rs`):
//!   plotters' own wasm text measurement appends a `<span>` to the page and
//!   forces a layout per label, which made one redraw take 15–45 ms.
//! - **Canvas sizes are read only after [`App::invalidate_layout`]**: reading
//!   `clientWidth` forces a layout, and it only changes on resize.
//! - **Backing store = CSS size × devicePixelRatio**, all plot sizes scaled by
//!   the same ratio: crisp on hi-DPI screens.

mod canvas;
mod plot;
mod series;

use forcetrack_core::params::check_range;
use forcetrack_core::{
    simulate_into, ControllerKind, Params, Preset, SimConfig, SimResult, Tolerance,
};
use js_sys::{Object, Reflect};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

use plot::{Frame, Look, Panels, Scratch};

/// Output interval at short horizons, s: the core's (and the CLI's) default,
/// so the page's metrics have the CLI's 1 ms resolution at the paper's 5 s.
const DT_FINEST: f64 = 0.001;

/// Most output intervals per run: longer horizons coarsen `dt` instead, so
/// the buffers never outgrow their first size (5,001 rows, flat memory).
const MAX_INTERVALS: f64 = 5000.0;

/// Output intervals of the frozen-estimate baseline: it is only overlaid on
/// the force panel (a smooth curve) and its settled force read off its last
/// row, so a coarser grid halves its cost without changing what is shown.
const BASELINE_INTERVALS: f64 = 1000.0;

/// Horizons the page allows, s: long enough to see the adaptation settle,
/// short enough that a drag stays interactive.
const T_END_MIN: f64 = 0.1;
const T_END_MAX: f64 = 60.0;

/// Step budget per run (the paper's trials need ~300 steps): a hopeless input
/// fails after a fraction of a second, not after the core's default 200,000
/// steps, so a slider drag never freezes the page for long.
const MAX_STEPS: usize = 50_000;

/// Installs a panic hook that logs to the console and also writes the panic
/// message into the element `element_id` (and un-hides it), so a panic never
/// leaves a silently dead page.
#[wasm_bindgen]
pub fn init_panic_reporting(element_id: &str) {
    let element_id = element_id.to_owned();
    std::panic::set_hook(Box::new(move |info| {
        console_error_panic_hook::hook(info);
        let element = web_sys::window()
            .and_then(|window| window.document())
            .and_then(|document| document.get_element_by_id(&element_id));
        if let Some(element) = element {
            element.set_text_content(Some(&format!(
                "The simulation crashed: {info}. Reload the page to start again."
            )));
            // Best effort: we are already panicking, nothing more to report.
            let _ = element.remove_attribute("hidden");
        }
    }));
}

/// Bytes of wasm linear memory currently reserved (grows, never shrinks), for
/// the page benchmark's check that redraws do not leak.
#[wasm_bindgen]
pub fn memory_bytes() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        (core::arch::wasm32::memory_size(0) * 65_536) as f64
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        0.0
    }
}

/// The whole demo state: parameters, settings, result buffers and canvases.
#[wasm_bindgen]
#[derive(Debug)]
pub struct App {
    params: Params,
    config: SimConfig,
    /// The last good run: what the plots show.
    shown: SimResult,
    /// Buffers for the next run, swapped with `shown` only when it succeeds,
    /// so a failed run leaves the last good plots and numbers in place.
    candidate: SimResult,
    /// The frozen-estimate baseline (same parameters, no adaptation).
    baseline: SimResult,
    show_baseline: bool,
    panels: Panels,
    /// Device pixel ratio the canvases were last fitted at; `None` until the
    /// first fit and after [`App::invalidate_layout`]. Reading the CSS size
    /// forces a page layout, so it is done only when the layout changed.
    fitted_scale: Option<f64>,
    scratch: Scratch,
}

#[wasm_bindgen]
impl App {
    /// Binds to the four panel canvases by element id, starting from trial B.
    #[wasm_bindgen(constructor)]
    pub fn new(
        position_id: &str,
        stiffness_id: &str,
        force_id: &str,
        energy_id: &str,
    ) -> Result<App, JsError> {
        let panels = Panels {
            position: canvas_by_id(position_id)?,
            stiffness: canvas_by_id(stiffness_id)?,
            force: canvas_by_id(force_id)?,
            energy: canvas_by_id(energy_id)?,
        };
        let mut app = App {
            params: Params::default(),
            config: SimConfig {
                max_steps: MAX_STEPS,
                ..SimConfig::default()
            },
            shown: SimResult::default(),
            candidate: SimResult::default(),
            baseline: SimResult::default(),
            show_baseline: false,
            panels,
            fitted_scale: None,
            scratch: Scratch::default(),
        };
        app.set_horizon(app.config.t_end);
        Ok(app)
    }

    /// Sets one parameter by its page name (the core's names plus `t_end`).
    /// On error nothing changes and the message names the parameter, the
    /// value and the allowed range.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), JsError> {
        if name == "t_end" {
            let t_end = check_range("t_end", value, T_END_MIN, T_END_MAX, "s").map_err(js_error)?;
            self.set_horizon(t_end);
            return Ok(());
        }
        self.params.set(name, value).map_err(js_error)
    }

    /// Reads one parameter by its page name.
    pub fn get_param(&self, name: &str) -> Result<f64, JsError> {
        if name == "t_end" {
            return Ok(self.config.t_end);
        }
        self.params.get(name).map_err(js_error)
    }

    /// Loads `trial-a` or `trial-b` (parameters only; the integrator, the
    /// controller and the horizon stay as chosen).
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsError> {
        let preset = Preset::from_name(name).map_err(js_error)?;
        self.params = Params::preset(preset);
        Ok(())
    }

    /// `accurate` (rtol 1e-9) or `ode45` (MATLAB's defaults, as in the paper).
    pub fn set_integrator(&mut self, name: &str) -> Result<(), JsError> {
        self.config.tolerance = match name {
            "accurate" => Tolerance::Accurate,
            "ode45" => Tolerance::Ode45,
            other => {
                return Err(JsError::new(&format!(
                    "unknown integrator '{other}': known names are accurate ode45"
                )))
            }
        };
        Ok(())
    }

    /// `adaptive` (the paper's controller) or `frozen` (estimates fixed at
    /// their initial guesses; `fixed` is accepted too).
    pub fn set_controller(&mut self, name: &str) -> Result<(), JsError> {
        self.config.controller = ControllerKind::from_name(name).ok_or_else(|| {
            JsError::new(&format!(
                "unknown controller '{name}': known names are adaptive frozen"
            ))
        })?;
        Ok(())
    }

    /// Overlays the frozen-estimate force on the force panel (the paper's
    /// argument: without adaptation F_e misses F_d).
    pub fn set_show_baseline(&mut self, show: bool) {
        self.show_baseline = show;
    }

    /// Tells the App that the canvases' CSS size or the device pixel ratio
    /// may have changed (call it from a resize observer); the next redraw
    /// re-reads them.
    pub fn invalidate_layout(&mut self) {
        self.fitted_scale = None;
    }

    /// Re-simulates and redraws all four panels. Returns a small object with
    /// the metrics and timings (`sim_ms`, `draw_ms`). Throws an `Error` whose
    /// message says what went wrong (bad parameters, divergence, a canvas
    /// failure); the last good plots stay on screen.
    pub fn redraw(&mut self) -> Result<JsValue, JsError> {
        let started = now_ms();
        simulate_into(&self.params, &self.config, &mut self.candidate).map_err(js_error)?;
        let baseline_ok = self.show_baseline
            && self.config.controller == ControllerKind::Adaptive
            && simulate_into(
                &self.params,
                &SimConfig {
                    controller: ControllerKind::Fixed,
                    dt: self.config.t_end / BASELINE_INTERVALS,
                    ..self.config
                },
                &mut self.baseline,
            )
            .is_ok();
        std::mem::swap(&mut self.shown, &mut self.candidate);
        let simulated = now_ms();

        let scale = match self.fitted_scale {
            Some(scale) => scale,
            None => {
                let scale = self.fit_canvases();
                self.fitted_scale = Some(scale);
                scale
            }
        };
        let look = Look { scale };
        let frame = Frame {
            result: &self.shown,
            baseline: baseline_ok.then_some(&self.baseline),
            params: &self.params,
            t_end: self.config.t_end,
        };
        plot::draw_all(&self.panels, look, frame, &mut self.scratch)
            .map_err(|e| JsError::new(&format!("drawing failed: {e}")))?;
        let drawn = now_ms();

        Ok(self.summary(simulated - started, drawn - simulated, baseline_ok))
    }
}

impl App {
    fn set_horizon(&mut self, t_end: f64) {
        self.config.t_end = t_end;
        self.config.dt = DT_FINEST.max(t_end / MAX_INTERVALS);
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

    /// The small object `redraw` returns. Missing times are `null`.
    fn summary(&self, sim_ms: f64, draw_ms: f64, baseline_ok: bool) -> JsValue {
        let object = Object::new();
        let put = |key: &str, value: JsValue| {
            // Setting a property on a fresh plain object cannot fail.
            let _ = Reflect::set(&object, &JsValue::from_str(key), &value);
        };
        let optional = |value: Option<f64>| value.map_or(JsValue::NULL, JsValue::from_f64);
        put("sim_ms", JsValue::from_f64(sim_ms));
        put("draw_ms", JsValue::from_f64(draw_ms));
        for (name, value) in self.shown.metrics.entries() {
            put(name, optional(value));
        }
        let trace = &self.shown.trace;
        let last = |column: &[f64]| column.last().copied();
        put("final_force", optional(last(&trace.f_e)));
        put("final_k_hat", optional(last(&trace.k_hat)));
        put("final_b_hat", optional(last(&trace.b_hat)));
        put("final_lyapunov", optional(last(&trace.lyapunov)));
        put(
            "baseline_final_force",
            optional(
                baseline_ok
                    .then(|| last(&self.baseline.trace.f_e))
                    .flatten(),
            ),
        );
        put("steps", JsValue::from_f64(self.shown.stats.steps as f64));
        put(
            "rhs_evals",
            JsValue::from_f64(self.shown.stats.rhs_evals as f64),
        );
        put("rows", JsValue::from_f64(trace.len() as f64));
        object.into()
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

fn js_error(error: impl std::fmt::Display) -> JsError {
    JsError::new(&error.to_string())
}

/// `performance.now()` in ms, or 0 where there is no clock.
fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|window| window.performance())
        .map_or(0.0, |performance| performance.now())
}
