//! [`GainMap`]: the cells of the page's gain map, for a Web Worker to run.
//! A map is a [`Sweep`] of the core over the sliders' ranges of two
//! parameters, from a Model's current setting; each cell is
//! [`forcetrack_core::sweep::run_cell`] with the page's run settings, so it
//! is the run the page makes when that cell is loaded into the sliders (its
//! metrics bit for bit), and `forcetrack sweep`'s cell for the same values
//! (for every cell that needs fewer than the page's 50,000 steps: the CLI's
//! budget is 200,000, see [`crate::model`]). No DOM.

use forcetrack_core::schema;
use forcetrack_core::sweep::{Axis, Sweep};
use forcetrack_core::METRICS;
use wasm_bindgen::prelude::*;

use crate::js::js_error;
use crate::model::{page_config, Model};

/// Values per cell in [`GainMap::run_cell`]'s output: the metrics of
/// [`crate::Run::metric_specs`], in that order.
pub const METRICS_PER_CELL: usize = METRICS.len();

/// The axis of `name` over its slider's range, `points` values, spaced as
/// the slider is (log for α, β).
fn slider_axis(name: &str, points: u32) -> Result<Axis, JsError> {
    let spec = schema::spec(name).map_err(js_error)?;
    let slider = spec.slider.ok_or_else(|| {
        JsError::new(&format!(
            "{name} has no slider: a map axis is a parameter with a slider"
        ))
    })?;
    Axis::new(
        spec.name,
        slider.min,
        slider.max,
        points as usize,
        slider.scale,
    )
    .map_err(js_error)
}

/// The cells of one gain map: `points × points` runs of a Model's setting
/// with two parameters set to the values of their axes (over the sliders'
/// ranges). Cell `index` is row-major, `y` outer: `x` index `index % points`,
/// `y` index `index / points` (the order of `forcetrack sweep`'s CSV).
#[wasm_bindgen]
#[derive(Debug)]
pub struct GainMap {
    sweep: Sweep,
}

#[wasm_bindgen]
impl GainMap {
    /// The map of `model`'s current setting (parameters, integrator,
    /// controller) over the slider ranges of `x` and `y` (schema names),
    /// `points` values each (2 to 1024). Throws for a name without a slider,
    /// two equal names, or a bad count.
    #[wasm_bindgen(constructor)]
    pub fn new(model: &Model, x: &str, y: &str, points: u32) -> Result<GainMap, JsError> {
        let config = page_config(model.settings, model.params.t_end);
        let sweep = Sweep::new(
            slider_axis(x, points)?,
            slider_axis(y, points)?,
            model.params.clone(),
            config,
        )
        .map_err(js_error)?;
        Ok(GainMap { sweep })
    }

    /// The `points` values of the axis of `name` over its slider's range,
    /// exactly [`Axis::value`] (the ends are the slider's ends), in the
    /// parameter's unit.
    pub fn axis_values(name: &str, points: u32) -> Result<Vec<f64>, JsError> {
        let axis = slider_axis(name, points)?;
        Ok((0..axis.count).map(|i| axis.value(i)).collect())
    }

    /// Number of cells, `points²`.
    pub fn cells(&self) -> u32 {
        self.sweep.cells() as u32
    }

    /// The `x` value of cell `index`, in its parameter's unit.
    pub fn x_of(&self, index: u32) -> f64 {
        self.sweep.values(index as usize).0
    }

    /// The `y` value of cell `index`, in its parameter's unit.
    pub fn y_of(&self, index: u32) -> f64 {
        self.sweep.values(index as usize).1
    }

    /// Runs cell `index` (one solve with the streaming metrics, no trace)
    /// and writes its metrics into `metrics[0..8]` in the order of
    /// [`crate::Run::metric_specs`], `NaN` for a value that does not exist
    /// (not settled, no contact). Returns `undefined` when the run
    /// completed, else why it failed (then `metrics` is all `NaN`).
    pub fn run_cell(&self, index: u32, metrics: &mut [f64]) -> Result<Option<String>, JsError> {
        if index as usize >= self.sweep.cells() || metrics.len() < METRICS_PER_CELL {
            return Err(JsError::new(&format!(
                "cell {index} of {}, {} output slots: need a cell below the count and {METRICS_PER_CELL} slots",
                self.sweep.cells(),
                metrics.len()
            )));
        }
        let cell = self.sweep.run_cell(index as usize);
        match cell.outcome {
            Ok(found) => {
                for (slot, (_, value)) in metrics.iter_mut().zip(found.entries()) {
                    *slot = value.unwrap_or(f64::NAN);
                }
                Ok(None)
            }
            Err(error) => {
                metrics[..METRICS_PER_CELL].fill(f64::NAN);
                Ok(Some(error.to_string()))
            }
        }
    }
}
