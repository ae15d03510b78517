//! The closed loop (robot + tissue + controller), its simulation with contact
//! events, and the columnar result.

use crate::controller::{
    project_k_hat, AdaptiveImpedance, ControlOutput, ControllerKind, Estimates, Measurement,
};
use crate::error::{Error, ParamError, SimError};
use crate::integrator::{Dopri5, OdeSystem, SolverOptions, SolverStats};
use crate::metrics::Metrics;
use crate::params::{check_range, Params};
use crate::setpoint::Setpoint;
use crate::tissue::{Deformation, Tissue, TissueKind};

/// The simulated state: robot position and velocity, controller estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Position `x`, m.
    pub x: f64,
    /// Velocity `ẋ`, m/s.
    pub v: f64,
    /// Stiffness estimate `k̂_e`, N/mⁿ.
    pub k_hat: f64,
    /// Damping estimate `b̂_e`, N·s/mⁿ⁺¹.
    pub b_hat: f64,
}

impl State {
    fn to_array(self) -> [f64; 4] {
        [self.x, self.v, self.k_hat, self.b_hat]
    }

    fn from_array(y: &[f64; 4]) -> Self {
        State {
            x: y[0],
            v: y[1],
            k_hat: y[2],
            b_hat: y[3],
        }
    }
}

/// Integrator tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Tolerance {
    /// rtol 1e-9, atol 1e-12: solution-accurate curves (agrees with the
    /// independent reference to better than 1e-5 of each column's range).
    #[default]
    Accurate,
    /// MATLAB ode45's defaults, rtol 1e-3, atol 1e-6, with which the paper's
    /// figures were made (and their spurious ±1 wiggles in `k̂_e`, MODEL.md).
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

/// Most output rows of one run: 10⁷ rows of 12 columns is ~1 GB.
pub const MAX_ROWS: usize = 10_000_000;

/// How to run a simulation (everything that is not physics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Horizon, s. Allowed 1e-6 to 1e4. Default 5 s, as in the paper.
    pub t_end: f64,
    /// Output interval, s: rows at `t = i·dt` for `i·dt ≤ t_end`, plus `t_end`
    /// itself when it is not on that grid. Allowed 1e-7 s to `t_end`.
    pub dt: f64,
    /// Integrator tolerance.
    pub tolerance: Tolerance,
    /// Adaptive or frozen-estimate controller.
    pub controller: ControllerKind,
    /// Tissue contact law.
    pub tissue: TissueKind,
    /// Step budget (accepted + rejected). Default 200,000: far above the
    /// ~1,000 steps of the paper's trials, small enough that a hopeless input
    /// fails within a fraction of a second.
    pub max_steps: usize,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            t_end: 5.0,
            dt: 0.001,
            tolerance: Tolerance::Accurate,
            controller: ControllerKind::Adaptive,
            tissue: TissueKind::HuntCrossley,
            max_steps: 200_000,
        }
    }
}

impl SimConfig {
    /// Checks the ranges given on each field; returns the number of rows.
    pub fn validate(&self) -> Result<usize, ParamError> {
        check_range("t_end", self.t_end, 1e-6, 1e4, "s")?;
        check_range("dt", self.dt, 1e-7, self.t_end, "s")?;
        let (rtol, atol) = self.tolerance.rtol_atol();
        check_range("rtol", rtol, 1e-13, 1.0, "")?;
        check_range("atol", atol, 1e-15, 1.0, "")?;
        if self.max_steps == 0 {
            return Err(ParamError::Inconsistent {
                what: "max_steps = 0 is out of range: allowed at least 1".to_string(),
            });
        }
        let rows = output_grid_len(self.t_end, self.dt);
        if rows > MAX_ROWS {
            return Err(ParamError::Inconsistent {
                what: format!(
                    "dt = {} s with t_end = {} s gives {rows} rows: allowed at most {MAX_ROWS} (raise dt)",
                    self.dt, self.t_end
                ),
            });
        }
        Ok(rows)
    }
}

/// Number of grid points `i·dt ≤ t_end`, plus one for `t_end` off the grid.
fn output_grid_len(t_end: f64, dt: f64) -> usize {
    let steps = t_end / dt;
    // Tolerate rounding: 5 / 0.001 may be 4999.999…
    let whole = (steps + 1e-9 * steps.max(1.0)).floor();
    let on_grid = (whole * dt - t_end).abs() <= 1e-9 * t_end;
    whole as usize + 1 + usize::from(!on_grid)
}

/// The `i`-th output time.
fn output_time(i: usize, rows: usize, t_end: f64, dt: f64) -> f64 {
    if i + 1 == rows {
        t_end
    } else {
        i as f64 * dt
    }
}

