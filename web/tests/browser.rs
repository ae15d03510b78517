//! The web layer in a real browser (headless Chromium through
//! wasm-bindgen-test-runner; `cargo xtask test` runs these):
//! the core's numbers survive compilation to wasm, errors reach JavaScript
//! with the parameter named, and the App draws on canvases.
#![cfg(target_arch = "wasm32")]

use forcetrack_core::{simulate, Params, Preset, SimConfig};
use forcetrack_web::{memory_bytes, App};
use js_sys::Reflect;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

wasm_bindgen_test_configure!(run_in_browser);

/// MODEL.md, trial B at t = 5 s (independent 8th-order reference). wasm's
/// `powf` is not bit-identical to native, so compare with a tolerance.
const X_AT_5S: f64 = 0.213790;
const F_E_AT_5S: f64 = 0.999908;
const TOLERANCE: f64 = 1e-4;

const PANEL_IDS: [&str; 4] = ["t-position", "t-stiffness", "t-force", "t-energy"];

/// Adds (once) four laid-out 480×300 canvases with the given ids.
fn ensure_canvases() -> Vec<HtmlCanvasElement> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .expect("a document");
    let body = document.body().expect("a body");
    PANEL_IDS
        .iter()
        .map(|id| {
            if let Some(existing) = document.get_element_by_id(id) {
                return existing.dyn_into().expect("a canvas");
            }
            let canvas: HtmlCanvasElement = document
                .create_element("canvas")
                .expect("create canvas")
                .dyn_into()
                .expect("a canvas");
            canvas.set_id(id);
            canvas
                .set_attribute("style", "display:block;width:480px;height:300px")
                .expect("style");
            body.append_child(&canvas).expect("append");
            canvas
        })
        .collect()
}

fn new_app() -> App {
    ensure_canvases();
    App::new(PANEL_IDS[0], PANEL_IDS[1], PANEL_IDS[2], PANEL_IDS[3])
        .unwrap_or_else(|_| panic!("App::new failed"))
}

fn number(frame: &JsValue, key: &str) -> f64 {
    Reflect::get(frame, &JsValue::from_str(key))
        .ok()
        .and_then(|value| value.as_f64())
        .unwrap_or_else(|| panic!("frame has no number `{key}`"))
}

/// The message of an error thrown towards JavaScript.
fn message(error: impl Into<JsValue>) -> String {
    let value: JsValue = error.into();
    value
        .dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .unwrap_or_else(|| format!("{value:?}"))
}

/// Share of pixels that are not (near) white.
fn ink(canvas: &HtmlCanvasElement) -> f64 {
    let context: CanvasRenderingContext2d = canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into().ok())
        .expect("a 2D context");
    let (width, height) = (canvas.width(), canvas.height());
    let data = context
        .get_image_data(0.0, 0.0, f64::from(width), f64::from(height))
        .expect("pixels")
        .data();
    let drawn = data
        .chunks_exact(4)
        .filter(|px| px[0] < 200 || px[1] < 200 || px[2] < 200)
        .count();
    drawn as f64 / f64::from(width * height)
}

#[wasm_bindgen_test]
fn trial_b_simulated_in_wasm_matches_the_reference_at_5_s() {
    let result = simulate(&Params::preset(Preset::TrialB), &SimConfig::default())
        .expect("trial B simulates");
    let trace = &result.trace;
    let last = trace.len() - 1;
    assert!((trace.t[last] - 5.0).abs() < 1e-12);
    assert!(
        (trace.x[last] - X_AT_5S).abs() < TOLERANCE,
        "x(5) = {}",
        trace.x[last]
    );
    assert!(
        (trace.f_e[last] - F_E_AT_5S).abs() < TOLERANCE,
        "F_e(5) = {}",
        trace.f_e[last]
    );
}

#[wasm_bindgen_test]
fn app_redraw_reports_trial_b_metrics_and_timings() {
    let mut app = new_app();
    let frame = app
        .redraw()
        .unwrap_or_else(|e| panic!("redraw: {}", message(e)));
    assert!((number(&frame, "final_force") - F_E_AT_5S).abs() < TOLERANCE);
    assert!(number(&frame, "final_force_error").abs() < 1e-3);
    assert!(number(&frame, "sim_ms") >= 0.0 && number(&frame, "draw_ms") >= 0.0);
    assert!(number(&frame, "contact_time") > 0.0);
}

#[wasm_bindgen_test]
fn out_of_range_parameter_is_refused_with_its_name_and_range() {
    let mut app = new_app();
    let error = message(app.set_param("n", 5.0).expect_err("n = 5 must be refused"));
    assert!(error.contains("n = 5"), "{error}");
    assert!(error.contains("allowed 1 to 2"), "{error}");
    // Nothing changed.
    assert_eq!(app.get_param("n").ok(), Some(1.8));

    let error = message(app.set_param("t_end", 1e6).expect_err("t_end too long"));
    assert!(error.contains("t_end"), "{error}");
    let error = message(app.set_param("warp", 1.0).expect_err("unknown name"));
    assert!(error.contains("warp"), "{error}");
    let error = message(app.set_integrator("euler").expect_err("unknown integrator"));
    assert!(error.contains("euler"), "{error}");
}

#[wasm_bindgen_test]
fn redraw_paints_all_four_canvases_at_their_css_size() {
    let mut app = new_app();
    app.set_show_baseline(true);
    app.redraw()
        .unwrap_or_else(|e| panic!("redraw: {}", message(e)));
    let ratio = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    for canvas in ensure_canvases() {
        let expected = (480.0 * ratio).round() as u32;
        assert_eq!(canvas.width(), expected, "{} backing width", canvas.id());
        let share = ink(&canvas);
        assert!(
            share > 0.01,
            "{}: {:.3} % drawn",
            canvas.id(),
            100.0 * share
        );
    }
}

#[wasm_bindgen_test]
fn presets_and_settings_change_the_run() {
    let mut app = new_app();
    app.load_preset("trial-a")
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(app.get_param("ke").ok(), Some(40.0));
    assert_eq!(app.get_param("fd").ok(), Some(0.25));
    app.set_controller("frozen")
        .unwrap_or_else(|e| panic!("{}", message(e)));
    let frame = app
        .redraw()
        .unwrap_or_else(|e| panic!("redraw: {}", message(e)));
    // MODEL.md: frozen estimates settle at 0.31975 N in trial A, +27.9 %.
    assert!((number(&frame, "final_force") - 0.31975).abs() < 1e-3);
    assert!(app.load_preset("trial-c").is_err());
}

#[wasm_bindgen_test]
fn redraws_do_not_grow_wasm_memory() {
    let mut app = new_app();
    app.set_show_baseline(true);
    let mut redraw_alternating = |count: usize| {
        for i in 0..count {
            let k_e = if i % 2 == 0 { 51.0 } else { 50.0 };
            app.set_param("ke", k_e)
                .unwrap_or_else(|e| panic!("{}", message(e)));
            app.redraw()
                .unwrap_or_else(|e| panic!("redraw: {}", message(e)));
        }
    };
    // Warm up: every buffer reaches its working size.
    redraw_alternating(20);
    let before = memory_bytes();
    redraw_alternating(300);
    let after = memory_bytes();
    assert_eq!(after, before, "grew from {before} to {after} bytes");
}
