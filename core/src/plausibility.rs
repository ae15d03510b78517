//! Runs the inputs allow that no real robot would make, or that cannot do
//! what they ask: a sampled loop past its stability limit, an actuator force
//! a hundred times the set-point, a robot that ends a metre from the tissue,
//! an actuator limit below the set-point, a robot that never touches the
//! tissue. The run is still computed and shown (it is what the model does);
//! these say so, as data the CLI prints on stderr and the page shows over
//! its plots.

use std::fmt;

use crate::error::rounded;
use crate::metrics::Metrics;
use crate::params::Params;
use crate::sampled_linear::StabilityLimit;
use crate::setpoint::{Setpoint, Shape};

/// `|F_in|` beyond this many times the largest `F_d`, and beyond
/// [`FORCE_FLOOR`], is called absurd.
pub const FORCE_RATIO: f64 = 100.0;

/// An actuator force below this is never called absurd, N: at `F_d` =
/// 1 mN an ordinary approach (0.64 N) is 640 times `F_d`.
pub const FORCE_FLOOR: f64 = 100.0;

/// A robot ending farther than this from the tissue's boundary, m.
pub const FAR_FROM_TISSUE: f64 = 1.0;

/// One reason a run is physically absurd.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Warning {
    /// The sampled loop is unstable at its `ts` (s): the limit, s.
    PastSampledLimit { ts: f64, limit: StabilityLimit },
    /// `|F_in|` reached `peak` (N), more than [`FORCE_RATIO`] × `f_d` (N).
    HugeActuatorForce { peak: f64, f_d: f64 },
    /// The robot ends `distance` (m) from the tissue's boundary `x_e`,
    /// beyond [`FAR_FROM_TISSUE`]; `behind` when on the robot's side.
    FarFromTissue { distance: f64, behind: bool },
    /// The actuator's limit `f_max` (N) is below the largest `F_d` (N): the
    /// set-point cannot be reached at rest.
    LimitBelowSetpoint { f_max: f64, f_d: f64 },
    /// The robot never reached the tissue.
    NoContact,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Warning::PastSampledLimit { ts, limit } => match limit {
                StabilityLimit::At(limit) => write!(
                    f,
                    "T_s = {} s is past the sampled loop's stability limit, {} s: there the \
                     linearised loop is unstable, and the run does not settle at F_d (it \
                     oscillates or diverges)",
                    rounded(ts),
                    rounded(limit)
                ),
                _ => write!(
                    f,
                    "T_s = {} s: the sampled loop is unstable at every sample period",
                    rounded(ts)
                ),
            },
            Warning::HugeActuatorForce { peak, f_d } => write!(
                f,
                "|F_in| reaches {} N, over {} times F_d = {} N: no actuator on tissue gives that",
                rounded(peak),
                FORCE_RATIO,
                rounded(f_d)
            ),
            Warning::FarFromTissue { distance, behind } => write!(
                f,
                "the robot ends {} m {} x_e, more than {} m from the tissue's surface",
                rounded(distance),
                if behind { "back from" } else { "deep, past" },
                FAR_FROM_TISSUE
            ),
            Warning::LimitBelowSetpoint { f_max, f_d } => write!(
                f,
                "the actuator's limit f_max = {} N is below F_d = {} N: at rest the force cannot reach F_d",
                rounded(f_max),
                rounded(f_d)
            ),
            Warning::NoContact => write!(f, "the robot never reaches the tissue (x stays below x_e)"),
        }
    }
}

/// The largest `F_d(t)` the set-point takes, N.
fn largest_setpoint(setpoint: &Setpoint) -> f64 {
    match setpoint.shape {
        Shape::Constant => setpoint.level(),
        Shape::Step | Shape::Ramp => setpoint.level().max(setpoint.final_level()),
        Shape::Sine => setpoint.level() + setpoint.sine_amplitude().abs(),
    }
}

