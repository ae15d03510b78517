//! [`Run`]: one result and the inputs that made it. JavaScript holds Runs as
//! handles (the shown run, the next run's buffers, the baseline overlay, a
//! pinned run); their traces stay in wasm memory and only small numbers and
//! strings cross the boundary. No DOM here.

use forcetrack_core::plausibility::warnings;
use forcetrack_core::sampled_linear::StabilityLimit;
use forcetrack_core::schema::{self, ParamSpec, PARAMS};
use forcetrack_core::{Params, Preset, SimConfig, SimResult, METRICS};
use js_sys::{Array, Object};
use wasm_bindgen::prelude::*;

use crate::js::{js_error, optional, put};
use crate::model::{controller_name, integrator_name, settings_object, Model};

/// A simulated run: its trace, counters and metrics, plus a copy of the
/// parameters and settings that made it and the preset they started from.
/// Filled by [`Model::simulate`], [`Model::simulate_into`] or
/// [`Model::simulate_baseline_into`]; drawn by [`crate::Figure::draw`].
#[wasm_bindgen]
#[derive(Debug, Clone)]
pub struct Run {
    pub(crate) result: SimResult,
    pub(crate) params: Params,
    pub(crate) config: SimConfig,
    pub(crate) preset: Preset,
    filled: bool,
    sim_ms: f64,
    /// The sampled loop's stability limit for these inputs: `None` when not
    /// looked for (only [`Model::simulate_into`] looks), `Some(None)` when
    /// there is none (the continuous run does not come to rest in contact).
    pub(crate) limit: Option<Option<StabilityLimit>>,
}

impl Default for Run {
    fn default() -> Self {
        Run {
            result: SimResult::default(),
            params: Params::preset(Preset::TrialB),
            config: SimConfig::default(),
            preset: Preset::TrialB,
            filled: false,
            sim_ms: 0.0,
            limit: None,
        }
    }
}

impl Run {
    /// Marks the Run empty before its buffers are refilled.
    pub(crate) fn clear(&mut self) {
        self.filled = false;
        self.limit = None;
    }

    /// Records the inputs of the result just simulated into it.
    pub(crate) fn record(&mut self, params: &Params, config: SimConfig, preset: Preset, ms: f64) {
        self.params.clone_from(params);
        self.config = config;
        self.preset = preset;
        self.sim_ms = ms;
        self.filled = true;
    }

    /// True when the Run holds a result.
    pub(crate) fn is_filled(&self) -> bool {
        self.filled
    }

    /// The inputs that differ between this run and `params`/`settings`, as
    /// "symbol = value unit" of this run's values, comma separated.
    pub(crate) fn difference(&self, params: &Params, settings: &SimConfig) -> String {
        self.difference_in(params, settings, Units::Shown)
    }

    fn difference_in(&self, params: &Params, settings: &SimConfig, units: Units) -> String {
        let mut parts = Vec::new();
        for spec in PARAMS {
            let (Ok(ours), Ok(theirs)) = (self.params.get(spec.name), params.get(spec.name)) else {
                continue;
            };
            // Both follow other parameters: any difference shows there.
            if ours.is_derived() && theirs.is_derived() {
                continue;
            }
            if ours.value() != theirs.value() {
                parts.push(match units {
                    Units::Shown => describe(spec, ours.value()),
                    Units::Left => format!("{} = {}", spec.symbol, significant(ours.value())),
                });
            }
        }
        if integrator_name(self.config.tolerance) != integrator_name(settings.tolerance) {
            parts.push(format!(
                "{} integrator",
                integrator_name(self.config.tolerance)
            ));
        }
        if self.params.setpoint.shape != params.setpoint.shape {
            parts.push(format!("{} set-point", self.params.setpoint.shape.name()));
        }
        if self.params.implementation.velocity != params.implementation.velocity {
            parts.push(format!(
                "velocity by {}",
                self.params.implementation.velocity.name()
            ));
        }
        if self.config.controller != settings.controller {
            parts.push(format!(
                "{} controller",
                controller_name(self.config.controller)
            ));
        }
        parts.join(", ")
    }
}

/// Whether a difference names the units (a banner) or not (a legend entry).
#[derive(Debug, Clone, Copy)]
enum Units {
    Shown,
    Left,
}

