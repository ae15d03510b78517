//! A Model and its Runs in a dedicated Web Worker (no `window`, no DOM):
//! what a page that simulates off its main thread relies on.
//! `e2e/tests/page-load.test.mjs` also does it from the served page's own glue.
#![cfg(target_arch = "wasm32")]

use forcetrack_web::{Model, Run};
use js_sys::Reflect;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_dedicated_worker);

#[wasm_bindgen_test]
fn a_model_simulates_trial_b_in_a_worker() {
    assert!(
        web_sys::window().is_none(),
        "this test must run in a worker"
    );
    let mut model = Model::new();
    let mut run = Run::new();
    assert!(model.simulate_into(&mut run).is_ok());
    let finals: JsValue = run.finals().into();
    let f_e = Reflect::get(&finals, &JsValue::from_str("f_e"))
        .ok()
        .and_then(|v| v.as_f64())
        .unwrap_or(f64::NAN);
    assert!((f_e - 0.999908).abs() < 1e-4, "F_e(5) = {f_e}");
    let stats: JsValue = run.stats().into();
    let sim_ms = Reflect::get(&stats, &JsValue::from_str("sim_ms"))
        .ok()
        .and_then(|v| v.as_f64());
    assert!(
        sim_ms.is_some_and(|ms| ms > 0.0),
        "worker clock: {sim_ms:?}"
    );
    assert_eq!(
        Model::schema().length() as usize,
        forcetrack_core::schema::PARAMS.len()
    );
    assert!(model.set_param("ke", 60.0).is_ok());
    assert_eq!(run.describe_difference(&model), "k_e = 50 N/mⁿ");
}

#[wasm_bindgen_test]
fn a_gain_map_cell_in_a_worker_is_the_cores_run_cell_for_its_values() {
    use forcetrack_core::sweep::run_cell;
    use forcetrack_core::{Params, Preset, SimConfig, Tolerance};
    use forcetrack_web::GainMap;

    let mut model = Model::new();
    assert!(model.set_integrator("ode45").is_ok());
    assert!(model.set_param("fd", 1.5).is_ok());
    let map = GainMap::new(&model, "k", "bt", 64).unwrap_or_else(|_| panic!("a K × B_t map"));
    assert_eq!(map.cells(), 4096);
    let mut base = Params::preset(Preset::TrialB);
    base.set("fd", 1.5).expect("F_d");
    // The page's run settings: its step budget, the chosen integrator.
    let config = SimConfig {
        tolerance: Tolerance::Ode45,
        max_steps: Some(50_000),
        ..SimConfig::default()
    };
    for index in [0_u32, 63, 64 * 20 + 40, 4095] {
        let (x, y) = (map.x_of(index), map.y_of(index));
        let mut cell = [f64::NAN; forcetrack_core::METRICS.len()];
        let failure = map
            .run_cell(index, &mut cell)
            .unwrap_or_else(|_| panic!("cell {index}"));
        let expected = run_cell(&base, &config, ("k", x), ("bt", y)).expect("the core's cell runs");
        assert_eq!(failure, None, "cell {index}");
        for ((name, value), got) in expected.entries().into_iter().zip(cell) {
            match value {
                Some(value) => assert_eq!(got.to_bits(), value.to_bits(), "cell {index} {name}"),
                None => assert!(got.is_nan(), "cell {index} {name}: {got} for none"),
            }
        }
    }
    // The axes are the sliders' ranges, ends exact, and the same as axis_values.
    let xs = GainMap::axis_values("k", 64).unwrap_or_default();
    assert_eq!(
        (xs[0], xs[63], map.x_of(63), map.y_of(4095)),
        (1.0, 100.0, 100.0, 10.0)
    );
    let alpha = GainMap::axis_values("alpha", 64).unwrap_or_default();
    assert_eq!((alpha[0], alpha[63]), (1e-9, 1e-5));
    assert!(
        (alpha[32] / alpha[31] - alpha[1] / alpha[0]).abs() < 1e-9,
        "α's axis is log"
    );
    // A parameter without a slider is no axis.
    assert!(GainMap::new(&model, "x0", "bt", 64).is_err());
    assert!(GainMap::new(&model, "k", "k", 64).is_err());
    // The state a worker starts from is the model's, exactly.
    let mut copy = Model::new();
    assert!(copy.apply_state_query(&model.state_query()).is_ok());
    assert_eq!(copy.state_query(), "preset=trial-b&fd=1.5&integrator=ode45");
    // Numbers parsed by JavaScript's `Number` in wasm come back bit for bit.
    let mut tricky = Model::new();
    for (name, value) in [
        ("bt", 0.1 + 0.2),
        ("alpha", 1.122_018_454_301_963_3e-7),
        ("ke", 5.0 + 95.0 * (17.0 / 63.0)),
    ] {
        assert!(tricky.set_param(name, value).is_ok());
    }
    let mut back = Model::new();
    assert!(back.apply_state_query(&tricky.state_query()).is_ok());
    assert_eq!(back.state_query(), tricky.state_query());
    for name in ["bt", "alpha", "ke"] {
        let (a, b) = (back.get_param(name).ok(), tricky.get_param(name).ok());
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{name}");
    }
    assert!(back.apply_state_query("k=0x10").is_err());
    assert!(back.apply_state_query("k=Infinity").is_err());
}