/// What is absurd about a run of `params` with these `metrics`; `limit` is
/// the sampled loop's stability limit when known (`None`: not judged).
pub fn warnings(params: &Params, metrics: &Metrics, limit: Option<StabilityLimit>) -> Vec<Warning> {
    let mut found = Vec::new();
    let ts = params.implementation.ts;
    if let Some(limit) = limit {
        if params.implementation.is_sampled() && !limit.allows(ts) {
            found.push(Warning::PastSampledLimit { ts, limit });
        }
    }
    let f_d = largest_setpoint(&params.setpoint);
    if metrics.peak_abs_f_in > (FORCE_RATIO * f_d).max(FORCE_FLOOR) {
        found.push(Warning::HugeActuatorForce {
            peak: metrics.peak_abs_f_in,
            f_d,
        });
    }
    let offset = metrics.final_x - params.x_e;
    if offset.abs() > FAR_FROM_TISSUE {
        found.push(Warning::FarFromTissue {
            distance: offset.abs(),
            behind: offset < 0.0,
        });
    }
    let f_max = params.implementation.saturation();
    if f_max < f_d {
        found.push(Warning::LimitBelowSetpoint { f_max, f_d });
    }
    if metrics.contact_time.is_none() {
        found.push(Warning::NoContact);
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::{run, SimConfig};
    use crate::metrics::MetricsRecorder;
    use crate::params::Preset;
    use crate::sampled_linear::sampled_stability;

    fn judged(changes: &[(&str, f64)]) -> Vec<Warning> {
        let mut params = Params::preset(Preset::TrialB);
        for &(name, value) in changes {
            params.set(name, value).unwrap();
        }
        let config = SimConfig::default();
        let mut metrics = MetricsRecorder::new();
        run(&params, &config, &mut [&mut metrics]).unwrap();
        // A run that does not rest in contact has no sampled limit to judge.
        let limit = sampled_stability(&params, &config)
            .ok()
            .map(|(stability, _)| stability.limit);
        warnings(&params, &metrics.metrics(), limit)
    }

    #[test]
    fn the_paper_trial_and_a_stable_sampled_run_are_not_absurd() {
        assert!(judged(&[]).is_empty());
        assert!(judged(&[("ts", 0.002)]).is_empty());
    }

    #[test]
    fn a_tiny_set_point_is_not_absurd_but_an_unreachable_one_is_said() {
        // F_d = 1 mN: the approach's 0.64 N is 640 × F_d, and ordinary.
        assert!(judged(&[("fd", 0.001)]).is_empty());
        let limited = judged(&[("f_max", 0.5)]);
        assert!(
            matches!(limited[..], [Warning::LimitBelowSetpoint { .. }]),
            "{limited:?}"
        );
        // A damping so low the robot creeps and never arrives in 5 s.
        let creeping = judged(&[("bt", 0.01)]);
        assert!(creeping.contains(&Warning::NoContact), "{creeping:?}");
    }

    #[test]
    fn a_long_sample_period_and_a_huge_set_point_are() {
        // 50 ms: the robot ends behind the tissue (−300 m on the way) with
        // F_in at 2e5 N.
        let slow = judged(&[("ts", 0.05)]);
        assert!(
            matches!(slow[0], Warning::PastSampledLimit { .. }),
            "{slow:?}"
        );
        assert!(
            matches!(slow[1], Warning::HugeActuatorForce { .. }),
            "{slow:?}"
        );
        // 1000 N: F_in peaks near 1 MN, and the robot ends 3.85 m deep.
        let hard = judged(&[("fd", 1000.0)]);
        assert!(
            matches!(hard[0], Warning::HugeActuatorForce { .. }),
            "{hard:?}"
        );
        assert!(
            matches!(hard[1], Warning::FarFromTissue { behind: false, .. }),
            "{hard:?}"
        );
        for warning in slow.iter().chain(&hard) {
            println!("{warning}");
        }
    }
}
