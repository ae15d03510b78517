//! The engine's parts against what they promise: streaming metrics against
//! a fine trace, events in and out of contact and at the estimate's bounds,
//! the controller's model apart from the plant, Kelvin–Voigt's meanings.

use std::ops::ControlFlow;

use forcetrack_core::events::TimeEvents;
use forcetrack_core::{
    run, run_metrics, simulate, ClosedLoop, ControllerKind, Event, EventKind, GridSampler,
    Observer, Params, Point, Preset, RowSink, SimConfig, StepView, TissueKind, Tolerance,
};
use forcetrack_tests::{largest_rise, max_abs, run as simulate_ok};

/// Collects the events of a run.
#[derive(Default)]
struct Events(Vec<Event>);

impl Observer for Events {
    fn start(&mut self, _: &ClosedLoop, _: &Point) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn step(&mut self, _: &StepView) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn event(&mut self, event: &Event) -> ControlFlow<()> {
        self.0.push(*event);
        ControlFlow::Continue(())
    }
}

fn events_of(params: &Params, config: &SimConfig) -> Vec<Event> {
    let mut events = Events::default();
    run(params, config, &mut [&mut events]).expect("runs");
    events.0
}

fn fine(dt: f64) -> SimConfig {
    SimConfig {
        dt,
        ..SimConfig::default()
    }
}

/// The streaming metrics (at step resolution, no trace) against the same
/// quantities read off a 10 µs trace, for both trials and the frozen
/// baseline.
#[test]
fn streaming_metrics_agree_with_a_fine_trace() {
    let dt = 1e-5;
    for (preset, controller) in [
        (Preset::TrialA, ControllerKind::Adaptive),
        (Preset::TrialB, ControllerKind::Adaptive),
        (Preset::TrialB, ControllerKind::Fixed),
    ] {
        let params = Params::preset(preset);
        let config = SimConfig {
            controller,
            ..fine(dt)
        };
        let result = simulate_ok(&params, &config);
        let trace = &result.trace;
        let (metrics, _) = run_metrics(&params, &SimConfig { dt: 5.0, ..config }).unwrap();
        let name = format!("{} {controller:?}", preset.name());
        // The same observer ran with and without a trace: identical.
        assert_eq!(metrics, result.metrics, "{name}");

        let peak = trace.f_e.iter().copied().fold(0.0, f64::max);
        // Located on the interpolant: at least the grid's maximum, and the
        // grid (10 µs) misses the true peak by less than 1e-6 N here.
        assert!(
            metrics.peak_force >= peak - 1e-12,
            "{name}: {} < {peak}",
            metrics.peak_force
        );
        assert!(
            metrics.peak_force - peak < 1e-6,
            "{name}: {} vs {peak}",
            metrics.peak_force
        );

        let errors: Vec<f64> = (0..trace.len())
            .map(|i| (trace.f_e[i] - trace.f_d[i]).abs())
            .collect();
        let iae = forcetrack_tests::simpson(&errors, dt);
        assert!(
            (metrics.iae - iae).abs() < 1e-5 * iae,
            "{name}: IAE {} vs {iae}",
            metrics.iae
        );

        let peak_f_in = max_abs(&trace.f_in);
        assert!(
            (metrics.peak_abs_f_in - peak_f_in).abs() < 1e-3 * peak_f_in,
            "{name}: peak |F_in| {} vs {peak_f_in}",
            metrics.peak_abs_f_in
        );

        // Settling: the last time outside the ±2 % band on the fine grid.
        let outside = |i: usize| (trace.f_e[i] - trace.f_d[i]).abs() > 0.02 * trace.f_d[i].abs();
        match (0..trace.len()).rev().find(|&i| outside(i)) {
            Some(last) if last + 1 < trace.len() => {
                let grid_settling = trace.t[last + 1];
                let located = metrics.settling_time.expect("settles");
                assert!(
                    located <= grid_settling && grid_settling - located <= dt * 1.0001,
                    "{name}: located {located} vs grid {grid_settling}"
                );
            }
            _ => assert!(metrics.settling_time.is_none(), "{name}"),
        }
        if controller == ControllerKind::Fixed {
            assert!(metrics.settling_time.is_none(), "{name}: misses F_d");
        }
    }
}

