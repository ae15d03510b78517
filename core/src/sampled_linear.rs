//! The sampled loop linearised: the map from one sample instant to the
//! next of exactly what [`crate::sampling::Sampler`] implements, linearised
//! at the equilibrium, its spectral radius, and the longest sample period
//! for which it is below 1 (the sampled loop's stability limit).
//!
//! At an equilibrium `(x*, 0, k̂*, b̂*)` of the continuous loop the sampled
//! loop rests too: the held force is the continuous one and both laws'
//! rates are 0 there (σ = 0). Around it, one period is
//!
//! - at instant `k` the controller measures `x_k` and `ẋ_k` (the sensor),
//!   or `(x_k − x_{k−1})/T_s` (the backward difference);
//! - it integrates (22) by forward Euler, `k̂_k = k̂_{k−1} + T_s k̂̇(meas_k,
//!   k̂_{k−1})`, and computes `u_k = F_in(meas_k, k̂_k)` (6), which the
//!   actuator holds over `[t_k, t_{k+1})`, or, with `delay_samples = 1`,
//!   holds `u_{k−1}`;
//! - the robot and tissue (2), (3) move under the held force: linearised,
//!   `ṗ = A p + B u` with `p = (x, ẋ)`, whose exact flow over one period is
//!   the zero-order hold `p_{k+1} = Φ p_k + Γ a_k`, `Φ = exp(A T_s)`,
//!   `Γ = A⁻¹(Φ − I)B`: the matrix exponential, exact to rounding, where
//!   integrating the linear ODE would add its own truncation error to the
//!   limit found. In closed form for the 2 × 2 `A` (`exp_2x2`, checked
//!   against nalgebra's Padé `exp()` by the tests): nalgebra's, with an
//!   eigenvalue solver for the radius, cost the page's wasm 31 KB more.
//!
//! The spectral radius is Gelfand's `lim ‖Mᵏ‖^(1/k)` by repeated squaring
//! (checked against the eigenvalues by the tests).
//!
//! The partials of (6) and (22) are the analytic ones of
//! [`crate::linear::jacobian`] (the controller's row of `ẍ` less the
//! plant's own terms). `b̂_e` is left out of the state: at rest its law (23)
//! and its weight in (6) are both proportional to `ẋ = 0`, so its row and
//! column of the map are those of the identity (an eigenvalue exactly 1,
//! the rest line of the continuous loop's eigenvalue 0), coupled to
//! nothing. For the frozen-estimate controller `k̂_e` is a constant too.
//! The state is `(x, ẋ)`, then `k̂_e` (adaptive), `x_{k−1}` (backward
//! difference), `u_{k−1}` (delay).

use nalgebra::SMatrix;

use crate::driver::SimConfig;
use crate::error::Error;
use crate::implementation::{Implementation, Velocity};
use crate::linear::{self, jacobian, linearise, Linearisation};
use crate::metrics::Metrics;
use crate::params::Params;
use crate::plant::{ClosedLoop, State};
use crate::schema;
use crate::setpoint::{Setpoint, Shape};
use crate::tissue::{Tissue, TissueKind};

/// Squarings in [`SampledLoop::spectral_radius`]: `‖M^(2⁴⁰)‖`.
const SQUARINGS: i32 = 40;

/// The largest state of the map: `(x, ẋ, k̂_e, x_{k−1}, u_{k−1})`.
pub const MAX_STATE: usize = 5;

/// A map of the state.
pub type Square = SMatrix<f64, MAX_STATE, MAX_STATE>;

/// The partials at the equilibrium that the map is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledLoop {
    /// `A` of the linearised plant `ṗ = A p + B u`, `p = (x, ẋ)`, 1/s and 1/s².
    plant: [[f64; 2]; 2],
    /// `B`, 1/kg.
    input: f64,
    /// `∂F_in/∂(x, ẋ, k̂_e)` of (6), measured `x`, `ẋ`: N/m, N·s/m, mⁿ.
    force: [f64; 3],
    /// `∂k̂̇_e/∂(x, ẋ, k̂_e)` of (22); `None` for frozen estimates.
    adaptation: Option<[f64; 3]>,
    /// Velocity from the sensor or the backward difference.
    velocity: Velocity,
    /// `u_{k−1}` applied instead of `u_k`.
    delayed: bool,
}

