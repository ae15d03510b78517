//! [`GainMap`]: the cells of the page's gain map, for a Web Worker to run.
//! A map is a [`Sweep`] of the core over the sliders' ranges of two
//! parameters, from a Model's current setting; each cell is
//! [`forcetrack_core::sweep::run_cell`] with the page's run settings, so it
//! is the run the page makes when that cell is loaded into the sliders (its
//! metrics bit for bit), and `forcetrack sweep`'s cell for the same values
//! (for every cell that needs fewer than the page's 50,000 steps: the CLI's
//! budget is 200,000, see [`crate::model`]). No DOM.

use forcetrack_core::schema::{self, Scale};
use forcetrack_core::sweep::{Axis, Sweep};
use forcetrack_core::{ParamError, METRICS};
use js_sys::Object;
use wasm_bindgen::prelude::*;

use crate::js::{js_error, put};
use crate::model::{page_config, Model};
use crate::state::parse_number;

/// Values per cell in [`GainMap::run_cell`]'s output: the metrics of
/// [`crate::Run::metric_specs`], in that order.
pub const METRICS_PER_CELL: usize = METRICS.len();

/// The axis of `name` over its slider's range, `points` values, spaced as
/// the slider is (log for α, β).
fn slider_axis(name: &str, points: u32) -> Result<Axis, ParamError> {
    let spec = schema::spec(name)?;
    let slider = spec.slider.ok_or_else(|| ParamError::Inconsistent {
        what: format!("{name} has no slider: a map axis is a parameter with a slider"),
    })?;
    Axis::new(
        spec.name,
        slider.min,
        slider.max,
        points as usize,
        slider.scale,
    )
}

/// A map axis as the page and its link write it: `NAME` (over the slider's
/// range, spaced as the slider is) or `NAME:LO:HI:lin|log` (any range
/// inside the parameter's allowed one; `:lin` may be left out), `points`
/// values. Checked as `forcetrack sweep --x` checks its axes, with the same
/// messages.
pub(crate) fn map_axis(text: &str, points: u32) -> Result<Axis, ParamError> {
    let bad = |why: String| ParamError::Inconsistent {
        what: format!(
            "map axis '{}': {why}; expected NAME or NAME:LO:HI:lin|log",
            text.chars().take(40).collect::<String>()
        ),
    };
    let parts: Vec<&str> = text.split(':').collect();
    let (name, lo, hi, spacing) = match parts.as_slice() {
        [name] => return slider_axis(name, points),
        [name, lo, hi] => (name, lo, hi, "lin"),
        [name, lo, hi, spacing] => (name, lo, hi, *spacing),
        _ => return Err(bad("wrong number of ':' fields".into())),
    };
    let number = |field: &str, what: &str| {
        parse_number(field).ok_or_else(|| {
            bad(format!(
                "{what} '{}' is not a number",
                field.chars().take(40).collect::<String>()
            ))
        })
    };
    let spacing = match spacing {
        "lin" => Scale::Linear,
        "log" => Scale::Log,
        other => {
            return Err(bad(format!(
                "spacing '{}' is not lin or log",
                other.chars().take(40).collect::<String>()
            )))
        }
    };
    if schema::spec(name)?.slider.is_none() {
        return slider_axis(name, points);
    }
    Axis::new(
        name,
        number(lo, "LO")?,
        number(hi, "HI")?,
        points as usize,
        spacing,
    )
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
    /// Values per cell of [`GainMap::run_cell`]'s output: one per metric of
    /// `Run.metric_specs()`, in that order.
    pub fn metrics_per_cell() -> usize {
        METRICS_PER_CELL
    }

    /// The map of `model`'s current setting (parameters, integrator,
    /// controller) over the axes `x` and `y` (`NAME` for a slider's range,
    /// or `NAME:LO:HI:lin|log`; see [`GainMap::axis`]), `points` values
    /// each (2 to 1024). Throws for a name without a slider, two equal
    /// names, a bad range or count.
    #[wasm_bindgen(constructor)]
    pub fn new(model: &Model, x: &str, y: &str, points: u32) -> Result<GainMap, JsError> {
        let config = page_config(model.settings, model.params.t_end);
        let sweep = Sweep::new(
            map_axis(x, points).map_err(js_error)?,
            map_axis(y, points).map_err(js_error)?,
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
        let axis = map_axis(name, points).map_err(js_error)?;
        Ok((0..axis.count).map(|i| axis.value(i)).collect())
    }

    /// A map axis checked (`NAME` over its slider's range, or
    /// `NAME:LO:HI:lin|log` inside the parameter's allowed range, as
    /// `forcetrack sweep --x` checks it): `{name, lo, hi, log, values}`
    /// (`values`: the `points` values of its cells). Throws what is wrong,
    /// with the value and the allowed range.
    pub fn axis(text: &str, points: u32) -> Result<Object, JsError> {
        let axis = map_axis(text, points).map_err(js_error)?;
        let values: Vec<f64> = (0..axis.count).map(|i| axis.value(i)).collect();
        let object = Object::new();
        put(&object, "name", axis.name.into());
        put(&object, "lo", axis.lo.into());
        put(&object, "hi", axis.hi.into());
        put(&object, "log", (axis.spacing == Scale::Log).into());
        put(
            &object,
            "values",
            js_sys::Float64Array::from(values.as_slice()).into(),
        );
        Ok(object)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_axis_is_a_slider_or_a_checked_range() {
        let slider = map_axis("alpha", 64).unwrap();
        assert_eq!(slider.spacing, Scale::Log);
        let range = map_axis("k:5:100:log", 16).unwrap();
        assert_eq!((range.lo, range.hi, range.count), (5.0, 100.0, 16));
        assert_eq!(range.spacing, Scale::Log);
        assert_eq!(map_axis("bt:1:2", 8).unwrap().spacing, Scale::Linear);
        for (text, needle) in [
            ("q", "unknown parameter 'q'"),
            ("k:5", "wrong number of ':' fields"),
            ("k:abc:5", "LO 'abc' is not a number"),
            ("k:5:1", "LO = 5 must be below HI = 1"),
            ("k:5:1e9", "out of range"),
            ("b:0:2:log", "a log axis needs LO > 0"),
            ("k:1:10:cubic", "spacing 'cubic' is not lin or log"),
            ("seed", "seed has no slider"),
        ] {
            let error = map_axis(text, 64).unwrap_err().to_string();
            assert!(error.contains(needle), "{text}: {error}");
        }
    }
}
