//! The parameters of one experiment (plant, the controller's model of it,
//! gains, set-point, estimate bounds, initial state, horizon), read and
//! written by the names of the one table in [`crate::schema`]; presets for
//! the paper's two trials.

use crate::error::{number, ParamError};
use crate::implementation::Implementation;
use crate::schema::{self, check, check_range, K_HAT_LIMIT};
use crate::setpoint::Setpoint;

/// Default floor of the `k̂_e` projection, as a fraction of `k̂_e(0)`: a
/// known lower bound of `k_e` when the initial guess is within 10× of the
/// truth (docs/model.md checked 3.75 = a tenth of trial B's `k̂_e(0)`).
pub const DEFAULT_FLOOR_FRACTION: f64 = 0.1;

/// Every parameter of one simulated trial.
///
/// Fields are public for reading and for direct construction; [`Params::set`]
/// is the checked way to change one by its name, and [`Params::validate`]
/// checks all of them against the ranges of [`schema::PARAMS`]. `Option`
/// fields are "derived unless set": `None` follows what the schema's default
/// names (the plant's value, a fraction of the truth, …).
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Robot mass `m`, kg, eq. (3).
    pub m: f64,
    /// Robot viscous damping `b`, N·s/m, eq. (3).
    pub b: f64,
    /// Tissue stiffness `k_e`, N/mⁿ, eqs. (2)/(4) (N/m for Kelvin–Voigt, eq. 1).
    /// Unknown to the controller.
    pub k_e: f64,
    /// Tissue damping `b_e`, N·s/mⁿ⁺¹, eqs. (2)/(4) (N·s/m for Kelvin–Voigt).
    /// Unknown to the controller.
    pub b_e: f64,
    /// Hertzian exponent `n` of the tissue, dimensionless, eq. (2) (1.8 in the paper).
    pub n: f64,
    /// Tissue boundary `x_e`, m, eq. (5).
    pub x_e: f64,
    /// Robot mass the controller assumes, kg (`None`: the plant's `m`).
    pub m_model: Option<f64>,
    /// Robot damping the controller assumes, N·s/m (`None`: the plant's `b`).
    pub b_model: Option<f64>,
    /// Exponent the controller assumes (`None`: the plant's `n`).
    pub n_model: Option<f64>,
    /// Boundary the controller assumes, m (`None`: the plant's `x_e`).
    pub x_e_model: Option<f64>,
    /// Target inertia `M_t`, kg, eq. (6).
    pub m_t: f64,
    /// Target damping `B_t`, N·s/m, eqs. (6), (9).
    pub b_t: f64,
    /// Target stiffness `K_t`, N/m, eqs. (6), (12). It cancels exactly in the
    /// closed loop (docs/model.md): kept so that the page can show that it does.
    pub k_t: f64,
    /// Sliding-surface gain `K`, 1/s, eq. (12): `σ̇ = −Kσ − (M_t/m)F̃_e`.
    pub k: f64,
    /// Stiffness adaptation weight `α`, s²·m²ⁿ, eqs. (13), (22); the adaptation
    /// gain is `1/α`.
    pub alpha: f64,
    /// Damping adaptation weight `β`, m²ⁿ⁺², eqs. (13), (23).
    pub beta: f64,
    /// Force set-point `F_d(t)`, N, eq. (28).
    pub setpoint: Setpoint,
    /// Floor of the `k̂_e` projection, N/mⁿ (`None`: a tenth of `k̂_e(0)`).
    pub k_hat_min: Option<f64>,
    /// Ceiling of the `k̂_e` projection, N/mⁿ (`None`: unbounded).
    pub k_hat_max: Option<f64>,
    /// Initial position `x(0)`, m.
    pub x0: f64,
    /// Initial velocity `ẋ(0)`, m/s.
    pub v0: f64,
    /// Initial stiffness estimate `k̂_e(0)`, N/mⁿ. `None`: the fraction
    /// [`Params::initial_estimate_fraction`] of `k_e` (75 % in the paper),
    /// recomputed whenever `k_e` changes.
    pub k_hat0: Option<f64>,
    /// Initial damping estimate `b̂_e(0)`, N·s/mⁿ⁺¹. `None`: the same fraction
    /// of `b_e`.
    pub b_hat0: Option<f64>,
    /// Fraction of the truth used for estimates not given explicitly,
    /// dimensionless (0.75 in the paper's Table II); set as `k_hat0_pct`.
    pub initial_estimate_fraction: f64,
    /// How the controller is implemented: sampling, noise, saturation
    /// (the default is the paper's ideal continuous controller).
    pub implementation: Implementation,
    /// Horizon `T`, s (5 s in the paper).
    pub t_end: f64,
}

