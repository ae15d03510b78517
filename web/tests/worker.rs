//! A Model and its Runs in a dedicated Web Worker (no `window`, no DOM):
//! what a page that simulates off its main thread relies on.
//! `e2e/test.mjs` also does it from the served page's own glue.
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
