//! # forcetrack-web
//!
//! The browser front of forcetrack: thin wasm-bindgen newtypes over
//! `forcetrack-core`, as rapier's JavaScript bindings are. JavaScript holds
//! three kinds of handle and never an array:
//!
//! - [`Model`] (`model.rs`): the inputs of the next run, parameters by their
//!   schema names (the horizon `t_end` among them) and the settings
//!   (integrator, controller); it simulates them into a [`Run`]. No DOM, so a
//!   Web Worker can own one. [`Model::schema`] hands JS the core's one
//!   parameter table.
//! - [`Run`] (`run.rs`): one result plus a copy of the inputs that made it, so
//!   what is on screen can always say what made it
//!   ([`Run::describe_difference`]). Its trace stays in wasm memory; JS gets
//!   small objects (metrics, final values, counters).
//! - [`Figure`] (`figure.rs`): the five panel canvases, drawn by the shared
//!   `forcetrack-plot` crate (the code `forcetrack plot` draws files with)
//!   through `plot.rs` and `canvas.rs`, with overlay slots for other runs
//!   (pinned runs, the frozen-estimate baseline) drawn over the current one.
//!   Drawing never simulates: a resize redraws the Run already on screen.
//!
//! - [`GainMap`] (`map.rs`): the cells of the gain map over two sliders'
//!   ranges from a Model's setting, run one by one in the page's Web Workers
//!   (`www/map-worker.js`); a Model's whole state crosses to a worker as
//!   [`Model::state_query`] (`state.rs`).
//!
//! No physics lives here: every number plotted comes from
//! [`forcetrack_core::simulate_into`].
//!
//! ## Why it is built this way (measured in headless Chromium, see `e2e/bench.mjs`)
//! - **Two result buffers, swapped on success**: the page keeps the Run on
//!   screen and a second Run that [`Model::simulate_into`] fills; they swap
//!   only when the run succeeds, so a failed run (bad input, divergence)
//!   leaves the last good plots and metrics in place, and no buffer is ever
//!   reallocated once warm: wasm memory stays flat.
//! - **At most 5,001 output rows**: 1 ms at the paper's 5 s horizon (the
//!   CLI's resolution), coarser beyond 5 s; the baseline overlay uses 1,001.
//! - **Min/max decimation to the plot's pixel columns** keeps one-sample
//!   peaks and the ode45 wiggles while capping canvas calls at about two per
//!   pixel column and series.
//! - **Text measured with the canvas's `measureText`** (`src/canvas.rs`):
//!   plotters' own wasm text measurement appends a `<span>` to the page and
//!   forces a layout per label, which made one redraw take 15–45 ms.
//! - **Canvas sizes are read only after [`Figure::invalidate_layout`]**:
//!   reading `clientWidth` forces a layout, and it only changes on resize.
//! - **Backing store = CSS size × devicePixelRatio**, all plot sizes scaled by
//!   the same ratio: crisp on hi-DPI screens.

mod canvas;
mod figure;
mod inspect;
mod js;
mod map;
mod model;
mod plot;
mod run;
mod state;

pub use figure::Figure;
pub use map::GainMap;
pub use model::Model;
pub use run::Run;

use wasm_bindgen::prelude::*;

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
