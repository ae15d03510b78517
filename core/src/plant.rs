//! The closed loop as one ODE: the plant (robot, eq. 3, pressing the tissue,
//! eqs. 1/2) driven by the controller (eqs. 6–29), and everything derived
//! from one instant of it.

use crate::controller::{
    AdaptiveImpedance, ControlOutput, ControllerConfig, ControllerKind, Estimates, ImpedanceGains,
    LawConstants, Measurement,
};
use crate::error::SimError;
use crate::implementation::anti_windup_share;
use crate::integrator::OdeSystem;
use crate::params::Params;
use crate::power::{AnchoredPower, Raise};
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
    /// `[x, v, k̂_e, b̂_e]`, the integrator's layout.
    pub fn to_array(self) -> [f64; 4] {
        [self.x, self.v, self.k_hat, self.b_hat]
    }

    /// The inverse of [`State::to_array`].
    pub fn from_array(y: &[f64; 4]) -> Self {
        State {
            x: y[0],
            v: y[1],
            k_hat: y[2],
            b_hat: y[3],
        }
    }
}

/// The robot and the tissue as they really are (the controller has only its
/// own model of them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// True robot mass `m`, kg, eq. (3).
    pub m: f64,
    /// True robot damping `b`, N·s/m, eq. (3).
    pub b: f64,
    /// The tissue with its true parameters.
    pub tissue: Tissue,
}

impl Plant {
    /// The plant part of `params`.
    pub fn from_params(params: &Params, kind: TissueKind) -> Self {
        Plant {
            m: params.m,
            b: params.b,
            tissue: Tissue::new(kind, params.k_e, params.b_e, params.n, params.x_e),
        }
    }
}

/// What one evaluation of the closed loop computes besides the rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// The tissue's true deformation.
    pub deformation: Deformation,
    /// Contact force `F_e`, N (never negative).
    pub f_e: f64,
    /// The contact law before the `F_e ≥ 0` clamp, N.
    pub f_e_unclamped: f64,
    /// The controller's outputs.
    pub control: ControlOutput,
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
    /// Ideal reference `x*_r = x_e + δ*`, eq. (27), m: where the robot rests
    /// when `F_e = F_d` (Hunt–Crossley `δ* = (F_d/k_e)^(1/n)`, Kelvin–Voigt
    /// `δ* = F_d/k_e`).
    pub x_r_star: f64,
    /// Lyapunov function `V`, eq. (13), N²·s².
    pub lyapunov: f64,
}

/// Robot (eq. 3) + tissue (eq. 2/4 or 1) + controller, as one ODE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoop {
    /// The controller (sees only measurements and its estimates).
    pub controller: AdaptiveImpedance,
    /// The simulated robot and tissue (true parameters).
    pub plant: Plant,
    /// Lyapunov weights `α`, `β` of eq. (13) (also used with the frozen baseline).
    pub alpha: f64,
    /// See `alpha`.
    pub beta: f64,
    /// The controller's model has the tissue's `x_e` and `n`: its measured
    /// deformation is the tissue's, so one `powf` serves both.
    shares_deformation: bool,
    /// `1/m` of the plant, kg⁻¹: eq. (3) multiplies by it (a division would
    /// end every evaluation's dependency chain).
    inv_m: f64,
    /// `(x*_r, k, b)` when `F_d` is constant: the ideal reference and the
    /// identifiable stiffness and damping V measures against, computed once.
    constant_targets: Option<(f64, Option<(f64, f64)>)>,
    /// The actuator between the control law and the robot.
    pub actuator: Actuator,
}

/// The actuator: saturation, and the force a sampled controller holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// `|F_in| ≤ f_max`, N (∞: an ideal actuator).
    pub f_max: f64,
    /// The adaptation is frozen while `|F_in|` is at `f_max` (anti-windup).
    pub anti_windup: bool,
    /// `Some(F_in)` (N) while a sampled controller holds it (zero-order
    /// hold; the estimates then do not move between samples); `None`: the
    /// continuous controller acts at every instant.
    pub held: Option<f64>,
}

