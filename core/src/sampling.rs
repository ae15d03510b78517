//! The controller on a real computer, what the paper's continuous-time
//! proof assumes away: a sample period with a zero-order hold and an
//! optional one-sample computation delay, Gaussian measurement noise (or
//! the velocity from a backward difference of measured positions), and a
//! saturating actuator.
//!
//! At each sample instant `t_k = k·T_s` (a time event of the driver) the
//! controller measures `x`, `ẋ`, integrates its adaptation laws (22), (23)
//! over the period by forward Euler, `θ_k = θ_{k−1} + T_s θ̇(meas_k, θ_{k−1})`
//! (`k̂_e` then projected), computes `F_in` (6) from the measurement and
//! `θ_k`, saturates it, and holds it until the next instant (or applies it
//! one sample later with `delay_samples = 1`; 0 N before the first). With
//! `anti_windup = 1` the update is skipped when the force the robot got
//! over the period just ended was at `f_max` (the continuous loop's freeze,
//! [`anti_windup_share`], of that force).
//!
//! The noise is drawn from ChaCha8 seeded by `seed` (`rand_chacha`, whose
//! stream is specified and the same on every platform) through
//! `rand_distr`'s standard normal: one draw for `x` and one for `ẋ` at every
//! sample, whatever the standard deviations, so zero noise is the noiseless
//! run bit for bit and a seed gives the same run natively and in wasm.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::controller::{AdaptiveImpedance, Estimates, Measurement};
use crate::implementation::{anti_windup_share, Implementation, Velocity};

/// The sampled controller's memory between instants.
#[derive(Debug, Clone)]
pub struct Sampler {
    ts: f64,
    delayed: bool,
    noise_x: f64,
    noise_v: f64,
    velocity: Velocity,
    f_max: f64,
    anti_windup: bool,
    rng: ChaCha8Rng,
    /// The last measured position (backward difference), m.
    previous_x: Option<f64>,
    /// The force computed at the last instant, applied at this one (delay), N.
    pending: f64,
    /// The force applied since the last instant, N.
    applied: f64,
}

impl Sampler {
    /// The sampler of `implementation`, `None` for a continuous controller.
    pub fn new(implementation: &Implementation) -> Option<Sampler> {
        implementation.is_sampled().then(|| Sampler {
            ts: implementation.ts,
            delayed: implementation.delay_samples >= 1.0,
            noise_x: implementation.noise_x,
            noise_v: implementation.noise_v,
            velocity: implementation.velocity,
            f_max: implementation.saturation(),
            anti_windup: implementation.freezes_when_saturated(),
            rng: ChaCha8Rng::seed_from_u64(implementation.seed as u64),
            previous_x: None,
            pending: 0.0,
            applied: 0.0,
        })
    }

    /// Sample period, s.
    pub fn period(&self) -> f64 {
        self.ts
    }

    /// One sample instant at time `t` (s) with the true state `y =
    /// [x, ẋ, k̂_e, b̂_e]`: updates the estimates in `y` (forward Euler of
    /// (22), (23) over the period, `k̂_e` projected) and returns the actuator
    /// force to hold until the next instant, N.
    pub fn sample(&mut self, controller: &AdaptiveImpedance, t: f64, y: &mut [f64; 4]) -> f64 {
        let x_noise: f64 = StandardNormal.sample(&mut self.rng);
        let v_noise: f64 = StandardNormal.sample(&mut self.rng);
        let x = y[0] + self.noise_x * x_noise;
        let v = match self.velocity {
            Velocity::Measured => y[1] + self.noise_v * v_noise,
            Velocity::Difference => self.previous_x.map_or(0.0, |p| (x - p) / self.ts),
        };
        self.previous_x = Some(x);
        let measurement = Measurement { t, x, v };
        // The first instant has no past period to integrate over. With
        // anti-windup a period spent at the actuator's limit is not
        // integrated (the continuous loop's share of the rates, of the
        // force the robot got over it).
        let share = if self.anti_windup {
            anti_windup_share(self.applied.abs(), self.f_max)
        } else {
            1.0
        };
        if t > 0.0 && share > 0.0 {
            let law = controller.control(
                &measurement,
                &Estimates {
                    k_hat: y[2],
                    b_hat: y[3],
                },
            );
            y[2] = controller.project(y[2] + self.ts * share * law.k_hat_rate);
            y[3] += self.ts * share * law.b_hat_rate;
        }
        let computed = controller
            .control(
                &measurement,
                &Estimates {
                    k_hat: y[2],
                    b_hat: y[3],
                },
            )
            .f_in
            .clamp(-self.f_max, self.f_max);
        self.applied = if self.delayed {
            std::mem::replace(&mut self.pending, computed)
        } else {
            computed
        };
        self.applied
    }
}