/// The paper's two simulated trials (Table II, docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// Softer "kidney" trial: `k_e = 40`, `F_d = 0.25`. A **reconstruction**:
    /// the paper's table is garbled for this trial, only `k_e` and `F_d` can be
    /// read; every other value is taken from trial B.
    TrialA,
    /// Stiffer "liver" trial, read whole from Table II.
    TrialB,
}

impl Preset {
    /// Every preset, in menu order.
    pub const ALL: [Preset; 2] = [Preset::TrialA, Preset::TrialB];

    /// Parses `trial-a` or `trial-b`.
    pub fn from_name(name: &str) -> Result<Self, ParamError> {
        Preset::ALL
            .into_iter()
            .find(|preset| preset.name() == name)
            .ok_or_else(|| ParamError::UnknownPreset {
                name: name.to_string(),
                known: "trial-a trial-b".to_string(),
            })
    }

    /// The preset's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Preset::TrialA => "trial-a",
            Preset::TrialB => "trial-b",
        }
    }

    /// A label for people, marking trial A as reconstructed.
    pub fn label(self) -> &'static str {
        match self {
            Preset::TrialA => "Trial A (softer, reconstructed)",
            Preset::TrialB => "Trial B (stiffer)",
        }
    }
}

impl Default for Params {
    /// Trial B.
    fn default() -> Self {
        Params::preset(Preset::TrialB)
    }
}

/// A parameter's value, and whether the user set it or it follows others.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue {
    /// Set explicitly (or a plain parameter, which always is).
    Explicit(f64),
    /// Derived from other parameters (the schema's default says how); setting
    /// it makes it explicit, [`Params::unset`] makes it follow again.
    /// `k_hat_max`'s "unbounded" is `f64::INFINITY`.
    Derived(f64),
}

impl ParamValue {
    /// The value in use.
    pub fn value(self) -> f64 {
        match self {
            ParamValue::Explicit(v) | ParamValue::Derived(v) => v,
        }
    }

    /// True when derived from other parameters.
    pub fn is_derived(self) -> bool {
        matches!(self, ParamValue::Derived(_))
    }
}

fn explicit_or(value: Option<f64>, derived: f64) -> ParamValue {
    value.map_or(ParamValue::Derived(derived), ParamValue::Explicit)
}

impl Params {
    /// The values of one of the paper's trials (docs/model.md, Table II).
    pub fn preset(preset: Preset) -> Self {
        let trial_b = Params {
            m: 1.0,
            b: 0.05,
            k_e: 50.0,
            b_e: 10.0,
            n: 1.8,
            x_e: 0.1,
            m_model: None,
            b_model: None,
            n_model: None,
            x_e_model: None,
            m_t: 1.0,
            b_t: 2.0,
            k_t: 1.0,
            k: 25.0,
            alpha: 1e-7,
            beta: 1e-5,
            setpoint: Setpoint::constant(1.0),
            k_hat_min: None,
            k_hat_max: None,
            x0: 0.09,
            v0: 0.0,
            k_hat0: None,
            b_hat0: None,
            initial_estimate_fraction: 0.75,
            implementation: Implementation::default(),
            t_end: 5.0,
        };
        match preset {
            Preset::TrialB => trial_b,
            Preset::TrialA => Params {
                k_e: 40.0,
                setpoint: Setpoint::constant(0.25),
                ..trial_b
            },
        }
    }

    /// Initial stiffness estimate actually used, N/mⁿ.
    pub fn k_hat_initial(&self) -> f64 {
        self.k_hat0
            .unwrap_or(self.initial_estimate_fraction * self.k_e)
    }

    /// Initial damping estimate actually used, N·s/mⁿ⁺¹.
    pub fn b_hat_initial(&self) -> f64 {
        self.b_hat0
            .unwrap_or(self.initial_estimate_fraction * self.b_e)
    }