/// A robot that starts inside the tissue moving out leaves contact and comes
/// back: both are located events, and the trace agrees on which side of
/// `x_e` each output row lies.
#[test]
fn contact_loss_and_onset_are_events() {
    let mut params = Params::preset(Preset::TrialB);
    params.x0 = 0.15;
    params.v0 = -2.0;
    params.t_end = 3.0;
    let config = fine(1e-4);
    let events = events_of(&params, &config);
    let kinds: Vec<EventKind> = events.iter().map(|e| e.kind).collect();
    assert!(
        kinds.starts_with(&[EventKind::ContactLoss, EventKind::ContactOnset]),
        "{kinds:?}"
    );
    let trace = simulate_ok(&params, &config).trace;
    for event in &events[..2] {
        let row = (event.t / 1e-4) as usize;
        let (before, after) = (trace.x[row] > params.x_e, trace.x[row + 1] > params.x_e);
        assert_ne!(before, after, "{event:?}: rows {row}, {}", row + 1);
    }
}

/// With `K = 1`, trial B's `k̂_e` falls towards 0 (docs/model.md); the floor at a
/// tenth of `k̂_e(0)` holds it (located events, reached then released),
/// `V` keeps falling, and the run converges.
#[test]
fn the_floor_holds_k_hat_and_v_keeps_falling() {
    let mut params = Params::preset(Preset::TrialB);
    params.k = 1.0;
    params.t_end = 20.0;
    let config = fine(0.001);
    let events = events_of(&params, &config);
    let reached = events
        .iter()
        .filter(|e| e.kind == EventKind::FloorReached)
        .count();
    let released = events
        .iter()
        .filter(|e| e.kind == EventKind::FloorReleased)
        .count();
    assert!(reached >= 1 && released == reached, "{events:?}");
    let result = simulate_ok(&params, &config);
    let trace = &result.trace;
    let (k_min, _) = params.k_hat_bounds();
    assert_eq!(k_min, 3.75);
    let held_rows = trace.k_hat.iter().filter(|&&k| k == k_min).count();
    assert!(held_rows > 10, "held for {held_rows} rows");
    assert!(trace.k_hat.iter().all(|&k| k >= k_min));
    let rise = largest_rise(&trace.lyapunov);
    assert!(rise <= 1e-9 * trace.lyapunov[0], "V rose by {rise:e}");
    let last = trace.len() - 1;
    assert!((trace.f_e[last] - 1.0).abs() < 0.01);
    assert!((trace.k_hat[last] - params.k_e).abs() < 0.01 * params.k_e);
    // x_r stayed where the floor bounds it: x_e + (F_d/k_min)^(1/n).
    let bound = params.x_e + (1.0f64 / k_min).powf(1.0 / params.n);
    assert!(trace.x_r.iter().all(|&x| x <= bound + 1e-12));
}

/// The controller's model is its own: setting it to the plant's values
/// explicitly changes nothing, bit for bit; a wrong mass changes the run but
/// not the plant (the tissue still pushes by its true law).
#[test]
fn the_controllers_model_is_apart_from_the_plant() {
    let base = Params::preset(Preset::TrialB);
    let config = fine(0.01);
    let reference = simulate_ok(&base, &config);
    let mut explicit = base.clone();
    for (name, value) in [
        ("m_model", 1.0),
        ("b_model", 0.05),
        ("n_model", 1.8),
        ("xe_model", 0.1),
    ] {
        explicit.set(name, value).unwrap();
    }
    assert_eq!(simulate_ok(&explicit, &config), reference);

    // A lighter assumed mass (0.9 kg for 1 kg) still tracks the force; a
    // heavier one (1.1 kg) does not (measured: F_e ends 4.2 N off).
    let mut lighter = base.clone();
    lighter.set("m_model", 0.9).unwrap();
    let wrong = simulate_ok(&lighter, &config);
    assert_ne!(wrong.trace.x, reference.trace.x);
    let last = wrong.trace.len() - 1;
    assert!(
        (wrong.trace.f_e[last] - 1.0).abs() < 0.01,
        "{}",
        wrong.trace.f_e[last]
    );
    let mut heavier = base.clone();
    heavier.set("m_model", 1.1).unwrap();
    let off = simulate_ok(&heavier, &config);
    assert!(
        (off.trace.f_e[last] - 1.0).abs() > 1.0,
        "{}",
        off.trace.f_e[last]
    );

    // A boundary the controller misplaces is a kink of its law: located.
    let mut shifted = base.clone();
    shifted.set("xe_model", 0.105).unwrap();
    let events = events_of(&shifted, &config);
    assert!(
        events.iter().any(|e| e.kind == EventKind::ModelBoundary),
        "{events:?}"
    );
    assert!(events.iter().any(|e| e.kind == EventKind::ContactOnset));
}