impl ClosedLoop {
    /// The closed loop described by the parameters and settings.
    pub fn new(params: &Params, controller: ControllerKind, tissue: TissueKind) -> Self {
        let config = ControllerConfig::from_params(params, controller);
        let plant = Plant::from_params(params, tissue);
        let mut system = ClosedLoop::from_parts(&config, plant);
        system.actuator.f_max = params.implementation.saturation();
        system.actuator.anti_windup = params.implementation.freezes_when_saturated();
        system
    }

    /// The closed loop of a controller configuration and a plant.
    pub fn from_parts(config: &ControllerConfig, plant: Plant) -> Self {
        let controller = AdaptiveImpedance::new(config);
        let shares_deformation = controller.x_e().to_bits() == plant.tissue.x_e.to_bits()
            && controller.n().to_bits() == plant.tissue.n.to_bits();
        let mut system = ClosedLoop {
            controller,
            plant,
            alpha: config.adaptation.alpha,
            beta: config.adaptation.beta,
            shares_deformation,
            inv_m: 1.0 / plant.m,
            constant_targets: None,
            actuator: Actuator {
                f_max: f64::INFINITY,
                anti_windup: false,
                held: None,
            },
        };
        if let Some(f_d) = config.setpoint.constant_value() {
            system.constant_targets = Some(system.compute_targets(f_d));
        }
        system
    }

    /// `x*_r` and the identifiable `(k, b)` for the set-point value `f_d`
    /// (computed once when `F_d` is constant).
    fn targets(&self, f_d: f64) -> (f64, Option<(f64, f64)>) {
        self.constant_targets
            .unwrap_or_else(|| self.compute_targets(f_d))
    }

    fn compute_targets(&self, f_d: f64) -> (f64, Option<(f64, f64)>) {
        let tissue = &self.plant.tissue;
        (
            self.ideal_reference(f_d),
            tissue.identifiable(f_d, self.controller.x_e(), self.controller.n()),
        )
    }

    /// The state and its rate at time `t`: the controller computes `F_in`
    /// from the measurement, the tissue `F_e` from the true deformation, and
    /// the robot (3) `m ẍ + b ẋ = F_in − F_e` gives the acceleration.
    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn rates(&self, t: f64, state: &State) -> (State, Evaluation) {
        self.rates_in(AnyCase, t, state)
    }

    /// [`Self::rates`] for a case known to hold ([`Case`]).
    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn rates_in(&self, case: impl Case, t: f64, state: &State) -> (State, Evaluation) {
        self.rates_with(
            case,
            t,
            state,
            self.controller.depth_power(),
            self.plant.tissue.depth_power(),
            self.controller.reference_power(),
        )
    }

    /// The paper's case, when it holds now: a continuous controller (no
    /// force held), an ideal actuator (`f_max = ∞`) and a constant `F_d`.
    /// Its evaluations ([`PaperLoop`]) skip the actuator and the set-point's
    /// shape, with the same results.
    #[inline]
    pub fn paper_case(&self) -> Option<PaperCase> {
        match (
            self.actuator.held,
            self.actuator.f_max == f64::INFINITY,
            self.controller.setpoint().constant_value(),
        ) {
            (None, true, Some(f_d)) => Some(PaperCase {
                f_d,
                targets: self.sample_targets(f_d),
            }),
            _ => None,
        }
    }

    /// [`Self::paper_case`] where the paper's case has its own compiled
    /// code: natively, a step of the integrator ([`PaperLoop`]) and the rows
    /// of an output grid, whose evaluations have no branch for the actuator
    /// or the set-point's shape (the same results; 119.2M → 109.1M
    /// instructions for 300 trial-B ode45 solves by callgrind). In wasm
    /// that second copy of the step cost 11 KB (380 → 391 KB) for no
    /// measured gain there, so every case takes the general code.
    #[inline]
    pub(crate) fn compiled_paper_case(&self) -> Option<PaperCase> {
        if cfg!(target_arch = "wasm32") {
            None
        } else {
            self.paper_case()
        }
    }