    /// The projection interval `[k_hat_min, k_hat_max]` of `k̂_e`, N/mⁿ.
    pub fn k_hat_bounds(&self) -> (f64, f64) {
        (
            self.k_hat_min
                .unwrap_or(DEFAULT_FLOOR_FRACTION * self.k_hat_initial()),
            self.k_hat_max.unwrap_or(f64::INFINITY),
        )
    }

    /// Robot mass the controller assumes, kg.
    pub fn model_m(&self) -> f64 {
        self.m_model.unwrap_or(self.m)
    }

    /// Robot damping the controller assumes, N·s/m.
    pub fn model_b(&self) -> f64 {
        self.b_model.unwrap_or(self.b)
    }

    /// Exponent the controller assumes.
    pub fn model_n(&self) -> f64 {
        self.n_model.unwrap_or(self.n)
    }

    /// Boundary the controller assumes, m.
    pub fn model_x_e(&self) -> f64 {
        self.x_e_model.unwrap_or(self.x_e)
    }

    /// True when the controller's model of the robot and tissue geometry is
    /// the plant's (the paper's assumption).
    pub fn model_is_exact(&self) -> bool {
        self.m_model.is_none_or(|v| v == self.m)
            && self.b_model.is_none_or(|v| v == self.b)
            && self.n_model.is_none_or(|v| v == self.n)
            && self.x_e_model.is_none_or(|v| v == self.x_e)
    }