/// Kelvin–Voigt tissue: `x*_r = x_e + F_d/k_e`; `k̂_e` converges to the
/// stiffness the Hunt–Crossley model can identify, `k_e δ*^(1−n)`, which is
/// what `final_k_hat_error` is measured against.
#[test]
fn kelvin_voigt_columns_mean_what_they_say() {
    let mut params = Params::preset(Preset::TrialB);
    // The mismatched model adapts slowly: k̂_e is within 1e-4 % after 60 s.
    params.t_end = 60.0;
    let config = SimConfig {
        tissue: TissueKind::KelvinVoigt,
        ..fine(0.01)
    };
    let result = simulate_ok(&params, &config);
    let trace = &result.trace;
    let depth = 1.0 / params.k_e;
    assert!(trace
        .x_r_star
        .iter()
        .all(|&x| (x - (params.x_e + depth)).abs() < 1e-15));
    let last = trace.len() - 1;
    assert!((trace.x[last] - trace.x_r_star[last]).abs() < 1e-4);
    let identifiable = params.k_e * depth.powf(1.0 - params.n);
    assert!((trace.k_hat[last] - identifiable).abs() < 1e-5 * identifiable);
    let error = result.metrics.final_k_hat_error.expect("defined");
    assert!((error - (trace.k_hat[last] - identifiable)).abs() < 1e-9);
    assert!(error.abs() < 1e-5 * identifiable, "{error}");
    // Against the true k_e = 50 it would read 1093: meaningless for this tissue.
    assert!((trace.k_hat[last] - params.k_e).abs() > 1000.0);
}

/// Time events are consumed in order, and only those inside the run.
#[test]
fn time_events_are_sorted_and_bounded() {
    let mut events = TimeEvents::new(&[3.0, -1.0, 1.0, 5.0, 1.0, 0.0, 2.5], 5.0, None);
    let mut seen = Vec::new();
    while let Some(t) = events.peek() {
        seen.push(t);
        events.pop();
    }
    assert_eq!(seen, [1.0, 2.5, 3.0]);
}

/// Rows collected one step at a time, as a streaming sink gets them.
#[derive(Default)]
struct StreamedRows(Vec<[f64; 13]>);

impl RowSink for StreamedRows {
    fn row(&mut self, values: &[f64; 13]) -> ControlFlow<()> {
        self.0.push(*values);
        ControlFlow::Continue(())
    }
}

/// The in-memory trace (its rows handed over in batches that span steps)
/// has exactly the rows a streaming sink gets step by step, in the paper's
/// case and out of it, for grids finer and coarser than the steps.
#[test]
fn a_trace_has_the_streamed_rows_bit_for_bit() {
    let mut ramp = Params::preset(Preset::TrialB);
    ramp.setpoint.shape = forcetrack_core::Shape::Ramp;
    (ramp.setpoint.f_d2, ramp.setpoint.t1, ramp.setpoint.rise) = (Some(2.0), 1.0, 0.5);
    for params in [Params::preset(Preset::TrialB), ramp] {
        for (dt, tolerance) in [
            (0.001, Tolerance::Ode45),
            (0.0007, Tolerance::Accurate),
            (0.05, Tolerance::Ode45),
            (5.0, Tolerance::Ode45),
        ] {
            let config = SimConfig {
                dt,
                tolerance,
                ..SimConfig::default()
            };
            let grid = config.grid(params.t_end, u64::MAX).unwrap();
            let mut streamed = GridSampler::new(grid, StreamedRows::default());
            run(&params, &config, &mut [&mut streamed]).unwrap();
            let streamed = streamed.into_sink().0;
            let trace = simulate(&params, &config).unwrap().trace;
            assert_eq!(trace.len(), streamed.len(), "rows at dt = {dt}");
            let columns = trace.csv_columns();
            for (i, row) in streamed.iter().enumerate() {
                for (j, (name, column)) in columns.iter().enumerate() {
                    assert_eq!(
                        column[i].to_bits(),
                        row[j].to_bits(),
                        "{name} in row {i} at dt = {dt}"
                    );
                }
            }
        }
    }
}

