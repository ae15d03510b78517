//! [`Model`]: the inputs of the next run (parameters and settings) and the
//! entry points that simulate them. No DOM here, so a Web Worker can own one.

use forcetrack_core::driver::proportional_budget;
use forcetrack_core::implementation::Velocity;
use forcetrack_core::sampled_linear::{sampled_stability, stability_limit_near, StabilityLimit};
use forcetrack_core::schema::{Default as SchemaDefault, PARAMS};
use forcetrack_core::{
    simulate_into, ControllerKind, Error, Params, Preset, Shape, SimConfig, SimError, SimResult,
    State, Tolerance,
};
use js_sys::{Array, Object};
use wasm_bindgen::prelude::*;

use crate::js::{js_error, now_ms, put};
use crate::run::Run;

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

/// Smallest step budget per run (the paper's trials need ~300 steps): a
/// hopeless input at a short horizon fails after a fraction of a second, not
/// after the core's 200,000 steps, so a slider drag never freezes the page
/// for long. Longer horizons get the core's 100 steps per simulated second.
const MIN_STEPS: usize = 50_000;

/// The integrator settings the page offers, by name.
pub(crate) fn integrator_name(tolerance: Tolerance) -> &'static str {
    match tolerance {
        Tolerance::Ode45 => "ode45",
        Tolerance::Accurate | Tolerance::Custom { .. } => "accurate",
    }
}

/// The controller names the page offers (`frozen` for the core's `fixed`).
pub(crate) fn controller_name(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Adaptive => "adaptive",
        ControllerKind::Fixed => "frozen",
    }
}

/// The settings of one run of the page at horizon `t_end`: the output grid
/// and the step budget follow the horizon.
pub(crate) fn page_config(settings: SimConfig, t_end: f64) -> SimConfig {
    SimConfig {
        dt: DT_FINEST.max(t_end / MAX_INTERVALS),
        max_steps: Some(proportional_budget(t_end, MIN_STEPS)),
        ..settings
    }
}

/// The frozen-estimate run overlaid on the force panel: the same inputs, no
/// adaptation, a coarser grid.
pub(crate) fn baseline_config(settings: SimConfig, t_end: f64) -> SimConfig {
    SimConfig {
        controller: ControllerKind::Fixed,
        dt: t_end / BASELINE_INTERVALS,
        ..page_config(settings, t_end)
    }
}

/// The inputs of the next run: every parameter of [`forcetrack_core::schema::PARAMS`]
/// (the horizon `t_end` among them), the integrator and the controller.
/// Simulating returns (or fills) a [`Run`], which keeps a copy of these
/// inputs, so what is on screen can always say what made it.
#[wasm_bindgen]
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) params: Params,
    /// Integrator tolerance and controller; the output grid and the step
    /// budget are set per run from the horizon ([`page_config`]).
    pub(crate) settings: SimConfig,
    pub(crate) preset: Preset,
    simulations: u32,
    /// The step budget of the last run, when that run failed by exhausting
    /// it (the page's budget is smaller than the CLI's, so the CLI may
    /// finish what the page did not).
    exhausted_budget: Option<usize>,
    /// The sampled loop's stability limit last found, and the inputs
    /// (`ts` set to 0: it does not depend on it) and settings it is for:
    /// dragging T_s does not look for it again.
    limit_found: Option<(Params, SimConfig, Option<StabilityLimit>)>,
}

impl Default for Model {
    fn default() -> Self {
        Model {
            params: Params::preset(Preset::TrialB),
            settings: SimConfig::default(),
            preset: Preset::TrialB,
            simulations: 0,
            exhausted_budget: None,
            limit_found: None,
        }
    }
}

