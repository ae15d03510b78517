//! Tissue contact models: Hunt–Crossley (eqs. 2/4) and Kelvin–Voigt (eq. 1).

use crate::power::{Power, Raise};

/// Which contact law the simulated tissue follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TissueKind {
    /// `F_e = k_e δⁿ + b_e δⁿ δ̇`, eqs. (2)/(4): the paper's model.
    #[default]
    HuntCrossley,
    /// `F_e = k_e δ + b_e δ̇`, eq. (1): linear, for comparison. The controller
    /// still assumes Hunt–Crossley with its `n`, so this is a model
    /// mismatch: force tracking survives (σ → 0 forces `F̂_e → F_e = F_d`), but
    /// `k̂_e` converges to whatever makes `k̂_e δⁿ = k_e δ`, not to `k_e`
    /// (see [`Tissue::identifiable`]).
    KelvinVoigt,
}

impl TissueKind {
    /// Parses `hunt-crossley` or `kelvin-voigt`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "hunt-crossley" => Some(TissueKind::HuntCrossley),
            "kelvin-voigt" => Some(TissueKind::KelvinVoigt),
            _ => None,
        }
    }

    /// The name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            TissueKind::HuntCrossley => "hunt-crossley",
            TissueKind::KelvinVoigt => "kelvin-voigt",
        }
    }
}

/// Deformation of the tissue, eq. (5), for one boundary `x_e` and exponent `n`
/// (the plant's true ones, or the controller's assumed ones).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deformation {
    /// `δ = x − x_e` in contact (`x > x_e`), else 0; m. (The paper prints
    /// `x > 0`; `x > x_e` is meant, docs/model.md.)
    pub depth: f64,
    /// `δ̇ = ẋ` in contact, else 0; m/s.
    pub rate: f64,
    /// `δⁿ`, mⁿ: computed once, used by the tissue, the estimate `F̂_e` and
    /// both adaptation laws when they share `x_e` and `n`.
    pub depth_pow_n: f64,
}

impl Deformation {
    /// Eq. (5) from position `x` (m), velocity `v` (m/s), boundary `x_e` (m)
    /// and exponent `n` (1 ≤ n ≤ 2).
    #[inline]
    pub fn new(x: f64, v: f64, x_e: f64, n: f64) -> Self {
        Deformation::with_power(x, v, x_e, &Power::new(n))
    }

    /// Eq. (5) with `δⁿ` from a precomputed [`Power`] (what the closed loop
    /// uses: made once per run, ~1.5× faster than `powf` natively and ~5×
    /// in wasm, within 0.52 ulp).
    #[inline]
    pub fn with_power(x: f64, v: f64, x_e: f64, n: &Power) -> Self {
        Deformation::with_pow(x, v, x_e, n)
    }

    /// Eq. (5) from position `x` (m), velocity `v` (m/s) and boundary `x_e`
    /// (m), with `δⁿ` computed by `pow_n` from `δ` (m) (for the rows of a
    /// trace, an [`AnchoredPower`](crate::power::AnchoredPower)).
    #[inline(always)]
    pub fn with_pow(x: f64, v: f64, x_e: f64, mut pow_n: impl Raise) -> Self {
        if x > x_e {
            let depth = x - x_e;
            Deformation {
                depth,
                rate: v,
                depth_pow_n: pow_n.raise(depth),
            }
        } else {
            Deformation {
                depth: 0.0,
                rate: 0.0,
                depth_pow_n: 0.0,
            }
        }
    }

    /// True when the robot is pressing into the tissue.
    #[inline]
    pub fn in_contact(&self) -> bool {
        self.depth > 0.0
    }
}

/// The simulated tissue: its law and its true parameters (unknown to the
/// controller, except where the paper assumes `n` and `x_e` known: the
/// controller has its own copies of those, see `controller::RobotModel`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tissue {
    /// Contact law.
    pub kind: TissueKind,
    /// Stiffness `k_e`, N/mⁿ (N/m for Kelvin–Voigt).
    pub k_e: f64,
    /// Damping `b_e`, N·s/mⁿ⁺¹ (N·s/m for Kelvin–Voigt).
    pub b_e: f64,
    /// Hertzian exponent `n`, eq. (2) (unused by Kelvin–Voigt).
    pub n: f64,
    /// Boundary `x_e`, m, eq. (5).
    pub x_e: f64,
    /// `δ ↦ δⁿ`, precomputed for `n` ([`Tissue::new`]).
    power_n: Power,
}

impl Tissue {
    /// The tissue of a law and its parameters: stiffness `k_e` (N/mⁿ),
    /// damping `b_e` (N·s/mⁿ⁺¹), exponent `n` (1 ≤ n ≤ 2), boundary `x_e` (m).
    pub fn new(kind: TissueKind, k_e: f64, b_e: f64, n: f64, x_e: f64) -> Self {
        Tissue {
            kind,
            k_e,
            b_e,
            n,
            x_e,
            power_n: Power::new(n),
        }
    }