/// `symbol = value unit`, as the page shows an input (`B_t = 3 N·s/m`).
pub(crate) fn describe(spec: &ParamSpec, value: f64) -> String {
    let value = significant(value);
    if spec.unit.is_empty() {
        format!("{} = {value}", spec.symbol)
    } else {
        format!("{} = {value} {}", spec.symbol, spec.unit)
    }
}

/// `value` to `digits` significant digits, trailing zeros dropped (`2.8`,
/// `0.952`), for a figure read at a glance.
pub(crate) fn significant_digits(value: f64, digits: i32) -> String {
    if value == 0.0 || !value.is_finite() {
        return significant(value);
    }
    let decimals = (digits - 1 - value.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// Six significant digits, trailing zeros dropped; an exponent below 1e-4 and
/// from 1e6 (`1e-7`, `0.0375`, `25`, `∞`).
pub(crate) fn significant(value: f64) -> String {
    if value.is_nan() {
        return "NaN".to_owned();
    }
    if value.is_infinite() {
        return if value > 0.0 { "∞" } else { "−∞" }.to_owned();
    }
    if value == 0.0 {
        return "0".to_owned();
    }
    let trim = |text: &str| -> String {
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text.to_owned()
        }
    };
    let magnitude = value.abs();
    if (1e-4..1e6).contains(&magnitude) {
        let digits = (5 - magnitude.log10().floor() as i32).max(0) as usize;
        trim(&format!("{value:.digits$}"))
    } else {
        let text = format!("{value:.5e}");
        match text.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa)),
            None => text,
        }
    }
}

#[wasm_bindgen]
impl Run {
    /// An empty Run, to be filled by [`Model::simulate_into`] (a page keeps
    /// two, swapping them when a run succeeds, so nothing is reallocated).
    #[wasm_bindgen(constructor)]
    pub fn new() -> Run {
        Run::default()
    }

    /// True when the Run holds no result (new, or its last fill failed).
    pub fn is_empty(&self) -> bool {
        !self.filled
    }

    /// A copy of this Run (to pin it while the shown runs go on).
    pub fn copy(&self) -> Run {
        self.clone()
    }

    /// The metrics as a plain object, one key per metric of
    /// [`Run::metric_specs`] (`contact_time`, …, `iae`, `peak_abs_f_in`);
    /// a value that does not exist (no contact, not settled) is `null`.
    pub fn metrics(&self) -> Object {
        let object = Object::new();
        for (name, value) in self.result.metrics.entries() {
            put(&object, name, optional(value.filter(|_| self.filled)));
        }
        object
    }

    /// The sampled loop's stability limit for this run's inputs, as the
    /// page shows it beside T_s: `{limit}` (s, `null` when there is none
    /// in the allowed range or it is not known), `text` ("stable up to
    /// T_s ≈ 2.8 ms"; empty when not known) and `beyond` (this run's T_s
    /// is past it).
    pub fn ts_stability(&self) -> Object {
        let object = Object::new();
        let looked = self.limit.filter(|_| self.filled);
        let limit = looked.flatten();
        let ts = self.params.implementation.ts;
        let text = match looked {
            Some(Some(StabilityLimit::At(limit))) => format!(
                "stable up to T_s ≈ {} ms",
                significant_digits(limit * 1e3, 3)
            ),
            Some(Some(StabilityLimit::Always(longest))) => {
                format!("stable at every T_s up to {} s", significant(longest))
            }
            Some(Some(StabilityLimit::Never)) => format!(
                "unstable sampled at every T_s allowed (from {} s)",
                significant(forcetrack_core::implementation::Implementation::MIN_TS)
            ),
            Some(None) => {
                "no stability limit for T_s: the continuous run does not come to rest in contact"
                    .to_owned()
            }
            None => String::new(),
        };
        put(
            &object,
            "limit",
            optional(limit.and_then(StabilityLimit::value)),
        );
        put(&object, "text", text.into());
        put(
            &object,
            "beyond",
            limit
                .is_some_and(|limit| ts > 0.0 && !limit.allows(ts))
                .into(),
        );
        object
    }