    /// [`Self::rates`] with its three powers taken by `model_depth` (the
    /// controller's `δⁿ`), `tissue_depth` (the tissue's, used when its `x_e`
    /// or `n` differ) and `reference` (`(F_d/k̂_e)^(1/n)`, eq. 28), in a
    /// `case` known to hold.
    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn rates_with(
        &self,
        case: impl Case,
        t: f64,
        state: &State,
        model_depth: impl Raise,
        tissue_depth: impl Raise,
        reference: impl Raise,
    ) -> (State, Evaluation) {
        let measurement = Measurement {
            t,
            x: state.x,
            v: state.v,
        };
        let controller = &self.controller;
        let measured = Deformation::with_pow(state.x, state.v, controller.x_e(), model_depth);
        let deformation = if self.shares_deformation {
            measured
        } else {
            let tissue = &self.plant.tissue;
            Deformation::with_pow(state.x, state.v, tissue.x_e, tissue_depth)
        };
        let f_e_unclamped = self.plant.tissue.unclamped_force(&deformation);
        let f_e = f_e_unclamped.max(0.0);
        let mut control = controller.control_with_reference(
            &measurement,
            &measured,
            &Estimates {
                k_hat: state.k_hat,
                b_hat: state.b_hat,
            },
            case.setpoint(controller.setpoint(), t),
            reference,
        );
        let (k_hat_rate, b_hat_rate) = case.actuate(&self.actuator, &mut control);
        let rate = State {
            x: state.v,
            v: (control.f_in - (f_e + self.plant.b * state.v)) * self.inv_m,
            k_hat: k_hat_rate,
            b_hat: b_hat_rate,
        };
        (
            rate,
            Evaluation {
                deformation,
                f_e,
                f_e_unclamped,
                control,
            },
        )
    }

    /// Everything at one instant, from the state and one evaluation of it,
    /// with the ideal reference (27) and the Lyapunov function (13)
    /// `V = ½σ² + ½α k̃_e² + ½β b̃_e²`, `k̃_e = k_e − k̂_e`. For a tissue the
    /// controller cannot model exactly (Kelvin–Voigt, or another `n`, `x_e`)
    /// `k_e`, `b_e` here are the identifiable values
    /// ([`Tissue::identifiable`]), or the true ones where none exist.
    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn sample_from(&self, t: f64, state: &State, rate: State, eval: &Evaluation) -> Sample {
        let targets = self.sample_targets(eval.control.f_d);
        self.sample_with_targets(t, state, rate, eval, targets)
    }

    /// `(x*_r, k_e, b_e)` of [`Self::sample_from`] at the set-point value
    /// `f_d` (N): the ideal reference (27), m, and the stiffness and damping
    /// `V` measures the estimates against.
    #[inline]
    fn sample_targets(&self, f_d: f64) -> (f64, f64, f64) {
        let (x_r_star, identifiable) = self.targets(f_d);
        let tissue = &self.plant.tissue;
        let (k_e, b_e) = identifiable.unwrap_or((tissue.k_e, tissue.b_e));
        (x_r_star, k_e, b_e)
    }

    /// [`Self::sample_from`] with its targets given
    /// ([`Self::sample_targets`]).
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn sample_with_targets(
        &self,
        t: f64,
        state: &State,
        rate: State,
        eval: &Evaluation,
        (x_r_star, k_e, b_e): (f64, f64, f64),
    ) -> Sample {
        let control = eval.control;
        let k_error = k_e - state.k_hat;
        let b_error = b_e - state.b_hat;
        Sample {
            t,
            state: *state,
            rate,
            f_e: eval.f_e,
            control,
            x_r_star,
            lyapunov: 0.5 * control.sigma * control.sigma
                + 0.5 * self.alpha * k_error * k_error
                + 0.5 * self.beta * b_error * b_error,
        }
    }

