//! Rodas4, the L-stable Rosenbrock method of order 4(3) with a dense output
//! of order 3, which `integrator::Dopri5` switches to where the
//! stability of Dormand–Prince, not its accuracy, limits the step: the
//! adaptation loop's ringing (poles −12.5 ± 634i at α = 1e-9, trial B)
//! holds Dormand–Prince to ~3 ms steps long after it has died out.
//!
//! # Source of the coefficients
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd
//! ed., §IV.7 (Rosenbrock methods, eq. 7.4' in the form `(1/(hγ) − J) u_i =
//! f(t + c_i h, y + Σ a_ij u_j) + Σ (c_ij/h) u_j + h d_i ∂f/∂t`), with the
//! coefficients and the dense output of Hairer's `rodas.f` (`RODCOE`,
//! `METH = 1`; `CONTRO`). Stiffly accurate: the 5th stage's input plus its
//! solve is the embedded 3rd-order solution, plus the 6th solve the 4th-order
//! one, so the 6th solve is the error estimate.
//!
//! The Jacobian is taken by central differences ([`jacobian`]): the closed
//! loop's right-hand side has a clamp, a projection and a sampled actuator,
//! and an analytic Jacobian would be a second copy of the law to keep in
//! step with the first. `rodas.f`'s forward differences (`N` evaluations
//! fewer) were measured first: on trial B at α = 1e-9 over 60 s their
//! Jacobian's error made Rodas4's error estimate larger, its steps smaller
//! and its hand-backs to Dormand–Prince more frequent (12 switches, 40,485
//! evaluations, against 1 and 35,538 with central differences).

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// `γ`, the diagonal of the method.
const GAMMA: f64 = 0.25;

const C2: f64 = 0.386;
const C3: f64 = 0.21;
const C4: f64 = 0.63;

const D1: f64 = 0.25;
const D2: f64 = -0.1043;
const D3: f64 = 0.1035;
const D4: f64 = -0.0362;

const A21: f64 = 1.544;
const A31: f64 = 0.946_678_528_081_582_6;
const A32: f64 = 0.255_701_169_898_328_4;
const A41: f64 = 3.314_825_187_068_521;
const A42: f64 = 2.896_124_015_972_201;
const A43: f64 = 0.998_641_913_997_781_7;
const A51: f64 = 1.221_224_509_226_641;
const A52: f64 = 6.019_134_481_288_629;
const A53: f64 = 12.537_083_329_320_87;
const A54: f64 = -0.687_886_036_105_895;

const C21: f64 = -5.6688;
const C31: f64 = -2.430_093_356_833_875;
const C32: f64 = -0.206_359_915_709_191_5;
const C41: f64 = -0.107_352_905_815_137_5;
const C42: f64 = -9.594_562_251_023_355;
const C43: f64 = -20.470_286_148_096_16;
const C51: f64 = 7.496_443_313_967_647;
const C52: f64 = -10.246_804_314_643_52;
const C53: f64 = -33.999_903_528_199_05;
const C54: f64 = 11.708_908_932_061_6;
const C61: f64 = 8.083_246_795_921_522;
const C62: f64 = -7.981_132_988_064_893;
const C63: f64 = -31.521_594_328_743_71;
const C64: f64 = 16.319_305_431_231_36;
const C65: f64 = -6.058_818_238_834_054;

// Dense output (rodas.f's D21…D35).
const H21: f64 = 10.126_235_083_445_86;
const H22: f64 = -7.487_995_877_610_167;
const H23: f64 = -34.800_918_615_557_47;
const H24: f64 = -7.992_771_707_568_823;
const H25: f64 = 1.025_137_723_295_662;
const H31: f64 = -0.676_280_339_280_125_3;
const H32: f64 = 6.087_714_651_680_015;
const H33: f64 = 16.430_843_208_924_78;
const H34: f64 = 24.767_225_114_183_86;
const H35: f64 = -6.594_389_125_716_872;

/// Right-hand-side evaluations of [`jacobian`].
pub(crate) const fn jacobian_evals(n: usize) -> usize {
    2 * n + 1
}

/// Evaluations of one [`attempt`] (stages 2 to 6; the first uses `f(t, y)`).
pub(crate) const ATTEMPT_EVALS: usize = 5;