/// `∂F_e/∂x` and `∂F_e/∂ẋ` of the tissue (eqs. 2, 1) at `x` (in contact), `ẋ`.
fn contact_partials(tissue: &Tissue, x: f64, v: f64) -> (f64, f64) {
    let depth = x - tissue.x_e;
    match tissue.kind {
        TissueKind::HuntCrossley => (
            tissue.n * depth.powf(tissue.n - 1.0) * (tissue.k_e + tissue.b_e * v),
            tissue.b_e * depth.powf(tissue.n),
        ),
        TissueKind::KelvinVoigt => (tissue.k_e, tissue.b_e),
    }
}

/// `exp(A t)` of a real 2 × 2 matrix in closed form (Cayley–Hamilton):
/// `e^{τt} (c I + s (A − τ I))` with `τ = tr A / 2`, `q = τ² − det A` and
/// `c, s = cosh(√q t), sinh(√q t)/√q` (`cos`, `sin` of `√−q` for `q < 0`;
/// `sinh x / x`'s series near 0). Exact to rounding, as nalgebra's Padé
/// `exp()` is (the tests compare them), and a few lines where that cost
/// the page's wasm tens of KB.
fn exp_2x2(a: [[f64; 2]; 2], t: f64) -> [[f64; 2]; 2] {
    let tau = 0.5 * (a[0][0] + a[1][1]);
    let q = tau * tau - (a[0][0] * a[1][1] - a[0][1] * a[1][0]);
    let root = q.abs().sqrt();
    let x = root * t;
    // sinh(x)/x or sin(x)/x, by its series where dividing loses digits.
    let (c, s_over_t) = if x < 1e-4 {
        let sign = q.signum();
        (1.0 + sign * x * x / 2.0, 1.0 + sign * x * x / 6.0)
    } else if q > 0.0 {
        // cosh and sinh by exp: the page's wasm has exp already.
        let (up, down) = (x.exp(), (-x).exp());
        (0.5 * (up + down), 0.5 * (up - down) / x)
    } else {
        (x.cos(), x.sin() / x)
    };
    let s = s_over_t * t;
    let scale = (tau * t).exp();
    [
        [scale * (c + s * (a[0][0] - tau)), scale * s * a[0][1]],
        [scale * s * a[1][0], scale * (c + s * (a[1][1] - tau))],
    ]
}

impl SampledLoop {
    /// The sampled loop of `system` with `implementation`'s velocity source
    /// and delay, linearised at the equilibrium `state` (where
    /// [`jacobian`] holds: in contact, `k̂_e` inside its interval, a
    /// constant set-point).
    pub fn at(
        system: &ClosedLoop,
        state: &State,
        implementation: &Implementation,
    ) -> Result<SampledLoop, Error> {
        let rows = jacobian(system, state)?;
        let plant = &system.plant;
        let (f_e_x, f_e_v) = contact_partials(&plant.tissue, state.x, state.v);
        // The row of ẍ is (F_in − F_e − b ẋ)/m (eq. 3): F_in's partials are
        // what is left once the plant's own terms are put back.
        let force = [
            plant.m * rows[1][0] + f_e_x,
            plant.m * rows[1][1] + f_e_v + plant.b,
            plant.m * rows[1][2],
        ];
        Ok(SampledLoop {
            plant: [[0.0, 1.0], [-f_e_x / plant.m, -(f_e_v + plant.b) / plant.m]],
            input: 1.0 / plant.m,
            force,
            adaptation: system
                .controller
                .adaptation()
                .map(|_| [rows[2][0], rows[2][1], rows[2][2]]),
            velocity: implementation.velocity,
            delayed: implementation.delay_samples >= 1.0,
        })
    }

    /// `(Φ, Γ)` of the zero-order hold over `ts` (s): `Φ = exp(A ts)`,
    /// `Γ = ∫₀^ts exp(A s) ds B = A⁻¹ (Φ − I) B` (A is invertible in
    /// contact: `det A = ∂F_e/∂x / m > 0`).
    fn hold(&self, ts: f64) -> ([[f64; 2]; 2], [f64; 2]) {
        let a = self.plant;
        let phi = exp_2x2(a, ts);
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        // (Φ − I) B with B = (0, input), then A⁻¹ by the adjugate.
        let (p, q) = (phi[0][1] * self.input, (phi[1][1] - 1.0) * self.input);
        let gamma = [
            (a[1][1] * p - a[0][1] * q) / det,
            (-a[1][0] * p + a[0][0] * q) / det,
        ];
        (phi, gamma)
    }