    /// Everything at one instant; see [`ClosedLoop::sample_from`].
    pub fn sample(&self, t: f64, state: &State) -> Sample {
        let (rate, eval) = self.rates(t, state);
        self.sample_from(t, state, rate, &eval)
    }

    /// [`Self::sample`] at time `t` (s) with the powers of eqs. (2), (28)
    /// anchored at the previous row's bases ([`RowPowers`]): what the rows of
    /// an output grid use, each power within 1.7 ulp of the exact value (as
    /// [`Self::sample`]'s are within 0.52).
    /// `case` is one known to hold ([`AnyCase`] always does).
    #[inline]
    pub fn sample_near(
        &self,
        case: impl Case,
        t: f64,
        state: &State,
        powers: &mut RowPowers,
    ) -> Sample {
        let (rate, eval) = self.rates_with(
            case,
            t,
            state,
            &mut powers.model_depth,
            &mut powers.tissue_depth,
            &mut powers.reference,
        );
        let targets = case.sample_targets(self, eval.control.f_d);
        self.sample_with_targets(t, state, rate, &eval, targets)
    }

    /// The stiffness `k̂_e` can converge to at set-point `f_d`, N/mⁿ: `k_e`
    /// for the paper's exactly modelled tissue, else the identifiable value.
    pub fn identifiable_stiffness(&self, f_d: f64) -> Option<f64> {
        let (_, identifiable) = self.targets(f_d);
        identifiable.map(|(k, _)| k)
    }

    /// Ideal reference (27), `x*_r = x_e + δ*`, m, with the tissue's rest
    /// depth `δ*` for `f_d` ([`Tissue::rest_depth`]).
    pub fn ideal_reference(&self, f_d: f64) -> f64 {
        self.plant.tissue.x_e + self.plant.tissue.rest_depth(f_d)
    }

    /// The places where the right-hand side has a kink in `x`: the tissue's
    /// boundary, and the controller's if it assumes another, m.
    pub fn boundaries(&self) -> (f64, Option<f64>) {
        let tissue = self.plant.tissue.x_e;
        let model = self.controller.x_e();
        (
            tissue,
            (model.to_bits() != tissue.to_bits()).then_some(model),
        )
    }
}

impl OdeSystem<4> for ClosedLoop {
    type Aux = Evaluation;

    #[inline]
    fn rhs_aux(&self, t: f64, y: &[f64; 4]) -> ([f64; 4], Evaluation) {
        let (rate, eval) = self.rates(t, &State::from_array(y));
        (rate.to_array(), eval)
    }

    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        self.rates(t, &State::from_array(y)).0.to_array()
    }
}

/// What the evaluations of a solve may take as settled, so that the
/// integrator's stages are compiled once per case (monomorphised) and the
/// paper's case pays nothing per evaluation for the features it does not
/// use: [`AnyCase`] reads the set-point's shape and the actuator at every
/// evaluation, [`PaperCase`] knows them.
pub trait Case: Copy {
    /// `(F_d(t), Ḟ_d(t)/F_d(t))`, N and 1/s, for eqs. (28), (29).
    fn setpoint(self, setpoint: &Setpoint, t: f64) -> (f64, f64);

    /// What the actuator does to the law's output: `control.f_in` becomes
    /// the force the robot gets in eq. (3); returns the estimates' rates
    /// `(k̂̇_e, b̂̇_e)` of eqs. (22), (23) that the state integrates.
    fn actuate(self, actuator: &Actuator, control: &mut ControlOutput) -> (f64, f64);

    /// `(x*_r, k_e, b_e)` of [`ClosedLoop::sample_from`] at the set-point
    /// value `f_d` (N) of `system`, in this case.
    fn sample_targets(self, system: &ClosedLoop, f_d: f64) -> (f64, f64, f64);
}

/// Every case: the set-point's shape and the actuator read at each
/// evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnyCase;

