//! The adaptive impedance controller of the paper (eqs. 6, 9, 12, 22, 23, 28,
//! 29) and the frozen-estimate baseline it argues against.
//!
//! The controller is a component fed only with what it may measure: time,
//! position and velocity ([`Measurement`]), and its own estimates. It is
//! built from a [`ControllerConfig`], which holds its own model of the plant
//! (the robot's `m`, `b`, the tissue's `n`, `x_e`: the paper assumes them
//! known, and they default to the plant's) and never `k_e`, `b_e` or the
//! contact force. It computes the deformation from its measurement.

use crate::params::Params;
use crate::power::{Power, Raise};
use crate::setpoint::Setpoint;
use crate::tissue::Deformation;

/// Which controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControllerKind {
    /// Estimates adapted by eqs. (22), (23): the paper's controller.
    #[default]
    Adaptive,
    /// The same impedance law with `k̂_e`, `b̂_e` frozen at their initial
    /// values: the baseline that misses `F_d` (docs/model.md).
    Fixed,
}

impl ControllerKind {
    /// Parses `adaptive`, or `fixed` (the CLI's word) / `frozen` (the page's).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "adaptive" => Some(ControllerKind::Adaptive),
            "fixed" | "frozen" => Some(ControllerKind::Fixed),
            _ => None,
        }
    }

    /// The name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Adaptive => "adaptive",
            ControllerKind::Fixed => "fixed",
        }
    }
}

/// What the controller may measure at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Time, s.
    pub t: f64,
    /// Position `x`, m.
    pub x: f64,
    /// Velocity `ẋ`, m/s.
    pub v: f64,
}

/// The controller's adaptive state: estimates of the tissue parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimates {
    /// `k̂_e`, N/mⁿ.
    pub k_hat: f64,
    /// `b̂_e`, N·s/mⁿ⁺¹.
    pub b_hat: f64,
}

/// Everything the controller computes at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Actuator force `F_in`, N, eq. (6) with γ from eq. (12).
    pub f_in: f64,
    /// `k̂̇_e`, N/(mⁿ·s), eq. (22) after projection.
    pub k_hat_rate: f64,
    /// `k̂̇_e` of the law (22) before projection, N/(mⁿ·s): its sign tells
    /// when an estimate held at a bound is released.
    pub k_hat_law: f64,
    /// `b̂̇_e`, N·s/(mⁿ⁺¹·s), eq. (23).
    pub b_hat_rate: f64,
    /// Online reference position `x_r`, m, eq. (28).
    pub x_r: f64,
    /// Sliding variable `σ`, N·s, eq. (9).
    pub sigma: f64,
    /// Estimated contact force `F̂_e`, N.
    pub f_e_hat: f64,
    /// Set-point `F_d(t)`, N.
    pub f_d: f64,
}

/// Impedance gains of eq. (6), fixed by the user.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceGains {
    /// Target inertia `M_t`, kg.
    pub m_t: f64,
    /// Target damping `B_t`, N·s/m.
    pub b_t: f64,
    /// Target stiffness `K_t`, N/m (cancels, see [`AdaptiveImpedance::control`]).
    pub k_t: f64,
    /// Sliding gain `K`, 1/s, eq. (12).
    pub k: f64,
}

/// Adaptation weights of eq. (13); the gains of eqs. (22), (23) are their
/// inverses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptationGains {
    /// `α`, s²·m²ⁿ.
    pub alpha: f64,
    /// `β`, m²ⁿ⁺².
    pub beta: f64,
}

/// What the controller assumes about the plant (the paper: all known).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotModel {
    /// Robot mass `m`, kg, eq. (6).
    pub m: f64,
    /// Robot damping `b`, N·s/m, eq. (6).
    pub b: f64,
    /// Tissue exponent `n`, eqs. (22), (23), (28).
    pub n: f64,
    /// Tissue boundary `x_e`, m, eqs. (5), (28).
    pub x_e: f64,
}