    /// The map `z_{k+1} = M z_k` from just before one instant to just
    /// before the next, sample period `ts` (s), with the state `z` of the
    /// module's documentation; rows and columns past its size are 0.
    pub fn map(&self, ts: f64) -> Square {
        type Row = [f64; MAX_STATE];
        let adaptive = self.adaptation.is_some();
        let difference = self.velocity == Velocity::Difference;
        let k_at = 2;
        let previous_x_at = k_at + usize::from(adaptive);
        let previous_u_at = previous_x_at + usize::from(difference);
        let unit = |i: usize| {
            let mut row = [0.0; MAX_STATE];
            row[i] = 1.0;
            row
        };
        let combine = |terms: &[(f64, Row)]| -> Row {
            std::array::from_fn(|j| terms.iter().map(|(c, row)| c * row[j]).sum())
        };
        // What the controller measures at the instant, as rows over z.
        let x = unit(0);
        let v = if difference {
            combine(&[(1.0 / ts, x), (-1.0 / ts, unit(previous_x_at))])
        } else {
            unit(1)
        };
        // k̂_k by forward Euler from k̂_{k−1} (constant when frozen).
        let k_hat = match self.adaptation {
            Some([r_x, r_v, r_k]) => {
                let before = unit(k_at);
                combine(&[
                    (1.0, before),
                    (ts * r_x, x),
                    (ts * r_v, v),
                    (ts * r_k, before),
                ])
            }
            None => [0.0; MAX_STATE],
        };
        let [f_x, f_v, f_k] = self.force;
        let u = combine(&[(f_x, x), (f_v, v), (f_k, k_hat)]);
        let applied = if self.delayed { unit(previous_u_at) } else { u };
        let (phi, gamma) = self.hold(ts);
        let mut rows = [[0.0; MAX_STATE]; MAX_STATE];
        rows[0] = combine(&[(phi[0][0], x), (phi[0][1], unit(1)), (gamma[0], applied)]);
        rows[1] = combine(&[(phi[1][0], x), (phi[1][1], unit(1)), (gamma[1], applied)]);
        if adaptive {
            rows[k_at] = k_hat;
        }
        if difference {
            rows[previous_x_at] = x;
        }
        if self.delayed {
            rows[previous_u_at] = u;
        }
        SMatrix::from_fn(|i, j| rows[i][j])
    }

    /// The eigenvalues of [`Self::map`] at `ts` (s); past the state's
    /// size they are 0 (its rows and columns there are). For the tests:
    /// [`Self::spectral_radius`] needs no Schur decomposition.
    #[cfg(test)]
    fn eigenvalues(&self, ts: f64) -> [nalgebra::Complex<f64>; MAX_STATE] {
        self.map(ts).complex_eigenvalues().into()
    }

    /// Largest eigenvalue magnitude of [`Self::map`] at `ts` (s), below 1
    /// where the sampled loop is locally stable: Gelfand's formula,
    /// `ρ = lim ‖Mᵏ‖^(1/k)`, at `k = 2⁴⁰` by squaring (rescaled at each
    /// square; the `k`-th root of the constant in `‖Mᵏ‖ ≈ C ρᵏ` is within
    /// 1e-10 of 1 there). A few multiplications of 5 × 5 matrices, where an
    /// eigenvalue solver cost the page's wasm a Schur decomposition.
    pub fn spectral_radius(&self, ts: f64) -> f64 {
        let mut power = self.map(ts);
        // ln of what was divided out of M^(2^j) so far.
        let mut log_scale = 0.0;
        for _ in 0..SQUARINGS {
            let norm = power.norm();
            if norm == 0.0 {
                return 0.0;
            }
            log_scale = 2.0 * (log_scale + norm.ln());
            power /= norm;
            power = power * power;
        }
        let norm = power.norm();
        if norm == 0.0 {
            return 0.0;
        }
        ((log_scale + norm.ln()) / 2f64.powi(SQUARINGS)).exp()
    }

