//! Physical parameters, gains and initial state, with their units, symbols,
//! equations and allowed ranges; presets for the paper's two trials.

use crate::error::ParamError;
use crate::setpoint::Setpoint;

/// Lower bound of the projection that keeps `k̂_e` positive (MODEL.md,
/// "k̂_e must stay positive or x_r is undefined"), N/mⁿ.
pub const K_HAT_MIN: f64 = 1e-6;
/// Upper bound of the same projection, N/mⁿ.
pub const K_HAT_MAX: f64 = 1e9;

/// Every parameter of one simulated trial.
///
/// Fields are public for reading and for direct construction; [`Params::set`]
/// is the checked way to change one by its name, and [`Params::validate`]
/// checks all of them against the ranges in [`PARAM_SPECS`].
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Robot mass `m`, kg, eq. (3). Allowed 1e-3 to 1e3.
    pub m: f64,
    /// Robot viscous damping `b`, N·s/m, eq. (3). Allowed 0 to 1e3.
    pub b: f64,
    /// Tissue stiffness `k_e`, N/mⁿ, eqs. (2)/(4) (N/m for Kelvin–Voigt, eq. 1).
    /// Unknown to the controller. Allowed 1e-2 to 1e5.
    pub k_e: f64,
    /// Tissue damping `b_e`, N·s/mⁿ⁺¹, eqs. (2)/(4) (N·s/m for Kelvin–Voigt).
    /// Unknown to the controller. Allowed 0 to 1e4.
    pub b_e: f64,
    /// Hertzian exponent `n`, dimensionless, eq. (2); known to the controller.
    /// Allowed 1 to 2 (the paper uses 1.8).
    pub n: f64,
    /// Tissue boundary `x_e`, m, eq. (5); known to the controller. Allowed −10 to 10.
    pub x_e: f64,
    /// Target inertia `M_t`, kg, eq. (6). Allowed 1e-3 to 1e3.
    pub m_t: f64,
    /// Target damping `B_t`, N·s/m, eqs. (6), (9). Allowed 1e-3 to 1e4.
    pub b_t: f64,
    /// Target stiffness `K_t`, N/m, eqs. (6), (12). It cancels exactly in the
    /// closed loop (MODEL.md): kept so that the page can show that it does.
    /// Allowed 0 to 1e4.
    pub k_t: f64,
    /// Sliding-surface gain `K`, 1/s, eq. (12): `σ̇ = −Kσ − (M_t/m)F̃_e`.
    /// Allowed 1e-3 to 1e4.
    pub k: f64,
    /// Stiffness adaptation weight `α`, s²·m²ⁿ, eqs. (13), (22); the adaptation
    /// gain is `1/α`. Allowed 1e-12 to 1e2.
    pub alpha: f64,
    /// Damping adaptation weight `β`, m²ⁿ⁺², eqs. (13), (23). Allowed 1e-12 to 1e2.
    pub beta: f64,
    /// Force set-point `F_d(t)`, N, eq. (28). Its `f_d` allowed 1e-3 to 1e3.
    pub setpoint: Setpoint,
    /// Initial position `x(0)`, m. Allowed −10 to 10.
    pub x0: f64,
    /// Initial velocity `ẋ(0)`, m/s. Allowed −100 to 100.
    pub v0: f64,
    /// Initial stiffness estimate `k̂_e(0)`, N/mⁿ. `None`: the fraction
    /// [`Params::initial_estimate_fraction`] of `k_e` (75 % in the paper),
    /// recomputed whenever `k_e` changes. Allowed 1e-6 to 1e9.
    pub k_hat0: Option<f64>,
    /// Initial damping estimate `b̂_e(0)`, N·s/mⁿ⁺¹. `None`: the same fraction
    /// of `b_e`. Allowed −1e5 to 1e5.
    pub b_hat0: Option<f64>,
    /// Fraction of the truth used for estimates not given explicitly,
    /// dimensionless (0.75 in the paper's Table II). Allowed 0.01 to 5
    /// (set as `k_hat0_pct`, 1 to 500 %).
    pub initial_estimate_fraction: f64,
}

/// The paper's two simulated trials (Table II, MODEL.md).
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
    /// Parses `trial-a` or `trial-b`.
    pub fn from_name(name: &str) -> Result<Self, ParamError> {
        match name {
            "trial-a" => Ok(Preset::TrialA),
            "trial-b" => Ok(Preset::TrialB),
            other => Err(ParamError::Unknown {
                name: other.to_string(),
                known: "trial-a trial-b",
            }),
        }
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

/// Name, unit and allowed closed range of one settable parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// CLI / page name.
    pub name: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
}

const fn spec(
    name: &'static str,
    symbol: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
) -> ParamSpec {
    ParamSpec {
        name,
        symbol,
        unit,
        min,
        max,
    }
}

/// Every name accepted by [`Params::set`] and [`Params::get`], in CLI order.
pub const PARAM_SPECS: [ParamSpec; 18] = [
    spec("m", "m", "kg", 1e-3, 1e3),
    spec("b", "b", "N·s/m", 0.0, 1e3),
    spec("ke", "k_e", "N/m^n", 1e-2, 1e5),
    spec("be", "b_e", "N·s/m^(n+1)", 0.0, 1e4),
    spec("n", "n", "", 1.0, 2.0),
    spec("mt", "M_t", "kg", 1e-3, 1e3),
    spec("bt", "B_t", "N·s/m", 1e-3, 1e4),
    spec("kt", "K_t", "N/m", 0.0, 1e4),
    spec("alpha", "α", "s²·m^(2n)", 1e-12, 1e2),
    spec("beta", "β", "m^(2n+2)", 1e-12, 1e2),
    spec("k", "K", "1/s", 1e-3, 1e4),
    spec("xe", "x_e", "m", -10.0, 10.0),
    spec("fd", "F_d", "N", 1e-3, 1e3),
    spec("x0", "x(0)", "m", -10.0, 10.0),
    spec("v0", "ẋ(0)", "m/s", -100.0, 100.0),
    spec("k_hat0", "k̂_e(0)", "N/m^n", K_HAT_MIN, K_HAT_MAX),
    spec("b_hat0", "b̂_e(0)", "N·s/m^(n+1)", -1e5, 1e5),
    spec("k_hat0_pct", "k̂_e(0)/k_e", "%", 1.0, 500.0),
];