/// `∂f/∂y` by central differences and `∂f/∂t` by a forward difference from
/// `f = f(t, y)` (the time may not go back past a set-point breakpoint),
/// with `rodas.f`'s increments `√(u·max(10⁻⁵, |z|))` (`u` the unit
/// roundoff), each rounded to the step actually taken: `2N + 1`
/// evaluations.
pub(crate) fn jacobian<const N: usize>(
    rhs: impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    f: &[f64; N],
) -> (SMatrix<f64, N, N>, [f64; N]) {
    let increment = |z: f64| {
        // Past |z| ≈ 1/u the square root is below z's last place; at least
        // two of its units keep the rounded step from vanishing.
        let delta = (f64::EPSILON * z.abs().max(1e-5))
            .sqrt()
            .max(2.0 * f64::EPSILON * z.abs());
        (z + delta) - z
    };
    let mut jac = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let delta = increment(y[j]);
        let mut shifted = *y;
        shifted[j] += delta;
        let column = rhs(t, &shifted);
        let mut back = *y;
        back[j] -= delta;
        let back_column = rhs(t, &back);
        for i in 0..N {
            jac[(i, j)] = (column[i] - back_column[i]) / (2.0 * delta);
        }
    }
    let delta_t = increment(t);
    let later = rhs(t + delta_t, y);
    let mut f_t = [0.0; N];
    for i in 0..N {
        f_t[i] = (later[i] - f[i]) / delta_t;
    }
    (jac, f_t)
}

/// One Rodas4 step of length `h` from `(t, y)`.
pub(crate) struct Attempt<const N: usize> {
    /// The 4th-order solution at `t + h`.
    pub y_new: [f64; N],
    /// The 4th-order minus the embedded 3rd-order solution.
    pub error: [f64; N],
    /// The dense output's two correction terms: `y(θ) = y + θ (y_new − y)
    /// + θ(1 − θ)(r3 + θ r4)` (`rodas.f`'s `CONTRO`).
    pub r3: [f64; N],
    pub r4: [f64; N],
}

/// `Σ c_j u_j` over the given terms.
#[inline]
fn combine<const N: usize>(terms: &[(f64, &SVector<f64, N>)]) -> SVector<f64, N> {
    let mut out = SVector::<f64, N>::zeros();
    for (c, u) in terms {
        out.axpy(*c, u, 1.0);
    }
    out
}

/// One attempt of length `h` from `(t, y)` with `f = f(t, y)` (`rhs` the
/// right-hand side `f`) and the [`jacobian`] there (eq. 7.4' of
/// Hairer–Wanner II §IV.7 with `rodas.f`'s coefficients); `None` if
/// `1/(hγ) − J` is singular. Five evaluations, at
/// `t_new` for the last two stages (`t + h`, or exactly the stop time).
pub(crate) fn attempt<const N: usize>(
    rhs: impl Fn(f64, &[f64; N]) -> [f64; N],
    (t, t_new, h): (f64, f64, f64),
    y: &[f64; N],
    f: &[f64; N],
    (jac, f_t): &(SMatrix<f64, N, N>, [f64; N]),
) -> Option<Attempt<N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let matrix = SMatrix::<f64, N, N>::identity() * (1.0 / (h * GAMMA)) - jac;
    let lu = matrix.lu();
    if !lu.is_invertible() {
        return None;
    }
    let y0 = SVector::<f64, N>::from(*y);
    let f_t = SVector::<f64, N>::from(*f_t);
    let inv_h = 1.0 / h;
    // u_i = (1/(hγ) − J)⁻¹ (f_i + Σ (c_ij/h) u_j + h d_i f_t).
    let solve = |rate: [f64; N], coupling: SVector<f64, N>, d: f64| {
        let right = SVector::<f64, N>::from(rate) + coupling * inv_h + f_t * (h * d);
        lu.solve(&right)
    };
    let at = |v: SVector<f64, N>| -> [f64; N] { v.into() };
    let u1 = solve(*f, SVector::zeros(), D1)?;
    let y2 = y0 + u1 * A21;
    let u2 = solve(rhs(t + C2 * h, &at(y2)), u1 * C21, D2)?;
    let y3 = y0 + combine(&[(A31, &u1), (A32, &u2)]);
    let u3 = solve(
        rhs(t + C3 * h, &at(y3)),
        combine(&[(C31, &u1), (C32, &u2)]),
        D3,
    )?;
    let y4 = y0 + combine(&[(A41, &u1), (A42, &u2), (A43, &u3)]);
    let u4 = solve(
        rhs(t + C4 * h, &at(y4)),
        combine(&[(C41, &u1), (C42, &u2), (C43, &u3)]),
        D4,
    )?;
    let y5 = y0 + combine(&[(A51, &u1), (A52, &u2), (A53, &u3), (A54, &u4)]);
    let u5 = solve(
        rhs(t_new, &at(y5)),
        combine(&[(C51, &u1), (C52, &u2), (C53, &u3), (C54, &u4)]),
        0.0,
    )?;
    let embedded = y5 + u5;
    let u6 = solve(
        rhs(t_new, &at(embedded)),
        combine(&[(C61, &u1), (C62, &u2), (C63, &u3), (C64, &u4), (C65, &u5)]),
        0.0,
    )?;
    let r3 = combine(&[(H21, &u1), (H22, &u2), (H23, &u3), (H24, &u4), (H25, &u5)]);
    let r4 = combine(&[(H31, &u1), (H32, &u2), (H33, &u3), (H34, &u4), (H35, &u5)]);
    Some(Attempt {
        y_new: at(embedded + u6),
        error: at(u6),
        r3: at(r3),
        r4: at(r4),
    })
}