/// `F_in`'s reach between rows holds every row's value and every value at
/// the integrator's points, so the actuator plot reaches the strip's peak
/// |F_in|: at 60 s and α = 1e-10 on the page's 12 ms rows, where `F_in`
/// is above 100 N for 1.6 ms, up to 1.7 kN, as `k̂_e` dives to its floor,
/// and the rows alone stay under 90 N; and for trial B on 1 ms rows.
#[test]
fn the_reach_of_f_in_holds_its_peak_between_rows() {
    let spiking = Params {
        alpha: 1e-10,
        t_end: 60.0,
        ..Params::preset(Preset::TrialB)
    };
    for (params, dt, rows_miss_it) in [
        (spiking, 0.012, true),
        (Params::preset(Preset::TrialB), 0.001, false),
    ] {
        let result = simulate_ok(&params, &fine(dt));
        let (trace, reach) = (&result.trace, &result.f_in_reach);
        assert_eq!(reach.len(), trace.len());
        for i in 0..trace.len() {
            assert!(
                reach.low[i] <= trace.f_in[i] && trace.f_in[i] <= reach.high[i],
                "row {i}: {} not within [{}, {}]",
                trace.f_in[i],
                reach.low[i],
                reach.high[i]
            );
        }
        let reached = max_abs(&reach.low).max(max_abs(&reach.high));
        let peak = result.metrics.peak_abs_f_in;
        // The reach holds the integrator's points and the rows; the metric
        // also locates peaks between points, so it is at least the reach.
        assert!(reached <= peak, "dt = {dt}: reach {reached} above {peak}");
        assert!(
            peak - reached <= 1e-6 * peak,
            "dt = {dt}: {peak} vs {reached}"
        );
        let rows_alone = max_abs(&trace.f_in);
        assert_eq!(
            peak > 10.0 * rows_alone,
            rows_miss_it,
            "dt = {dt}: peak |F_in| {peak} N, rows {rows_alone} N"
        );
    }
}

/// Each point's `F_in` lands in the row whose interval `(t_{i−1}, t_i]`
/// holds it: the reach rebuilt from every point of the same run (an
/// observer of its own) and the rows equals the recorded one, bit for bit.
#[test]
fn the_reach_is_the_points_of_each_rows_interval() {
    #[derive(Default)]
    struct Points(Vec<(f64, f64)>);
    impl Observer for Points {
        fn start(&mut self, _: &ClosedLoop, first: &Point) -> ControlFlow<()> {
            self.0.push((first.t, first.eval.control.f_in));
            ControlFlow::Continue(())
        }
        fn step(&mut self, step: &StepView) -> ControlFlow<()> {
            self.0.push((step.end.t, step.end.eval.control.f_in));
            ControlFlow::Continue(())
        }
    }
    let params = Params::preset(Preset::TrialB);
    for dt in [0.25, 0.3, 0.001] {
        let config = fine(dt);
        let mut points = Points::default();
        run(&params, &config, &mut [&mut points]).unwrap();
        let result = simulate_ok(&params, &config);
        let trace = &result.trace;
        let (mut low, mut high) = (trace.f_in.clone(), trace.f_in.clone());
        for &(t, f_in) in &points.0 {
            // The first row time at or after t, found by a linear scan.
            let i = trace.t.iter().position(|&row| row >= t).unwrap();
            low[i] = low[i].min(f_in);
            high[i] = high[i].max(f_in);
        }
        assert_eq!(result.f_in_reach.low, low, "dt = {dt}");
        assert_eq!(result.f_in_reach.high, high, "dt = {dt}");
        if dt > 0.1 {
            assert!(
                (0..trace.len()).any(|i| high[i] > trace.f_in[i] + 1e-3),
                "dt = {dt}: some row's interval reaches past its value"
            );
        }
    }
}