/// Columnar traces at the output times; every column has the same length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Time, s.
    pub t: Vec<f64>,
    /// Position `x`, m.
    pub x: Vec<f64>,
    /// Velocity `ẋ`, m/s.
    pub v: Vec<f64>,
    /// Online reference `x_r`, eq. (28), m.
    pub x_r: Vec<f64>,
    /// Ideal reference `x*_r = x_e + (F_d/k_e)^(1/n)`, eq. (27), m.
    pub x_r_star: Vec<f64>,
    /// Stiffness estimate `k̂_e`, N/mⁿ.
    pub k_hat: Vec<f64>,
    /// Damping estimate `b̂_e`, N·s/mⁿ⁺¹.
    pub b_hat: Vec<f64>,
    /// Contact force `F_e`, N.
    pub f_e: Vec<f64>,
    /// Estimated contact force `F̂_e`, N.
    pub f_e_hat: Vec<f64>,
    /// Set-point `F_d(t)`, N.
    pub f_d: Vec<f64>,
    /// Actuator force `F_in`, eq. (6), N.
    pub f_in: Vec<f64>,
    /// Sliding variable `σ`, eq. (9), N·s.
    pub sigma: Vec<f64>,
    /// Lyapunov function `V`, eq. (13), N²·s².
    pub lyapunov: Vec<f64>,
}

impl Trace {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The twelve columns of `forcetrack simulate`'s CSV and of the reference
    /// trajectories, by name, in that order (every column but `f_d`).
    pub fn csv_columns(&self) -> [(&'static str, &[f64]); 12] {
        [
            ("t", &self.t),
            ("x", &self.x),
            ("v", &self.v),
            ("x_r", &self.x_r),
            ("x_r_star", &self.x_r_star),
            ("k_hat", &self.k_hat),
            ("b_hat", &self.b_hat),
            ("f_e", &self.f_e),
            ("f_e_hat", &self.f_e_hat),
            ("f_in", &self.f_in),
            ("sigma", &self.sigma),
            ("lyapunov", &self.lyapunov),
        ]
    }

    fn columns_mut(&mut self) -> [&mut Vec<f64>; 13] {
        [
            &mut self.t,
            &mut self.x,
            &mut self.v,
            &mut self.x_r,
            &mut self.x_r_star,
            &mut self.k_hat,
            &mut self.b_hat,
            &mut self.f_e,
            &mut self.f_e_hat,
            &mut self.f_d,
            &mut self.f_in,
            &mut self.sigma,
            &mut self.lyapunov,
        ]
    }

    /// Empties every column, keeping the allocations for the next run.
    fn clear_and_reserve(&mut self, rows: usize) {
        for column in self.columns_mut() {
            column.clear();
            column.reserve(rows);
        }
    }

    fn push(&mut self, sample: &Sample) {
        let values = [
            sample.t,
            sample.state.x,
            sample.state.v,
            sample.control.x_r,
            sample.x_r_star,
            sample.state.k_hat,
            sample.state.b_hat,
            sample.f_e,
            sample.control.f_e_hat,
            sample.control.f_d,
            sample.control.f_in,
            sample.control.sigma,
            sample.lyapunov,
        ];
        for (column, value) in self.columns_mut().into_iter().zip(values) {
            column.push(value);
        }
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
}

/// One instant of the closed loop with everything derived from the state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The state.
    pub state: State,
    /// Time derivative of the state.
    pub rate: State,
    /// Contact force `F_e`, N.
    pub f_e: f64,
    /// The controller's outputs.
    pub control: ControlOutput,
    /// Ideal reference `x*_r`, eq. (27), m.
    pub x_r_star: f64,
    /// Lyapunov function `V`, eq. (13).
    pub lyapunov: f64,
}

/// Robot (eq. 3) + tissue (eq. 2/4 or 1) + controller, as one ODE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoop {
    /// The controller (sees only measurements and its estimates).
    pub controller: AdaptiveImpedance,
    /// The simulated tissue (true parameters).
    pub tissue: Tissue,
    /// True robot mass `m`, kg.
    pub m: f64,
    /// True robot damping `b`, N·s/m.
    pub b: f64,
    /// Lyapunov weights `α`, `β` of eq. (13) (also used with the frozen baseline).
    pub alpha: f64,
    /// See `alpha`.
    pub beta: f64,
    /// `x*_r` when `F_d` is constant: computed once, not once per output row.
    constant_ideal_reference: Option<f64>,
}

