//! Adaptive Dormand–Prince 5(4) with error control, dense output and a step
//! budget, driven one step at a time by the caller (who locates events on the
//! dense output and restarts there), switching to Rodas4 where stability,
//! not accuracy, holds Dormand–Prince's steps.
//!
//! # Stiffness switching
//! Hairer's `dopri5.f` estimates `h·|λ|` of the dominant eigenvalue from
//! each accepted step's last two stages; 15 steps in a row on the edge of
//! the stability region (`h·|λ| > 3.25`), with at least 100 steps of that
//! size left before the stop time, switch to Rodas4 (`core/src/rodas.rs`:
//! L-stable, order 4(3), 3rd-order dense output in [`DenseStep`]'s form,
//! its Jacobian by central differences, `2N + 7` evaluations a step). It hands back
//! once its proposed steps have stayed below twice the Dormand–Prince step
//! it replaced for 50 steps, after a grace of a tenth of the horizon that
//! remained when it switched. Where it never fires (trials A and B at
//! ode45's and the accurate tolerances) the steps are Dormand–Prince's, bit
//! for bit. Where it does (the adaptation loop ringing at 101 Hz around a
//! slow convergence: α = 1e-9, or long horizons), the run takes a quarter
//! of the steps.
//!
//! # Why hand-written
//! The crates were measured on this very problem (`docs/design.md`):
//! `ode_solvers` 0.6 returns a wrong value at `t_end` in its dense mode, has no
//! event location, allocates per solve and pins nalgebra 0.34; `diffsol` has
//! events but pulls in 88 crates and costs 2.3× the right-hand side. A plain
//! DP5(4) on fixed-size arrays measured 1.5×, needs no allocation, builds for
//! wasm32 with nothing extra, and lets the caller drive (step, look at the
//! dense output, restart at an event), which is what the contact event and the
//! per-frame trace of the page need.
//!
//! # Source of the coefficients
//! J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//! J. Comput. Appl. Math. 6 (1980) 19–26; tableau as printed in Hairer,
//! Nørsett, Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Table 5.2 (p. 178). Dense output: the continuous extension of Hairer's
//! `dopri5.f` (`CONTD5`, coefficients `d1…d7`), 4th order. Step-size control
//! and the initial step: Hairer–Nørsett–Wanner §II.4 (eq. 4.11–4.13 and the
//! `HINIT` algorithm).
//!
//! ```text
//!   0   |
//!  1/5  | 1/5
//!  3/10 | 3/40        9/40
//!  4/5  | 44/45      −56/15      32/9
//!  8/9  | 19372/6561 −25360/2187 64448/6561 −212/729
//!   1   | 9017/3168  −355/33     46732/5247  49/176  −5103/18656
//!   1   | 35/384      0          500/1113    125/192 −2187/6784    11/84
//! ------+---------------------------------------------------------------------
//!  b    | 35/384      0          500/1113    125/192 −2187/6784    11/84     0
//!  b̂    | 5179/57600  0          7571/16695  393/640 −92097/339200 187/2100 1/40
//! ```
//! The last stage is evaluated at the new point and reused as the first stage
//! of the next step (FSAL).

use std::sync::OnceLock;

/// The bound [`Dopri5::step`] puts on the state's size `N` (Rodas4's LU is
/// nalgebra's), re-exported for generic callers: `where Const<N>:
/// DimMin<Const<N>, Output = Const<N>>`, which every `N` meets.
pub use nalgebra::{Const, DimMin};

use crate::error::SimError;
use crate::rodas;
use crate::step_power::TablePower;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;

// Error estimate coefficients e = b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// Dense output (Hairer's dopri5.f, CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size controller constants: Hairer's `dopri5.f` defaults (safety 0.9,
/// step ratio in [0.2, 10]) with its PI stabilisation ("Lund", β = 0.04,
/// HNW II §IV.2), which avoids the reject–accept oscillation of the plain
/// controller on the ringing of the adaptation loop.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const PI_BETA: f64 = 0.04;
const PI_EXPONENT: f64 = 0.2 - PI_BETA * 0.75;

/// Stiffness detection (Hairer's `dopri5.f`): a step whose estimate `h·|λ|`
/// of the dominant eigenvalue exceeds 3.25 sits on the edge of
/// Dormand–Prince's stability region (its step is held there by stability,
/// not accuracy); 15 such accepted steps in a row, with no 6 in a row below
/// it in between, switch to Rodas4.
const STIFF_H_LAMBDA: f64 = 3.25;
const STIFF_STEPS: u32 = 15;
const NONSTIFF_STEPS: u32 = 6;