/// A run with no observer integrates exactly what the others do.
#[test]
fn observers_do_not_change_the_solution() {
    let params = Params::preset(Preset::TrialB);
    let config = fine(0.001);
    let bare = run(&params, &config, &mut []).unwrap();
    let traced = simulate_ok(&params, &config);
    assert_eq!(bare, traced.stats);
}

/// The page's own K × B_t plane (a 10 × 10 grid over the schema's slider
/// ranges, trial B otherwise) completes, at both of the page's tolerances:
/// before the floor at a tenth of k̂_e(0), 14 % of it failed as k̂_e fell to 0.
#[test]
fn the_pages_gain_plane_completes() {
    use forcetrack_core::schema;
    use forcetrack_core::Tolerance;
    let range = |name: &str| {
        let slider = schema::spec(name).unwrap().slider.unwrap();
        (slider.min, slider.max)
    };
    let ((k_lo, k_hi), (bt_lo, bt_hi)) = (range("k"), range("bt"));
    for tolerance in [Tolerance::Accurate, Tolerance::Ode45] {
        let config = SimConfig {
            dt: 5.0,
            tolerance,
            ..SimConfig::default()
        };
        let mut failed = Vec::new();
        for i in 0..10 {
            for j in 0..10 {
                let mut params = Params::preset(Preset::TrialB);
                params
                    .set("k", k_lo + (k_hi - k_lo) * f64::from(i) / 9.0)
                    .unwrap();
                params
                    .set("bt", bt_lo + (bt_hi - bt_lo) * f64::from(j) / 9.0)
                    .unwrap();
                if let Err(error) = run_metrics(&params, &config) {
                    failed.push(format!("K = {}, B_t = {}: {error}", params.k, params.b_t));
                }
            }
        }
        println!(
            "{tolerance:?}: {} of 100 runs completed",
            100 - failed.len()
        );
        assert!(failed.len() <= 2, "{tolerance:?}: {failed:#?}");
    }
}

/// Sample periods and horizons whose last instant `k·T_s` is a rounded
/// product a few ulps before `t_end` (`10000 × 0.0006 = 5.999999999999999`)
/// or before a breakpoint: each run completes, its last row at `t_end`.
#[test]
fn sampled_runs_end_at_t_end_whatever_the_rounding_of_k_ts() {
    let mut cases = vec![
        (0.0006, 6.0, false),
        (0.0045, 13.5, false),
        (0.0003, 5.0, true),
    ];
    // A grid of the slider's periods against whole and half horizons, 20 in all.
    for ts in [0.0007, 0.0011, 0.0013, 0.0017, 0.0021] {
        for t_end in [1.5, 2.0, 3.0, 4.5] {
            cases.push((ts, t_end, false));
        }
    }
    let mut rounded = 0;
    for (ts, t_end, step) in cases {
        let mut params = Params::preset(Preset::TrialB);
        params.set("ts", ts).unwrap();
        params.set("t_end", t_end).unwrap();
        if step {
            params.setpoint.shape = forcetrack_core::Shape::Step;
            params.set("fd_t1", 3.6).unwrap();
        }
        let instants = (t_end / ts).round();
        if instants * ts != t_end {
            rounded += 1;
        }
        let config = SimConfig {
            dt: 0.5,
            ..SimConfig::default()
        };
        let result = simulate(&params, &config)
            .unwrap_or_else(|e| panic!("ts = {ts}, t_end = {t_end}: {e}"));
        assert_eq!(result.trace.t.last(), Some(&t_end), "ts = {ts}");
    }
    assert!(
        rounded >= 5,
        "only {rounded} cases with a rounded last instant"
    );
}

/// The run from the report: under ode45 the rows' `|F_in|` reached 241.6 N
/// at contact onset, between step ends whose largest was 208.3 N.
#[test]
fn peak_abs_f_in_is_located_between_step_ends() {
    let mut params = Params::preset(Preset::TrialB);
    params.set("be", 2908.56478429369).unwrap();
    params.set("mt", 0.6137296714501125).unwrap();
    params.set("k_hat0_pct", 2.08850573351739).unwrap();
    let config = SimConfig {
        tolerance: Tolerance::Ode45,
        ..SimConfig::default()
    };
    let result = simulate_ok(&params, &config);
    let rows = max_abs(&result.trace.f_in);
    let peak = result.metrics.peak_abs_f_in;
    assert!(rows > 241.0, "rows reach {rows} N");
    assert!(peak >= rows, "metric {peak} N below the rows' {rows} N");
    assert!(
        peak < 1.1 * rows,
        "metric {peak} N far above the rows' {rows} N"
    );
}