    fn slot(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "m_model" => &mut self.m_model,
            "b_model" => &mut self.b_model,
            "n_model" => &mut self.n_model,
            "xe_model" => &mut self.x_e_model,
            "k_hat_min" => &mut self.k_hat_min,
            "k_hat_max" => &mut self.k_hat_max,
            "k_hat0" => &mut self.k_hat0,
            "b_hat0" => &mut self.b_hat0,
            "fd2" => &mut self.setpoint.f_d2,
            "f_max" => &mut self.implementation.f_max,
            "fd_amplitude" => &mut self.setpoint.amplitude,
            _ => return None,
        })
    }

    /// Sets one parameter by its name in [`schema::PARAMS`], after checking
    /// its range. Nothing changes on error. A derived parameter becomes
    /// explicit.
    ///
    /// `k_hat0_pct` sets the fraction of the truth used for the initial
    /// estimates that are not given: an explicit `k_hat0`/`b_hat0` always
    /// beats it, so the order of two settings never changes the result
    /// ([`Self::unset`] makes an estimate follow the fraction again).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let spec = schema::spec(name)?;
        let value = check(spec, value)?;
        if let Some(slot) = self.slot(spec.name) {
            *slot = Some(value);
            return Ok(());
        }
        match spec.name {
            "m" => self.m = value,
            "b" => self.b = value,
            "ke" => self.k_e = value,
            "be" => self.b_e = value,
            "n" => self.n = value,
            "xe" => self.x_e = value,
            "mt" => self.m_t = value,
            "bt" => self.b_t = value,
            "kt" => self.k_t = value,
            "alpha" => self.alpha = value,
            "beta" => self.beta = value,
            "k" => self.k = value,
            "fd" => self.setpoint.set_level(value),
            "fd_t1" => self.setpoint.t1 = value,
            "fd_rise" => self.setpoint.rise = value,
            "fd_frequency" => self.setpoint.frequency = value,
            "ts" => self.implementation.ts = value,
            "delay_samples" => self.implementation.delay_samples = value,
            "noise_x" => self.implementation.noise_x = value,
            "noise_v" => self.implementation.noise_v = value,
            "seed" => self.implementation.seed = value,
            "anti_windup" => self.implementation.anti_windup = value,
            "x0" => self.x0 = value,
            "v0" => self.v0 = value,
            "k_hat0_pct" => self.initial_estimate_fraction = value / 100.0,
            "t_end" => self.t_end = value,
            other => unreachable_name(other),
        }
        Ok(())
    }

    /// Makes a derived parameter follow again (`m_model` the plant's `m`,
    /// `k_hat_min` a tenth of `k̂_e(0)`, `k_hat_max` unbounded, …). A plain
    /// parameter is refused by name.
    pub fn unset(&mut self, name: &str) -> Result<(), ParamError> {
        let spec = schema::spec(name)?;
        match self.slot(spec.name) {
            Some(slot) => {
                *slot = None;
                Ok(())
            }
            None => Err(ParamError::Inconsistent {
                what: format!("{name} is not a derived parameter: it has no value to follow"),
            }),
        }
    }

    /// Reads one parameter by its name: the value in use, and whether it is
    /// explicit or derived.
    pub fn get(&self, name: &str) -> Result<ParamValue, ParamError> {
        Ok(self.value_of(schema::spec(name)?))
    }

    /// [`Self::get`] for a parameter already looked up in the schema: every
    /// run's [`Self::validate`] reads them all, and a lookup by name for
    /// each cost ~7,000 instructions a run (1.9 % of a trial-B ode45 solve).
    fn value_of(&self, spec: &schema::ParamSpec) -> ParamValue {
        use ParamValue::Explicit;
        match spec.name {
            "m" => Explicit(self.m),
            "b" => Explicit(self.b),
            "ke" => Explicit(self.k_e),
            "be" => Explicit(self.b_e),
            "n" => Explicit(self.n),
            "xe" => Explicit(self.x_e),
            "m_model" => explicit_or(self.m_model, self.m),
            "b_model" => explicit_or(self.b_model, self.b),
            "n_model" => explicit_or(self.n_model, self.n),
            "xe_model" => explicit_or(self.x_e_model, self.x_e),
            "mt" => Explicit(self.m_t),
            "bt" => Explicit(self.b_t),
            "kt" => Explicit(self.k_t),
            "k" => Explicit(self.k),
            "alpha" => Explicit(self.alpha),
            "beta" => Explicit(self.beta),
            "fd" => Explicit(self.setpoint.level()),
            "fd2" => explicit_or(self.setpoint.f_d2, self.setpoint.final_level()),
            "fd_t1" => Explicit(self.setpoint.t1),
            "fd_rise" => Explicit(self.setpoint.rise),
            "fd_amplitude" => explicit_or(self.setpoint.amplitude, self.setpoint.sine_amplitude()),
            "fd_frequency" => Explicit(self.setpoint.frequency),
            "ts" => Explicit(self.implementation.ts),
            "delay_samples" => Explicit(self.implementation.delay_samples),
            "noise_x" => Explicit(self.implementation.noise_x),
            "noise_v" => Explicit(self.implementation.noise_v),
            "seed" => Explicit(self.implementation.seed),
            "f_max" => explicit_or(self.implementation.f_max, f64::INFINITY),
            "anti_windup" => Explicit(self.implementation.anti_windup),
            "k_hat_min" => explicit_or(self.k_hat_min, self.k_hat_bounds().0),
            "k_hat_max" => explicit_or(self.k_hat_max, f64::INFINITY),
            "x0" => Explicit(self.x0),
            "v0" => Explicit(self.v0),
            "k_hat0" => explicit_or(self.k_hat0, self.k_hat_initial()),
            "b_hat0" => explicit_or(self.b_hat0, self.b_hat_initial()),
            "k_hat0_pct" => Explicit(self.initial_estimate_fraction * 100.0),
            "t_end" => Explicit(self.t_end),
            other => unreachable_name(other),
        }
    }

    /// Checks every explicit value against its range in [`schema::PARAMS`],
    /// the set-point's own constraints, and that the projection interval
    /// holds the initial estimate: `k_hat_min ≤ k̂_e(0) ≤ k_hat_max`.
    pub fn validate(&self) -> Result<(), ParamError> {
        for spec in schema::PARAMS {
            if let ParamValue::Explicit(value) = self.value_of(spec) {
                check(spec, value)?;
            }
        }
        self.setpoint.validate()?;
        let implementation = &self.implementation;
        let inconsistent = |what: String| Err(ParamError::Inconsistent { what });
        if implementation.ts > 0.0 && implementation.ts < Implementation::MIN_TS {
            return inconsistent(format!(
                "ts = {} s is out of range: allowed 0 (continuous) or {} to 1 s",
                number(implementation.ts),
                number(Implementation::MIN_TS)
            ));
        }
        let instants = self.t_end / implementation.ts;
        if implementation.ts > 0.0 && instants > Implementation::MAX_INSTANTS {
            return inconsistent(format!(
                "ts = {} s with t_end = {} s gives {} sample instants: allowed at most {} (raise ts)",
                number(implementation.ts),
                number(self.t_end),
                number(instants.ceil()),
                number(Implementation::MAX_INSTANTS)
            ));
        }
        if implementation.ts > self.t_end {
            return inconsistent(format!(
                "ts = {} s is longer than t_end = {} s: allowed 0 to t_end",
                number(implementation.ts),
                number(self.t_end)
            ));
        }
        // Derived estimates cannot leave their ranges: 1 % of the smallest k_e
        // is 1e-4 ≥ 1e-6 and 500 % of the largest b_e is inside ±1e5.
        let k_hat0 = self.k_hat_initial();
        let (k_min, k_max) = self.k_hat_bounds();
        let unit = "N/mⁿ";
        // k̂_e(0) is derived (k_hat0_pct/100 · k_e: 33 % of 0.7 is
        // 0.23099999999999998), so a bound on it allows its rounding error.
        if let Some(explicit_min) = self.k_hat_min {
            let (max, slack) = (k_hat0, derived_slack(k_hat0));
            check_range("k_hat_min", explicit_min, 1e-6, max + slack, unit)
                .map_err(|e| with_range(e, 1e-6, shown_bound(max, slack)))
                .map_err(|e| with_reason(e, "at most the initial estimate k̂_e(0)"))?;
        }
        if self.k_hat_max.is_some() {
            let min = k_hat0.max(k_min);
            let slack = derived_slack(min);
            check_range("k_hat_max", k_max, min - slack, K_HAT_LIMIT, unit)
                .map_err(|e| with_range(e, shown_bound(min, slack), K_HAT_LIMIT))
                .map_err(|e| with_reason(e, "at least k̂_e(0) and k_hat_min"))?;
        }
        Ok(())
    }
}