/// Everything that configures the controller, and nothing of the plant's
/// truth: its model, gains, adaptation weights, the projection interval of
/// `k̂_e` and the set-point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig {
    /// Adaptive (the paper) or frozen estimates.
    pub kind: ControllerKind,
    /// Its model of the robot and the tissue geometry.
    pub model: RobotModel,
    /// Impedance gains.
    pub gains: ImpedanceGains,
    /// Adaptation weights `α`, `β` (unused when frozen).
    pub adaptation: AdaptationGains,
    /// Projection interval `[k_min, k_max]` of `k̂_e`, N/mⁿ.
    pub k_hat_bounds: (f64, f64),
    /// `F_d(t)`.
    pub setpoint: Setpoint,
}

impl ControllerConfig {
    /// The controller part of `params` (the model values, explicit or
    /// following the plant; never `k_e`, `b_e`).
    pub fn from_params(params: &Params, kind: ControllerKind) -> Self {
        ControllerConfig {
            kind,
            model: RobotModel {
                m: params.model_m(),
                b: params.model_b(),
                n: params.model_n(),
                x_e: params.model_x_e(),
            },
            gains: ImpedanceGains {
                m_t: params.m_t,
                b_t: params.b_t,
                k_t: params.k_t,
                k: params.k,
            },
            adaptation: AdaptationGains {
                alpha: params.alpha,
                beta: params.beta,
            },
            k_hat_bounds: params.k_hat_bounds(),
            setpoint: params.setpoint,
        }
    }
}

/// The adaptive impedance controller: gains apart from adaptive state.
///
/// It knows its [`RobotModel`] (the paper's assumptions), never `k_e` or
/// `b_e`. Built by [`AdaptiveImpedance::new`], which also precomputes the
/// constant ratios of the laws below: the right-hand side is evaluated
/// ~1,000 times a run, and divisions are its dearest operations after `powf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveImpedance {
    /// Robot mass `m`, kg (assumed).
    m: f64,
    /// Robot damping `b`, N·s/m (assumed).
    b: f64,
    /// Tissue boundary `x_e`, m (assumed).
    x_e: f64,
    /// Hertzian exponent `n` (assumed).
    n: f64,
    /// `1/n`.
    inv_n: f64,
    /// `δ ↦ δⁿ` (eqs. 22, 23 and `F̂_e`).
    power_n: Power,
    /// `r ↦ r^(1/n)` (eq. 28).
    power_inv_n: Power,
    /// Impedance gains.
    gains: ImpedanceGains,
    /// `None`: estimates frozen ([`ControllerKind::Fixed`]).
    adaptation: Option<AdaptationGains>,
    /// `M_t/(m α)` and `M_t/(m β)`: the gains of eqs. (22), (23).
    adaptation_rates: (f64, f64),
    /// `m/M_t` of eq. (6).
    mass_ratio: f64,
    /// `(m/M_t) B_t / n`: the weight of `ẋ_r` in eq. (6) times eq. (29)'s `1/n`.
    mass_ratio_b_t_inv_n: f64,
    /// Projection interval of `k̂_e`, N/mⁿ.
    k_min: f64,
    /// See `k_min`.
    k_max: f64,
    /// `F_d(t)`.
    setpoint: Setpoint,
}

/// The constants of the adaptive law as [`AdaptiveImpedance::control_with`]
/// uses them (the paper's case's rows evaluate it a column at a time with
/// them, [`crate::plant::RowLaw`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LawConstants {
    /// `x_e`, m.
    pub x_e: f64,
    /// The impedance gains of eq. (6).
    pub gains: ImpedanceGains,
    /// `M_t/(m α)`, `M_t/(m β)` of eqs. (22), (23).
    pub adaptation_rates: (f64, f64),
    /// `m/M_t`.
    pub mass_ratio: f64,
    /// `(m/M_t) B_t / n`.
    pub mass_ratio_b_t_inv_n: f64,
    /// The assumed robot damping `b`, N·s/m.
    pub b: f64,
    /// The projection interval of `k̂_e`, N/mⁿ.
    pub k_min: f64,
    /// See `k_min`.
    pub k_max: f64,
}