    /// What makes this run physically absurd, one sentence each (empty for
    /// a plausible run): a sampled loop past its limit, |F_in| over 100 ×
    /// F_d, the robot ending over 1 m from the tissue.
    pub fn warnings(&self) -> Array {
        if !self.filled {
            return Array::new();
        }
        warnings(&self.params, &self.result.metrics, self.limit.flatten())
            .iter()
            .map(|warning| JsValue::from(warning.to_string()))
            .collect()
    }

    /// What the run's numbers do not say by themselves: that `k̂_e` ends
    /// held at a bound of its projection (the force then settles where the
    /// bound puts it), one sentence; `null` when it does not.
    pub fn bound_note(&self) -> Option<String> {
        if !self.filled {
            return None;
        }
        let metrics = &self.result.metrics;
        metrics
            .k_hat_at_bound
            .note(self.params.k_hat_bounds(), metrics.settling_time.is_some())
    }

    /// The last row, as a plain object: `t`, `x`, `f_e`, `k_hat`, `b_hat`,
    /// `lyapunov` (all `null` when empty).
    pub fn finals(&self) -> Object {
        let object = Object::new();
        let trace = &self.result.trace;
        let last = |column: &[f64]| column.last().copied().filter(|_| self.filled);
        for (key, column) in [
            ("t", &trace.t),
            ("x", &trace.x),
            ("f_e", &trace.f_e),
            ("k_hat", &trace.k_hat),
            ("b_hat", &trace.b_hat),
            ("lyapunov", &trace.lyapunov),
        ] {
            put(&object, key, optional(last(column)));
        }
        object
    }

    /// Counters as a plain object: `steps`, `rejected_steps`, `rhs_evals`,
    /// `rows`, and `sim_ms` (wall time of the simulation).
    pub fn stats(&self) -> Object {
        let object = Object::new();
        let stats = &self.result.stats;
        put(&object, "steps", (stats.steps as f64).into());
        put(
            &object,
            "rejected_steps",
            (stats.rejected_steps as f64).into(),
        );
        put(&object, "rhs_evals", (stats.rhs_evals as f64).into());
        put(&object, "rows", (self.result.trace.len() as f64).into());
        put(&object, "sim_ms", self.sim_ms.into());
        object
    }

    /// The value this run used for one parameter (schema name).
    pub fn param(&self, name: &str) -> Result<f64, JsError> {
        self.params
            .get(name)
            .map(|value| value.value())
            .map_err(js_error)
    }

    /// The value this run used for one parameter with its symbol and unit
    /// (`n = 1.8`, `B_t = 3 N·s/m`).
    pub fn describe_param(&self, name: &str) -> Result<String, JsError> {
        let spec = schema::spec(name).map_err(js_error)?;
        let value = self.params.get(name).map_err(js_error)?;
        Ok(describe(spec, value.value()))
    }

    /// What differs between the inputs of this run and the model's current
    /// ones, as this run's values: `K = 6 1/s, B_t = 3 N·s/m, ode45
    /// integrator`. Empty when they agree (what is shown is what is set).
    pub fn describe_difference(&self, model: &Model) -> String {
        self.difference(&model.params, &model.settings)
    }

    /// What differs between the inputs of this run and those of `current`
    /// (another Run: the one a pinned run is drawn over), as this run's
    /// values with units, like [`Run::describe_difference`]: `K = 40 1/s,
    /// B_t = 3 N·s/m`. Empty when they agree.
    pub fn describe_difference_from(&self, current: &Run) -> String {
        self.difference(&current.params, &current.config)
    }

    /// The same difference as a legend names it, without units: `K = 40,
    /// B_t = 3` (`same inputs` when they agree).
    pub fn difference_label(&self, current: &Run) -> String {
        let label = self.difference_in(&current.params, &current.config, Units::Left);
        if label.is_empty() {
            "same inputs".to_owned()
        } else {
            label
        }
    }

    /// The settings the run was made with, as a plain object: `integrator`,
    /// `controller`, `setpoint`, `velocity` and `preset` (the one its
    /// parameters started from).
    pub fn settings(&self) -> Object {
        settings_object(&self.config, &self.params, self.preset)
    }