impl Case for AnyCase {
    #[inline(always)]
    fn setpoint(self, setpoint: &Setpoint, t: f64) -> (f64, f64) {
        setpoint.value_and_relative_rate(t)
    }

    #[inline(always)]
    fn actuate(self, actuator: &Actuator, control: &mut ControlOutput) -> (f64, f64) {
        match actuator.held {
            // Sampled: the law's outputs are what it would compute from the
            // true state now (σ, x_r, F̂_e for the traces and V); the robot
            // gets the held force and the estimates stay.
            Some(held) => {
                control.f_in = held;
                (0.0, 0.0)
            }
            None => {
                // Only a saturating actuator pays for the bound (f64::clamp
                // checks its own bounds on every call).
                let f_max = actuator.f_max;
                if control.f_in.abs() > f_max {
                    control.f_in = f_max.copysign(control.f_in);
                }
                // Anti-windup: while the robot gets f_max, not the law's
                // force, the laws (22), (23) would adapt to a force error
                // the estimates did not make; they are frozen.
                if actuator.anti_windup {
                    let share = anti_windup_share(control.f_in.abs(), f_max);
                    control.k_hat_rate *= share;
                    control.b_hat_rate *= share;
                }
                (control.k_hat_rate, control.b_hat_rate)
            }
        }
    }

    #[inline(always)]
    fn sample_targets(self, system: &ClosedLoop, f_d: f64) -> (f64, f64, f64) {
        system.sample_targets(f_d)
    }
}

/// The paper's case ([`ClosedLoop::paper_case`]): the continuous
/// controller's force reaches the robot unchanged (`|F_in| > ∞` never
/// holds, so [`AnyCase`] would not change it either, nor freeze the
/// adaptation for anti-windup, which needs `|F_in| ≥ f_max`) and `F_d` is the
/// constant `f_d` (`Ḟ_d/F_d = 0`, as [`Setpoint::value_and_relative_rate`]
/// gives): the same numbers with no branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCase {
    /// The constant set-point `F_d`, N.
    f_d: f64,
    /// `(x*_r, k_e, b_e)` at `f_d` ([`ClosedLoop::sample_from`]), the same
    /// for every row.
    targets: (f64, f64, f64),
}

impl Case for PaperCase {
    #[inline(always)]
    fn setpoint(self, _: &Setpoint, _: f64) -> (f64, f64) {
        (self.f_d, 0.0)
    }

    #[inline(always)]
    fn actuate(self, _: &Actuator, control: &mut ControlOutput) -> (f64, f64) {
        (control.k_hat_rate, control.b_hat_rate)
    }

    #[inline(always)]
    fn sample_targets(self, _: &ClosedLoop, _: f64) -> (f64, f64, f64) {
        self.targets
    }
}

/// The closed loop as an [`OdeSystem`] in the paper's case, which the
/// driver integrates with while [`ClosedLoop::paper_case`] holds: the same
/// right-hand side as [`ClosedLoop`]'s, bit for bit, without the branches
/// of the features not in use.
#[derive(Debug, Clone, Copy)]
pub struct PaperLoop<'a> {
    /// The closed loop.
    pub system: &'a ClosedLoop,
    /// What holds for it.
    pub case: PaperCase,
}

impl OdeSystem<4> for PaperLoop<'_> {
    type Aux = Evaluation;

    #[inline]
    fn rhs_aux(&self, t: f64, y: &[f64; 4]) -> ([f64; 4], Evaluation) {
        let (rate, eval) = self.system.rates_in(self.case, t, &State::from_array(y));
        (rate.to_array(), eval)
    }

    // Forced natively as ClosedLoop's; a hint in wasm.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        self.system
            .rates_in(self.case, t, &State::from_array(y))
            .0
            .to_array()
    }
}