/// Rodas4 costs `2N + 7` evaluations a step against Dormand–Prince's 6, so it
/// hands back once its steps stay below this multiple of the
/// stability-limited Dormand–Prince step it replaced for more than
/// [`STIFF_PATIENCE`] steps in a row, after a grace of [`STIFF_GRACE`] of
/// the horizon that remained when it switched.
///
/// The grace is what lets it pay: a Dormand–Prince step held on its
/// stability edge leaves the mode it is held by ringing at the tolerance's
/// level (a numerical limit cycle; trial B at α = 1e-9 rings with ±1.5e-8 in
/// `k̂_e` at 101 Hz, 30 s in), and Rodas4 must first damp that ringing at
/// about the same step, for a time set by the mode's decay (12.5/s there),
/// not by a number of steps. Measured with a patience of steps alone: at
/// α = 1e-9 over 60 s (rtol 1e-9; Dormand–Prince alone 143,109
/// evaluations) none switched back 348 times and saved nothing, 20 and 50
/// steps took 34,529 and 35,538; at α = 1e-10 (594,527 alone) 20 steps saved
/// nothing, 50 took 122,745, and 50 again saved nothing once the step
/// factor's power was taken by square roots instead of `powf` (the last
/// bits of the steps): a count of steps sat on an edge. With a grace of 5,
/// 10 or 20 % of the remaining horizon the two runs took 35,103 and 136,021
/// in each case, with one switch.
const STIFF_GAIN_TO_STAY: f64 = 2.0;
const STIFF_PATIENCE: u32 = 50;
const STIFF_GRACE: f64 = 0.1;

/// In the grace, Rodas4 still hands back after [`STIFF_PATIENCE`] steps in a
/// row below this fraction of the Dormand–Prince step it replaced: then
/// something else than the ringing holds it (a violent transient, `k̂_e`
/// chattering on its floor), where Dormand–Prince's steps are cheaper. (α =
/// 1e-12 with K = 10⁴ at ode45's tolerances, 2 s: the grace alone kept Rodas4
/// at a tenth of the replaced step from 0.008 s to 0.3 s.)
const STIFF_GRACE_STEP: f64 = 0.5;

/// Switching costs a Jacobian and a Rodas4 phase that may not pay before
/// the end: only when at least this many Dormand–Prince steps of the
/// current size remain before `t_stop`. (Trial B at ode45's tolerances
/// would otherwise switch 0.6 s before its end and take 5 Rodas4 steps,
/// 35 evaluations fewer and a slower run.)
const STIFF_MIN_REMAINING_STEPS: f64 = 100.0;

/// Hairer's `dopri5.f` keeps the previous error at least 1e-4 (`FACOLD`),
/// and starts from it: as a mean square, 1e-8.
const ERROR_SQUARED_FLOOR: f64 = 1e-8;

/// Rodas4's step-size factor bounds (`rodas.f`: 0.2 and 6) and safety.
const RODAS_FAC_MIN: f64 = 0.2;
const RODAS_FAC_MAX: f64 = 6.0;

/// `err² ↦ err^-0.17` and `err² ↦ err^0.04` of the PI controller (the
/// powers −0.085 and 0.02 of the mean square), to a few millionths
/// ([`TablePower`]: less work than [`crate::power::Power`]'s and no
/// division after the negative one), built once.
fn pi_powers() -> &'static (TablePower, TablePower) {
    static POWERS: OnceLock<(TablePower, TablePower)> = OnceLock::new();
    POWERS.get_or_init(|| {
        (
            TablePower::new(-PI_EXPONENT / 2.0),
            TablePower::new(PI_BETA / 2.0),
        )
    })
}

/// An ODE `y' = f(t, y)` on `N` real components.
pub trait OdeSystem<const N: usize> {
    /// What an evaluation computes besides the rates (for the closed loop:
    /// the contact force and the controller's outputs). The integrator keeps
    /// the one of its current point (the FSAL stage), so observers of the
    /// step ends get it without another evaluation.
    type Aux: Copy + std::fmt::Debug;
    /// The right-hand side `f(t, y)` and its by-products (evaluated at the
    /// end of each step, and at restarts).
    fn rhs_aux(&self, t: f64, y: &[f64; N]) -> ([f64; N], Self::Aux);
    /// The right-hand side alone (the inner stages); override it when the
    /// by-products cost something to return.
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        self.rhs_aux(t, y).0
    }
}

