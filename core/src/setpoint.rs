//! The force set-point `F_d(t)`, a function of time: the paper's constant
//! (eq. 28) and the shapes of its "future work" (a time-varying set-point,
//! with eq. (29) generalised to `Ḟ_d ≠ 0`, docs/model.md).

use crate::error::{number, ParamError};

/// Which function of time `F_d(t)` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shape {
    /// `F_d(t) = f_d`, as in the paper.
    #[default]
    Constant,
    /// From `f_d` to `f_d2` between `t1` and `t1 + rise` along the smoothstep
    /// `3s² − 2s³`: C¹, so `Ḟ_d` and eq. (29) stay defined everywhere.
    Step,
    /// From `f_d` to `f_d2` linearly between `t1` and `t1 + rise` (`Ḟ_d`
    /// jumps at both ends: time events).
    Ramp,
    /// `F_d(t) = f_d + amplitude · sin(2π frequency t)`.
    Sine,
}

impl Shape {
    /// Every shape, in the order a menu lists them.
    pub const ALL: [Shape; 4] = [Shape::Constant, Shape::Step, Shape::Ramp, Shape::Sine];

    /// The CLI's and the page's name (`constant`, `step`, `ramp`, `sine`).
    pub fn name(self) -> &'static str {
        match self {
            Shape::Constant => "constant",
            Shape::Step => "step",
            Shape::Ramp => "ramp",
            Shape::Sine => "sine",
        }
    }

    /// The shape called `name`, or an error listing the names.
    pub fn from_name(name: &str) -> Result<Shape, ParamError> {
        Shape::ALL
            .into_iter()
            .find(|shape| shape.name() == name)
            .ok_or_else(|| ParamError::Inconsistent {
                what: format!(
                    "unknown set-point shape '{name}': known shapes are constant step ramp sine"
                ),
            })
    }
}

/// Which piece of a step or ramp the integrator is on: the ramp's `Ḟ_d`
/// jumps at both ends of its rise, so a step of the integrator that ends on
/// one must see the rate of the piece it started on (the driver locks the
/// piece at each step's start and at each restart).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Piece {
    /// `t < t1`.
    #[default]
    Before,
    /// `t1 ≤ t < t1 + rise`.
    Rising,
    /// `t ≥ t1 + rise`.
    After,
}

/// Force set-point `F_d(t)`, N: a shape and the parameters of every shape
/// (so that switching shapes keeps what was set for each).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    /// Which function of time.
    pub shape: Shape,
    /// Constant level, the level before a step or ramp, the sine's mean, N.
    pub f_d: f64,
    /// Level after a step or ramp, N (`fd2`; `None`: twice `f_d`).
    pub f_d2: Option<f64>,
    /// Start of a step or ramp, s (`fd_t1`).
    pub t1: f64,
    /// Duration of a step's or ramp's rise, s (`fd_rise`), > 0.
    pub rise: f64,
    /// Sine amplitude, N (`fd_amplitude`; `None`: half of `f_d`), below
    /// `f_d` so that `F_d(t) > 0`.
    pub amplitude: Option<f64>,
    /// Sine frequency, Hz (`fd_frequency`).
    pub frequency: f64,
    /// The piece whose `Ḟ_d` [`Setpoint::rate`] gives for a ramp (see
    /// [`Piece`]); set by [`Setpoint::lock`] (for a ramp only).
    pub piece: Piece,
}

impl Setpoint {
    /// The constant `f_d` (N) of the paper, with the other shapes'
    /// parameters at their schema defaults.
    pub const fn constant(f_d: f64) -> Self {
        Setpoint {
            shape: Shape::Constant,
            f_d,
            f_d2: None,
            t1: 2.0,
            rise: 0.5,
            amplitude: None,
            frequency: 0.5,
            piece: Piece::Before,
        }
    }

    /// Locks the piece of a ramp that starts at time `t`, s: the ramp's
    /// rate is that piece's until the next lock, also at the end of an
    /// integrator step that lands on the next breakpoint. No other shape
    /// reads the piece (a step's rate is continuous), so for them this does
    /// nothing (the driver locks at every step).
    #[inline]
    pub fn lock(&mut self, t: f64) {
        if self.shape != Shape::Ramp {
            return;
        }
        self.piece = if t < self.t1 {
            Piece::Before
        } else if t < self.t1 + self.rise {
            Piece::Rising
        } else {
            Piece::After
        };
    }

    /// The level after a step or ramp in use, N.
    #[inline]
    pub fn final_level(&self) -> f64 {
        self.f_d2.unwrap_or(2.0 * self.f_d)
    }

    /// The sine's amplitude in use, N.
    #[inline]
    pub fn sine_amplitude(&self) -> f64 {
        self.amplitude.unwrap_or(0.5 * self.f_d)
    }

    /// Fraction `s ∈ [0, 1]` of a step's or ramp's rise done at `t`.
    #[inline]
    fn progress(&self, t: f64) -> f64 {
        ((t - self.t1) / self.rise).clamp(0.0, 1.0)
    }

