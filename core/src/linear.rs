//! The closed loop linearised at the equilibrium a run approaches: the
//! equilibrium (Newton from the run's final state), the Jacobian there
//! (analytic: the chain rule through eqs. 3, 5, 6, 9, 12, 22, 23, 28, 29,
//! checked against central differences of [`ClosedLoop::rates`] by the
//! tests) and its eigenvalues (nalgebra's real Schur decomposition).
//!
//! The equilibrium is not a point but a line: at rest `δ̇ = 0`, so the law
//! (23) of `b̂_e` is not excited and any `b̂_e` rests. `b̂_e` is held at its
//! final value, and the Jacobian has the eigenvalue 0 that belongs to it
//! (docs/model.md, "Linearised at the equilibrium").

use nalgebra::{Const, DimMin, Matrix2, Matrix4, SMatrix, SVector};

use crate::controller::ControllerKind;
use crate::driver::{run, SimConfig};
use crate::error::{rounded, Error, ParamError};
use crate::metrics::{Metrics, MetricsRecorder};
use crate::observer::{Observer, Point, StepView};
use crate::params::Params;
use crate::plant::{ClosedLoop, State};
use crate::setpoint::{Setpoint, Shape};
use crate::tissue::{Tissue, TissueKind};

/// One eigenvalue `re + i·im`, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pole {
    /// Real part, 1/s (negative: decays).
    pub re: f64,
    /// Imaginary part, rad/s.
    pub im: f64,
}

/// What [`linearise`] finds.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearisation {
    /// Set-point the equilibrium is for (`F_d` at the end of the run), N.
    pub f_d: f64,
    /// The run's final state, where Newton started.
    pub final_state: State,
    /// The equilibrium (`ẋ = 0`, `x = x_r`, `F_e = F_d`; `b̂_e` the final one).
    pub equilibrium: State,
    /// Newton iterations taken.
    pub newton_iterations: usize,
    /// `∂f/∂y` at the equilibrium, rows and columns `[x, ẋ, k̂_e, b̂_e]`.
    pub jacobian: [[f64; 4]; 4],
    /// The eigenvalues, sorted by real part (slowest first), conjugates
    /// with the positive imaginary part first: four for the adaptive
    /// controller, the robot's two for the frozen-estimate one.
    pub poles: Vec<Pole>,
}

impl Linearisation {
    /// See [`predicted_settling_time`].
    pub fn predicted_settling_time(&self) -> Option<f64> {
        predicted_settling_time(&self.poles)
    }
}

/// `4/|Re λ|` of the slowest pole whose real part is not zero (to `1e-9`
/// of the largest pole's magnitude), s: the local 2 % settling time a
/// linear system would have. `None` if no pole decays.
pub fn predicted_settling_time(poles: &[Pole]) -> Option<f64> {
    let scale = poles.iter().map(|p| p.re.hypot(p.im)).fold(0.0, f64::max);
    poles
        .iter()
        .filter(|p| p.re < -1e-9 * scale)
        .map(|p| -p.re)
        .fold(None, |slowest: Option<f64>, rate| {
            Some(slowest.map_or(rate, |s| s.min(rate)))
        })
        .map(|rate| 4.0 / rate)
}

/// A bound for a message: rounded, `∞` for none (as every other message).
fn bound(value: f64) -> String {
    if value == f64::INFINITY {
        "∞".to_string()
    } else {
        rounded(value)
    }
}

/// Where the closed loop's right-hand side is not smooth, so that it has
/// no Jacobian: see [`kink`].
enum Kink {
    /// Out of contact with the tissue or the controller's model of it.
    OutOfContact { x_e: f64 },
    /// `k̂_e` on a bound of its projection interval (`on_bound`) or outside it.
    Projection {
        on_bound: bool,
        k_min: f64,
        k_max: f64,
    },
    /// The contact law gives `F_e ≤ 0` (this value, N): clamped at 0.
    NoForce { f_e: f64 },
}

impl Kink {
    /// The message for a linearisation asked for at `state`.
    fn at(&self, state: &State) -> String {
        match self {
            Kink::OutOfContact { .. } => {
                format!(
                    "no linearisation at x = {} m: {}",
                    rounded(state.x),
                    self.place()
                )
            }
            Kink::Projection { .. } => format!(
                "no linearisation at k̂_e = {} N/mⁿ: {}",
                rounded(state.k_hat),
                self.place()
            ),
            Kink::NoForce { f_e } => format!(
                "no linearisation where F_e = {} N: {}",
                rounded(*f_e),
                self.place()
            ),
        }
    }

    /// What a Newton step that reached the kink did, without the iterate's
    /// value (it says nothing about the run).
    fn reached(&self) -> String {
        match self {
            Kink::OutOfContact { .. } => format!("took x {}", self.place()),
            Kink::Projection { .. } => format!("took k̂_e {}", self.place()),
            Kink::NoForce { .. } => format!("reached F_e ≤ 0 N, where {}", self.place()),
        }
    }