#[wasm_bindgen]
impl Model {
    /// Trial B, the accurate integrator and the adaptive controller.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Model {
        Model::default()
    }

    /// Sets one parameter by its schema name (`ke`, `fd`, `t_end`, …). On
    /// error nothing changes and the message names the parameter, the value
    /// and the schema's allowed range.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), JsError> {
        self.params.set(name, value).map_err(js_error)
    }

    /// The value in use of one parameter (derived ones included; an
    /// unbounded `k_hat_max` is `Infinity`).
    pub fn get_param(&self, name: &str) -> Result<f64, JsError> {
        self.params
            .get(name)
            .map(|value| value.value())
            .map_err(js_error)
    }

    /// True when the parameter follows others (`k_hat0` follows `ke` until set).
    pub fn is_derived(&self, name: &str) -> Result<bool, JsError> {
        self.params
            .get(name)
            .map(|value| value.is_derived())
            .map_err(js_error)
    }

    /// Loads `trial-a` or `trial-b`: its parameters, except the horizon
    /// `t_end`, which stays as chosen (as do the integrator and controller).
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsError> {
        let preset = Preset::from_name(name).map_err(js_error)?;
        let t_end = self.params.t_end;
        self.params = Params::preset(preset);
        self.params.t_end = t_end;
        self.preset = preset;
        Ok(())
    }

    /// `accurate` (rtol 1e-9) or `ode45` (MATLAB's defaults, as in the paper).
    pub fn set_integrator(&mut self, name: &str) -> Result<(), JsError> {
        self.settings.tolerance = match name {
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
        self.settings.controller = ControllerKind::from_name(name).ok_or_else(|| {
            JsError::new(&format!(
                "unknown controller '{name}': known names are adaptive frozen"
            ))
        })?;
        Ok(())
    }

    /// The set-point shape: `constant`, `step`, `ramp` or `sine` (their
    /// parameters `fd2 fd_t1 fd_rise fd_amplitude fd_frequency` are set
    /// with [`Model::set_param`] and kept while another shape is shown).
    pub fn set_setpoint(&mut self, name: &str) -> Result<(), JsError> {
        self.params.setpoint.shape = Shape::from_name(name).map_err(js_error)?;
        Ok(())
    }

    /// The sampled controller's velocity: `measured` (its sensor, with
    /// `noise_v`) or `difference` (backward difference of measured positions).
    pub fn set_velocity(&mut self, name: &str) -> Result<(), JsError> {
        self.params.implementation.velocity = Velocity::from_name(name).ok_or_else(|| {
            JsError::new(&format!(
                "unknown velocity source '{name}': known names are measured difference"
            ))
        })?;
        Ok(())
    }

    /// The settings as a plain object: `integrator` (`accurate`/`ode45`),
    /// `controller` (`adaptive`/`frozen`), `setpoint` (the shape's name),
    /// `velocity` (`measured`/`difference`) and `preset` (the one last
    /// loaded, `trial-b` at first).
    pub fn settings(&self) -> Object {
        settings_object(&self.settings, &self.params, self.preset)
    }

    /// Simulates the current inputs into a new [`Run`]. Throws an `Error`
    /// naming what went wrong (bad input, divergence with the time reached).
    /// Each call allocates a Run (~0.5 MB at 5,001 rows) that only
    /// `run.free()` or the garbage collector releases; a page redrawing every
    /// frame should use [`Model::simulate_into`], which reuses a Run's buffers.
    pub fn simulate(&mut self) -> Result<Run, JsError> {
        let mut run = Run::default();
        self.simulate_into(&mut run)?;
        Ok(run)
    }

    /// Simulates the current inputs into `run`, reusing its buffers (no
    /// allocation once they have grown). On error `run` is left empty
    /// ([`Run::is_empty`]): keep the last good Run in another handle.
    pub fn simulate_into(&mut self, run: &mut Run) -> Result<(), JsError> {
        let config = page_config(self.settings, self.params.t_end);
        self.fill(run, config)?;
        run.limit = Some(self.stability_limit(&config, &run.result));
        Ok(())
    }

    /// After a failed run of the current inputs: the numerical remedies
    /// that were tried and complete it under the page's settings
    /// ([`forcetrack_core::remedy::working_remedies`]), as
    /// `[{kind: "max_steps", steps}, {kind: "ode45"}, {kind:
    /// "ode45_max_steps", steps}]`, and the page's own
    /// budget as `budget`; empty when the run completes or only the physics
    /// can be changed.
    pub fn remedies(&self) -> Object {
        use forcetrack_core::remedy::{working_remedies, Remedy};
        let config = page_config(self.settings, self.params.t_end);
        let found = Array::new();
        if let Err(forcetrack_core::Error::Sim(error)) =
            forcetrack_core::run_metrics(&self.params, &config)
        {
            for remedy in working_remedies(&self.params, &config, &error) {
                let entry = Object::new();
                match remedy {
                    Remedy::MaxSteps(steps) => {
                        put(&entry, "kind", "max_steps".into());
                        put(&entry, "steps", (steps as f64).into());
                    }
                    Remedy::Ode45 => put(&entry, "kind", "ode45".into()),
                    Remedy::Ode45WithMaxSteps(steps) => {
                        put(&entry, "kind", "ode45_max_steps".into());
                        put(&entry, "steps", (steps as f64).into());
                    }
                }
                found.push(&entry);
            }
        }
        let answer = Object::new();
        put(&answer, "found", found.into());
        put(
            &answer,
            "budget",
            (config.step_budget(self.params.t_end) as f64).into(),
        );
        answer
    }

    /// Simulates the frozen-estimate baseline of the current inputs into
    /// `run` (the same parameters and integrator, no adaptation, 1,001
    /// rows): the overlay of the force panel.
    pub fn simulate_baseline_into(&mut self, run: &mut Run) -> Result<(), JsError> {
        let config = baseline_config(self.settings, self.params.t_end);
        self.fill(run, config)
    }

    /// The `forcetrack simulate` command of the current inputs, as a run
    /// of them would give it ([`Run::cli_command`]): what the page offers
    /// when the values set now did not make the run on screen, so that the
    /// failure can be run in the CLI (the page adds `--max-steps` when the
    /// run ran out of its budget: [`Model::exhausted_step_budget`]).
    pub fn cli_command(&self) -> String {
        let config = page_config(self.settings, self.params.t_end);
        crate::state::cli_command(&self.params, &config, self.preset)
    }

    /// The step budget (accepted + rejected steps) of the last run when it
    /// failed by exhausting it, else `undefined`: the page's budget is
    /// 50,000 (`MIN_STEPS`) or 100 a simulated second, the CLI's 200,000 or 100 a
    /// second, so the page says that the CLI may finish such a run.
    pub fn exhausted_step_budget(&self) -> Option<usize> {
        self.exhausted_budget
    }

    /// The CLI's step budget for these inputs when `--max-steps` is not
    /// given, for the page's note beside [`Model::exhausted_step_budget`].
    pub fn cli_step_budget(&self) -> usize {
        proportional_budget(self.params.t_end, forcetrack_core::driver::BUDGET_MIN_STEPS)
    }

    /// How many runs this Model has simulated (for tests that check a
    /// redraw did not re-simulate).
    pub fn simulations(&self) -> u32 {
        self.simulations
    }

    /// The parameter table, as an array of plain objects
    /// `{name, symbol, unit, meaning, min, max, slider, default, derived, group}`:
    /// `slider` is `null` or `{min, max, step, scale}` (`scale` is `linear`
    /// or `log`; a log slider's `step` is in log₁₀ units, its `min`/`max` in
    /// the parameter's unit); `default` is the value, or `null` when the
    /// parameter is derived, and then `derived` says from what.
    pub fn schema() -> Array {
        PARAMS
            .iter()
            .map(|spec| {
                let object = Object::new();
                put(&object, "name", spec.name.into());
                put(&object, "symbol", spec.symbol.into());
                put(&object, "unit", spec.unit.into());
                put(&object, "meaning", spec.meaning.into());
                put(&object, "min", spec.min.into());
                put(&object, "max", spec.max.into());
                let slider = spec.slider.map_or(JsValue::NULL, |slider| {
                    let object = Object::new();
                    put(&object, "min", slider.min.into());
                    put(&object, "max", slider.max.into());
                    put(&object, "step", slider.step.into());
                    put(&object, "scale", slider.scale.name().into());
                    object.into()
                });
                put(&object, "slider", slider);
                let (default, derived) = match spec.default {
                    SchemaDefault::Value(value) => (value.into(), JsValue::NULL),
                    SchemaDefault::Derived(how) => (JsValue::NULL, how.into()),
                };
                put(&object, "default", default);
                put(&object, "derived", derived);
                put(&object, "group", spec.group.name().into());
                JsValue::from(object)
            })
            .collect()
    }
}