/// The powers of the rows of an output grid, each an [`AnchoredPower`]: a
/// row's bases are close to the previous row's, and a base within 2^-6 of
/// the anchor costs a short series instead of a whole power.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowPowers {
    model_depth: AnchoredPower,
    tissue_depth: AnchoredPower,
    reference: AnchoredPower,
}

impl RowPowers {
    /// The powers of `system`, with no anchor yet.
    pub fn new(system: &ClosedLoop) -> Self {
        RowPowers {
            model_depth: AnchoredPower::new(*system.controller.depth_power()),
            tissue_depth: AnchoredPower::new(*system.plant.tissue.depth_power()),
            reference: AnchoredPower::new(*system.controller.reference_power()),
        }
    }
}

/// The closed loop of the paper's case in its commonest form (an adaptive
/// controller whose model has the tissue's `x_e` and `n`, Hunt–Crossley
/// tissue), for the rows of an output grid: the same arithmetic as
/// [`ClosedLoop::sample_near`] (eqs. 2, 6, 9, 13, 22, 28, 29 in the same
/// order, so the same bits), written without branches so that the rows of
/// a chunk are evaluated a column at a time, two to a vector register.
/// (The paper's case has no saturation, so no anti-windup freeze either.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RowLaw {
    law: LawConstants,
    /// The tissue's `k_e`, `b_e` (eq. 2).
    k_e: f64,
    b_e: f64,
    /// The constant `F_d`, N.
    f_d: f64,
    /// `(x*_r, k_e, b_e)` of [`ClosedLoop::sample_from`].
    targets: (f64, f64, f64),
    alpha: f64,
    beta: f64,
}

/// One row's inputs to [`RowLaw::row`]: the state (`k̂_e` projected) and
/// the two powers [`RowPowers`] raised for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RowInput {
    pub x: f64,
    pub v: f64,
    pub k_hat: f64,
    pub b_hat: f64,
    /// `δⁿ` (0 out of contact), as [`RowLaw::depth_base`]'s power.
    pub depth_pow_n: f64,
    /// `(F_d/k̂_e)^(1/n)`, as [`RowLaw::reference_base`]'s power.
    pub reference: f64,
}

/// The columns of one row that [`RowLaw::row`] computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RowOutput {
    pub x_r: f64,
    pub f_e: f64,
    pub f_e_hat: f64,
    pub f_in: f64,
    pub sigma: f64,
    pub lyapunov: f64,
}

impl RowLaw {
    /// The row law of `system` in `case`, when it has that form.
    pub(crate) fn of(system: &ClosedLoop, case: PaperCase) -> Option<RowLaw> {
        let tissue = &system.plant.tissue;
        let law = system.controller.law_constants()?;
        (system.shares_deformation && tissue.kind == TissueKind::HuntCrossley).then_some(RowLaw {
            law,
            k_e: tissue.k_e,
            b_e: tissue.b_e,
            f_d: case.f_d,
            targets: case.targets,
            alpha: system.alpha,
            beta: system.beta,
        })
    }

    /// The base of the row's `δⁿ` (eq. 5), `None` out of contact.
    #[inline(always)]
    pub(crate) fn depth_base(&self, x: f64) -> Option<f64> {
        (x > self.law.x_e).then_some(x - self.law.x_e)
    }

    /// The base `F_d/k̂_e` of eq. (28), `k̂_e` projected.
    #[inline(always)]
    pub(crate) fn reference_base(&self, k_hat: f64) -> f64 {
        self.f_d / k_hat
    }

    /// `F_d`, N, and `x*_r`, m, the same in every row.
    pub(crate) fn constant_columns(&self) -> (f64, f64) {
        (self.f_d, self.targets.0)
    }