    /// The longest sample period from [`Implementation::MIN_TS`] up to
    /// `ts` allowed (the schema's 1 s) at which the map is still stable:
    /// the first crossing of a spectral radius of 1, bracketed on a
    /// geometric grid of [`SCAN_STEP`] and bisected to 1e-6 relative (an
    /// unstable window narrower than one grid step could be missed).
    pub fn stability_limit(&self) -> StabilityLimit {
        let stable = |ts: f64| self.spectral_radius(ts) < 1.0;
        let mut low = Implementation::MIN_TS;
        if !stable(low) {
            return StabilityLimit::Never;
        }
        let longest = schema::spec("ts").map_or(1.0, |spec| spec.max);
        let mut high = low;
        loop {
            high = (high * SCAN_STEP).min(longest);
            if !stable(high) {
                break;
            }
            if high >= longest {
                return StabilityLimit::Always(longest);
            }
            low = high;
        }
        while high - low > 1e-6 * high {
            let middle = 0.5 * (low + high);
            if stable(middle) {
                low = middle;
            } else {
                high = middle;
            }
        }
        StabilityLimit::At(low)
    }
}

/// The ratio of one sample period to the next when [`SampledLoop::stability_limit`]
/// looks for the first unstable one: 29 steps from 1e-5 to 1 s, then 20
/// of bisection, 4 µs each (the page finds the limit at each input).
pub const SCAN_STEP: f64 = 1.5;

/// Where the sampled loop stops being stable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StabilityLimit {
    /// Stable for every `T_s` up to this one, s, and unstable just past it.
    At(f64),
    /// Stable for every `T_s` allowed, up to this one, s.
    Always(f64),
    /// Unstable even at the shortest `T_s` allowed (the continuous loop
    /// is not stable there).
    Never,
}

impl StabilityLimit {
    /// The limit, s, when there is one in the allowed range.
    pub fn value(self) -> Option<f64> {
        match self {
            StabilityLimit::At(ts) => Some(ts),
            _ => None,
        }
    }

    /// True when the sampled loop is stable at `ts` (s) by this limit.
    pub fn allows(self, ts: f64) -> bool {
        match self {
            StabilityLimit::At(limit) => ts <= limit,
            StabilityLimit::Always(_) => true,
            StabilityLimit::Never => false,
        }
    }
}

/// What [`sampled_stability`] finds.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledStability {
    /// The continuous loop linearised where its run ends.
    pub linearisation: Linearisation,
    /// The sampled loop's stability limit there.
    pub limit: StabilityLimit,
    /// The map's spectral radius at the run's `ts`; `None` for `ts = 0`.
    pub spectral_radius: Option<f64>,
}

/// `params` with its sample period set to 0: the continuous loop whose
/// equilibrium the sampled one shares.
fn continuous(params: &Params) -> Params {
    let mut continuous = params.clone();
    continuous.implementation.ts = 0.0;
    continuous
}

/// Runs the continuous controller of `params` (`ts` set to 0; a sampled
/// run past its limit has no equilibrium to end near), linearises where it
/// ends ([`linearise`]) and linearises the sampled loop of `params`'
/// implementation there; also returns the continuous run's metrics.
pub fn sampled_stability(
    params: &Params,
    config: &SimConfig,
) -> Result<(SampledStability, Metrics), Error> {
    let continuous = continuous(params);
    let (linearisation, metrics) = linearise(&continuous, config)?;
    let sampled = sampled_loop_at(&continuous, config, &linearisation)?;
    let ts = params.implementation.ts;
    Ok((
        SampledStability {
            limit: sampled.stability_limit(),
            spectral_radius: (ts > 0.0).then(|| sampled.spectral_radius(ts)),
            linearisation,
        },
        metrics,
    ))
}

/// The sampled loop's stability limit of `params` (its `ts` aside) at the
/// equilibrium near `final_state`, where a continuous run of it ends, for
/// the set-point `f_d` (N) held ([`linear::linearise_at`]): what the page
/// finds from the run it shows when that run is continuous.
pub fn stability_limit_near(
    params: &Params,
    config: &SimConfig,
    final_state: State,
    f_d: f64,
) -> Result<StabilityLimit, Error> {
    let continuous = continuous(params);
    let linearisation = linear::linearise_at(&continuous, config, final_state, f_d)?;
    Ok(sampled_loop_at(&continuous, config, &linearisation)?.stability_limit())
}

