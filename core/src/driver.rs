//! Running a simulation: the settings that are not physics ([`SimConfig`]),
//! the stepping loop with its events, and the entry points that attach
//! observers ([`run`], [`simulate_into`], [`run_metrics`]).
//!
//! The loop is one `match` per step, as diffsol's stepping API: the
//! integrator says whether it took a step or landed on a time event, the
//! state events (the tissue's boundary, and the controller's if it assumes
//! another) are located on the step's dense output, the integrator is
//! restarted at each event and at each projection of `k̂_e`, and every
//! observer sees the accepted part of the step.

use std::ops::ControlFlow;

use crate::controller::ControllerKind;
use crate::controller::{Estimates, Measurement};
use crate::error::{number, rounded, Error, ParamError, SimError};
use crate::events::{Event, EventKind, StateEvents, TimeEvents};
use crate::integrator::{Dopri5, SolverOptions, SolverStats, StepOutcome};
use crate::metrics::{Metrics, MetricsRecorder};
use crate::observer::{Observer, Point, StepView};
use crate::params::Params;
use crate::plant::{check_state, ClosedLoop, Evaluation, PaperLoop, State};
use crate::sampling::Sampler;
use crate::schema::{self, check_range};
use crate::tissue::TissueKind;
use crate::trace::{GridSampler, OutputGrid, Reach, ReachRecorder, Trace};

/// Integrator tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Tolerance {
    /// rtol 1e-9, atol 1e-12: solution-accurate curves (agrees with the
    /// independent reference to better than 1e-5 of each column's range).
    #[default]
    Accurate,
    /// MATLAB ode45's defaults, rtol 1e-3, atol 1e-6, with which the paper's
    /// figures were made (and their spurious ±1 wiggles in `k̂_e`, docs/model.md).
    Ode45,
    /// Any other pair.
    Custom {
        /// Relative tolerance, 1e-13 to 1.
        rtol: f64,
        /// Absolute tolerance, 1e-15 to 1.
        atol: f64,
    },
}

impl Tolerance {
    /// `(rtol, atol)`.
    pub fn rtol_atol(self) -> (f64, f64) {
        match self {
            Tolerance::Accurate => (1e-9, 1e-12),
            Tolerance::Ode45 => (1e-3, 1e-6),
            Tolerance::Custom { rtol, atol } => (rtol, atol),
        }
    }
}

/// Most rows of a trace held in memory: 10⁷ rows of 13 columns is ~1 GB.
pub const MAX_ROWS: u64 = 10_000_000;

/// Most rows a streamed output may have (about 20 GB of CSV).
pub const MAX_STREAMED_ROWS: u64 = 100_000_000;

/// Steps per simulated second the default budget allows beyond its floor:
/// near rest the adaptation's ringing mode caps an explicit method's step at
/// about 22 steps per second at rtol 1e-9 (docs/model.md), so 100 leaves room.
pub const BUDGET_STEPS_PER_SECOND: f64 = 100.0;

/// The budget's floor: far above the ~300 steps of the paper's trials, small
/// enough that a hopeless input fails within a fraction of a second.
pub const BUDGET_MIN_STEPS: usize = 200_000;

/// A step budget of [`BUDGET_STEPS_PER_SECOND`] per simulated second of a
/// horizon `t_end` (s), and at least `floor` steps.
pub fn proportional_budget(t_end: f64, floor: usize) -> usize {
    floor.max((BUDGET_STEPS_PER_SECOND * t_end).ceil() as usize)
}

/// Largest step budget that may be asked for.
pub const BUDGET_MAX_STEPS: usize = 100_000_000;

/// How to run a simulation (everything that is not physics; the horizon is
/// [`Params::t_end`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Output interval, s: rows at `t = i·dt` for `i·dt ≤ t_end`, plus `t_end`
    /// itself when it is not on that grid. Allowed 1e-7 s to `t_end`.
    pub dt: f64,
    /// Integrator tolerance.
    pub tolerance: Tolerance,
    /// Adaptive or frozen-estimate controller.
    pub controller: ControllerKind,
    /// Tissue contact law of the plant.
    pub tissue: TissueKind,
    /// Step budget (accepted + rejected). `None`: proportional to the horizon,
    /// `max(200,000, 100 per simulated second)`, so every allowed horizon is
    /// reachable.
    pub max_steps: Option<usize>,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 0.001,
            tolerance: Tolerance::Accurate,
            controller: ControllerKind::Adaptive,
            tissue: TissueKind::HuntCrossley,
            max_steps: None,
        }
    }
}