/// Why [`Dopri5::step`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// One accepted step, ending before `t_stop`.
    Step,
    /// The accepted step ended exactly on `t_stop`.
    StopReached,
}

impl StepOutcome {
    /// The outcome of an accepted step that ended at `t_new`.
    fn of(t_new: f64, t_stop: f64) -> Self {
        if t_new == t_stop {
            StepOutcome::StopReached
        } else {
            StepOutcome::Step
        }
    }
}

/// Error control and budget of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// Relative tolerance, per component, of the local error estimate.
    pub rtol: f64,
    /// Absolute tolerance, same units as each component.
    pub atol: f64,
    /// Most steps (accepted + rejected) before giving up with
    /// [`SimError::StepBudget`].
    pub max_steps: usize,
    /// Largest step, same unit as `t`.
    pub h_max: f64,
    /// Switch to Rodas4 (`core/src/rodas.rs`) where Dormand–Prince's steps are
    /// held by its stability region, and back where they no longer are.
    pub stiff_switch: bool,
}

/// Counters of one solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error too large, retried with a smaller step).
    pub rejected_steps: usize,
    /// Right-hand-side evaluations, including the initial-step heuristic,
    /// restarts after events and Rodas4's difference Jacobians.
    pub rhs_evals: usize,
    /// Accepted steps taken by Rodas4 (included in `steps`).
    pub stiff_steps: usize,
    /// Switches from Dormand–Prince to Rodas4.
    pub stiff_switches: usize,
}

/// The continuous extension of one accepted step (Hairer's `CONTD5`, or
/// for a Rodas4 step `rodas.f`'s `CONTRO` with `r5 = 0`), a value that
/// outlives the solver's next step or restart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    t_start: f64,
    h: f64,
    /// `1/h`: the interpolant's `θ = (t − t_start)/h` is a multiply.
    inv_h: f64,
    r1: [f64; N],
    r2: [f64; N],
    r3: [f64; N],
    r4: [f64; N],
    r5: [f64; N],
}

impl<const N: usize> DenseStep<N> {
    /// One component `i` of the interpolated state at `t` (what an event
    /// function on that component needs; the same arithmetic as [`Self::at`]).
    #[inline]
    pub fn component(&self, t: f64, i: usize) -> f64 {
        let theta = (t - self.t_start) * self.inv_h;
        let theta1 = 1.0 - theta;
        self.r1[i]
            + theta
                * (self.r2[i] + theta1 * (self.r3[i] + theta * (self.r4[i] + theta1 * self.r5[i])))
    }

    /// Bounds `(lo, hi)` on component `i` of the interpolant over the whole
    /// step, as computed in floating point by [`Self::component`]:
    /// `y(θ) = r1 + θ r2 + θ(1−θ)(r3 + θ(r4 + (1−θ) r5))` with
    /// `θ(1−θ) ≤ 1/4`, so `y` stays within `(|r3| + |r4| + |r5|)/4` of the
    /// chord's range, widened by `2^-48` of the magnitudes involved for the
    /// rounding of the evaluation.
    #[inline]
    pub fn component_bounds(&self, i: usize) -> (f64, f64) {
        let (start, chord_end) = (self.r1[i], self.r1[i] + self.r2[i]);
        let bulge = 0.25 * (self.r3[i].abs() + self.r4[i].abs() + self.r5[i].abs());
        let rounding = (start.abs() + self.r2[i].abs() + 4.0 * bulge) * (16.0 * f64::EPSILON);
        let slack = bulge + rounding;
        (start.min(chord_end) - slack, start.max(chord_end) + slack)
    }

    /// The interpolated state at `t` (4th order on a Dormand–Prince step,
    /// 3rd on a Rodas4 one; exact at both ends).
    #[inline]
    pub fn at(&self, t: f64) -> [f64; N] {
        let theta = (t - self.t_start) * self.inv_h;
        let theta1 = 1.0 - theta;
        let mut out = [0.0; N];
        for (i, value) in out.iter_mut().enumerate() {
            *value = self.r1[i]
                + theta
                    * (self.r2[i]
                        + theta1 * (self.r3[i] + theta * (self.r4[i] + theta1 * self.r5[i])));
        }
        out
    }
}