impl ClosedLoop {
    /// The closed loop described by the parameters and settings.
    pub fn new(params: &Params, controller: ControllerKind, tissue: TissueKind) -> Self {
        let mut system = ClosedLoop {
            controller: AdaptiveImpedance::new(params, controller),
            tissue: Tissue {
                kind: tissue,
                k_e: params.k_e,
                b_e: params.b_e,
            },
            m: params.m,
            b: params.b,
            alpha: params.alpha,
            beta: params.beta,
            constant_ideal_reference: None,
        };
        if let Setpoint::Constant { f_d } = params.setpoint {
            system.constant_ideal_reference = Some(system.ideal_reference(f_d));
        }
        system
    }

    /// The state and its rate at time `t`: the controller computes `F_in`
    /// from the measurement, the tissue `F_e` from the true deformation, and
    /// the robot (3) `m ẍ + b ẋ = F_in − F_e` gives the acceleration.
    #[inline]
    pub fn rates(&self, t: f64, state: &State) -> (State, f64, ControlOutput) {
        let controller = &self.controller;
        let deformation = Deformation::new(state.x, state.v, controller.x_e(), controller.n());
        let f_e = self.tissue.force(&deformation);
        let control = controller.control(
            &Measurement {
                t,
                x: state.x,
                v: state.v,
            },
            &deformation,
            &Estimates {
                k_hat: state.k_hat,
                b_hat: state.b_hat,
            },
        );
        let rate = State {
            x: state.v,
            v: (control.f_in - f_e - self.b * state.v) / self.m,
            k_hat: control.k_hat_rate,
            b_hat: control.b_hat_rate,
        };
        (rate, f_e, control)
    }

    /// Everything at one instant, with the ideal reference (27) and the
    /// Lyapunov function (13) `V = ½σ² + ½α k̃_e² + ½β b̃_e²`, `k̃_e = k_e − k̂_e`.
    pub fn sample(&self, t: f64, state: &State) -> Sample {
        let (rate, f_e, control) = self.rates(t, state);
        let k_error = self.tissue.k_e - state.k_hat;
        let b_error = self.tissue.b_e - state.b_hat;
        let x_r_star = self
            .constant_ideal_reference
            .unwrap_or_else(|| self.ideal_reference(control.f_d));
        Sample {
            t,
            state: *state,
            rate,
            f_e,
            control,
            x_r_star,
            lyapunov: 0.5 * control.sigma * control.sigma
                + 0.5 * self.alpha * k_error * k_error
                + 0.5 * self.beta * b_error * b_error,
        }
    }

    /// Ideal reference (27), `x*_r = x_e + (F_d/k_e)^(1/n)`, m.
    pub fn ideal_reference(&self, f_d: f64) -> f64 {
        self.controller.x_e() + (f_d / self.tissue.k_e).powf(1.0 / self.controller.n())
    }

    /// Signed distance to the contact boundary, `x − x_e`, m: the event function.
    #[inline]
    fn contact_gap(&self, y: &[f64; 4]) -> f64 {
        y[0] - self.controller.x_e()
    }
}

impl OdeSystem<4> for ClosedLoop {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        self.rates(t, &State::from_array(y)).0.to_array()
    }
}

/// Bounds past which a run is called diverged: far outside anything a 1-DOF
/// robot on tissue does, small enough to stop before overflow.
const MAX_ABS_POSITION: f64 = 1e3;
const MAX_ABS_VELOCITY: f64 = 1e5;

fn check_state(t: f64, y: &[f64; 4]) -> Result<(), SimError> {
    let diverged = |reason: String| Err(SimError::Diverged { time: t, reason });
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        let name = ["x", "v", "k_hat", "b_hat"][i];
        return diverged(format!("{name} became {}", y[i]));
    }
    if y[0].abs() > MAX_ABS_POSITION {
        return diverged(format!(
            "|x| = {} m exceeds {MAX_ABS_POSITION} m",
            y[0].abs()
        ));
    }
    if y[1].abs() > MAX_ABS_VELOCITY {
        return diverged(format!(
            "|v| = {} m/s exceeds {MAX_ABS_VELOCITY} m/s",
            y[1].abs()
        ));
    }
    Ok(())
}