    /// One row, as [`ClosedLoop::rates_with`] (with [`PaperCase`]),
    /// [`AdaptiveImpedance::control_with_reference`] and
    /// [`ClosedLoop::sample_from`] compute it, with selects for branches.
    #[inline(always)]
    pub(crate) fn row(&self, input: &RowInput) -> RowOutput {
        let LawConstants {
            x_e,
            gains,
            adaptation_rates: (k_gain, _),
            mass_ratio,
            mass_ratio_b_t_inv_n,
            b,
            k_min,
            k_max,
        } = self.law;
        let ImpedanceGains { m_t, b_t, k_t, k } = gains;
        let RowInput {
            x,
            v,
            k_hat,
            b_hat,
            depth_pow_n,
            reference,
        } = *input;
        // Eq. (5): δ̇ = ẋ in contact, else 0 (and δⁿ is 0 there).
        let rate = if x > x_e { v } else { 0.0 };
        // Eq. (2); out of contact 0·(k_e + b_e·0) = 0, as the branch gives.
        let f_e = (depth_pow_n * (self.k_e + self.b_e * rate)).max(0.0);
        let f_e_hat = depth_pow_n * (k_hat + b_hat * rate);
        let inv_k_hat = 1.0 / k_hat;
        let x_r = x_e + reference;
        let error = x - x_r;
        let sigma = (m_t * v + b_t * (x - x_e)) - b_t * reference;
        let raw = (-k_gain * depth_pow_n) * sigma;
        let pushes_out = (k_hat <= k_min && raw < 0.0) | (k_hat >= k_max && raw > 0.0);
        let k_hat_rate = if pushes_out { 0.0 } else { raw };
        let c = mass_ratio_b_t_inv_n * reference;
        let x_r_rate_term = c * 0.0 - (c * inv_k_hat) * k_hat_rate;
        let gamma = -k * sigma + k_t * error;
        let f_in =
            (mass_ratio * ((-b_t * v - k_t * error) + gamma) + (f_e_hat + b * v)) + x_r_rate_term;
        let (_, k_e, b_e) = self.targets;
        let k_error = k_e - k_hat;
        let b_error = b_e - b_hat;
        RowOutput {
            x_r,
            f_e,
            f_e_hat,
            f_in,
            sigma,
            lyapunov: 0.5 * sigma * sigma
                + 0.5 * self.alpha * k_error * k_error
                + 0.5 * self.beta * b_error * b_error,
        }
    }
}

impl RowPowers {
    /// The controller's `δⁿ` and `(F_d/k̂_e)^(1/n)` for `row_law`'s rows,
    /// from `x` and the projected `k̂_e`: the powers
    /// [`ClosedLoop::sample_near`] raises there, in the same order.
    #[inline(always)]
    pub(crate) fn raise_for(&mut self, row_law: &RowLaw, x: f64, k_hat: f64) -> (f64, f64) {
        let depth_pow_n = match row_law.depth_base(x) {
            Some(depth) => self.model_depth.pow(depth),
            None => 0.0,
        };
        (
            depth_pow_n,
            self.reference.pow(row_law.reference_base(k_hat)),
        )
    }
}

/// Bounds past which a run is called diverged: far outside anything a 1-DOF
/// robot on tissue does, small enough to stop before overflow.
pub const MAX_ABS_POSITION: f64 = 1e3;
/// See [`MAX_ABS_POSITION`], m/s.
pub const MAX_ABS_VELOCITY: f64 = 1e5;

/// Refuses a state that is non-finite or beyond the divergence bounds.
pub fn check_state(t: f64, y: &[f64; 4]) -> Result<(), SimError> {
    let diverged = |reason: String| Err(SimError::Diverged { time: t, reason });
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        let name = ["x", "v", "k_hat", "b_hat"][i];
        return diverged(format!("{name} became {}", y[i]));
    }
    if y[0].abs() > MAX_ABS_POSITION {
        return diverged(format!(
            "|x| = {} m exceeds {MAX_ABS_POSITION} m",
            crate::error::rounded(y[0].abs())
        ));
    }
    if y[1].abs() > MAX_ABS_VELOCITY {
        return diverged(format!(
            "|v| = {} m/s exceeds {MAX_ABS_VELOCITY} m/s",
            crate::error::rounded(y[1].abs())
        ));
    }
    Ok(())
}