impl SimConfig {
    /// The step budget for a horizon `t_end` (s).
    pub fn step_budget(&self, t_end: f64) -> usize {
        self.max_steps
            .unwrap_or_else(|| proportional_budget(t_end, BUDGET_MIN_STEPS))
    }

    /// Checks the tolerance and the budget (the output grid is checked by
    /// [`SimConfig::grid`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        let (rtol, atol) = self.tolerance.rtol_atol();
        check_range("rtol", rtol, 1e-13, 1.0, "")?;
        check_range("atol", atol, 1e-15, 1.0, "")?;
        if let Some(steps) = self.max_steps {
            if !(1..=BUDGET_MAX_STEPS).contains(&steps) {
                return Err(ParamError::Inconsistent {
                    what: format!(
                        "max_steps = {steps} is out of range: allowed 1 to {BUDGET_MAX_STEPS}"
                    ),
                });
            }
        }
        Ok(())
    }

    /// The output grid for horizon `t_end`, refused when it would have more
    /// than `max_rows` rows.
    pub fn grid(&self, t_end: f64, max_rows: u64) -> Result<OutputGrid, ParamError> {
        check_range("dt", self.dt, 1e-7, t_end, "s")?;
        let grid = OutputGrid::new(t_end, self.dt);
        if grid.rows > max_rows {
            return Err(ParamError::Inconsistent {
                what: format!(
                    "dt = {} s with t_end = {} s gives {} rows: allowed at most {max_rows} (raise dt)",
                    number(self.dt),
                    number(t_end),
                    grid.rows
                ),
            });
        }
        Ok(grid)
    }
}

/// Everything one run produces.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimResult {
    /// Traces at the output times.
    pub trace: Trace,
    /// Integrator counters.
    pub stats: SolverStats,
    /// What a person tuning gains looks at.
    pub metrics: Metrics,
    /// How far `F_in` went between the rows, row by row (what the plots
    /// draw beside `trace.f_in`).
    pub f_in_reach: Reach,
}

/// Simulates and returns a new result. See [`simulate_into`].
pub fn simulate(params: &Params, config: &SimConfig) -> Result<SimResult, Error> {
    let mut result = SimResult::default();
    simulate_into(params, config, &mut result)?;
    Ok(result)
}

/// Simulates from `t = 0` to `params.t_end` with the trace on the output
/// grid and the metrics, filling `result` (its buffers are reused: a page
/// redrawing every frame allocates nothing after the first run). On error
/// `result` holds no trustworthy data.
pub fn simulate_into(
    params: &Params,
    config: &SimConfig,
    result: &mut SimResult,
) -> Result<(), Error> {
    params.validate()?;
    config.validate()?;
    let grid = config.grid(params.t_end, MAX_ROWS)?;
    result.trace.clear_and_reserve(grid.rows as usize);
    let mut rows = GridSampler::new(grid, &mut result.trace);
    let mut metrics = MetricsRecorder::new();
    let mut reach = ReachRecorder::new(grid, &mut result.f_in_reach);
    result.stats = run_validated(params, config, &mut [&mut rows, &mut metrics, &mut reach])?;
    result.metrics = metrics.metrics();
    result.f_in_reach.include_rows(&result.trace.f_in);
    Ok(())
}

/// The metrics of one run and its counters, with no trace: one solve.
pub fn run_metrics(params: &Params, config: &SimConfig) -> Result<(Metrics, SolverStats), Error> {
    let mut metrics = MetricsRecorder::new();
    let stats = run(params, config, &mut [&mut metrics])?;
    Ok((metrics.metrics(), stats))
}

/// Integrates the closed loop of `params` from `t = 0` to `params.t_end`,
/// feeding every observer, and returns the integrator's counters.
///
/// Contact onset and loss (`x` crossing `x_e`, a kink of the right-hand
/// side) and, when the controller assumes another boundary, its crossings
/// are located as events on the dense output; set-point breakpoints are time
/// events; the integrator restarts at each.
pub fn run(
    params: &Params,
    config: &SimConfig,
    observers: &mut [&mut dyn Observer],
) -> Result<SolverStats, Error> {
    params.validate()?;
    config.validate()?;
    run_validated(params, config, observers)
}

