//! The one table of parameters: every name that `--set`, the CLI's help,
//! `forcetrack params`, the page's controls and (next) the URL state know,
//! with its symbol, unit, meaning, allowed range, slider range and default.
//!
//! Nothing else in the workspace lists parameters: validation
//! ([`check`]), [`crate::Params::set`]/[`crate::Params::get`], the CLI and the
//! page read this table, and a test checks the page's controls against it.

use crate::error::{number, ParamError};

/// How a slider maps its position to the value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Position = value.
    Linear,
    /// Position = log₁₀(value): for weights spanning decades (α, β).
    Log,
}

impl Scale {
    /// `linear` or `log`, as the page's `data-scale` attribute spells it.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Linear => "linear",
            Scale::Log => "log",
        }
    }
}

/// The range a slider offers: what a person explores, inside the allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slider {
    /// Smallest value on the slider (in the parameter's unit, also for log).
    pub min: f64,
    /// Largest value on the slider.
    pub max: f64,
    /// Step of the slider's position (in log₁₀ units for a log slider).
    pub step: f64,
    /// Linear or logarithmic.
    pub scale: Scale,
}

/// Where a parameter's value comes from when the user has not set it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Default {
    /// A fixed value (trial B's).
    Value(f64),
    /// Derived from other parameters until set explicitly; the text says how.
    Derived(&'static str),
}

/// Which part of the experiment a parameter belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The simulated robot and tissue (unknown to the controller: `ke`, `be`).
    Plant,
    /// What the controller assumes about the plant (the paper: known).
    Model,
    /// The controller's gains, set-point and estimate bounds.
    Controller,
    /// The shape of a time-varying set-point `F_d(t)`.
    Setpoint,
    /// The controller on a real computer: sampling, noise, saturation.
    Implementation,
    /// Initial state and initial estimates.
    Initial,
    /// The run itself (horizon).
    Run,
}

impl Group {
    /// Lower-case name for listings.
    pub fn name(self) -> &'static str {
        match self {
            Group::Plant => "plant",
            Group::Model => "model",
            Group::Controller => "controller",
            Group::Setpoint => "set-point",
            Group::Implementation => "implementation",
            Group::Initial => "initial",
            Group::Run => "run",
        }
    }
}

/// One settable parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// CLI, page and URL name (`ke`, `bt`, …).
    pub name: &'static str,
    /// The paper's symbol, in Unicode (`k_e`, `B_t`, `k̂_e(0)`).
    pub symbol: &'static str,
    /// Unit, plain text with Unicode superscripts (`N/mⁿ`); empty if none.
    pub unit: &'static str,
    /// One line for a person: what it is and where the paper uses it.
    pub meaning: &'static str,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// The page's slider, if it has one.
    pub slider: Option<Slider>,
    /// Value when not set.
    pub default: Default,
    /// Part of the experiment.
    pub group: Group,
    /// Only whole numbers are allowed (a count, a seed).
    pub whole: bool,
}

impl ParamSpec {
    /// True when the value follows other parameters until set explicitly.
    pub fn is_derived(&self) -> bool {
        matches!(self.default, Default::Derived(_))
    }
}

const fn slider(min: f64, max: f64, step: f64) -> Option<Slider> {
    Some(Slider {
        min,
        max,
        step,
        scale: Scale::Linear,
    })
}

const fn log_slider(min: f64, max: f64, step: f64) -> Option<Slider> {
    Some(Slider {
        min,
        max,
        step,
        scale: Scale::Log,
    })
}

/// Largest value a stiffness bound or estimate may take, N/mⁿ.
pub const K_HAT_LIMIT: f64 = 1e9;