impl AdaptiveImpedance {
    /// The constants of the law, `None` for the frozen baseline.
    pub(crate) fn law_constants(&self) -> Option<LawConstants> {
        self.adaptation.map(|_| LawConstants {
            x_e: self.x_e,
            gains: self.gains,
            adaptation_rates: self.adaptation_rates,
            mass_ratio: self.mass_ratio,
            mass_ratio_b_t_inv_n: self.mass_ratio_b_t_inv_n,
            b: self.b,
            k_min: self.k_min,
            k_max: self.k_max,
        })
    }

    /// The controller described by `config`, adaptive or frozen.
    pub fn new(config: &ControllerConfig) -> Self {
        let adaptation = match config.kind {
            ControllerKind::Adaptive => Some(config.adaptation),
            ControllerKind::Fixed => None,
        };
        let RobotModel { m, b, n, x_e } = config.model;
        let m_t = config.gains.m_t;
        let adaptation_rates =
            adaptation.map_or((0.0, 0.0), |a| (m_t / (m * a.alpha), m_t / (m * a.beta)));
        AdaptiveImpedance {
            m,
            b,
            x_e,
            n,
            inv_n: 1.0 / n,
            power_n: Power::new(n),
            power_inv_n: Power::new(1.0 / n),
            gains: config.gains,
            adaptation,
            adaptation_rates,
            mass_ratio: m / m_t,
            mass_ratio_b_t_inv_n: m / m_t * config.gains.b_t / n,
            k_min: config.k_hat_bounds.0,
            k_max: config.k_hat_bounds.1,
            setpoint: config.setpoint,
        }
    }

    /// `δ ↦ δⁿ` for the model's `n` (eqs. 22, 23 and `F̂_e`).
    pub fn depth_power(&self) -> &Power {
        &self.power_n
    }

    /// `r ↦ r^(1/n)` of eq. (28).
    pub fn reference_power(&self) -> &Power {
        &self.power_inv_n
    }

    /// Tissue boundary `x_e`, m.
    pub fn x_e(&self) -> f64 {
        self.x_e
    }

    /// Hertzian exponent `n`.
    pub fn n(&self) -> f64 {
        self.n
    }

    /// Robot mass `m` and damping `b` the controller assumes, kg and N·s/m.
    pub fn robot(&self) -> (f64, f64) {
        (self.m, self.b)
    }

    /// Impedance gains.
    pub fn gains(&self) -> ImpedanceGains {
        self.gains
    }

    /// Adaptation weights, `None` for the frozen baseline.
    pub fn adaptation(&self) -> Option<AdaptationGains> {
        self.adaptation
    }

    /// The set-point `F_d(t)`.
    pub fn setpoint(&self) -> &Setpoint {
        &self.setpoint
    }

    /// Locks the piece of the set-point for a step starting at `t`, s
    /// ([`Setpoint::lock`]).
    #[inline]
    pub fn lock_setpoint(&mut self, t: f64) {
        self.setpoint.lock(t);
    }

    /// True when the estimates adapt (eqs. 22, 23); false when frozen.
    pub fn adapts(&self) -> bool {
        self.adaptation.is_some()
    }

    /// Projection interval `[k_min, k_max]` of `k̂_e`, N/mⁿ.
    pub fn k_hat_bounds(&self) -> (f64, f64) {
        (self.k_min, self.k_max)
    }

    /// `k̂_e` projected onto `[k_min, k_max]` (the projection operator of
    /// robust adaptive control; docs/model.md): trial stages of an explicit
    /// integrator, and the interpolant between two projected steps, may
    /// leave the interval, where eq. (28) is undefined or far off.
    #[inline]
    pub fn project(&self, k_hat: f64) -> f64 {
        k_hat.clamp(self.k_min, self.k_max)
    }