    /// Name, unit and meaning of every metric, in the order of
    /// [`Run::metrics`]: an array of `{name, unit, meaning}`.
    pub fn metric_specs() -> Array {
        METRICS
            .iter()
            .map(|(name, unit, meaning)| {
                let object = Object::new();
                put(&object, "name", (*name).into());
                put(&object, "unit", (*unit).into());
                put(&object, "meaning", (*meaning).into());
                JsValue::from(object)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcetrack_core::{simulate_into, ControllerKind, Tolerance};

    fn run_of(params: &Params) -> Run {
        let mut run = Run::default();
        let config = crate::model::page_config(SimConfig::default(), params.t_end);
        simulate_into(params, &config, &mut run.result).expect("simulates");
        run.record(params, config, Preset::TrialB, 0.0);
        run
    }

    #[test]
    fn a_run_agrees_with_the_inputs_that_made_it() {
        let params = Params::preset(Preset::TrialB);
        let run = run_of(&params);
        assert!(run.is_filled());
        assert_eq!(run.difference(&params, &SimConfig::default()), "");
    }

    #[test]
    fn the_difference_names_the_runs_values_with_symbols_and_units() {
        let mut params = Params::preset(Preset::TrialB);
        params.set("k", 6.0).expect("K");
        params.set("bt", 3.0).expect("B_t");
        let run = run_of(&params);
        let mut now = params.clone();
        now.set("k", 7.0).expect("K");
        now.set("bt", 2.5).expect("B_t");
        now.set("n", 1.5).expect("n");
        let settings = SimConfig {
            tolerance: Tolerance::Ode45,
            controller: ControllerKind::Fixed,
            ..SimConfig::default()
        };
        assert_eq!(
            run.difference(&now, &settings),
            "n = 1.8, B_t = 3 N·s/m, K = 6 1/s, accurate integrator, adaptive controller"
        );
    }

    #[test]
    fn a_legend_label_names_the_pinned_runs_values_against_the_current_run() {
        let mut params = Params::preset(Preset::TrialB);
        params.set("k", 40.0).expect("K");
        params.set("bt", 3.0).expect("B_t");
        let pinned = run_of(&params);
        let current = run_of(&Params::preset(Preset::TrialB));
        assert_eq!(pinned.difference_label(&current), "B_t = 3, K = 40");
        assert_eq!(
            pinned.describe_difference_from(&current),
            "B_t = 3 N·s/m, K = 40 1/s"
        );
        assert_eq!(current.difference_label(&current.copy()), "same inputs");
        assert_eq!(current.describe_difference_from(&current), "");
    }

    #[test]
    fn derived_values_that_follow_a_change_are_not_named_twice() {
        let params = Params::preset(Preset::TrialB);
        let run = run_of(&params);
        let mut now = params.clone();
        now.set("ke", 60.0).expect("k_e");
        // k̂_e(0) and k̂_min follow k_e in both: only k_e is named.
        assert_eq!(run.difference(&now, &SimConfig::default()), "k_e = 50 N/mⁿ");
        now.set("ke", 50.0).expect("k_e");
        now.set("k_hat0", 40.0).expect("k̂_e(0)");
        assert_eq!(
            run.difference(&now, &SimConfig::default()),
            "k̂_e(0) = 37.5 N/mⁿ"
        );
    }

    #[test]
    fn a_glance_figure_has_the_digits_asked_for() {
        assert_eq!(significant_digits(2.804_68, 3), "2.8");
        assert_eq!(significant_digits(0.951_778, 3), "0.952");
        assert_eq!(significant_digits(5.627_11, 3), "5.63");
        assert_eq!(significant_digits(123.4, 3), "123");
    }

    #[test]
    fn numbers_have_six_significant_digits_at_most() {
        assert_eq!(significant(25.0), "25");
        assert_eq!(significant(1e-7), "1e-7");
        assert_eq!(significant(1.122_018_454_3e-7), "1.12202e-7");
        assert_eq!(significant(0.0375), "0.0375");
        assert_eq!(significant(1.05), "1.05");
        assert_eq!(significant(-2.5), "-2.5");
        assert_eq!(significant(1e9), "1e9");
        assert_eq!(significant(f64::INFINITY), "∞");
    }
}