/// Root of the contact gap on the dense output of the last
/// step, by the Illinois variant of regula falsi (bisection when a secant
/// step leaves the bracket), to ~1e-13 s.
fn locate_contact(system: &ClosedLoop, solver: &Dopri5<4>, mut a: f64, mut b: f64) -> f64 {
    let gap = |t: f64| system.contact_gap(&solver.dense(t));
    let (mut ga, mut gb) = (gap(a), gap(b));
    let mut side = 0;
    for _ in 0..100 {
        if (b - a).abs() <= 1e-13 * b.abs().max(1.0) {
            break;
        }
        let c = if ga != gb {
            (a * gb - b * ga) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        let c = if c > a && c < b { c } else { 0.5 * (a + b) };
        let gc = gap(c);
        if gc == 0.0 {
            return c;
        }
        if (gc > 0.0) == (gb > 0.0) {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    // The end on the far side of the kink: the next step starts across it.
    b
}

/// Simulates and returns a new result. See [`simulate_into`].
pub fn simulate(params: &Params, config: &SimConfig) -> Result<SimResult, Error> {
    let mut result = SimResult::default();
    simulate_into(params, config, &mut result)?;
    Ok(result)
}

/// Simulates from `t = 0` to `config.t_end`, filling `result` (its buffers
/// are reused: a page redrawing every frame allocates nothing after the first
/// run).
///
/// Contact onset and release (`x` crossing `x_e`, where the right-hand side
/// has a kink) are located as events on the dense output, and the step is
/// restarted there. On error `result` holds no trustworthy data.
pub fn simulate_into(
    params: &Params,
    config: &SimConfig,
    result: &mut SimResult,
) -> Result<(), Error> {
    params.validate()?;
    let rows = config.validate()?;
    let system = ClosedLoop::new(params, config.controller, config.tissue);
    let (rtol, atol) = config.tolerance.rtol_atol();
    let options = SolverOptions {
        rtol,
        atol,
        max_steps: config.max_steps,
        h_max: config.t_end,
    };
    let y0 = State {
        x: params.x0,
        v: params.v0,
        k_hat: params.k_hat_initial(),
        b_hat: params.b_hat_initial(),
    }
    .to_array();
    let t_end = config.t_end;
    let dt = config.dt;

    result.trace.clear_and_reserve(rows);
    let mut solver = Dopri5::new(&system, 0.0, y0, t_end, options);
    let mut in_contact = system.contact_gap(&y0) > 0.0;
    let mut contact_time = in_contact.then_some(0.0);
    let mut next_row = 0;
    let emit_until = |solver: &Dopri5<4>, trace: &mut Trace, next_row: &mut usize, t_last: f64| {
        while *next_row < rows {
            let t = output_time(*next_row, rows, t_end, dt);
            if t > t_last {
                break;
            }
            let mut y = if t == solver.t() {
                *solver.y()
            } else {
                solver.dense(t)
            };
            // The interpolant between two projected end points can still dip
            // outside the projection's bounds: show the projected estimate.
            y[2] = project_k_hat(y[2]);
            trace.push(&system.sample(t, &State::from_array(&y)));
            *next_row += 1;
        }
    };
    emit_until(&solver, &mut result.trace, &mut next_row, 0.0);

    while solver.t() < t_end {
        solver.step(&system, t_end).map_err(Error::from)?;
        check_state(solver.t(), solver.y())?;
        let (t0, t1) = (solver.step_start(), solver.t());
        // Look for a crossing of x_e inside the step, also one that goes in
        // and out again (sampled at quarter steps).
        let mut crossing = None;
        let mut t_prev = t0;
        for quarter in 1..=4 {
            let t = if quarter == 4 {
                t1
            } else {
                t0 + (t1 - t0) * quarter as f64 / 4.0
            };
            let y = if quarter == 4 {
                *solver.y()
            } else {
                solver.dense(t)
            };
            if (system.contact_gap(&y) > 0.0) != in_contact {
                crossing = Some((t_prev, t));
                break;
            }
            t_prev = t;
        }
        match crossing {
            Some((a, b)) => {
                let t_event = locate_contact(&system, &solver, a, b);
                let mut y_event = solver.dense(t_event);
                emit_until(&solver, &mut result.trace, &mut next_row, t_event);
                in_contact = !in_contact;
                if in_contact && contact_time.is_none() {
                    contact_time = Some(t_event);
                }
                y_event[2] = project_k_hat(y_event[2]);
                solver.restart(&system, t_event, y_event);
            }
            None => {
                emit_until(&solver, &mut result.trace, &mut next_row, t1);
                // Projection of k̂_e (MODEL.md): an accepted step may overshoot
                // the bound by its local error; put it back.
                let k_hat = solver.y()[2];
                if project_k_hat(k_hat) != k_hat {
                    let mut y = *solver.y();
                    y[2] = project_k_hat(k_hat);
                    solver.restart(&system, t1, y);
                }
            }
        }
    }
    result.stats = solver.stats();
    result.metrics = Metrics::from_trace(&result.trace, params.k_e, contact_time);
    Ok(())
}