    /// Where the kink is.
    fn place(&self) -> String {
        match self {
            Kink::OutOfContact { x_e } => format!(
                "out of contact (x_e = {} m), where the right-hand side has a kink",
                rounded(*x_e)
            ),
            Kink::Projection {
                on_bound,
                k_min,
                k_max,
            } => format!(
                "{} its projection interval [{}, {}] N/mⁿ, where the adaptation law has a kink",
                if *on_bound {
                    "on a bound of"
                } else {
                    "outside"
                },
                bound(*k_min),
                bound(*k_max)
            ),
            Kink::NoForce { .. } => "the contact force is clamped at 0 there".to_string(),
        }
    }
}

/// The kink of the right-hand side at `state`, if it has one there.
fn kink(system: &ClosedLoop, state: &State) -> Option<Kink> {
    let controller = &system.controller;
    let tissue = &system.plant.tissue;
    if state.x <= tissue.x_e || state.x <= controller.x_e() {
        return Some(Kink::OutOfContact { x_e: tissue.x_e });
    }
    // The projection's kink matters only where k̂_e moves: frozen, it is a constant.
    let (k_min, k_max) = controller.k_hat_bounds();
    let k_hat = state.k_hat;
    if controller.adaptation().is_some() && !(k_min < k_hat && k_hat < k_max) {
        return Some(Kink::Projection {
            on_bound: k_hat == k_min || k_hat == k_max,
            k_min,
            k_max,
        });
    }
    let (f_e, _, _) = contact_force(tissue, state);
    (f_e <= 0.0).then_some(Kink::NoForce { f_e })
}

/// The plant's contact law, eqs. (2)/(4) or (1), in contact and before its
/// clamp: `F_e` and its partials in `x` and `ẋ`.
fn contact_force(tissue: &Tissue, state: &State) -> (f64, f64, f64) {
    let (depth, v) = (state.x - tissue.x_e, state.v);
    match tissue.kind {
        TissueKind::HuntCrossley => {
            let p = depth.powf(tissue.n);
            let p_x = tissue.n * depth.powf(tissue.n - 1.0);
            (
                p * (tissue.k_e + tissue.b_e * v),
                p_x * (tissue.k_e + tissue.b_e * v),
                tissue.b_e * p,
            )
        }
        TissueKind::KelvinVoigt => (tissue.k_e * depth + tissue.b_e * v, tissue.k_e, tissue.b_e),
    }
}