/// `{integrator, controller, setpoint, velocity, preset}` of a Model or a Run.
pub(crate) fn settings_object(settings: &SimConfig, params: &Params, preset: Preset) -> Object {
    let object = Object::new();
    put(
        &object,
        "integrator",
        integrator_name(settings.tolerance).into(),
    );
    put(
        &object,
        "controller",
        controller_name(settings.controller).into(),
    );
    put(&object, "setpoint", params.setpoint.shape.name().into());
    put(
        &object,
        "velocity",
        params.implementation.velocity.name().into(),
    );
    put(&object, "preset", preset.name().into());
    object
}

#[wasm_bindgen]
impl Model {
    /// Times the same solves as `forcetrack bench --dt T` natively, in this
    /// wasm instance, for `cargo xtask bench-core`: with a two-row trace and
    /// the metrics, metrics only, and the bare solve, interleaved, each timed
    /// over batches of `batch` runs (the browser's clock is coarse, ~0.1 ms
    /// without cross-origin isolation). Returns the medians over `batches`
    /// batches in µs per run: `{per_run_us, metrics_us, solve_us, rhs_evals}`.
    pub fn bench(&self, batches: u32, batch: u32) -> Result<Object, JsError> {
        let batches = batches.clamp(1, 10_000);
        let batch = batch.clamp(1, 10_000);
        let config = SimConfig {
            dt: self.params.t_end,
            ..self.settings
        };
        let times = forcetrack_core::timing::time_solves(
            &self.params,
            &config,
            batches as usize,
            batch as usize,
            || now_ms() * 1e3,
        )
        .map_err(js_error)?;
        let object = Object::new();
        put(&object, "per_run_us", JsValue::from_f64(times.per_run_us));
        put(&object, "metrics_us", JsValue::from_f64(times.metrics_us));
        put(&object, "solve_us", JsValue::from_f64(times.solve_us));
        put(
            &object,
            "rhs_evals",
            JsValue::from_f64(times.result.stats.rhs_evals as f64),
        );
        Ok(object)
    }
}