/// How far past a bound computed from other values (`bound`, in its unit)
/// a value is still taken as on it: 4 ulps, the rounding error of the few
/// operations that make such a bound.
fn derived_slack(bound: f64) -> f64 {
    4.0 * f64::EPSILON * bound.abs()
}

/// A derived `bound` as a person writes it: the shortest decimal within
/// `slack` of it (so `0.231` for 0.23099999999999998), which the check
/// accepts.
fn shown_bound(bound: f64, slack: f64) -> f64 {
    if !bound.is_finite() || bound == 0.0 {
        return bound;
    }
    // Rounded by arithmetic, not by formatting and parsing back: the
    // float parser would add 18 KB to the page's wasm. A power of ten up
    // to 10²² is exact, so each candidate is the double nearest its decimal.
    let magnitude = bound.abs().log10().floor() as i32;
    (0..17)
        .map(|digits| {
            let decimals = digits - magnitude;
            if decimals >= 0 {
                let scale = 10f64.powi(decimals);
                (bound * scale).round() / scale
            } else {
                let scale = 10f64.powi(-decimals);
                (bound / scale).round() * scale
            }
        })
        .find(|shown| (shown - bound).abs() <= slack)
        .unwrap_or(bound)
}

/// The same range error with the range shown as `min` to `max`.
fn with_range(error: ParamError, min: f64, max: f64) -> ParamError {
    match error {
        ParamError::OutOfRange {
            name, value, unit, ..
        } => ParamError::OutOfRange {
            name,
            value,
            min,
            max,
            unit,
        },
        ParamError::NotFinite {
            name, value, unit, ..
        } => ParamError::NotFinite {
            name,
            value,
            min,
            max,
            unit,
        },
        other => other,
    }
}

/// Adds why the range is what it is to an out-of-range message.
fn with_reason(error: ParamError, reason: &str) -> ParamError {
    ParamError::Inconsistent {
        what: format!("{error} ({reason})"),
    }
}

/// The schema and the `match` arms above list the same names; a name in one
/// and not the other is a programming error caught by the unit test below.
fn unreachable_name(name: &str) -> ! {
    unreachable!("parameter '{name}' is in the schema but not in Params")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_name_can_be_read_and_written() {
        for spec in schema::PARAMS {
            let mut params = Params::default();
            let value = params.get(spec.name).unwrap().value();
            let target = if value.is_finite() && check(spec, value).is_ok() {
                value
            } else {
                spec.min.max(1e-3)
            };
            params.set(spec.name, target).unwrap();
            assert_eq!(params.get(spec.name).unwrap(), ParamValue::Explicit(target));
        }
    }
}
