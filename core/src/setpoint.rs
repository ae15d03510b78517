//! The force set-point `F_d(t)`, a function of time (eq. 28 and its
//! time-varying extension in MODEL.md).

use crate::error::ParamError;
use crate::schema::check_range;

/// Force set-point `F_d(t)`, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setpoint {
    /// Constant `F_d`, as in the paper.
    Constant {
        /// Set-point force, N. Allowed 1e-3 to 1e3.
        f_d: f64,
    },
    /// `F_d(t) = f_d + amplitude · sin(2π frequency t)`, the paper's
    /// "future work" (MODEL.md: x then follows x_r through a first-order lag of
    /// time constant M_t/B_t).
    Sine {
        /// Mean force, N. Allowed 1e-3 to 1e3.
        f_d: f64,
        /// Amplitude, N. Allowed 0 to `0.99·f_d`, so that `F_d(t) > 0` and
        /// eq. (28) stays defined.
        amplitude: f64,
        /// Frequency, Hz. Allowed 0 to 100.
        frequency: f64,
    },
}

impl Setpoint {
    /// `F_d(t)`, N.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Setpoint::Constant { f_d } => f_d,
            Setpoint::Sine {
                f_d,
                amplitude,
                frequency,
            } => f_d + amplitude * (std::f64::consts::TAU * frequency * t).sin(),
        }
    }

    /// `(F_d(t), Ḟ_d(t)/F_d(t))`, N and 1/s: what eqs. (28), (29) need
    /// (for a constant set-point no division is made).
    #[inline]
    pub fn value_and_relative_rate(&self, t: f64) -> (f64, f64) {
        match *self {
            Setpoint::Constant { f_d } => (f_d, 0.0),
            Setpoint::Sine { .. } => {
                let f_d = self.value(t);
                (f_d, self.rate(t) / f_d)
            }
        }
    }

    /// `Ḟ_d(t)`, N/s.
    #[inline]
    pub fn rate(&self, t: f64) -> f64 {
        match *self {
            Setpoint::Constant { .. } => 0.0,
            Setpoint::Sine {
                amplitude,
                frequency,
                ..
            } => {
                let omega = std::f64::consts::TAU * frequency;
                amplitude * omega * (omega * t).cos()
            }
        }
    }

    /// The constant or mean level `f_d`, N.
    pub fn level(&self) -> f64 {
        match *self {
            Setpoint::Constant { f_d } | Setpoint::Sine { f_d, .. } => f_d,
        }
    }

    /// Changes the constant or mean level, N, keeping the shape.
    pub fn set_level(&mut self, level: f64) {
        match self {
            Setpoint::Constant { f_d } | Setpoint::Sine { f_d, .. } => *f_d = level,
        }
    }

    /// Times (s) where `F_d(t)` or `Ḟ_d(t)` has a kink or jump: time events
    /// of the driver, which restarts the integrator there so that no step
    /// straddles one. None for the smooth shapes of today.
    pub fn breakpoints(&self) -> &'static [f64] {
        &[]
    }

    /// Checks the ranges given on each field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("fd", self.level(), 1e-3, 1e3, "N")?;
        if let Setpoint::Sine {
            f_d,
            amplitude,
            frequency,
        } = *self
        {
            check_range("fd_amplitude", amplitude, 0.0, 0.99 * f_d, "N")?;
            check_range("fd_frequency", frequency, 0.0, 100.0, "Hz")?;
        }
        Ok(())
    }
}