impl Model {
    /// The sampled loop's stability limit of the current inputs, `None`
    /// where it has none (the continuous run does not settle in contact).
    /// A continuous run (`result`, just simulated) is linearised where it
    /// ends; for a sampled one the continuous run is made first. Kept for
    /// the next run with the same inputs but `ts`.
    fn stability_limit(
        &mut self,
        config: &SimConfig,
        result: &SimResult,
    ) -> Option<StabilityLimit> {
        let mut key = self.params.clone();
        key.implementation.ts = 0.0;
        if let Some((params, settings, limit)) = &self.limit_found {
            if *params == key && settings == config {
                return *limit;
            }
        }
        let limit = if self.params.implementation.is_sampled() {
            sampled_stability(&self.params, config)
                .ok()
                .map(|(found, _)| found.limit)
        } else {
            let trace = &result.trace;
            let last = trace.len().checked_sub(1)?;
            let final_state = State {
                x: trace.x[last],
                v: trace.v[last],
                k_hat: trace.k_hat[last],
                b_hat: trace.b_hat[last],
            };
            stability_limit_near(&self.params, config, final_state, trace.f_d[last]).ok()
        };
        self.limit_found = Some((key, *config, limit));
        limit
    }

    fn fill(&mut self, run: &mut Run, config: SimConfig) -> Result<(), JsError> {
        self.simulations += 1;
        let started = now_ms();
        run.clear();
        self.exhausted_budget = None;
        simulate_into(&self.params, &config, &mut run.result).map_err(|error| {
            if let Error::Sim(SimError::StepBudget { max_steps, .. }) = &error {
                self.exhausted_budget = Some(*max_steps);
            }
            js_error(error)
        })?;
        run.record(&self.params, config, self.preset, now_ms() - started);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcetrack_core::sampled_linear::StabilityLimit;

    #[test]
    fn the_pages_budget_runs_out_where_the_clis_finishes() {
        // k_e = 0.5 N/mⁿ: the page's 50,000 steps run out (the CLI's 200,000
        // finish it); www/app.js reads the budget and the remedies that were
        // tried (no untried advice to raise rtol is in the message).
        let mut model = Model::new();
        model.set_param("ke", 0.5).expect("k_e");
        let config = page_config(model.settings, model.params.t_end);
        let mut run = Run::default();
        let error = simulate_into(&model.params, &config, &mut run.result)
            .expect_err("the page's budget runs out");
        assert!(!error.to_string().contains("raise rtol"), "{error}");
        // The CLI's budget for the same inputs is larger, and its run finishes.
        assert!(model.cli_step_budget() > MIN_STEPS);
        let cli = SimConfig {
            max_steps: None,
            ..config
        };
        assert!(simulate_into(&model.params, &cli, &mut run.result).is_ok());
        // (The Model's own bookkeeping goes through a JsError, which exists
        // only in wasm: e2e/tests/failures.test.mjs checks the page's note.)
    }

    #[test]
    fn the_sampled_limit_is_found_once_for_every_sample_period() {
        // Trial B: stable sampled up to 2.80 ms, whether the run on screen
        // is continuous (linearised where it ends) or sampled (the
        // continuous run made first); T_s alone does not look again.
        let mut model = Model::new();
        let mut run = Run::default();
        let mut limits = Vec::new();
        for ts in [0.0, 0.004, 0.002] {
            model.set_param("ts", ts).expect("T_s");
            model.simulate_into(&mut run).expect("a run");
            limits.push(run.limit);
        }
        let Some(Some(StabilityLimit::At(limit))) = limits[0] else {
            panic!("{limits:?}")
        };
        assert!((0.0028..0.0029).contains(&limit), "{limit}");
        assert_eq!(limits[1], limits[0]);
        assert_eq!(limits[2], limits[0]);
        // Another gain is another limit (α doubled: 5.6 ms).
        model.set_param("alpha", 2e-7).expect("α");
        model.simulate_into(&mut run).expect("a run");
        let Some(Some(StabilityLimit::At(doubled))) = run.limit else {
            panic!("{:?}", run.limit)
        };
        assert!((0.0055..0.0057).contains(&doubled), "{doubled}");
    }

    #[test]
    fn the_output_grid_and_budget_follow_the_horizon() {
        let settings = SimConfig::default();
        let short = page_config(settings, 5.0);
        assert_eq!(short.dt, 0.001);
        assert_eq!(short.max_steps, Some(MIN_STEPS));
        let long = page_config(settings, 1e4);
        assert_eq!(long.dt, 2.0);
        assert_eq!(long.max_steps, Some(1_000_000));
        let baseline = baseline_config(settings, 5.0);
        assert_eq!(baseline.controller, ControllerKind::Fixed);
        assert_eq!(baseline.dt, 0.005);
        // The smallest horizon the schema allows still has a valid grid.
        let t_min = forcetrack_core::schema::spec("t_end")
            .map(|s| s.min)
            .unwrap_or(f64::NAN);
        assert!(page_config(settings, t_min).grid(t_min, 10_000).is_ok());
        assert!(baseline_config(settings, t_min).grid(t_min, 10_000).is_ok());
    }
}
