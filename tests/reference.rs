//! Agreement with the independent reference trajectories
//! (`tests/data/README.md` says how they were made): at rtol 1e-9, every
//! column within 1e-7 of that column's largest magnitude (the worst
//! measured is 4.7e-9: the bound leaves the two solvers' rounding 20× room).

use forcetrack_core::{Params, Preset, SimConfig, Tolerance};
use forcetrack_tests::{max_abs, run, Table, REFERENCE_COLUMNS};

fn check_against_reference(preset: Preset) {
    let reference = Table::reference(preset);
    let config = SimConfig {
        dt: 0.005,
        tolerance: Tolerance::Custom {
            rtol: 1e-9,
            atol: 1e-12,
        },
        ..SimConfig::default()
    };
    let ours = Table::from_trace(&run(&Params::preset(preset), &config).trace);
    assert_eq!(ours.column("t").len(), reference.column("t").len(), "rows");
    for name in REFERENCE_COLUMNS {
        let scale = max_abs(reference.column(name));
        let worst = ours
            .column(name)
            .iter()
            .zip(reference.column(name))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Printed for the README's table (`-- --nocapture`).
        println!(
            "{} {name:>9}: worst |ours − reference| = {:.1e} of the column's largest magnitude",
            preset.name(),
            worst / scale
        );
        assert!(
            worst <= 1e-7 * scale,
            "{}: column {name} differs by {worst:e}, more than 1e-7 × {scale:e}",
            preset.name()
        );
    }
}

#[test]
fn trial_b_matches_reference_at_rtol_1e_9() {
    check_against_reference(Preset::TrialB);
}

#[test]
fn trial_a_matches_reference_at_rtol_1e_9() {
    check_against_reference(Preset::TrialA);
}

/// The selected values docs/model.md quotes, from the default (accurate) run.
#[test]
fn trial_b_selected_values_from_model_md() {
    let result = run(&Params::preset(Preset::TrialB), &SimConfig::default());
    let trace = &result.trace;
    let at = |t: f64| trace.t.iter().position(|&s| (s - t).abs() < 1e-12).unwrap();
    let (one, five) = (at(1.0), at(5.0));
    assert!((trace.x[one] - 0.196896).abs() < 5e-7);
    assert!((trace.k_hat[one] - 50.0849).abs() < 5e-5);
    assert!((trace.f_e[one] - 0.753757).abs() < 5e-7);
    assert!((trace.x[five] - 0.213790).abs() < 5e-7);
    assert!((trace.f_e[five] - 0.999908).abs() < 5e-7);
    assert!((trace.lyapunov[five] - 3.0714e-5).abs() < 5e-9);
}