/// Dormand–Prince 5(4) stepping state, for a system whose evaluations also
/// produce an `A` (see [`OdeSystem::Aux`]).
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize, A> {
    options: SolverOptions,
    t: f64,
    y: [f64; N],
    /// `f(t, y)`, the FSAL stage.
    f: [f64; N],
    /// The by-products of the evaluation `f`.
    aux: A,
    h: f64,
    /// `err^β` of the last accepted step (PI controller memory), kept raised
    /// to the power.
    previous_error_pow: f64,
    /// The last attempt was rejected: do not grow the next step.
    just_rejected: bool,
    /// [`pi_powers`].
    pi_powers: &'static (TablePower, TablePower),
    dense: Option<DenseStep<N>>,
    stats: SolverStats,
    /// `Some` while Rodas4 takes the steps.
    stiff: Option<StiffMode>,
    /// Accepted Dormand–Prince steps in a row with `h·|λ| > 3.25`, and in a
    /// row without (`dopri5.f`'s `IASTI`, `NONSTI`).
    stiff_in_a_row: u32,
    nonstiff_in_a_row: u32,
}

/// What Rodas4 keeps between its steps (the Jacobian is taken afresh at
/// each step's start, and kept across its rejected attempts only).
#[derive(Debug, Clone, Copy)]
struct StiffMode {
    /// The Dormand–Prince step size when it switched (held there by
    /// stability), the measure of whether Rodas4 still pays.
    explicit_step: f64,
    /// Until this time only steps under [`STIFF_GRACE_STEP`] of
    /// `explicit_step` count against Rodas4 ([`STIFF_GRACE`]).
    grace_end: f64,
    /// Accepted steps in a row that did not pay (under
    /// [`STIFF_GAIN_TO_STAY`] times `explicit_step`, or in the grace
    /// [`STIFF_GRACE_STEP`]).
    unpaid_in_a_row: u32,
}

/// `y + h (Σ c_j k_j + c_last k_last)`, summed so that `k_last` enters last:
/// one stage's input of an explicit Runge–Kutta method (Hairer–Nørsett–Wanner
/// I, eq. II.1.8), or with `y = 0` part of its error estimate.
#[inline(always)]
fn stage<const N: usize>(
    y: &[f64; N],
    h: f64,
    older: &[(f64, &[f64; N])],
    (c_last, k_last): (f64, &[f64; N]),
) -> [f64; N] {
    let mut out = [0.0; N];
    for (i, value) in out.iter_mut().enumerate() {
        let mut sum = 0.0;
        for (coef, k) in older {
            sum += (h * coef) * k[i];
        }
        *value = (y[i] + sum) + (h * c_last) * k_last[i];
    }
    out
}

/// `Σ v_i²`, summed in pairs. (Written to shorten the chain from a step's
/// last evaluation to the next step size; that chain was later measured not
/// to limit the step (20 extra multiplies on it changed nothing). Kept, as changing
/// the order of the sum would change every step size's last bits.)
#[inline(always)]
fn sum_of_squares<const N: usize>(v: &[f64; N]) -> f64 {
    let mut pairs = v.chunks_exact(2);
    let mut sum = pairs
        .next()
        .map_or(0.0, |pair| pair[0] * pair[0] + pair[1] * pair[1]);
    for pair in pairs.by_ref() {
        sum += pair[0] * pair[0] + pair[1] * pair[1];
    }
    if let [last] = pairs.remainder() {
        sum += last * last;
    }
    sum
}

#[inline]
fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (i, value) in out.iter_mut().enumerate() {
        let mut sum = 0.0;
        for (coef, k) in terms {
            sum += coef * k[i];
        }
        *value += h * sum;
    }
    out
}