    /// Online reference (28), `x_r = x_e + (F_d / k̂_e)^(1/n)`, m, with the
    /// stiffness estimate projected onto `[k_min, k_max]`.
    #[inline]
    pub fn reference(&self, f_d: f64, k_hat: f64) -> f64 {
        self.x_e + self.power_inv_n.pow(f_d / self.project(k_hat))
    }

    /// The deformation (5) as the controller computes it from its
    /// measurement and its model's `x_e`, `n`.
    #[inline]
    pub fn deformation(&self, measurement: &Measurement) -> Deformation {
        Deformation::with_power(measurement.x, measurement.v, self.x_e, &self.power_n)
    }

    /// One evaluation of the control law from the measurement alone; see
    /// [`Self::control_with`].
    #[inline]
    pub fn control(&self, measurement: &Measurement, estimates: &Estimates) -> ControlOutput {
        self.control_with(measurement, &self.deformation(measurement), estimates)
    }

    /// One evaluation of the control law from measured `x`, `ẋ`, the
    /// deformation [`Self::deformation`] computed from them (passed in so a
    /// caller that already has it, for the same measurement, `x_e` and `n`,
    /// does not pay a second `powf`), and the estimates.
    ///
    /// - `δ, δ̇` from eq. (5); `F̂_e = k̂_e δⁿ + b̂_e δⁿ δ̇`.
    /// - `x_r` from eq. (28); `e = x − x_r`; `σ = M_t ẋ + B_t e`, eq. (9).
    /// - Adaptation, eqs. (22), (23): `k̂̇_e = −M_t σ δⁿ / (m α)`,
    ///   `b̂̇_e = −M_t σ δⁿ δ̇ / (m β)`; `k̂̇_e` is projected (set to 0 when it
    ///   would push `k̂_e` out of `[k_min, k_max]`), the standard
    ///   projection operator of the adaptive-control literature the paper
    ///   cites, which keeps `x_r` defined and bounded,
    ///   `x_r ≤ x_e + (F_d/k_min)^(1/n)`, and keeps `V̇ ≤ −Kσ² ≤ 0` whenever
    ///   the true `k_e` lies in `[k_min, k_max]` (at the floor the law is
    ///   held only while it pushes down, i.e. while `σδⁿ > 0`, and then
    ///   `α k̃_e k̂̇_e ≤ 0` is dropped from V̇ with `k̃_e = k_e − k_min ≥ 0`).
    /// - Reference rate, eq. (29) generalised to `F_d(t)` (docs/model.md):
    ///   `ẋ_r = (1/n)(F_d/k̂_e)^(1/n−1)(Ḟ_d k̂_e − F_d k̂̇_e)/k̂_e²`; `ė = ẋ − ẋ_r`.
    /// - Control input (6) with γ of eq. (12), `γ = −Kσ + K_t e`:
    ///   `F_in = (m/M_t)(−B_t ė − K_t e + γ) + F̂_e + b ẋ`. Written with `K_t`
    ///   as the paper does, so that its exact cancellation is visible here and
    ///   testable; the closed loop is `σ̇ = −Kσ − (M_t/m)F̃_e`, eq. (11).
    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn control_with(
        &self,
        measurement: &Measurement,
        deformation: &Deformation,
        estimates: &Estimates,
    ) -> ControlOutput {
        let setpoint = self.setpoint.value_and_relative_rate(measurement.t);
        self.control_with_reference(
            measurement,
            deformation,
            estimates,
            setpoint,
            &self.power_inv_n,
        )
    }