/// Against a moving set-point the tracking metrics are the RMS and the
/// largest `|F_e − F_d|` after a sine's first period or a ramp's end, as a
/// fine trace gives them; a constant set-point has none.
#[test]
fn tracking_metrics_agree_with_a_fine_trace() {
    let dt = 1e-4;
    for (shape, from) in [
        (forcetrack_core::Shape::Sine, 0.5),
        (forcetrack_core::Shape::Ramp, 2.0),
    ] {
        let mut params = Params::preset(Preset::TrialB);
        params.setpoint.shape = shape;
        params.set("fd_frequency", 2.0).unwrap();
        params.set("fd_amplitude", 0.3).unwrap();
        params.set("fd_t1", 1.0).unwrap();
        params.set("fd_rise", 1.0).unwrap();
        params.set("fd2", 1.5).unwrap();
        let result = simulate_ok(&params, &fine(dt));
        let trace = &result.trace;
        let first = trace.t.iter().position(|&t| t >= from - 1e-12).unwrap();
        let errors: Vec<f64> = (first..trace.len())
            .map(|i| trace.f_e[i] - trace.f_d[i])
            .collect();
        let squares: Vec<f64> = errors.iter().map(|e| e * e).collect();
        let rms = (forcetrack_tests::simpson(&squares, dt) / (5.0 - from)).sqrt();
        let largest = max_abs(&errors);
        let metrics = result.metrics;
        let (got_rms, got_max) = (metrics.tracking_rms.unwrap(), metrics.tracking_max.unwrap());
        assert!(
            (got_rms - rms).abs() < 1e-3 * rms,
            "{shape:?}: RMS {got_rms} vs {rms}"
        );
        assert!(
            got_max <= largest * (1.0 + 1e-6) && got_max > largest * 0.999,
            "{shape:?}: max {got_max} vs {largest}"
        );
    }
    let constant = simulate_ok(&Params::preset(Preset::TrialB), &fine(0.01)).metrics;
    assert_eq!((constant.tracking_rms, constant.tracking_max), (None, None));
}

/// An outside tester's cases: a horizon a few ulps past a sample instant
/// (`t_end = k·T_s·(1 + 1e-15)`), and a step set-point whose breakpoint
/// lies a period's fraction before an instant (the step from the
/// breakpoint was proposed a sliver short of the instant, 2.2e-15 s, which
/// no step could then take). Each completes at `t_end`.
#[test]
fn sampled_runs_complete_near_instants_and_breakpoints() {
    let mut cases: Vec<(f64, f64, Option<f64>)> = vec![
        (0.0006, 0.7050000000000007, None),
        (1e-5, 0.01786000000000002, None),
        (3e-5, 0.027300000000000033, None),
        (0.0011, 5.0, Some(2.1)),
        (0.0011, 5.0, Some(1.6)),
        (0.0022, 5.0, Some(3.7)),
    ];
    for (k, ts) in [(701, 0.0007), (1234, 0.0013), (433, 0.0023)] {
        cases.push((ts, k as f64 * ts * (1.0 + 1e-15), None));
    }
    for (ts, t_end, step_at) in cases {
        let mut params = Params::preset(Preset::TrialB);
        params.set("ts", ts).unwrap();
        params.set("t_end", t_end).unwrap();
        if let Some(t1) = step_at {
            params.setpoint.shape = forcetrack_core::Shape::Step;
            params.set("fd_t1", t1).unwrap();
        }
        let config = SimConfig {
            dt: t_end,
            ..SimConfig::default()
        };
        let result = simulate(&params, &config)
            .unwrap_or_else(|e| panic!("ts = {ts}, t_end = {t_end}, step at {step_at:?}: {e}"));
        assert_eq!(result.trace.t.last(), Some(&t_end), "ts = {ts}");
    }
}
