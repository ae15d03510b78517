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

    /// Sampled-data (`ts > 0`) rather than continuous.
    pub fn is_sampled(&self) -> bool {
        self.ts > 0.0
    }
}