const KNOWN_NAMES: &str = "m b ke be n mt bt kt alpha beta k xe fd x0 v0 k_hat0 b_hat0 k_hat0_pct";

/// Looks up the spec of a parameter name.
pub fn param_spec(name: &str) -> Result<&'static ParamSpec, ParamError> {
    PARAM_SPECS
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| ParamError::Unknown {
            name: name.to_string(),
            known: KNOWN_NAMES,
        })
}

/// Checks a value against a closed range, naming it in the error.
pub fn check_range(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
    unit: &'static str,
) -> Result<f64, ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NotFinite {
            name,
            value,
            min,
            max,
            unit,
        });
    }
    if value < min || value > max {
        return Err(ParamError::OutOfRange {
            name,
            value,
            min,
            max,
            unit,
        });
    }
    Ok(value)
}

fn check(spec: &ParamSpec, value: f64) -> Result<f64, ParamError> {
    check_range(spec.name, value, spec.min, spec.max, spec.unit)
}

impl Params {
    /// The values of one of the paper's trials (MODEL.md, Table II).
    pub fn preset(preset: Preset) -> Self {
        let trial_b = Params {
            m: 1.0,
            b: 0.05,
            k_e: 50.0,
            b_e: 10.0,
            n: 1.8,
            x_e: 0.1,
            m_t: 1.0,
            b_t: 2.0,
            k_t: 1.0,
            k: 25.0,
            alpha: 1e-7,
            beta: 1e-5,
            setpoint: Setpoint::Constant { f_d: 1.0 },
            x0: 0.09,
            v0: 0.0,
            k_hat0: None,
            b_hat0: None,
            initial_estimate_fraction: 0.75,
        };
        match preset {
            Preset::TrialB => trial_b,
            Preset::TrialA => Params {
                k_e: 40.0,
                setpoint: Setpoint::Constant { f_d: 0.25 },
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

    /// Sets one parameter by its CLI name (see [`PARAM_SPECS`]), after
    /// checking its range. Nothing changes on error.
    ///
    /// `k_hat0_pct` sets the fraction of the truth used for both initial
    /// estimates and forgets explicit `k_hat0`/`b_hat0`, so they follow
    /// `k_e`/`b_e` again.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let spec = param_spec(name)?;
        let value = check(spec, value)?;
        match spec.name {
            "m" => self.m = value,
            "b" => self.b = value,
            "ke" => self.k_e = value,
            "be" => self.b_e = value,
            "n" => self.n = value,
            "mt" => self.m_t = value,
            "bt" => self.b_t = value,
            "kt" => self.k_t = value,
            "alpha" => self.alpha = value,
            "beta" => self.beta = value,
            "k" => self.k = value,
            "xe" => self.x_e = value,
            "fd" => self.setpoint.set_level(value),
            "x0" => self.x0 = value,
            "v0" => self.v0 = value,
            "k_hat0" => self.k_hat0 = Some(value),
            "b_hat0" => self.b_hat0 = Some(value),
            "k_hat0_pct" => {
                self.initial_estimate_fraction = value / 100.0;
                self.k_hat0 = None;
                self.b_hat0 = None;
            }
            _ => unreachable!("every name in PARAM_SPECS is matched"),
        }
        Ok(())
    }

    /// Reads one parameter by its CLI name; `k_hat0`/`b_hat0` give the value
    /// in use (explicit or the fraction of the truth).
    pub fn get(&self, name: &str) -> Result<f64, ParamError> {
        let spec = param_spec(name)?;
        Ok(match spec.name {
            "m" => self.m,
            "b" => self.b,
            "ke" => self.k_e,
            "be" => self.b_e,
            "n" => self.n,
            "mt" => self.m_t,
            "bt" => self.b_t,
            "kt" => self.k_t,
            "alpha" => self.alpha,
            "beta" => self.beta,
            "k" => self.k,
            "xe" => self.x_e,
            "fd" => self.setpoint.level(),
            "x0" => self.x0,
            "v0" => self.v0,
            "k_hat0" => self.k_hat_initial(),
            "b_hat0" => self.b_hat_initial(),
            "k_hat0_pct" => self.initial_estimate_fraction * 100.0,
            _ => unreachable!("every name in PARAM_SPECS is matched"),
        })
    }

    /// Checks every value against its range in [`PARAM_SPECS`] and the
    /// set-point's own constraints.
    pub fn validate(&self) -> Result<(), ParamError> {
        for spec in &PARAM_SPECS {
            let value = match spec.name {
                // Only explicit values are the user's; derived ones are checked below.
                "k_hat0" => match self.k_hat0 {
                    Some(v) => v,
                    None => continue,
                },
                "b_hat0" => match self.b_hat0 {
                    Some(v) => v,
                    None => continue,
                },
                "fd" => continue, // checked by the set-point itself
                name => self.get(name)?,
            };
            check(spec, value)?;
        }
        // Derived estimates cannot leave their ranges: 1 % of the smallest k_e
        // is above K_HAT_MIN and 500 % of the largest b_e is inside ±1e5.
        self.setpoint.validate()
    }
}