/// The analytic Jacobian `∂f/∂y` of the closed loop's right-hand side at
/// `state`, rows and columns `[x, ẋ, k̂_e, b̂_e]`, for a system with a
/// constant set-point and a state in contact with both the tissue and the
/// controller's model of it, `k̂_e` inside its projection interval (for
/// the adaptive controller) and `F_e > 0` (where the right-hand side is
/// smooth). For the frozen-estimate controller the rows of `k̂_e` and `b̂_e`
/// are zero.
pub fn jacobian(system: &ClosedLoop, state: &State) -> Result<[[f64; 4]; 4], Error> {
    let controller = &system.controller;
    let State { x, v, k_hat, b_hat } = *state;
    let outside = |what: String| Err(Error::from(ParamError::Inconsistent { what }));
    let Some(f_d) = controller.setpoint().constant_value() else {
        return outside(
            "no linearisation with a time-varying set-point: it has no equilibrium".into(),
        );
    };
    if let Some(kink) = kink(system, state) {
        return outside(kink.at(state));
    }
    let (_, f_e_x, f_e_v) = contact_force(&system.plant.tissue, state);
    // Controller's model: δ_c = x − x_ec, p = δ_cⁿ (eq. 5), F̂_e = p(k̂ + b̂ẋ).
    let n = controller.n();
    let depth_c = x - controller.x_e();
    let p = depth_c.powf(n);
    let p_x = n * depth_c.powf(n - 1.0);
    let gains = controller.gains();
    let (m_c, b_c) = controller.robot();
    // x_r = x_ec + r, r = (F_d/k̂)^(1/n) (eq. 28); ∂r/∂k̂ = −r/(n k̂).
    let r = (f_d / k_hat).powf(1.0 / n);
    let r_k = -r / (n * k_hat);
    let error = depth_c - r;
    // σ = M_t ẋ + B_t e (eq. 9); gradient over [x, ẋ, k̂, b̂].
    let sigma = gains.m_t * v + gains.b_t * error;
    let sigma_d = [gains.b_t, gains.m_t, -gains.b_t * r_k, 0.0];
    // Laws (22), (23): k̂̇ = −c_k σ p, b̂̇ = −c_b σ p ẋ.
    let (c_k, c_b) = controller.adaptation().map_or((0.0, 0.0), |a| {
        (gains.m_t / (m_c * a.alpha), gains.m_t / (m_c * a.beta))
    });
    let p_d = [p_x, 0.0, 0.0, 0.0];
    let v_d = [0.0, 1.0, 0.0, 0.0];
    let mut k_rate_d = [0.0; 4];
    let mut b_rate_d = [0.0; 4];
    for j in 0..4 {
        let sigma_p_d = sigma_d[j] * p + sigma * p_d[j];
        k_rate_d[j] = -c_k * sigma_p_d;
        b_rate_d[j] = -c_b * (sigma_p_d * v + sigma * p * v_d[j]);
    }
    let k_rate = -c_k * sigma * p;
    // Eq. (29) with Ḟ_d = 0: ẋ_r = g(k̂) k̂̇, g = −r/(n k̂),
    // g' = r (n + 1)/(n² k̂²).
    let g = -r / (n * k_hat);
    let g_k = r * (n + 1.0) / (n * n * k_hat * k_hat);
    // F_in = (m_c/M_t)(−B_t ė − K_t e + γ) + F̂_e + b_c ẋ with γ = −Kσ + K_t e
    // (eqs. 6, 12): K_t cancels; ė = ẋ − ẋ_r.
    let mass_ratio = m_c / gains.m_t;
    let f_e_hat_d = [p_x * (k_hat + b_hat * v), p * b_hat, p, p * v];
    let mut rows = [[0.0; 4]; 4];
    rows[0] = v_d;
    for j in 0..4 {
        let k_hat_d = if j == 2 { 1.0 } else { 0.0 };
        let x_r_rate_d = g_k * k_hat_d * k_rate + g * k_rate_d[j];
        let error_rate_d = v_d[j] - x_r_rate_d;
        let f_in_d = mass_ratio * (-gains.b_t * error_rate_d - gains.k * sigma_d[j])
            + f_e_hat_d[j]
            + b_c * v_d[j];
        let f_e_d = [f_e_x, f_e_v, 0.0, 0.0][j];
        // Robot, eq. (3): ẍ = (F_in − F_e − b ẋ)/m.
        rows[1][j] = (f_in_d - f_e_d - system.plant.b * v_d[j]) / system.plant.m;
        rows[2][j] = k_rate_d[j];
        rows[3][j] = b_rate_d[j];
    }
    Ok(rows)
}

/// Most Newton iterations before [`equilibrium`] gives up.
const NEWTON_ITERATIONS: usize = 50;

/// The equilibrium near `from` of `system`, whose set-point must be
/// constant: Newton on `(ẋ, ẍ, k̂̇_e) = 0` in `(x, ẋ, k̂_e)` with
/// `b̂_e` held (the rest line), using the analytic Jacobian. For the
/// frozen-estimate controller `k̂_e` is held too (its row of the Jacobian
/// is zero, so the 3 × 3 block would be singular by construction) and
/// Newton runs on `(ẋ, ẍ) = 0` in `(x, ẋ)`. Returns it and the iterations
/// taken.
pub fn equilibrium(system: &ClosedLoop, from: &State) -> Result<(State, usize), Error> {
    if system.controller.adaptation().is_none() {
        newton::<2>(system, from, "the robot's Jacobian")
    } else {
        newton::<3>(system, from, "the Jacobian")
    }
}

/// [`equilibrium`]'s Newton iteration in the first `N` of `(x, ẋ, k̂_e)`
/// (`jacobian_name` for its message).
fn newton<const N: usize>(
    system: &ClosedLoop,
    from: &State,
    jacobian_name: &str,
) -> Result<(State, usize), Error>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    // Every failure names the state the run reached (not an iterate of
    // Newton's, which may be far from anything the run did).
    let estimate = if N == 3 {
        format!(", k̂_e = {} N/mⁿ", rounded(from.k_hat))
    } else {
        String::new()
    };
    let near = format!(
        "no equilibrium found near the final state (x = {} m{estimate})",
        rounded(from.x)
    );
    let fail = |why: String| Error::from(ParamError::Inconsistent { what: why });
    let mut state = *from;
    let scale = [from.x.abs().max(1e-3), 1e-3, from.k_hat.abs().max(1e-6)];
    for iteration in 1..=NEWTON_ITERATIONS {
        if iteration > 1 {
            if let Some(kink) = kink(system, &state) {
                return Err(fail(format!(
                    "{near}: Newton's steps from it {}: has the run settled? (try a longer t_end)",
                    kink.reached()
                )));
            }
        }
        let (rate, _) = system.rates(0.0, &state);
        let rates = [rate.x, rate.v, rate.k_hat];
        let residual = SVector::<f64, N>::from_fn(|i, _| rates[i]);
        let full = jacobian(system, &state)?;
        let block = SMatrix::<f64, N, N>::from_fn(|i, j| full[i][j]);
        let step = block.lu().solve(&residual).ok_or_else(|| {
            let at = if iteration == 1 {
                "there"
            } else {
                "at a Newton step from it"
            };
            fail(format!("{near}: {jacobian_name} is singular {at}"))
        })?;
        for (i, value) in [&mut state.x, &mut state.v, &mut state.k_hat]
            .into_iter()
            .take(N)
            .enumerate()
        {
            *value -= step[i];
        }
        if (0..N).all(|i| (step[i] / scale[i]).abs() < 1e-13) {
            return Ok((state, iteration));
        }
        if ![state.x, state.v, state.k_hat][..N]
            .iter()
            .all(|v| v.is_finite())
        {
            break;
        }
    }
    Err(fail(format!(
        "{near} in {NEWTON_ITERATIONS} Newton steps: has the run settled? (try a longer t_end)"
    )))
}

