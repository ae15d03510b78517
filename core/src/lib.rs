//! # forcetrack-core
//!
//! The adaptive impedance controller of the paper (a 1-DOF robot pressing
//! Hunt–Crossley tissue with a set-point force `F_d`, without a force sensor
//! and without acceleration; `k_e`, `b_e` unknown and adapted by laws from a
//! Lyapunov function), the tissue models, the robot, an adaptive
//! Dormand–Prince 5(4) integrator with contact events, and the metrics.
//! Pure Rust; no browser dependency. The model is `shared/MODEL.md`.
//!
//! ```
//! use forcetrack_core::{simulate, Params, Preset, SimConfig};
//! let result = simulate(&Params::preset(Preset::TrialB), &SimConfig::default()).unwrap();
//! let last = result.trace.len() - 1;
//! assert!((result.trace.f_e[last] - 1.0).abs() < 1e-3); // F_e → F_d = 1 N
//! ```
//!
//! | paper | what | where |
//! |---|---|---|
//! | (1) | Kelvin–Voigt tissue | [`tissue::Tissue::force`] |
//! | (2)/(4) | Hunt–Crossley tissue | [`tissue::Tissue::force`] |
//! | (3) | robot `m ẍ + b ẋ = F_in − F_e` | [`sim::ClosedLoop::rates`] |
//! | (5) | deformation `δ` | [`tissue::Deformation::new`] |
//! | (6), (12) | control input, γ | [`controller::AdaptiveImpedance::control`] |
//! | (9) | sliding variable σ | [`controller::AdaptiveImpedance::control`] |
//! | (13) | Lyapunov function V | [`sim::ClosedLoop::sample`] |
//! | (22), (23) | adaptation laws | [`controller::AdaptiveImpedance::control`] |
//! | (27) | ideal reference `x*_r` | [`sim::ClosedLoop::sample`] |
//! | (28) | online reference `x_r` | [`controller::AdaptiveImpedance::reference`] |
//! | (29) | reference rate `ẋ_r` | [`controller::AdaptiveImpedance::control`] |

pub mod controller;
pub mod error;
pub mod integrator;
pub mod metrics;
pub mod params;
pub mod setpoint;
pub mod sim;
pub mod tissue;

pub use controller::{AdaptiveImpedance, ControllerKind, Estimates, Measurement};
pub use error::{Error, ParamError, SimError};
pub use integrator::SolverStats;
pub use metrics::Metrics;
pub use params::{Params, Preset, PARAM_SPECS};
pub use setpoint::Setpoint;
pub use sim::{simulate, simulate_into, ClosedLoop, SimConfig, SimResult, State, Tolerance, Trace};
pub use tissue::TissueKind;