    /// `δ ↦ δⁿ` for the tissue's `n` (eq. 2; `δ` in m, `δⁿ` in mⁿ).
    pub fn depth_power(&self) -> &Power {
        &self.power_n
    }

    /// The tissue's deformation (5) at position `x` (m) and velocity `v` (m/s).
    #[inline]
    pub fn deform(&self, x: f64, v: f64) -> Deformation {
        Deformation::with_power(x, v, self.x_e, &self.power_n)
    }

    /// Contact force `F_e`, N, eq. (2)/(4) or eq. (1), for a deformation of
    /// this tissue.
    ///
    /// Never negative: like every trusted contact library (Drake, Simbody,
    /// RigidBodyDynamics.jl, Modelica) the tissue pushes but never pulls. For
    /// Hunt–Crossley the clamp acts only when `δ̇ < −k_e/b_e` (−5 m/s in trial
    /// B), so it never acts in the paper's trials (docs/model.md).
    #[inline]
    pub fn force(&self, deformation: &Deformation) -> f64 {
        self.unclamped_force(deformation).max(0.0)
    }

    /// The contact law before the `F_e ≥ 0` clamp, N (negative where the
    /// law alone would pull): tells when the clamp acts.
    #[inline]
    pub fn unclamped_force(&self, deformation: &Deformation) -> f64 {
        if !deformation.in_contact() {
            return 0.0;
        }
        match self.kind {
            TissueKind::HuntCrossley => {
                deformation.depth_pow_n * (self.k_e + self.b_e * deformation.rate)
            }
            TissueKind::KelvinVoigt => self.k_e * deformation.depth + self.b_e * deformation.rate,
        }
    }

    /// `dF_e/dt`, N/s, along a motion with acceleration `a` (m/s²), for a
    /// deformation of this tissue: the time derivative of eq. (2)
    /// `nδⁿ⁻¹δ̇(k_e + b_e δ̇) + δⁿ b_e δ̈` or of eq. (1) `k_e δ̇ + b_e δ̈`;
    /// 0 out of contact and while the clamp holds `F_e` at 0. Used by the
    /// metrics to interpolate `F_e` between steps without evaluating it.
    #[inline]
    pub fn force_rate(&self, deformation: &Deformation, a: f64) -> f64 {
        if !deformation.in_contact() || self.unclamped_force(deformation) < 0.0 {
            return 0.0;
        }
        let rate = deformation.rate;
        match self.kind {
            TissueKind::HuntCrossley => {
                let depth_pow_n_minus_1 = deformation.depth_pow_n / deformation.depth;
                self.n * depth_pow_n_minus_1 * rate * (self.k_e + self.b_e * rate)
                    + deformation.depth_pow_n * self.b_e * a
            }
            TissueKind::KelvinVoigt => self.k_e * rate + self.b_e * a,
        }
    }

    /// Depth `δ*` at which the tissue at rest pushes with `f_d` (N): the
    /// inverse of eq. (2) at `δ̇ = 0`, `(F_d/k_e)^(1/n)`, or of eq. (1),
    /// `F_d/k_e`; m.
    pub fn rest_depth(&self, f_d: f64) -> f64 {
        match self.kind {
            TissueKind::HuntCrossley => (f_d / self.k_e).powf(1.0 / self.n),
            TissueKind::KelvinVoigt => f_d / self.k_e,
        }
    }

    /// The Hunt–Crossley stiffness and damping `(k, b)` that a controller
    /// assuming boundary `model_x_e` and exponent `model_n` can identify at the
    /// rest depth of `f_d`: those for which its model `k δ̂ⁿ̂ + b δ̂ⁿ̂ δ̇`
    /// matches this tissue's force and its slope in `δ̇` there. They are what
    /// `k̂_e`, `b̂_e` can converge to, what `V` (13) measures the estimates
    /// against, and what `final_k_hat_error` compares with. For Hunt–Crossley
    /// tissue and a controller that knows `x_e`, `n` (the paper's case) they
    /// are exactly `(k_e, b_e)`. `None` when the controller's boundary lies
    /// beyond that depth (it would not see contact there).
    pub fn identifiable(&self, f_d: f64, model_x_e: f64, model_n: f64) -> Option<(f64, f64)> {
        let exact_model = self.kind == TissueKind::HuntCrossley
            && model_x_e.to_bits() == self.x_e.to_bits()
            && model_n.to_bits() == self.n.to_bits();
        if exact_model {
            return Some((self.k_e, self.b_e));
        }
        let depth = self.rest_depth(f_d);
        // The same position x seen from the controller's boundary.
        let model_depth = depth + self.x_e - model_x_e;
        if !(model_depth > 0.0 && depth.is_finite()) {
            return None;
        }
        let model_pow = model_depth.powf(model_n);
        let damping_weight = match self.kind {
            TissueKind::HuntCrossley => depth.powf(self.n),
            TissueKind::KelvinVoigt => 1.0,
        };
        Some((f_d / model_pow, self.b_e * damping_weight / model_pow))
    }
}