    /// [`Self::control_with`] with the set-point's `(F_d, Ḟ_d/F_d)` at the
    /// measurement's time given ([`Setpoint::value_and_relative_rate`], or
    /// `(F_d, 0)` from a caller that knows it constant) and `(F_d/k̂_e)^(1/n)`
    /// of eq. (28) computed by `reference_pow` (the rows of a trace pass an
    /// [`AnchoredPower`](crate::power::AnchoredPower) of
    /// [`Self::reference_power`]).
    // Forced natively (measured: the bare solve 56 → 48 µs); a hint in wasm,
    // where forcing cost 39 KB (393 → 354 KB) and no measurable speed.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub(crate) fn control_with_reference(
        &self,
        measurement: &Measurement,
        deformation: &Deformation,
        estimates: &Estimates,
        (f_d, relative_f_d_rate): (f64, f64),
        mut reference_pow: impl Raise,
    ) -> ControlOutput {
        let ImpedanceGains { m_t, b_t, k_t, k } = self.gains;
        let k_hat = self.project(estimates.k_hat);
        let depth_pow_n = deformation.depth_pow_n;
        let f_e_hat = depth_pow_n * (k_hat + estimates.b_hat * deformation.rate);

        // Ḟ_d/F_d (given) and 1/k̂_e depend only on t and the estimate:
        // computed beside the power below, so that no division waits for it.
        let inv_k_hat = 1.0 / k_hat;
        let force_ratio = f_d / k_hat;
        let penetration_ref = reference_pow.raise(force_ratio);
        let x_r = self.x_e + penetration_ref;
        let error = measurement.x - x_r;
        // σ = M_t ẋ + B_t (x − x_e − (F_d/k̂)^(1/n)), eq. (9), with the part
        // known before the power summed while it is computed.
        let sigma =
            (m_t * measurement.v + b_t * (measurement.x - self.x_e)) - b_t * penetration_ref;

        let (k_hat_rate, k_hat_law, b_hat_rate) = match self.adaptation {
            Some(_) => {
                // The gains of eqs. (22), (23) times δⁿ (and δ̇), formed
                // before σ is known.
                let (k_gain, b_gain) = self.adaptation_rates;
                let raw = (-k_gain * depth_pow_n) * sigma;
                let pushes_out = (estimates.k_hat <= self.k_min && raw < 0.0)
                    || (estimates.k_hat >= self.k_max && raw > 0.0);
                let k_rate = if pushes_out { 0.0 } else { raw };
                let b_rate = (-b_gain * depth_pow_n * deformation.rate) * sigma;
                (k_rate, raw, b_rate)
            }
            None => (0.0, 0.0, 0.0),
        };

        // ẋ_r = (1/n)(F_d/k̂)^(1/n−1)(Ḟ_d k̂ − F_d k̂̇)/k̂², eq. (29), written
        // (1/n)(F_d/k̂)^(1/n)(Ḟ_d/F_d − k̂̇/k̂): the power already computed and
        // no division after it. It enters F_in as (m/M_t) B_t ẋ_r, i.e.
        // c (Ḟ_d/F_d) − (c/k̂) k̂̇ with c = (m/M_t)(B_t/n)(F_d/k̂)^(1/n), whose
        // factors are ready before k̂̇ is.
        let c = self.mass_ratio_b_t_inv_n * penetration_ref;
        let x_r_rate_term = c * relative_f_d_rate - (c * inv_k_hat) * k_hat_rate;
        let gamma = -k * sigma + k_t * error;
        // F_in of eq. (6), (m/M_t)(−B_t ė − K_t e + γ) + F̂_e + b ẋ, with
        // ė = ẋ − ẋ_r split: (m/M_t)(−B_t ẋ − K_t e + γ) + (F̂_e + b ẋ) plus
        // the term of ẋ_r above.
        let f_in = (self.mass_ratio * ((-b_t * measurement.v - k_t * error) + gamma)
            + (f_e_hat + self.b * measurement.v))
            + x_r_rate_term;

        ControlOutput {
            f_in,
            k_hat_rate,
            k_hat_law,
            b_hat_rate,
            x_r,
            sigma,
            f_e_hat,
            f_d,
        }
    }
}