/// The sampled loop of `params` (its implementation's velocity source and
/// delay) at the equilibrium `linearisation` found for it.
pub fn sampled_loop_at(
    params: &Params,
    config: &SimConfig,
    linearisation: &Linearisation,
) -> Result<SampledLoop, Error> {
    let mut frozen = continuous(params);
    frozen.setpoint = Setpoint {
        shape: Shape::Constant,
        f_d: linearisation.f_d,
        ..params.setpoint
    };
    let system = ClosedLoop::new(&frozen, config.controller, config.tissue);
    SampledLoop::at(&system, &linearisation.equilibrium, &params.implementation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::poles;
    use crate::params::Preset;

    fn trial_b() -> (SampledLoop, Linearisation) {
        let params = Params::preset(Preset::TrialB);
        let config = SimConfig::default();
        let (found, _) = linearise(&params, &config).unwrap();
        let sampled = sampled_loop_at(&params, &config, &found).unwrap();
        (sampled, found)
    }

    #[test]
    fn a_short_period_maps_each_continuous_pole_to_its_exponential() {
        // As T_s → 0 the map is I + T_s J + O(T_s²) on (x, ẋ, k̂_e): its
        // eigenvalues are e^{λ T_s} of the continuous poles (less b̂_e's 0).
        // The O(T_s²) term holds the update of k̂_e before F_in is
        // computed, large here (∂k̂̇_e/∂x is 4e5): 1e-8 s makes it small.
        let (sampled, found) = trial_b();
        let ts = 1e-8;
        let mut discrete: Vec<(f64, f64)> = sampled
            .eigenvalues(ts)
            .iter()
            // The padding past (x, ẋ, k̂_e) is 0; these are near 1.
            .filter(|z| z.norm() > 0.5)
            .map(|z| (z.ln().re / ts, z.ln().im / ts))
            .collect();
        discrete.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1)));
        let continuous: Vec<_> = poles(&found.jacobian)
            .into_iter()
            .filter(|p| p.re.hypot(p.im) > 1e-6)
            .collect();
        assert_eq!(discrete.len(), continuous.len());
        for ((re, im), pole) in discrete.iter().zip(&continuous) {
            let scale = pole.re.hypot(pole.im);
            assert!(
                (re - pole.re).abs() < 1e-3 * scale && (im - pole.im).abs() < 1e-3 * scale,
                "discrete {re} + {im}i, continuous {pole:?}"
            );
        }
    }

    #[test]
    fn the_closed_form_exponential_is_nalgebras() {
        // Real, complex and nearly repeated eigenvalues, short and long t.
        for (a, t) in [
            ([[0.0, 1.0], [-961.5, -2.1]], 3e-3),
            ([[0.0, 1.0], [-4.0, -5.0]], 0.7),
            ([[0.0, 1.0], [-1.0, -2.0 - 1e-9]], 2.0),
            ([[0.0, 1.0], [-961.5, -2.1]], 1e-9),
        ] {
            let ours = exp_2x2(a, t);
            let theirs = (nalgebra::Matrix2::new(a[0][0], a[0][1], a[1][0], a[1][1]) * t).exp();
            for i in 0..2 {
                for j in 0..2 {
                    let scale = theirs.norm();
                    assert!(
                        (ours[i][j] - theirs[(i, j)]).abs() <= 1e-12 * scale,
                        "{a:?} at {t}: {ours:?} against {theirs}"
                    );
                }
            }
        }
    }

    #[test]
    fn gelfands_radius_is_the_largest_eigenvalue_magnitude() {
        let (sampled, _) = trial_b();
        for variant in [
            sampled,
            SampledLoop {
                delayed: true,
                velocity: Velocity::Difference,
                ..sampled
            },
        ] {
            for ts in [1e-4, 1e-3, 2.8e-3, 2.9e-3, 1e-2] {
                let largest = variant
                    .eigenvalues(ts)
                    .iter()
                    .map(|z| z.norm())
                    .fold(0.0, f64::max);
                let radius = variant.spectral_radius(ts);
                assert!(
                    (radius - largest).abs() <= 1e-9 * largest,
                    "ts {ts}: {radius} against {largest}"
                );
            }
        }
    }

    #[test]
    fn the_radius_crosses_one_at_the_limit() {
        let (sampled, _) = trial_b();
        let StabilityLimit::At(limit) = sampled.stability_limit() else {
            panic!("trial B has a limit")
        };
        assert!(sampled.spectral_radius(0.999 * limit) < 1.0);
        assert!(sampled.spectral_radius(1.001 * limit) > 1.0);
    }
}