/// Every parameter, in the order the CLI's help and `forcetrack params` list them.
pub static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "m",
        symbol: "m",
        unit: "kg",
        meaning: "robot mass, eq. (3)",
        min: 1e-3,
        max: 1e3,
        slider: slider(0.1, 5.0, 0.1),
        default: Default::Value(1.0),
        group: Group::Plant,
        whole: false,
    },
    ParamSpec {
        name: "b",
        symbol: "b",
        unit: "N·s/m",
        meaning: "robot viscous damping, eq. (3)",
        min: 0.0,
        max: 1e3,
        slider: slider(0.0, 2.0, 0.05),
        default: Default::Value(0.05),
        group: Group::Plant,
        whole: false,
    },
    ParamSpec {
        name: "ke",
        symbol: "k_e",
        unit: "N/mⁿ",
        meaning: "tissue stiffness, eq. (2), unknown to the controller (N/m for Kelvin–Voigt)",
        min: 1e-2,
        max: 1e5,
        slider: slider(5.0, 200.0, 1.0),
        default: Default::Value(50.0),
        group: Group::Plant,
        whole: false,
    },
    ParamSpec {
        name: "be",
        symbol: "b_e",
        unit: "N·s/mⁿ⁺¹",
        meaning: "tissue damping, eq. (2), unknown to the controller (N·s/m for Kelvin–Voigt)",
        min: 0.0,
        max: 1e4,
        slider: slider(0.0, 50.0, 0.5),
        default: Default::Value(10.0),
        group: Group::Plant,
        whole: false,
    },
    ParamSpec {
        name: "n",
        symbol: "n",
        unit: "",
        meaning: "Hertzian exponent of the tissue, eq. (2)",
        min: 1.0,
        max: 2.0,
        slider: slider(1.0, 2.0, 0.05),
        default: Default::Value(1.8),
        group: Group::Plant,
        whole: false,
    },
    ParamSpec {
        name: "xe",
        symbol: "x_e",
        unit: "m",
        meaning: "tissue boundary: contact when x > x_e, eq. (5)",
        min: -10.0,
        max: 10.0,
        slider: None,
        default: Default::Value(0.1),
        group: Group::Plant,
        whole: false,
    },
    ParamSpec {
        name: "m_model",
        symbol: "m̂",
        unit: "kg",
        meaning: "robot mass the controller assumes, eq. (6)",
        min: 1e-3,
        max: 1e3,
        slider: None,
        default: Default::Derived("the plant's m"),
        group: Group::Model,
        whole: false,
    },
    ParamSpec {
        name: "b_model",
        symbol: "b̂",
        unit: "N·s/m",
        meaning: "robot damping the controller assumes, eq. (6)",
        min: 0.0,
        max: 1e3,
        slider: None,
        default: Default::Derived("the plant's b"),
        group: Group::Model,
        whole: false,
    },
    ParamSpec {
        name: "n_model",
        symbol: "n̂",
        unit: "",
        meaning: "Hertzian exponent the controller assumes, eqs. (22), (28)",
        min: 1.0,
        max: 2.0,
        slider: None,
        default: Default::Derived("the plant's n"),
        group: Group::Model,
        whole: false,
    },
    ParamSpec {
        name: "xe_model",
        symbol: "x̂_e",
        unit: "m",
        meaning: "tissue boundary the controller assumes, eqs. (5), (28)",
        min: -10.0,
        max: 10.0,
        slider: None,
        default: Default::Derived("the plant's xe"),
        group: Group::Model,
        whole: false,
    },
    ParamSpec {
        name: "mt",
        symbol: "M_t",
        unit: "kg",
        meaning: "target inertia of the impedance, eq. (6)",
        min: 1e-3,
        max: 1e3,
        slider: slider(0.1, 5.0, 0.1),
        default: Default::Value(1.0),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "bt",
        symbol: "B_t",
        unit: "N·s/m",
        meaning: "target damping, eqs. (6), (9): x follows x_r with time constant M_t/B_t",
        min: 1e-3,
        max: 1e4,
        slider: slider(0.2, 10.0, 0.1),
        default: Default::Value(2.0),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "kt",
        symbol: "K_t",
        unit: "N/m",
        meaning: "target stiffness, eqs. (6), (12): cancels exactly in the closed loop",
        min: 0.0,
        max: 1e4,
        slider: slider(0.0, 10.0, 0.5),
        default: Default::Value(1.0),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "k",
        symbol: "K",
        unit: "1/s",
        meaning: "sliding gain, eq. (12): sigma decays at rate K",
        min: 1e-3,
        max: 1e4,
        slider: slider(1.0, 100.0, 1.0),
        default: Default::Value(25.0),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "alpha",
        symbol: "α",
        unit: "s²·m²ⁿ",
        meaning: "stiffness adaptation weight, eqs. (13), (22): how slowly k̂_e adapts",
        min: 1e-12,
        max: 1e2,
        slider: log_slider(1e-9, 1e-5, 0.05),
        default: Default::Value(1e-7),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "beta",
        symbol: "β",
        unit: "m²ⁿ⁺²",
        meaning: "damping adaptation weight, eqs. (13), (23): how slowly b̂_e adapts",
        min: 1e-12,
        max: 1e2,
        slider: log_slider(1e-7, 1e-3, 0.05),
        default: Default::Value(1e-5),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "fd",
        symbol: "F_d",
        unit: "N",
        meaning: "desired contact force, eq. (28)",
        min: 1e-3,
        max: 1e3,
        slider: slider(0.05, 5.0, 0.05),
        default: Default::Value(1.0),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "fd2",
        symbol: "F_d2",
        unit: "N",
        meaning: "set-point after a step or ramp (--setpoint step|ramp)",
        min: 1e-3,
        max: 1e3,
        slider: slider(0.05, 5.0, 0.05),
        default: Default::Derived("twice fd"),
        group: Group::Setpoint,
        whole: false,
    },
    ParamSpec {
        name: "fd_t1",
        symbol: "t_1",
        unit: "s",
        meaning: "start of a step's or ramp's rise",
        min: 0.0,
        max: 1e4,
        slider: slider(0.0, 10.0, 0.1),
        default: Default::Value(2.0),
        group: Group::Setpoint,
        whole: false,
    },
    ParamSpec {
        name: "fd_rise",
        symbol: "t_rise",
        unit: "s",
        meaning: "duration of a step's or ramp's rise from fd to fd2",
        min: 1e-3,
        max: 1e4,
        slider: log_slider(0.01, 10.0, 0.05),
        default: Default::Value(0.5),
        group: Group::Setpoint,
        whole: false,
    },
    ParamSpec {
        name: "fd_amplitude",
        symbol: "A_d",
        unit: "N",
        meaning: "amplitude of a sine set-point (--setpoint sine), below 0.99 fd",
        min: 0.0,
        max: 1e3,
        slider: slider(0.0, 2.5, 0.01),
        default: Default::Derived("half of fd"),
        group: Group::Setpoint,
        whole: false,
    },
    ParamSpec {
        name: "fd_frequency",
        symbol: "f_d",
        unit: "Hz",
        meaning: "frequency of a sine set-point",
        min: 0.0,
        max: 100.0,
        slider: slider(0.0, 5.0, 0.05),
        default: Default::Value(0.5),
        group: Group::Setpoint,
        whole: false,
    },
    ParamSpec {
        name: "k_hat_min",
        symbol: "k̂_min",
        unit: "N/mⁿ",
        meaning: "floor of the k̂_e projection, a known lower bound of k_e (V̇ ≤ 0 needs k_e ≥ it)",
        min: 1e-6,
        max: K_HAT_LIMIT,
        slider: None,
        default: Default::Derived("a tenth of k̂_e(0)"),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "k_hat_max",
        symbol: "k̂_max",
        unit: "N/mⁿ",
        meaning: "ceiling of the k̂_e projection, a known upper bound of k_e",
        min: 1e-6,
        max: K_HAT_LIMIT,
        slider: None,
        default: Default::Derived("unbounded"),
        group: Group::Controller,
        whole: false,
    },
    ParamSpec {
        name: "x0",
        symbol: "x(0)",
        unit: "m",
        meaning: "initial position",
        min: -10.0,
        max: 10.0,
        slider: None,
        default: Default::Value(0.09),
        group: Group::Initial,
        whole: false,
    },
    ParamSpec {
        name: "v0",
        symbol: "ẋ(0)",
        unit: "m/s",
        meaning: "initial velocity",
        min: -100.0,
        max: 100.0,
        slider: None,
        default: Default::Value(0.0),
        group: Group::Initial,
        whole: false,
    },
    ParamSpec {
        name: "k_hat0",
        symbol: "k̂_e(0)",
        unit: "N/mⁿ",
        meaning: "initial stiffness estimate",
        min: 1e-6,
        max: K_HAT_LIMIT,
        slider: None,
        default: Default::Derived("k_hat0_pct of ke"),
        group: Group::Initial,
        whole: false,
    },
    ParamSpec {
        name: "b_hat0",
        symbol: "b̂_e(0)",
        unit: "N·s/mⁿ⁺¹",
        meaning: "initial damping estimate",
        min: -1e5,
        max: 1e5,
        slider: None,
        default: Default::Derived("k_hat0_pct of be"),
        group: Group::Initial,
        whole: false,
    },
    ParamSpec {
        name: "k_hat0_pct",
        symbol: "k̂_e(0)/k_e",
        unit: "%",
        meaning:
            "initial estimates in % of the truth, when k_hat0/b_hat0 are not set (75 in the paper)",
        min: 1.0,
        max: 500.0,
        slider: slider(10.0, 200.0, 5.0),
        default: Default::Value(75.0),
        group: Group::Initial,
        whole: false,
    },
    ParamSpec {
        name: "ts",
        symbol: "T_s",
        unit: "s",
        meaning: "sample period of a digital controller (0: the paper's continuous controller); at least 1e-5 s when set",
        min: 0.0,
        max: 1.0,
        slider: slider(0.0, 0.05, 0.0005),
        default: Default::Value(0.0),
        group: Group::Implementation,
        whole: false,
    },
    ParamSpec {
        name: "delay_samples",
        symbol: "d",
        unit: "",
        meaning: "computation delay of the sampled controller: 0 or 1 sample",
        min: 0.0,
        max: 1.0,
        slider: slider(0.0, 1.0, 1.0),
        default: Default::Value(0.0),
        group: Group::Implementation,
        whole: true,
    },
    ParamSpec {
        name: "noise_x",
        symbol: "σ_x",
        unit: "m",
        meaning: "standard deviation of the Gaussian noise on the measured x, per sample",
        min: 0.0,
        max: 1.0,
        slider: slider(0.0, 0.001, 0.00001),
        default: Default::Value(0.0),
        group: Group::Implementation,
        whole: false,
    },
    ParamSpec {
        name: "noise_v",
        symbol: "σ_v",
        unit: "m/s",
        meaning: "standard deviation of the Gaussian noise on the measured ẋ, per sample",
        min: 0.0,
        max: 10.0,
        slider: slider(0.0, 0.05, 0.0005),
        default: Default::Value(0.0),
        group: Group::Implementation,
        whole: false,
    },
    ParamSpec {
        name: "seed",
        symbol: "seed",
        unit: "",
        meaning: "seed of the measurement noise (a whole number): one seed, one run",
        min: 0.0,
        max: 4294967295.0,
        slider: None,
        default: Default::Value(1.0),
        group: Group::Implementation,
        whole: true,
    },
    ParamSpec {
        name: "f_max",
        symbol: "F_max",
        unit: "N",
        meaning: "actuator saturation: |F_in| is clipped to it",
        min: 1e-3,
        max: 1e6,
        // No slider: the page has a checkbox (unchecked: unbounded) and a
        // box; a slider would also make it a gain-map axis and a dimension
        // of the property tests' slider space.
        slider: None,
        default: Default::Derived("unbounded"),
        group: Group::Implementation,
        whole: false,
    },
    ParamSpec {
        name: "anti_windup",
        symbol: "anti-windup",
        unit: "",
        meaning: "1: the adaptation (22), (23) is frozen while |F_in| is at f_max (it would adapt to a force the robot never got); 0: it is not",
        min: 0.0,
        max: 1.0,
        // No slider: a switch, not a dimension of the gain map.
        slider: None,
        default: Default::Value(0.0),
        group: Group::Implementation,
        whole: true,
    },
    ParamSpec {
        name: "t_end",
        symbol: "T",
        unit: "s",
        meaning: "simulated duration",
        min: 1e-3,
        max: 1e4,
        slider: slider(1.0, 20.0, 0.5),
        default: Default::Value(5.0),
        group: Group::Run,
        whole: false,
    },
];