    /// `F_d(t)`, N.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        match self.shape {
            Shape::Constant => self.f_d,
            Shape::Step => {
                let s = self.progress(t);
                self.f_d + (self.final_level() - self.f_d) * s * s * (3.0 - 2.0 * s)
            }
            Shape::Ramp => self.f_d + (self.final_level() - self.f_d) * self.progress(t),
            Shape::Sine => {
                self.f_d
                    + self.sine_amplitude() * (std::f64::consts::TAU * self.frequency * t).sin()
            }
        }
    }

    /// `(F_d(t), Ḟ_d(t)/F_d(t))`, N and 1/s: what eqs. (28), (29) need
    /// (for a constant set-point no division is made).
    #[inline]
    pub fn value_and_relative_rate(&self, t: f64) -> (f64, f64) {
        match self.shape {
            Shape::Constant => (self.f_d, 0.0),
            Shape::Step | Shape::Ramp | Shape::Sine => {
                let f_d = self.value(t);
                (f_d, self.rate(t) / f_d)
            }
        }
    }

    /// `Ḟ_d(t)`, N/s; a ramp's is the slope of the locked [`Piece`].
    #[inline]
    pub fn rate(&self, t: f64) -> f64 {
        match self.shape {
            Shape::Constant => 0.0,
            Shape::Step => {
                let s = self.progress(t);
                (self.final_level() - self.f_d) * 6.0 * s * (1.0 - s) / self.rise
            }
            Shape::Ramp => match self.piece {
                Piece::Rising => (self.final_level() - self.f_d) / self.rise,
                Piece::Before | Piece::After => 0.0,
            },
            Shape::Sine => {
                let omega = std::f64::consts::TAU * self.frequency;
                self.sine_amplitude() * omega * (omega * t).cos()
            }
        }
    }

    /// The level `f_d`, N.
    pub fn level(&self) -> f64 {
        self.f_d
    }

    /// Changes the level `f_d`, N, keeping the shape.
    pub fn set_level(&mut self, level: f64) {
        self.f_d = level;
    }

    /// The constant value when `F_d` does not change in time.
    pub fn constant_value(&self) -> Option<f64> {
        match self.shape {
            Shape::Constant => Some(self.f_d),
            _ => None,
        }
    }

    /// Times (s) where `F_d(t)` or its derivatives used by the controller
    /// have a kink or jump: the ends of a step's or ramp's rise (the ramp's
    /// `Ḟ_d` jumps; the step's `F̈_d`, so the right-hand side's derivative).
    /// Time events of the driver, which restarts the integrator there.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self.shape {
            Shape::Step | Shape::Ramp => vec![self.t1, self.t1 + self.rise],
            Shape::Constant | Shape::Sine => Vec::new(),
        }
    }

    /// Checks what the ranges of the schema cannot: the sine stays positive
    /// (`amplitude ≤ 0.99 f_d`), so eq. (28) stays defined.
    pub fn validate(&self) -> Result<(), ParamError> {
        let (amplitude, max) = (self.sine_amplitude(), 0.99 * self.f_d);
        if self.shape == Shape::Sine && amplitude > max {
            return Err(ParamError::Inconsistent {
                what: format!(
                    "fd_amplitude = {} N is out of range: allowed 0 to {} N (0.99 F_d, so that F_d(t) stays positive)",
                    number(amplitude),
                    number(max)
                ),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shaped(shape: Shape) -> Setpoint {
        Setpoint {
            shape,
            f_d: 1.0,
            f_d2: Some(3.0),
            t1: 2.0,
            rise: 0.5,
            amplitude: Some(0.5),
            frequency: 0.5,
            piece: Piece::Before,
        }
    }

    #[test]
    fn step_and_ramp_go_from_fd_to_fd2_over_the_rise() {
        for shape in [Shape::Step, Shape::Ramp] {
            let s = shaped(shape);
            assert_eq!(s.value(0.0), 1.0);
            assert_eq!(s.value(2.0), 1.0);
            assert_eq!(s.value(2.5), 3.0);
            assert_eq!(s.value(9.0), 3.0);
            assert_eq!(s.value(2.25), 2.0, "{shape:?}: halfway");
            assert_eq!(s.breakpoints(), vec![2.0, 2.5]);
        }
        // The step is C¹: its rate vanishes at both ends and peaks at 1.5 × the ramp's.
        let step = shaped(Shape::Step);
        assert_eq!((step.rate(2.0), step.rate(2.5)), (0.0, 0.0));
        assert!((step.rate(2.25) - 1.5 * 2.0 / 0.5).abs() < 1e-12);
        // The ramp's rate is the locked piece's, also at the piece's ends.
        let mut ramp = shaped(Shape::Ramp);
        assert_eq!(ramp.rate(2.1), 0.0);
        ramp.lock(2.0);
        assert_eq!(
            (ramp.piece, ramp.rate(2.0), ramp.rate(2.5)),
            (Piece::Rising, 4.0, 4.0)
        );
        ramp.lock(2.5);
        assert_eq!((ramp.piece, ramp.rate(2.5)), (Piece::After, 0.0));
    }

    #[test]
    fn rates_are_the_derivatives_of_the_values() {
        for shape in Shape::ALL {
            let mut s = shaped(shape);
            for t in [0.3, 1.9, 2.1, 2.3, 2.45, 3.0, 7.7] {
                s.lock(t);
                let h = 1e-6;
                let numeric = (s.value(t + h) - s.value(t - h)) / (2.0 * h);
                assert!((numeric - s.rate(t)).abs() < 1e-6, "{shape:?} at {t}");
            }
        }
    }

    #[test]
    fn names_round_trip_and_a_sine_must_stay_positive() {
        for shape in Shape::ALL {
            assert_eq!(Shape::from_name(shape.name()), Ok(shape));
        }
        assert!(Shape::from_name("square")
            .unwrap_err()
            .to_string()
            .contains("known shapes are constant step ramp sine"));
        let mut sine = shaped(Shape::Sine);
        sine.amplitude = Some(0.995);
        let error = sine.validate().unwrap_err().to_string();
        assert!(error.contains("fd_amplitude = 0.995 N is out of range: allowed 0 to 0.99 N"));
    }
}
