//! What makes a failed run complete, found by trying it: a run that ran out
//! of steps, or whose step size collapsed, is run again (metrics only) with
//! each numerical remedy, and only the ones that complete are advised. A
//! remedy advised without trying ("raise rtol") failed too in the runs that
//! needed it most (`k_e = 0.5` in the page, a 2,000 s sine).

use crate::driver::{run_metrics, SimConfig, Tolerance, BUDGET_MAX_STEPS};
use crate::error::SimError;
use crate::params::Params;

/// A change of the numerics that made a failed run complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Remedy {
    /// A larger step budget (accepted + rejected steps): `--max-steps N`.
    MaxSteps(usize),
    /// ode45's tolerances (rtol 1e-3, atol 1e-6): `--ode45`, the page's
    /// ode45 integrator.
    Ode45,
    /// Both: ode45's tolerances with this larger budget.
    Ode45WithMaxSteps(usize),
}

/// The remedies that make the run of `params` under `config`, which failed
/// with `error`, complete, each tried with a metrics-only run (so a failure
/// costs at most four more runs):
/// - out of steps at `t`: the budget that the fraction `t / t_end` reached
///   suggests, with a quarter to spare; where that fails too (a transient
///   late in the run), four times it (both at most [`BUDGET_MAX_STEPS`]);
/// - at a tolerance tighter than ode45's: ode45's, with the same budget,
///   or else with the larger budget that completed.
///
/// A divergence has no numerical remedy: the physics is the cause.
pub fn working_remedies(params: &Params, config: &SimConfig, error: &SimError) -> Vec<Remedy> {
    if matches!(error, SimError::Diverged { .. }) {
        return Vec::new();
    }
    let mut found = Vec::new();
    let mut larger_budget = None;
    if let SimError::StepBudget {
        time, max_steps, ..
    } = *error
    {
        let reached = (time / params.t_end).max(1e-9);
        let estimate = max_steps as f64 * 1.25 / reached;
        for factor in [1.0, 4.0] {
            let steps = (estimate * factor).min(BUDGET_MAX_STEPS as f64).ceil() as usize;
            if steps <= max_steps {
                continue;
            }
            if completes(params, &with(config, params, Remedy::MaxSteps(steps))) {
                found.push(Remedy::MaxSteps(steps));
                larger_budget = Some(steps);
                break;
            }
        }
    }
    let (rtol, _) = config.tolerance.rtol_atol();
    let (ode45_rtol, _) = Tolerance::Ode45.rtol_atol();
    if rtol < ode45_rtol {
        if completes(params, &with(config, params, Remedy::Ode45)) {
            found.push(Remedy::Ode45);
        } else if let Some(steps) = larger_budget {
            let both = SimConfig {
                tolerance: Tolerance::Ode45,
                max_steps: Some(steps),
                ..*config
            };
            if completes(params, &both) {
                found.push(Remedy::Ode45WithMaxSteps(steps));
            }
        }
    }
    found
}

/// `config` with `remedy` applied (the budget kept for ode45 alone).
fn with(config: &SimConfig, params: &Params, remedy: Remedy) -> SimConfig {
    match remedy {
        Remedy::MaxSteps(steps) => SimConfig {
            max_steps: Some(steps),
            ..*config
        },
        Remedy::Ode45 => SimConfig {
            tolerance: Tolerance::Ode45,
            max_steps: Some(config.step_budget(params.t_end)),
            ..*config
        },
        Remedy::Ode45WithMaxSteps(steps) => SimConfig {
            tolerance: Tolerance::Ode45,
            max_steps: Some(steps),
            ..*config
        },
    }
}

fn completes(params: &Params, config: &SimConfig) -> bool {
    run_metrics(params, config).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use crate::setpoint::Shape;

    fn failure(params: &Params, config: &SimConfig) -> SimError {
        match run_metrics(params, config) {
            Err(Error::Sim(error)) => error,
            other => panic!("expected a failed run, got {other:?}"),
        }
    }

    #[test]
    fn a_long_sine_is_given_the_budget_it_needs_and_ode45_only_if_it_completes() {
        let mut params = Params::default();
        params.setpoint.shape = Shape::Sine;
        params.set("t_end", 2000.0).unwrap();
        let config = SimConfig::default();
        let error = failure(&params, &config);
        let remedies = working_remedies(&params, &config, &error);
        let Some(Remedy::MaxSteps(steps)) = remedies.first().copied() else {
            panic!("{remedies:?}");
        };
        let fixed = SimConfig {
            max_steps: Some(steps),
            ..config
        };
        assert!(run_metrics(&params, &fixed).is_ok());
        for remedy in remedies {
            assert!(
                completes(&params, &with(&config, &params, remedy)),
                "{remedy:?}"
            );
        }
    }

    #[test]
    fn a_transient_late_in_the_run_is_given_a_larger_budget_than_its_fraction_says() {
        // A step to 50 N at 4.9 s: the budget runs out at 4.906 s of 5, and
        // the 1.25 × 5/4.906 estimate is short; four times it completes.
        let mut params = Params::default();
        params.setpoint.shape = Shape::Step;
        params.set("fd_t1", 4.9).unwrap();
        params.set("fd_rise", 0.01).unwrap();
        params.set("fd2", 50.0).unwrap();
        let config = SimConfig {
            max_steps: Some(400),
            ..SimConfig::default()
        };
        let error = failure(&params, &config);
        let remedies = working_remedies(&params, &config, &error);
        assert!(
            remedies.iter().any(|r| matches!(r, Remedy::MaxSteps(_))),
            "{remedies:?}"
        );
        for remedy in remedies {
            assert!(
                completes(&params, &with(&config, &params, remedy)),
                "{remedy:?}"
            );
        }
    }

    #[test]
    fn a_soft_tissue_out_of_the_pages_budget_is_not_sent_to_ode45_when_that_fails() {
        let mut params = Params::default();
        params.set("ke", 0.5).unwrap();
        let config = SimConfig {
            max_steps: Some(50_000),
            ..SimConfig::default()
        };
        let error = failure(&params, &config);
        let remedies = working_remedies(&params, &config, &error);
        let ode45 = SimConfig {
            tolerance: Tolerance::Ode45,
            ..config
        };
        assert_eq!(
            remedies.contains(&Remedy::Ode45),
            run_metrics(&params, &ode45).is_ok(),
            "{remedies:?}"
        );
        assert!(
            remedies.iter().any(|r| matches!(r, Remedy::MaxSteps(_))),
            "{remedies:?}"
        );
    }
}