/// Eigenvalues of the robot's 2 × 2 block `[x, ẋ]` of a Jacobian, sorted
/// as [`poles`] sorts: the poles of the frozen-estimate loop, whose
/// estimates are constants, not states.
pub fn robot_poles(jacobian: &[[f64; 4]; 4]) -> Vec<Pole> {
    let matrix = Matrix2::from_fn(|i, j| jacobian[i][j]);
    sorted(
        matrix
            .complex_eigenvalues()
            .iter()
            .map(|z| Pole { re: z.re, im: z.im })
            .collect(),
    )
}

/// `poles` slowest (largest real part) first, conjugate pairs positive
/// imaginary part first.
fn sorted(mut poles: Vec<Pole>) -> Vec<Pole> {
    poles.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    poles
}

/// Eigenvalues of a 4 × 4 Jacobian, sorted slowest (largest real part)
/// first, conjugate pairs positive imaginary part first.
pub fn poles(jacobian: &[[f64; 4]; 4]) -> Vec<Pole> {
    let matrix = Matrix4::from_fn(|i, j| jacobian[i][j]);
    sorted(
        matrix
            .complex_eigenvalues()
            .iter()
            .map(|z| Pole { re: z.re, im: z.im })
            .collect(),
    )
}

/// Keeps the final point of a run.
#[derive(Debug, Default)]
struct FinalState(Option<State>);

impl Observer for FinalState {
    fn start(&mut self, _system: &ClosedLoop, _first: &Point) -> std::ops::ControlFlow<()> {
        std::ops::ControlFlow::Continue(())
    }
    fn step(&mut self, _step: &StepView) -> std::ops::ControlFlow<()> {
        std::ops::ControlFlow::Continue(())
    }
    fn finish(&mut self, _system: &ClosedLoop, last: &Point) -> std::ops::ControlFlow<()> {
        self.0 = Some(State::from_array(&last.y));
        std::ops::ControlFlow::Continue(())
    }
}

/// Runs `params` to `t_end` and linearises near its final state
/// ([`linearise_at`]); also returns the run's metrics (its measured
/// settling time, beside the predicted one).
pub fn linearise(params: &Params, config: &SimConfig) -> Result<(Linearisation, Metrics), Error> {
    let mut last = FinalState::default();
    let mut metrics = MetricsRecorder::new();
    run(params, config, &mut [&mut last, &mut metrics])?;
    let Some(final_state) = last.0 else {
        unreachable!("a run that succeeded reports its final point")
    };
    let f_d = params.setpoint.value(params.t_end);
    Ok((
        linearise_at(params, config, final_state, f_d)?,
        metrics.metrics(),
    ))
}

/// Finds the equilibrium of `params` near `final_state` for the set-point
/// `f_d` (N) held constant (a moving set-point has no equilibrium: this is
/// the loop frozen at that instant), and linearises there.
pub fn linearise_at(
    params: &Params,
    config: &SimConfig,
    final_state: State,
    f_d: f64,
) -> Result<Linearisation, Error> {
    if params.implementation.is_sampled() {
        return Err(ParamError::Inconsistent {
            what: "no linearisation of a sampled controller here: these are the continuous controller's poles (set ts = 0)".into(),
        }
        .into());
    }
    let mut frozen = params.clone();
    frozen.setpoint = Setpoint {
        shape: Shape::Constant,
        f_d,
        ..params.setpoint
    };
    let system = ClosedLoop::new(&frozen, config.controller, config.tissue);
    let (equilibrium, newton_iterations) = equilibrium(&system, &final_state)?;
    let jacobian = jacobian(&system, &equilibrium)?;
    let poles = match config.controller {
        ControllerKind::Adaptive => poles(&jacobian),
        ControllerKind::Fixed => robot_poles(&jacobian),
    };
    Ok(Linearisation {
        f_d,
        final_state,
        equilibrium,
        newton_iterations,
        poles,
        jacobian,
    })
}
