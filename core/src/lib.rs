//! # forcetrack-core
//!
//! The adaptive impedance controller of the paper (a 1-DOF robot pressing
//! Hunt–Crossley tissue with a set-point force `F_d`, without a force sensor
//! and without acceleration; `k_e`, `b_e` unknown and adapted by laws from a
//! Lyapunov function), the tissue models, the robot, an adaptive
//! Dormand–Prince 5(4) integrator (switching to Rodas4 where the
//! adaptation loop's ringing holds its steps) with events, observers that make traces and
//! metrics, and the one parameter table. Pure Rust; no browser dependency.
//! The model, in the project's words: `docs/model.md`.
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
//! | (3) | robot `m ẍ + b ẋ = F_in − F_e` | [`plant::ClosedLoop::rates`] |
//! | (5) | deformation `δ` | [`tissue::Deformation::new`] |
//! | (6), (12) | control input, γ | [`controller::AdaptiveImpedance::control_with`] |
//! | (9) | sliding variable σ | [`controller::AdaptiveImpedance::control_with`] |
//! | (13) | Lyapunov function V | [`plant::ClosedLoop::sample_from`] |
//! | (22), (23) | adaptation laws, projection of `k̂_e` | [`controller::AdaptiveImpedance::control_with`] |
//! | (27) | ideal reference `x*_r` | [`plant::ClosedLoop::ideal_reference`] |
//! | (28) | online reference `x_r` | [`controller::AdaptiveImpedance::reference`] |
//! | (29) | reference rate `ẋ_r` | [`controller::AdaptiveImpedance::control_with`] |
//!
//! Modules, each importing only those listed after it: `sweep` (a grid of
//! runs over two parameters), `plausibility` (what makes a run physically
//! absurd), `sampled_linear` (the sampled loop linearised:
//! its spectral radius and stability limit), `linear` (equilibrium, Jacobian, poles),
//! `timing` (the benchmarks' loop), `driver` (the
//! stepping loop, [`simulate`], [`run`]), `metrics`, `trace`, `observer`,
//! `plant`, `sampling` (the sampled controller), `controller`, `params`,
//! `implementation`, `setpoint`, `events`, `integrator` (Dormand–Prince
//! 5(4), switching to Rodas4 where its stability holds its steps), `rodas`,
//! `step_power`, `schema`, `tissue`, `error`, `power` (a fast `x^y` for a
//! fixed `y`).

pub mod controller;
pub mod driver;
pub mod error;
pub mod events;
pub mod implementation;
pub mod integrator;
pub mod linear;
pub mod metrics;
pub mod observer;
pub mod params;
pub mod plant;
pub mod plausibility;
pub mod power;
pub mod remedy;
mod rodas;
pub mod sampled_linear;
pub mod sampling;
pub mod schema;
pub mod setpoint;
pub mod step_power;
pub mod sweep;
pub mod timing;
pub mod tissue;
pub mod trace;

pub use controller::{AdaptiveImpedance, ControllerConfig, ControllerKind, Estimates, Measurement};
pub use driver::{
    run, run_metrics, simulate, simulate_into, SimConfig, SimResult, Tolerance, MAX_ROWS,
    MAX_STREAMED_ROWS,
};
pub use error::{Error, ParamError, SimError};
pub use events::{Event, EventKind};
pub use integrator::SolverStats;
pub use metrics::{HeldAt, Metrics, MetricsRecorder, METRICS};
pub use observer::{Observer, Point, StepView};
pub use params::{ParamValue, Params, Preset};
pub use plant::{ClosedLoop, Plant, Sample, State};
pub use schema::{ParamSpec, PARAMS};
pub use setpoint::{Setpoint, Shape};
pub use tissue::TissueKind;
pub use trace::{
    push_csv_line, GridSampler, OutputGrid, Reach, ReachRecorder, RowBatch, RowSink, Trace,
    CSV_COLUMNS, CSV_COLUMN_UNITS,
};
