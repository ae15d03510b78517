//! Typed errors: every error names what was wrong, its value and the allowed
//! range (or the reason a run stopped).

use thiserror::Error;

/// A parameter or setting that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A finite value outside its allowed closed range.
    #[error("{name} = {} is out of range: allowed {} to {}", quantity(*value, unit), number(*min), quantity(*max, unit))]
    OutOfRange {
        /// The CLI/page name of the parameter (`fd`, `ke`, …).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
        /// Unit of the value, for the message.
        unit: &'static str,
    },
    /// NaN or ±∞.
    #[error("{name} = {} is not a finite number: allowed {} to {}", infinite(*value), number(*min), quantity(*max, unit))]
    NotFinite {
        /// The parameter's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
        /// Unit of the value.
        unit: &'static str,
    },
    /// A name that is not a parameter.
    #[error("unknown parameter '{name}': known names are {known}")]
    Unknown {
        /// What was asked for.
        name: String,
        /// The names that exist, space separated.
        known: String,
    },
    /// A name that is not a preset.
    #[error("unknown preset '{name}': known presets are {known}")]
    UnknownPreset {
        /// What was asked for.
        name: String,
        /// The presets that exist, space separated.
        known: String,
    },
    /// Values that are each in range but not together.
    #[error("{what}")]
    Inconsistent {
        /// The full message, naming the values involved.
        what: String,
    },
}

/// A simulation that started but could not finish. Every message names the
/// time reached and, in `cause`, what the state was doing then (k̂_e held at
/// its floor, x_r far away, …) and what may help, never advice that is
/// already at its limit.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// The integrator used its whole step budget before `t_end`.
    #[error("step budget of {max_steps} steps exhausted at t = {} s{cause}", rounded(*time))]
    StepBudget {
        /// Time reached, s.
        time: f64,
        /// The budget, accepted + rejected steps.
        max_steps: usize,
        /// `": …"`: the state at that time and what may help (may be empty).
        cause: String,
    },
    /// The step size fell below what floating point can resolve.
    #[error("step size {} s too small at t = {} s{cause}", rounded(*step), rounded(*time))]
    StepSizeTooSmall {
        /// Time reached, s.
        time: f64,
        /// The step size, s.
        step: f64,
        /// `": …"`: the state at that time and what may help (may be empty).
        cause: String,
    },
    /// The state left every physically meaningful bound or became non-finite.
    #[error("simulation diverged at t = {} s: {reason}", rounded(*time))]
    Diverged {
        /// Time reached, s.
        time: f64,
        /// What exceeded which bound.
        reason: String,
    },
}

impl SimError {
    /// Time reached, s.
    pub fn time(&self) -> f64 {
        match *self {
            SimError::StepBudget { time, .. }
            | SimError::StepSizeTooSmall { time, .. }
            | SimError::Diverged { time, .. } => time,
        }
    }

    /// The same error with `cause` (a `": …"` suffix) attached.
    pub fn with_cause(self, new_cause: String) -> Self {
        match self {
            SimError::StepBudget {
                time, max_steps, ..
            } => SimError::StepBudget {
                time,
                max_steps,
                cause: new_cause,
            },
            SimError::StepSizeTooSmall { time, step, .. } => SimError::StepSizeTooSmall {
                time,
                step,
                cause: new_cause,
            },
            other => other,
        }
    }
}

/// Any error of [`crate::simulate`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad input: nothing was simulated.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The run failed part way; no partial result is returned as success.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// An observer stopped the run (its output failed; it knows why).
    #[error("stopped at t = {} s: the output failed", rounded(*time))]
    Stopped {
        /// Time reached, s.
        time: f64,
    },
}

/// A number for a message: integers plainly (from 10⁶ on, the shorter of
/// that and the exponent form: `4294967295`, the seed's bound, but `1e9`),
/// very small or large values with an exponent, the rest with Rust's
/// shortest round-trip form.
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value == value.trunc() && magnitude < 1e6 {
        format!("{value}")
    } else if value == value.trunc() && magnitude < 1e16 {
        let (plain, exponent) = (format!("{value}"), format!("{value:e}"));
        if plain.len() <= exponent.len() {
            plain
        } else {
            exponent
        }
    } else if magnitude != 0.0 && !(1e-4..1e6).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// A number rounded to what a person reads in a diagnosis: 4 significant
/// digits (`2.16e-15`, `0.0375`, `18320`).
pub fn rounded(value: f64) -> String {
    if !value.is_finite() || value == 0.0 {
        return format!("{value}");
    }
    let magnitude = value.abs();
    if (1e-4..1e6).contains(&magnitude) {
        let digits = (3 - magnitude.log10().floor() as i32).max(0) as usize;
        let text = format!("{value:.digits$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        let text = format!("{value:.3e}");
        match text.split_once('e') {
            Some((mantissa, exponent)) if mantissa.contains('.') => format!(
                "{}e{exponent}",
                mantissa.trim_end_matches('0').trim_end_matches('.')
            ),
            _ => text,
        }
    }
}

/// NaN or ±∞ as a person writes them.
fn infinite(value: f64) -> &'static str {
    if value.is_nan() {
        "NaN"
    } else if value > 0.0 {
        "∞"
    } else {
        "−∞"
    }
}

/// A number with its unit, if it has one.
fn quantity(value: f64, unit: &str) -> String {
    if unit.is_empty() {
        number(value)
    } else {
        format!("{} {unit}", number(value))
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn whole_numbers_read_as_a_person_writes_them() {
        // The seed's bound read 4.294967295e9; k̂_e's bound stays 1e9.
        assert_eq!(number(4_294_967_295.0), "4294967295");
        assert_eq!(number(4_294_967_296.0), "4294967296");
        assert_eq!(number(1e9), "1e9");
        assert_eq!(number(1.5e6), "1.5e6");
        assert_eq!(number(100_000.0), "100000");
        assert_eq!(number(2.5e-7), "2.5e-7");
        assert_eq!(number(0.231), "0.231");
        assert_eq!(number(1e20), "1e20");
    }
}
