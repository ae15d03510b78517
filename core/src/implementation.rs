//! How the controller is implemented (the schema's "implementation"
//! group): plain settings, used by [`crate::sampling::Sampler`] and the
//! closed loop's actuator.

/// Where the controller's velocity comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Velocity {
    /// A velocity sensor (the measured `ẋ`, with `noise_v`).
    #[default]
    Measured,
    /// The backward difference of measured positions, `(x_k − x_{k−1})/T_s`
    /// (0 at the first sample).
    Difference,
}

impl Velocity {
    /// `measured` or `difference`.
    pub fn name(self) -> &'static str {
        match self {
            Velocity::Measured => "measured",
            Velocity::Difference => "difference",
        }
    }

    /// Parses [`Velocity::name`].
    pub fn from_name(name: &str) -> Option<Velocity> {
        match name {
            "measured" => Some(Velocity::Measured),
            "difference" => Some(Velocity::Difference),
            _ => None,
        }
    }
}

/// How the controller is implemented (schema group "implementation").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Implementation {
    /// Sample period `T_s`, s; 0 is the paper's continuous controller.
    pub ts: f64,
    /// Computation delay, samples: 0 or 1.
    pub delay_samples: f64,
    /// Standard deviation of the noise on the measured `x`, m.
    pub noise_x: f64,
    /// Standard deviation of the noise on the measured `ẋ`, m/s.
    pub noise_v: f64,
    /// Seed of the noise (a whole number).
    pub seed: f64,
    /// Actuator saturation `|F_in| ≤ f_max`, N (`None`: unbounded).
    pub f_max: Option<f64>,
    /// 1: the adaptation is frozen while `|F_in|` is at `f_max`; 0: not.
    pub anti_windup: f64,
    /// Velocity sensor or backward difference.
    pub velocity: Velocity,
}

impl Default for Implementation {
    fn default() -> Self {
        Implementation {
            ts: 0.0,
            delay_samples: 0.0,
            noise_x: 0.0,
            noise_v: 0.0,
            seed: 1.0,
            f_max: None,
            anti_windup: 0.0,
            velocity: Velocity::Measured,
        }
    }
}

impl Implementation {
    /// Shortest sample period allowed when sampling, s.
    pub const MIN_TS: f64 = 1e-5;
    /// Most sample instants a run may have (each ends an integrator step:
    /// 10⁷ take about 10 s).
    pub const MAX_INSTANTS: f64 = 1e7;

    /// The saturation bound in use, N (∞ when unbounded).
    pub fn saturation(&self) -> f64 {
        self.f_max.unwrap_or(f64::INFINITY)
    }

    /// True when the adaptation is frozen while the actuator saturates.
    pub fn freezes_when_saturated(&self) -> bool {
        self.anti_windup >= 1.0
    }

    /// Sampled-data (`ts > 0`) rather than continuous.
    pub fn is_sampled(&self) -> bool {
        self.ts > 0.0
    }
}

/// The part of the adaptation's rates the anti-windup lets through at an
/// actuator force `magnitude` (|F_in| as the law computes it, N, before
/// saturation) under the limit `f_max` (N): 0 at the limit and beyond, 1
/// below `(1 − ANTI_WINDUP_RAMP) f_max`, linear between. A switch at
/// `f_max` would make the right-hand side jump where the adaptation itself
/// brings the law's force back under the limit, and the loop then slides
/// along it (Filippov's sliding mode), which the integrator can only
/// chatter through; the ramp is that sliding's continuous approximation.
#[inline]
pub fn anti_windup_share(magnitude: f64, f_max: f64) -> f64 {
    // An unbounded actuator (f_max = ∞) never saturates: all of it.
    if magnitude <= (1.0 - ANTI_WINDUP_RAMP) * f_max {
        1.0
    } else {
        ((f_max - magnitude) / (ANTI_WINDUP_RAMP * f_max)).clamp(0.0, 1.0)
    }
}

/// The width of [`anti_windup_share`]'s ramp, as a fraction of `f_max`.
pub const ANTI_WINDUP_RAMP: f64 = 0.01;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_anti_windup_passes_all_below_its_ramp_and_nothing_at_the_limit() {
        assert_eq!(anti_windup_share(0.98, 1.0), 1.0);
        assert_eq!(anti_windup_share(1.0, 1.0), 0.0);
        assert_eq!(anti_windup_share(7.0, 1.0), 0.0);
        assert!((anti_windup_share(0.995, 1.0) - 0.5).abs() < 1e-9);
        assert_eq!(anti_windup_share(1e300, f64::INFINITY), 1.0);
    }
}