/// [`run`] for inputs already validated (each validation walks the schema).
fn run_validated(
    params: &Params,
    config: &SimConfig,
    observers: &mut [&mut dyn Observer],
) -> Result<SolverStats, Error> {
    let t_end = params.t_end;
    let mut system = ClosedLoop::new(params, config.controller, config.tissue);
    system.controller.lock_setpoint(0.0);
    let (rtol, atol) = config.tolerance.rtol_atol();
    let mut sampler = Sampler::new(&params.implementation);
    // A sampled controller adds a step per period (each instant ends one).
    let sample_steps = sampler.as_ref().map_or(0, |sampler| {
        (2.0 * t_end / sampler.period()).ceil() as usize
    });
    let options = SolverOptions {
        rtol,
        atol,
        max_steps: config.step_budget(t_end).saturating_add(sample_steps),
        h_max: t_end,
        stiff_switch: true,
    };
    let mut y0 = State {
        x: params.x0,
        v: params.v0,
        k_hat: params.k_hat_initial(),
        b_hat: params.b_hat_initial(),
    }
    .to_array();
    if let Some(sampler) = sampler.as_mut() {
        system.actuator.held = Some(sampler.sample(&system.controller, 0.0, &mut y0));
    }

    let mut solver = Dopri5::new(&system, 0.0, y0, t_end, options);
    // The law's k̂̇_e before projection, for the release from a bound.
    let law = |system: &ClosedLoop, t: f64, y: &[f64; 4]| {
        system
            .controller
            .control(
                &Measurement {
                    t,
                    x: y[0],
                    v: y[1],
                },
                &Estimates {
                    k_hat: y[2],
                    b_hat: y[3],
                },
            )
            .k_hat_law
    };
    let (tissue_boundary, model_boundary) = system.boundaries();
    // A sampled controller projects k̂_e in its own update: between
    // instants the estimates do not move, so no bound can be crossed.
    let k_bounds = match sampler {
        Some(_) => (f64::NEG_INFINITY, f64::INFINITY),
        None => system.controller.k_hat_bounds(),
    };
    let mut state_events = StateEvents::new(
        &y0,
        tissue_boundary,
        model_boundary,
        k_bounds,
        solver.aux().control.k_hat_law,
    );
    let mut time_events = TimeEvents::new(
        &params.setpoint.breakpoints(),
        t_end,
        sampler.as_ref().map(Sampler::period),
    );

    // The step's start and end points live in two slots that swap roles,
    // so a step copies its end point once, not three times.
    let mut points = [current_point(&solver); 2];
    let mut start_slot = 0;
    notify(observers, 0.0, |o| o.start(&system, &points[0]))?;
    while solver.t() < t_end {
        // A step never straddles a set-point breakpoint (time events), so
        // the piece it starts on is its piece up to its last stage.
        system.controller.lock_setpoint(solver.t());
        let t_stop = time_events.peek().unwrap_or(t_end);
        let outcome = match system.compiled_paper_case() {
            Some(case) => solver.step(
                &PaperLoop {
                    system: &system,
                    case,
                },
                t_stop,
            ),
            None => solver.step(&system, t_stop),
        }
        .map_err(|error| diagnose(error, &system, &solver, params))?;
        check_state(solver.t(), solver.y())?;
        let Some(dense) = solver.dense_step() else {
            unreachable!("an accepted step always leaves its dense output")
        };
        let t0 = points[start_slot].t;
        // The force held during this step, and the one held from its end on.
        let step_held = system.actuator.held;
        let mut next_held = step_held;
        // Where to restart the integrator, if anywhere, and why.
        let law = |t: f64, y: &[f64; 4]| law(&system, t, y);
        let (restart, event) =
            match state_events.first_crossing(dense, t0, solver.t(), solver.y(), law) {
                Some(event) => {
                    let mut y = dense.at(event.t);
                    y[2] = state_events.k_hat_after(event.kind, system.controller.project(y[2]));
                    (Some((event.t, y)), Some(event))
                }
                None => {
                    let at_time_event = outcome == StepOutcome::StopReached && solver.t() < t_end;
                    let mut y = *solver.y();
                    let projected = system.controller.project(y[2]);
                    // Projection of k̂_e (docs/model.md): an accepted step may overshoot
                    // the bound by its local error; put it back.
                    let mut restart = (at_time_event || projected != y[2]).then(|| {
                        y[2] = projected;
                        (solver.t(), y)
                    });
                    let event = at_time_event.then(|| {
                        let what = time_events.pop();
                        if let (true, Some(sampler)) = (what.sample, sampler.as_mut()) {
                            let (t, y) = restart.as_mut().unwrap_or_else(|| {
                                unreachable!("every time event restarts the integrator")
                            });
                            next_held = Some(sampler.sample(&system.controller, *t, y));
                        }
                        Event {
                            t: solver.t(),
                            kind: EventKind::Time,
                        }
                    });
                    (restart, event)
                }
            };
        // A restart discards the solver's interpolant: keep a copy for the observers.
        let kept_dense = match restart {
            Some((t, y)) => {
                let kept = *dense;
                // The restart evaluates the piece that starts at t; the
                // observers then sample the step just taken, on its own.
                system.controller.lock_setpoint(t);
                system.actuator.held = next_held;
                solver.restart(&system, t, y);
                system.controller.lock_setpoint(t0);
                system.actuator.held = step_held;
                Some(kept)
            }
            None => None,
        };
        let end_slot = 1 - start_slot;
        points[end_slot] = current_point(&solver);
        let (start, end) = (&points[start_slot], &points[end_slot]);
        let dense = match &kept_dense {
            Some(kept) => kept,
            None => solver
                .dense_step()
                .unwrap_or_else(|| unreachable!("no restart, so the interpolant is there")),
        };
        let view = StepView {
            system: &system,
            start,
            end,
            dense,
        };
        notify(observers, end.t, |o| o.step(&view))?;
        if let Some(event) = event {
            notify(observers, end.t, |o| o.event(&event))?;
        }
        system.actuator.held = next_held;
        start_slot = end_slot;
    }
    let last = &points[start_slot];
    notify(observers, last.t, |o| o.finish(&system, last))?;
    Ok(solver.stats())
}