impl<const N: usize, A: Copy> Dopri5<N, A> {
    /// Starts at `(t0, y0)`, picking the first step by Hairer's `HINIT`
    /// heuristic, bounded by `t_span` (the length of the whole solve).
    pub fn new<S: OdeSystem<N, Aux = A>>(
        system: &S,
        t0: f64,
        y0: [f64; N],
        t_span: f64,
        options: SolverOptions,
    ) -> Self {
        let (f, aux) = system.rhs_aux(t0, &y0);
        let mut solver = Dopri5 {
            options,
            t: t0,
            y: y0,
            f,
            aux,
            h: 0.0,
            previous_error_pow: pi_powers().1.pow(ERROR_SQUARED_FLOOR),
            just_rejected: false,
            pi_powers: pi_powers(),
            dense: None,
            stats: SolverStats {
                rhs_evals: 1,
                ..SolverStats::default()
            },
            stiff: None,
            stiff_in_a_row: 0,
            nonstiff_in_a_row: 0,
        };
        solver.h = solver.initial_step(system, t_span);
        solver
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// `f(t, y)` at the current point.
    pub fn rate(&self) -> &[f64; N] {
        &self.f
    }

    /// The by-products of the evaluation at the current point.
    pub fn aux(&self) -> &A {
        &self.aux
    }

    /// Counters so far.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// Weighted RMS norm of `v`, weights `atol + rtol·max(|a|, |b|)`
    /// (Hairer–Nørsett–Wanner eq. II.4.11).
    #[inline]
    fn error_norm(&self, v: &[f64; N], a: &[f64; N], b: &[f64; N]) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let scale = self.options.atol + self.options.rtol * a[i].abs().max(b[i].abs());
            let r = v[i] / scale;
            sum += r * r;
        }
        (sum / N as f64).sqrt()
    }

    /// `1/(√N·(atol + rtol·max(|a_i|, |b_i|)))`: the inverse weights of
    /// [`Self::error_norm`] (Hairer–Nørsett–Wanner eq. II.4.11) with its
    /// `1/N` inside, so that the sum of the weighted squares is the mean
    /// square (for N = 4 the factor is ½, exact).
    #[inline]
    fn error_weights(&self, a: &[f64; N], b: &[f64; N]) -> [f64; N] {
        let root_n = (N as f64).sqrt();
        let mut out = [0.0; N];
        for (i, value) in out.iter_mut().enumerate() {
            *value = 1.0
                / (root_n * (self.options.atol + self.options.rtol * a[i].abs().max(b[i].abs())));
        }
        out
    }

    /// Hairer's `HINIT` (HNW I, §II.4, "starting step size"); one evaluation.
    fn initial_step<S: OdeSystem<N, Aux = A>>(&mut self, system: &S, t_span: f64) -> f64 {
        let h_max = self.options.h_max.min(t_span.abs());
        let d0 = self.error_norm(&self.y, &self.y, &self.y);
        let d1 = self.error_norm(&self.f, &self.y, &self.y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(h_max);
        let y1 = axpy(&self.y, h0, &[(1.0, &self.f)]);
        let f1 = system.rhs(self.t + h0, &y1);
        self.stats.rhs_evals += 1;
        let mut diff = [0.0; N];
        for i in 0..N {
            diff[i] = f1[i] - self.f[i];
        }
        let d2 = self.error_norm(&diff, &self.y, &self.y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / 5.0)
        };
        (100.0 * h0).min(h1).min(h_max)
    }

    /// Takes one accepted step, never past `t_stop`, retrying with smaller
    /// steps while the error estimate exceeds 1, and says whether it landed
    /// on `t_stop`. Afterwards [`Self::dense`] interpolates anywhere in the
    /// step just taken. Errors carry an empty `cause` for the caller to fill.
    pub fn step<S: OdeSystem<N, Aux = A>>(
        &mut self,
        system: &S,
        t_stop: f64,
    ) -> Result<StepOutcome, SimError>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        if let Some(mode) = self.stiff.take() {
            return self.stiff_step(system, t_stop, mode);
        }
        loop {
            let (h, remaining) = self.attempt_size(t_stop)?;
            let (t, y, k1) = (self.t, self.y, self.f);
            // Each stage's input is y + h Σ a_ij k_j with the newest k_j added
            // last, so that only a multiply and an add wait for the stage
            // before (the rest is summed while that stage is evaluated).
            let k2 = system.rhs(t + C2 * h, &stage(&y, h, &[], (A21, &k1)));
            let k3 = system.rhs(t + C3 * h, &stage(&y, h, &[(A31, &k1)], (A32, &k2)));
            let k4 = system.rhs(
                t + C4 * h,
                &stage(&y, h, &[(A41, &k1), (A42, &k2)], (A43, &k3)),
            );
            let k5 = system.rhs(
                t + C5 * h,
                &stage(&y, h, &[(A51, &k1), (A52, &k2), (A53, &k3)], (A54, &k4)),
            );
            let t_new = if h == remaining { t_stop } else { t + h };
            let y6 = stage(
                &y,
                h,
                &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4)],
                (A65, &k5),
            );
            let k6 = system.rhs(t_new, &y6);
            let y_new = stage(
                &y,
                h,
                &[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5)],
                (A76, &k6),
            );
            // The weighted error estimate r_i = e_i/(√N·scale_i), with e the
            // difference of the two solutions (b − b̂ above) and the weights
            // of eq. II.4.11 (Hairer–Nørsett–Wanner I): all but k7's term are
            // summed and weighted while k7 is evaluated, so that after it a
            // multiply, an add and the sum of squares give err².
            let weights = self.error_weights(&y, &y_new);
            let before_k7 = stage(
                &[0.0; N],
                h,
                &[(E1, &k1), (E3, &k3), (E4, &k4), (E5, &k5)],
                (E6, &k6),
            );
            let mut weighted_before_k7 = [0.0; N];
            let mut k7_weight = [0.0; N];
            for i in 0..N {
                weighted_before_k7[i] = before_k7[i] * weights[i];
                k7_weight[i] = (h * E7) * weights[i];
            }
            let (k7, aux_new) = system.rhs_aux(t_new, &y_new);
            self.stats.rhs_evals += 6;
            let mut weighted = [0.0; N];
            for i in 0..N {
                weighted[i] = weighted_before_k7[i] + k7_weight[i] * k7[i];
            }
            // err² (the mean square; err itself is never needed: err > 1 iff
            // err² > 1, and err^p = (err²)^(p/2)).
            let err_squared = sum_of_squares(&weighted);
            if !err_squared.is_finite() {
                // A non-finite stage: shrink hard and retry; the budget ends it.
                self.stats.rejected_steps += 1;
                self.h = h * FAC_MIN;
                continue;
            }
            // Hairer's dopri5.f: fac11 = err^0.17, PI-corrected by the
            // previous accepted error^0.04; the new step is
            // h · clamp(SAFETY · err_prev^0.04 · err^-0.17, FAC_MIN, FAC_MAX)
            // (the negative power from its table: no division).
            let inverse_err_pow = self.pi_powers.0.pow(err_squared);
            if err_squared > 1.0 {
                self.stats.rejected_steps += 1;
                self.just_rejected = true;
                self.h = h * (SAFETY * inverse_err_pow).max(FAC_MIN);
                continue;
            }
            let growth =
                ((SAFETY * self.previous_error_pow) * inverse_err_pow).clamp(FAC_MIN, FAC_MAX);
            let mut h_next = h * growth;
            if self.just_rejected {
                h_next = h_next.min(h);
            }
            self.previous_error_pow = self.pi_powers.1.pow(err_squared.max(ERROR_SQUARED_FLOOR));
            self.just_rejected = false;

            let mut dense = DenseStep {
                t_start: t,
                h,
                inv_h: 1.0 / h,
                r1: y,
                r2: [0.0; N],
                r3: [0.0; N],
                r4: [0.0; N],
                r5: [0.0; N],
            };
            for i in 0..N {
                let ydiff = y_new[i] - y[i];
                let bspl = h * k1[i] - ydiff;
                dense.r2[i] = ydiff;
                dense.r3[i] = bspl;
                dense.r4[i] = ydiff - h * k7[i] - bspl;
                dense.r5[i] = h
                    * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            }
            self.dense = Some(dense);
            self.stats.steps += 1;
            if self.options.stiff_switch {
                self.note_stiffness(h, t_stop - t_new, (&y6, &k6), (&y_new, &k7));
            }
            self.t = t_new;
            self.y = y_new;
            self.f = k7;
            self.aux = aux_new;
            self.h = h_next;
            return Ok(StepOutcome::of(t_new, t_stop));
        }
    }

    /// The next attempt's length `h` and what remains to `t_stop`: the
    /// proposed step within `h_max`, landing exactly on `t_stop` instead of
    /// leaving a sliver; an error once the budget is spent or the step is
    /// lost in the rounding of `t` (either method's attempt).
    #[inline(always)]
    fn attempt_size(&self, t_stop: f64) -> Result<(f64, f64), SimError> {
        if self.stats.steps + self.stats.rejected_steps >= self.options.max_steps {
            return Err(SimError::StepBudget {
                time: self.t,
                max_steps: self.options.max_steps,
                cause: String::new(),
            });
        }
        let remaining = t_stop - self.t;
        let mut h = self.h.min(self.options.h_max);
        // Landing on t_stop rather than short of it by a sliver no step could
        // take: a proposal within the smallest step of the stop is the stop.
        if h >= remaining * (1.0 - 1e-12) || remaining - h <= smallest_step(t_stop) {
            h = remaining;
        }
        if h <= smallest_step(self.t) {
            return Err(SimError::StepSizeTooSmall {
                time: self.t,
                step: h,
                cause: String::new(),
            });
        }
        Ok((h, remaining))
    }

    /// Hairer's stiffness detection (`dopri5.f`) after an accepted
    /// Dormand–Prince step of length `h`: `h·|λ| ≈ h ‖k₇ − k₆‖ / ‖y₁ − y₆‖`,
    /// from the last two stages, both at the step's end (HNW II, §IV.2,
    /// eq. 2.11), with `y₆` the 6th stage's input. Switches to Rodas4 after
    /// [`STIFF_STEPS`] such steps, if [`STIFF_MIN_REMAINING_STEPS`] steps of
    /// this size remain before `t_stop` (`remaining` after this step, in
    /// the unit of `t`).
    #[inline]
    fn note_stiffness(
        &mut self,
        h: f64,
        remaining: f64,
        (y6, k6): (&[f64; N], &[f64; N]),
        (y_new, k7): (&[f64; N], &[f64; N]),
    ) {
        let (mut rates, mut states) = (0.0, 0.0);
        for i in 0..N {
            rates += (k7[i] - k6[i]) * (k7[i] - k6[i]);
            states += (y_new[i] - y6[i]) * (y_new[i] - y6[i]);
        }
        if states > 0.0 && h * h * rates > STIFF_H_LAMBDA * STIFF_H_LAMBDA * states {
            self.nonstiff_in_a_row = 0;
            self.stiff_in_a_row += 1;
            if self.stiff_in_a_row >= STIFF_STEPS && remaining >= STIFF_MIN_REMAINING_STEPS * h {
                self.stiff_in_a_row = 0;
                self.stats.stiff_switches += 1;
                self.stiff = Some(StiffMode {
                    explicit_step: h,
                    grace_end: self.t + h + STIFF_GRACE * remaining,
                    unpaid_in_a_row: 0,
                });
            }
        } else {
            self.nonstiff_in_a_row += 1;
            if self.nonstiff_in_a_row >= NONSTIFF_STEPS {
                self.stiff_in_a_row = 0;
            }
        }
    }

    /// One accepted Rodas4 step (`core/src/rodas.rs`), with the contract of
    /// [`Self::step`]; its dense output is `rodas.f`'s (3rd order) in
    /// [`DenseStep`]'s form (`r5 = 0`). The Jacobian at the step's start
    /// costs `2N + 1` evaluations, each attempt 5, the accepted step's end 1
    /// (its rate and by-products, as Dormand–Prince's FSAL stage gives).
    /// Hands the next step back to Dormand–Prince once Rodas4's proposed step
    /// has stayed below [`STIFF_GAIN_TO_STAY`] times the one it replaced for
    /// more than [`STIFF_PATIENCE`] steps in a row, past its grace.
    // Out of line: the page's wasm compiles a function at its first call, so
    // the runs that never switch (the page's first) never compile this one.
    // (One interleaved measurement read the first run and draw 8 ms later
    // with it inlined into `step`; later ones could not tell the two apart.)
    #[inline(never)]
    fn stiff_step<S: OdeSystem<N, Aux = A>>(
        &mut self,
        system: &S,
        t_stop: f64,
        mut mode: StiffMode,
    ) -> Result<StepOutcome, SimError>
    where
        Const<N>: DimMin<Const<N>, Output = Const<N>>,
    {
        let (t, y) = (self.t, self.y);
        let rhs = |t: f64, y: &[f64; N]| system.rhs(t, y);
        self.stats.rhs_evals += rodas::jacobian_evals(N);
        let jacobian = rodas::jacobian(rhs, t, &y, &self.f);
        let mut rejected = false;
        loop {
            let (h, remaining) = match self.attempt_size(t_stop) {
                Ok(size) => size,
                Err(error) => {
                    self.stiff = Some(mode);
                    return Err(error);
                }
            };
            let t_new = if h == remaining { t_stop } else { t + h };
            self.stats.rhs_evals += rodas::ATTEMPT_EVALS;
            let attempt = rodas::attempt(rhs, (t, t_new, h), &y, &self.f, &jacobian)
                .map(|attempt| {
                    let err = self.error_norm(&attempt.error, &y, &attempt.y_new);
                    (attempt, err)
                })
                .filter(|(_, err)| err.is_finite());
            let Some((attempt, err)) = attempt else {
                // A singular matrix or a non-finite stage: shrink hard and
                // retry; the budget ends it.
                self.stats.rejected_steps += 1;
                self.h = h * RODAS_FAC_MIN;
                rejected = true;
                continue;
            };
            // h_new = h · clamp(SAFETY · err^(-1/4), …) (rodas.f, order 4),
            // the power as two square roots: correctly rounded, so the page's
            // wasm takes the same steps as the native build (`powf` is the
            // platform's).
            let factor = SAFETY / err.sqrt().sqrt();
            if err > 1.0 {
                self.stats.rejected_steps += 1;
                self.h = h * factor.max(RODAS_FAC_MIN);
                rejected = true;
                continue;
            }
            let mut h_next = h * factor.clamp(RODAS_FAC_MIN, RODAS_FAC_MAX);
            if rejected {
                h_next = h_next.min(h);
            }
            let (f_new, aux_new) = system.rhs_aux(t_new, &attempt.y_new);
            self.stats.rhs_evals += 1;
            let mut r2 = [0.0; N];
            for i in 0..N {
                r2[i] = attempt.y_new[i] - y[i];
            }
            self.dense = Some(DenseStep {
                t_start: t,
                h,
                inv_h: 1.0 / h,
                r1: y,
                r2,
                r3: attempt.r3,
                r4: attempt.r4,
                r5: [0.0; N],
            });
            self.stats.steps += 1;
            self.stats.stiff_steps += 1;
            self.t = t_new;
            self.y = attempt.y_new;
            self.f = f_new;
            self.aux = aux_new;
            // A step cut short by t_stop says nothing about the step size.
            // In the grace a step pays if it is not far below the one
            // replaced (the ringing being damped), after it if it is twice it.
            let to_pay = if self.t < mode.grace_end {
                STIFF_GRACE_STEP
            } else {
                STIFF_GAIN_TO_STAY
            };
            if h != remaining {
                if h_next < to_pay * mode.explicit_step {
                    mode.unpaid_in_a_row += 1;
                } else {
                    mode.unpaid_in_a_row = 0;
                }
            }
            if mode.unpaid_in_a_row > STIFF_PATIENCE {
                // Back to Dormand–Prince, its PI memory afresh (its stiffness
                // counters were reset when it switched).
                self.h = h_next.min(mode.explicit_step);
                self.previous_error_pow = self.pi_powers.1.pow(ERROR_SQUARED_FLOOR);
                self.just_rejected = false;
            } else {
                self.h = h_next;
                self.stiff = Some(mode);
            }
            return Ok(StepOutcome::of(t_new, t_stop));
        }
    }

    /// The continuous extension of the last accepted step at time `t`
    /// (4th order, 3rd after a Rodas4 step; exact at both ends of the
    /// step). Before any step, the
    /// current state.
    #[inline]
    pub fn dense(&self, t: f64) -> [f64; N] {
        match &self.dense {
            None => self.y,
            Some(d) => d.at(t),
        }
    }

    /// The continuous extension of the last accepted step, `None` before
    /// any step and right after a restart.
    pub fn dense_step(&self) -> Option<&DenseStep<N>> {
        self.dense.as_ref()
    }

    /// Start of the last accepted step (its end is [`Self::t`]).
    pub fn step_start(&self) -> f64 {
        self.dense.as_ref().map_or(self.t, |d| d.t_start)
    }

    /// Discards the part of the last step after `t` and restarts from
    /// `(t, y)`: used at an event, so that no step straddles a kink of the
    /// right-hand side. Costs one evaluation.
    pub fn restart<S: OdeSystem<N, Aux = A>>(&mut self, system: &S, t: f64, y: [f64; N]) {
        let (f, aux) = system.rhs_aux(t, &y);
        self.t = t;
        self.y = y;
        self.f = f;
        self.aux = aux;
        self.stats.rhs_evals += 1;
        self.dense = None;
    }
}

/// The shortest step the integrators take at time `t`, s: 16 ulps of
/// `max(|t|, 1)`, below which a step is lost in the rounding of `t`. Two
/// instants closer than this are one ([`crate::events::TimeEvents`]).
pub fn smallest_step(t: f64) -> f64 {
    16.0 * f64::EPSILON * t.abs().max(1.0)
}
