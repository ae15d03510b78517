//! Tissue contact models: Hunt–Crossley (eqs. 2/4) and Kelvin–Voigt (eq. 1).

/// Which contact law the simulated tissue follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TissueKind {
    /// `F_e = k_e δⁿ + b_e δⁿ δ̇`, eqs. (2)/(4): the paper's model.
    #[default]
    HuntCrossley,
    /// `F_e = k_e δ + b_e δ̇`, eq. (1): linear, for comparison. The controller
    /// still assumes Hunt–Crossley with the known `n`, so this is a model
    /// mismatch: force tracking survives (σ → 0 forces `F̂_e → F_e = F_d`), but
    /// `k̂_e` converges to whatever makes `k̂_e δⁿ = k_e δ`, not to `k_e`.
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
}

/// Deformation of the tissue, eq. (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deformation {
    /// `δ = x − x_e` in contact (`x > x_e`), else 0; m. (The paper prints
    /// `x > 0`; `x > x_e` is meant, MODEL.md.)
    pub depth: f64,
    /// `δ̇ = ẋ` in contact, else 0; m/s.
    pub rate: f64,
    /// `δⁿ`, mⁿ: computed once, used by the tissue, the estimate `F̂_e` and
    /// both adaptation laws.
    pub depth_pow_n: f64,
}

impl Deformation {
    /// Eq. (5) from position `x` (m), velocity `v` (m/s), boundary `x_e` (m)
    /// and exponent `n`.
    #[inline]
    pub fn new(x: f64, v: f64, x_e: f64, n: f64) -> Self {
        if x > x_e {
            let depth = x - x_e;
            Deformation {
                depth,
                rate: v,
                depth_pow_n: depth.powf(n),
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
/// controller).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tissue {
    /// Contact law.
    pub kind: TissueKind,
    /// Stiffness `k_e`, N/mⁿ (N/m for Kelvin–Voigt).
    pub k_e: f64,
    /// Damping `b_e`, N·s/mⁿ⁺¹ (N·s/m for Kelvin–Voigt).
    pub b_e: f64,
}

impl Tissue {
    /// Contact force `F_e`, N, eq. (2)/(4) or eq. (1), for a deformation.
    ///
    /// Never negative: like every trusted contact library (Drake, Simbody,
    /// RigidBodyDynamics.jl, Modelica) the tissue pushes but never pulls. For
    /// Hunt–Crossley the clamp acts only when `δ̇ < −k_e/b_e` (−5 m/s in trial
    /// B), so it never acts in the paper's trials (MODEL.md).
    #[inline]
    pub fn force(&self, deformation: &Deformation) -> f64 {
        if !deformation.in_contact() {
            return 0.0;
        }
        let force = match self.kind {
            TissueKind::HuntCrossley => {
                deformation.depth_pow_n * (self.k_e + self.b_e * deformation.rate)
            }
            TissueKind::KelvinVoigt => self.k_e * deformation.depth + self.b_e * deformation.rate,
        };
        force.max(0.0)
    }
}