fn current_point(solver: &Dopri5<4, Evaluation>) -> Point {
    Point {
        t: solver.t(),
        y: *solver.y(),
        rate: *solver.rate(),
        eval: *solver.aux(),
    }
}

/// Calls every observer; the first `Break` ends the run.
fn notify(
    observers: &mut [&mut dyn Observer],
    t: f64,
    mut call: impl FnMut(&mut dyn Observer) -> ControlFlow<()>,
) -> Result<(), Error> {
    for observer in observers.iter_mut() {
        if call(&mut **observer).is_break() {
            return Err(Error::Stopped { time: t });
        }
    }
    Ok(())
}

/// Says what the state was doing when the integrator gave up, and what may
/// help, naming only remedies that are not already at their limit.
fn diagnose(
    error: SimError,
    system: &ClosedLoop,
    solver: &Dopri5<4, Evaluation>,
    params: &Params,
) -> SimError {
    let y = solver.y();
    let controller = &system.controller;
    let (k_min, k_max) = controller.k_hat_bounds();
    let f_d = controller.setpoint().value(solver.t());
    let x_r = controller.reference(f_d, y[2]);
    let mut state = format!(
        "x = {} m, ẋ = {} m/s, k̂_e = {} N/mⁿ, x_r = {} m",
        rounded(y[0]),
        rounded(y[1]),
        rounded(y[2]),
        rounded(x_r)
    );
    let at_floor = y[2] <= k_min * (1.0 + 1e-9);
    if at_floor {
        state = format!(
            "k̂_e is held at its floor k_hat_min = {} N/mⁿ with x_r at {} m ({state})",
            rounded(k_min),
            rounded(x_r)
        );
    } else if y[2] >= k_max * (1.0 - 1e-9) {
        state = format!(
            "k̂_e is held at its ceiling k_hat_max = {} N/mⁿ ({state})",
            rounded(k_max)
        );
    }
    // Only remedies that address the cause, and only for a value outside
    // what a person normally explores (the schema's slider range): K = 1
    // failing says nothing about K.
    let slider = |name: &str| {
        schema::spec(name)
            .ok()
            .and_then(|spec| spec.slider)
            .map_or((f64::NEG_INFINITY, f64::INFINITY), |s| (s.min, s.max))
    };
    let mut remedies = Vec::new();
    if at_floor && k_min < params.k_hat_initial() {
        remedies.push("raise k_hat_min towards a known lower bound of k_e".to_string());
    }
    if params.alpha < slider("alpha").0 {
        remedies.push(format!(
            "raise α (now {} s²·m²ⁿ: a very fast stiffness adaptation)",
            rounded(params.alpha)
        ));
    }
    if params.beta < slider("beta").0 {
        remedies.push(format!(
            "raise β (now {} m²ⁿ⁺²: a very fast damping adaptation)",
            rounded(params.beta)
        ));
    }
    if params.k > slider("k").1 {
        remedies.push(format!("lower K (now {} 1/s)", rounded(params.k)));
    }
    // Numerical remedies (a larger budget, a looser tolerance) are advised
    // only once tried: [`crate::remedy::working_remedies`].
    let advice = if remedies.is_empty() {
        String::new()
    } else {
        format!("; try: {}", remedies.join(", or "))
    };
    let what = match error {
        SimError::StepBudget { .. } => "the solution needs more steps than the budget allows",
        _ => "the solution changes too fast to integrate",
    };
    error.with_cause(format!(": {what}; {state}{advice}"))
}