/// The names of [`PARAMS`], space separated, for messages.
pub fn known_names() -> String {
    PARAMS
        .iter()
        .map(|spec| spec.name)
        .collect::<Vec<_>>()
        .join(" ")
}

/// Looks up a parameter by name.
pub fn spec(name: &str) -> Result<&'static ParamSpec, ParamError> {
    PARAMS
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| ParamError::Unknown {
            name: name.to_string(),
            known: known_names(),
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

/// Checks a value against its parameter's allowed range (and that it is
/// whole, for a count or a seed).
pub fn check(spec: &ParamSpec, value: f64) -> Result<f64, ParamError> {
    let value = check_range(spec.name, value, spec.min, spec.max, spec.unit)?;
    if spec.whole && value.fract() != 0.0 {
        return Err(ParamError::Inconsistent {
            what: format!(
                "{} = {} is not a whole number: allowed whole numbers from {} to {}",
                spec.name,
                number(value),
                number(spec.min),
                number(spec.max)
            ),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_sliders_lie_inside_the_allowed_range() {
        for (i, spec) in PARAMS.iter().enumerate() {
            assert!(
                PARAMS[i + 1..].iter().all(|other| other.name != spec.name),
                "{} twice",
                spec.name
            );
            assert!(spec.min < spec.max, "{}", spec.name);
            if let Some(slider) = spec.slider {
                assert!(
                    spec.min <= slider.min && slider.max <= spec.max && slider.min < slider.max,
                    "{}: slider {}..{} outside {}..{}",
                    spec.name,
                    slider.min,
                    slider.max,
                    spec.min,
                    spec.max
                );
            }
            if let Default::Value(value) = spec.default {
                assert!(check(spec, value).is_ok(), "{} default", spec.name);
            }
        }
    }
}
