//! The web layer in a real browser (headless Chromium through
//! wasm-bindgen-test-runner; `cargo xtask test` runs these): the core's
//! numbers survive compilation to wasm, errors reach JavaScript with the
//! parameter named, a Run says which inputs made it, the Figure draws on
//! canvases without simulating, and the page's controls agree with the
//! schema. `tests/worker.rs` runs a Model in a Web Worker.
#![cfg(target_arch = "wasm32")]

use forcetrack_core::schema::{Default as SchemaDefault, Scale, PARAMS};
use forcetrack_core::{simulate, Params, Preset, SimConfig, METRICS};
use forcetrack_web::{memory_bytes, Figure, Model, Run};
use js_sys::Reflect;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{CanvasRenderingContext2d, DomParser, Element, HtmlCanvasElement, SupportedType};

wasm_bindgen_test_configure!(run_in_browser);

/// docs/model.md, trial B at t = 5 s (independent 8th-order reference). wasm's
/// `powf` is not bit-identical to native, so compare with a tolerance.
const X_AT_5S: f64 = 0.213790;
const F_E_AT_5S: f64 = 0.999908;
const TOLERANCE: f64 = 1e-4;

const PANEL_IDS: [&str; 5] = [
    "t-position",
    "t-stiffness",
    "t-force",
    "t-actuator",
    "t-energy",
];

/// The page, as served (checked against the schema below).
const INDEX_HTML: &str = include_str!("../../www/index.html");

/// Adds (once) five laid-out 480×300 canvases with the given ids.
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

fn new_figure() -> Figure {
    ensure_canvases();
    Figure::new(
        PANEL_IDS[0],
        PANEL_IDS[1],
        PANEL_IDS[2],
        PANEL_IDS[3],
        PANEL_IDS[4],
    )
    .unwrap_or_else(|e| panic!("Figure::new: {}", message(e)))
}

fn simulate_model(model: &mut Model) -> Run {
    model
        .simulate()
        .unwrap_or_else(|e| panic!("simulate: {}", message(e)))
}

fn field(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

fn number(object: &JsValue, key: &str) -> f64 {
    field(object, key)
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{key}`"))
}

fn text(object: &JsValue, key: &str) -> String {
    field(object, key)
        .as_string()
        .unwrap_or_else(|| panic!("no string `{key}`"))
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
fn a_run_of_trial_b_reports_its_metrics_finals_and_counters() {
    let mut model = Model::new();
    let run = simulate_model(&mut model);
    assert!(!run.is_empty());
    let finals: JsValue = run.finals().into();
    assert!((number(&finals, "f_e") - F_E_AT_5S).abs() < TOLERANCE);
    assert!((number(&finals, "x") - X_AT_5S).abs() < TOLERANCE);
    assert_eq!(number(&finals, "t"), 5.0);
    let metrics: JsValue = run.metrics().into();
    // Every metric of the core's table is there, the new ones included.
    for (name, _, _) in METRICS {
        assert!(
            Reflect::has(&metrics, &JsValue::from_str(name)).unwrap_or(false),
            "{name}"
        );
    }
    assert!(number(&metrics, "final_force_error").abs() < 1e-3);
    assert!(number(&metrics, "contact_time") > 0.0);
    assert!(number(&metrics, "iae") > 0.0);
    assert!(number(&metrics, "peak_abs_f_in") > 0.0);
    let stats: JsValue = run.stats().into();
    assert_eq!(number(&stats, "rows"), 5001.0);
    assert!(number(&stats, "steps") > 100.0 && number(&stats, "sim_ms") >= 0.0);
    let settings: JsValue = run.settings().into();
    assert_eq!(text(&settings, "preset"), "trial-b");
    assert_eq!(text(&settings, "integrator"), "accurate");
    assert_eq!(text(&settings, "controller"), "adaptive");
    // What is shown is what is set.
    assert_eq!(run.describe_difference(&model), "");
    let specs = Run::metric_specs();
    assert_eq!(specs.length() as usize, METRICS.len());
    assert_eq!(text(&specs.get(6), "unit"), "N·s");
}

#[wasm_bindgen_test]
fn out_of_range_values_are_refused_with_the_schemas_range() {
    let mut model = Model::new();
    let error = message(
        model
            .set_param("n", 5.0)
            .expect_err("n = 5 must be refused"),
    );
    assert!(error.contains("n = 5"), "{error}");
    assert!(error.contains("allowed 1 to 2"), "{error}");
    // Nothing changed.
    assert_eq!(model.get_param("n").ok(), Some(1.8));

    // The horizon has one range, the schema's (0.001 to 10000 s).
    let error = message(model.set_param("t_end", 1e6).expect_err("t_end too long"));
    assert!(
        error.contains("t_end") && error.contains("allowed 0.001 to 10000 s"),
        "{error}"
    );
    for t_end in [0.001, 60.5, 10_000.0] {
        model
            .set_param("t_end", t_end)
            .unwrap_or_else(|e| panic!("t_end = {t_end}: {}", message(e)));
        assert_eq!(model.get_param("t_end").ok(), Some(t_end));
    }
    let error = message(model.set_param("warp", 1.0).expect_err("unknown name"));
    assert!(error.contains("warp"), "{error}");
    let error = message(
        model
            .set_integrator("euler")
            .expect_err("unknown integrator"),
    );
    assert!(error.contains("euler"), "{error}");
    let error = message(model.set_controller("pid").expect_err("unknown controller"));
    assert!(error.contains("pid"), "{error}");
}

#[wasm_bindgen_test]
fn derived_parameters_follow_until_set() {
    let mut model = Model::new();
    assert_eq!(model.is_derived("k_hat0").ok(), Some(true));
    assert_eq!(model.get_param("k_hat0").ok(), Some(37.5));
    assert_eq!(model.is_derived("ke").ok(), Some(false));
    assert_eq!(model.get_param("k_hat_max").ok(), Some(f64::INFINITY));
    model
        .set_param("k_hat0", 40.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(model.is_derived("k_hat0").ok(), Some(false));
    assert!(model.is_derived("nope").is_err());
}

#[wasm_bindgen_test]
fn a_failed_run_leaves_its_target_empty_and_the_shown_run_says_what_made_it() {
    let mut model = Model::new();
    let mut shown = Run::new();
    model
        .simulate_into(&mut shown)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    let mut next = Run::new();
    model
        .set_param("alpha", 1e-12)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    let error = message(model.simulate_into(&mut next).expect_err("α = 1e-12 fails"));
    assert!(error.contains("t ="), "{error}");
    assert!(next.is_empty());
    assert!(!shown.is_empty());
    assert_eq!(shown.describe_difference(&model), "α = 1e-7 s²·m²ⁿ");
    assert_eq!(
        shown.describe_param("alpha").ok().as_deref(),
        Some("α = 1e-7 s²·m²ⁿ")
    );
    assert_eq!(shown.param("alpha").ok(), Some(1e-7));

    model
        .set_param("alpha", 1e-7)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(shown.describe_difference(&model), "");
    model
        .set_param("k", 6.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    model
        .set_param("bt", 3.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    model
        .set_integrator("ode45")
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(
        shown.describe_difference(&model),
        "B_t = 2 N·s/m, K = 25 1/s, accurate integrator"
    );
    // A copy (a pinned run) keeps its inputs while the model moves on.
    let pinned = shown.copy();
    model
        .simulate_into(&mut shown)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(shown.describe_difference(&model), "");
    assert_eq!(pinned.param("k").ok(), Some(25.0));
}

#[wasm_bindgen_test]
fn the_figure_paints_all_five_canvases_at_their_css_size_and_never_simulates() {
    let mut model = Model::new();
    let run = simulate_model(&mut model);
    let mut baseline = Run::new();
    model
        .simulate_baseline_into(&mut baseline)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(text(&baseline.settings().into(), "controller"), "frozen");
    let stats: JsValue = baseline.stats().into();
    assert_eq!(number(&stats, "rows"), 1001.0);
    let simulations = model.simulations();

    let mut figure = new_figure();
    figure
        .set_overlay(Figure::overlay_slots() - 1, &baseline)
        .unwrap_or_else(|e| panic!("overlay: {}", message(e)));
    let draw_ms = figure
        .draw(&run)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    assert!(draw_ms >= 0.0);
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
    // A resize redraws the same Run.
    figure.invalidate_layout();
    figure
        .draw(&run)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    assert_eq!(model.simulations(), simulations);
    // An empty Run is refused, not drawn.
    let error = message(figure.draw(&Run::new()).expect_err("empty run"));
    assert!(error.contains("no result"), "{error}");
}

/// Pixels of `canvas` within 8 of `colour` in each channel.
fn pixels_of(canvas: &HtmlCanvasElement, colour: &str) -> usize {
    let channel = |at: usize| u8::from_str_radix(&colour[at..at + 2], 16).expect("hex colour");
    let wanted = [channel(1), channel(3), channel(5)];
    let context: CanvasRenderingContext2d = canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into().ok())
        .expect("a 2D context");
    let data = context
        .get_image_data(
            0.0,
            0.0,
            f64::from(canvas.width()),
            f64::from(canvas.height()),
        )
        .expect("pixels")
        .data();
    data.chunks_exact(4)
        .filter(|px| (0..3).all(|i| px[i].abs_diff(wanted[i]) <= 8))
        .count()
}

#[wasm_bindgen_test]
fn overlays_are_drawn_in_every_panel_in_their_own_styles_until_cleared() {
    let styles = Figure::overlay_styles();
    assert_eq!(styles.length(), Figure::overlay_slots());
    assert_eq!(Figure::overlay_slots(), 6);
    let colours: Vec<String> = styles.iter().map(|style| text(&style, "colour")).collect();
    let dashes: Vec<String> = styles
        .iter()
        .map(|style| format!("{:?}", field(&style, "dash")))
        .collect();
    for i in 0..colours.len() {
        for j in 0..i {
            assert_ne!(colours[i], colours[j], "slots {j} and {i} share a colour");
            assert_ne!(dashes[i], dashes[j], "slots {j} and {i} share a dash");
        }
    }

    let mut model = Model::new();
    let current = simulate_model(&mut model);
    model
        .set_param("k", 60.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    let pinned = simulate_model(&mut model);
    assert_eq!(pinned.difference_label(&current), "K = 60");
    assert_eq!(current.difference_label(&current.copy()), "same inputs");
    let mut figure = new_figure();
    // A pinned run identical to the current one must still show (dashed, on top).
    figure
        .set_overlay(0, &current.copy())
        .unwrap_or_else(|e| panic!("{}", message(e)));
    figure
        .set_overlay(1, &pinned)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    figure
        .draw(&current)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    for canvas in ensure_canvases() {
        for colour in &colours[..2] {
            let count = pixels_of(&canvas, colour);
            assert!(count > 30, "{}: {count} pixels of {colour}", canvas.id());
        }
    }
    // The Figure keeps its own copy: freeing the pinned Run changes nothing drawn.
    drop(pinned);
    figure.invalidate_layout();
    figure
        .draw(&current)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    assert!(pixels_of(&ensure_canvases()[2], &colours[1]) > 30);
    figure
        .clear_overlay(1)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    figure
        .draw(&current)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    for canvas in ensure_canvases() {
        assert!(pixels_of(&canvas, &colours[0]) > 30, "{}", canvas.id());
        assert_eq!(pixels_of(&canvas, &colours[1]), 0, "{}", canvas.id());
    }
    figure.clear_overlays();
    figure
        .draw(&current)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    assert_eq!(pixels_of(&ensure_canvases()[0], &colours[0]), 0);
    // Wrong slots and empty runs are refused.
    let error = message(figure.set_overlay(6, &current).expect_err("slot 6"));
    assert!(error.contains("0 to 5"), "{error}");
    let error = message(figure.set_overlay(0, &Run::new()).expect_err("empty"));
    assert!(error.contains("no result"), "{error}");
    assert!(figure.clear_overlay(9).is_err());
}

/// Runs `cycle(warm)` (every buffer reaches its working size), then checks
/// that `cycle(cycles)` leaves wasm memory as it was, to the byte.
fn assert_memory_flat(warm: usize, cycles: usize, mut cycle: impl FnMut(usize)) {
    cycle(warm);
    let before = memory_bytes();
    cycle(cycles);
    let after = memory_bytes();
    assert_eq!(after, before, "grew from {before} to {after} bytes");
}

/// Every panel's pixels, as PNG data URLs.
fn panel_pictures() -> Vec<String> {
    ensure_canvases()
        .iter()
        .map(|canvas| canvas.to_data_url().expect("a data URL"))
        .collect()
}

#[wasm_bindgen_test]
fn a_figure_draws_the_same_pixels_after_another_view_and_overlays() {
    // The canvas pen sets a style only when it changes: whatever was drawn
    // before, the same run in the same view gives the same pixels.
    let mut model = Model::new();
    let mut figure = new_figure();
    let shown = simulate_model(&mut model);
    figure
        .draw(&shown)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    let first = panel_pictures();
    model
        .set_param("k", 60.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    let other = simulate_model(&mut model);
    for view in ["dark", "projector", "light"] {
        figure
            .set_theme(view)
            .unwrap_or_else(|e| panic!("{}", message(e)));
        figure
            .set_overlay(0, &other)
            .unwrap_or_else(|e| panic!("{}", message(e)));
        figure
            .draw(&other)
            .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    }
    figure.clear_overlays();
    figure
        .draw(&shown)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    let again = panel_pictures();
    for (i, (a, b)) in first.iter().zip(&again).enumerate() {
        assert!(a == b, "panel {} differs after other views", PANEL_IDS[i]);
    }
}

#[wasm_bindgen_test]
fn pinning_and_unpinning_overlays_does_not_grow_wasm_memory() {
    let mut model = Model::new();
    let mut figure = new_figure();
    let shown = simulate_model(&mut model);
    assert_memory_flat(20, 200, |count| {
        for i in 0..count {
            let pinned = shown.copy();
            figure
                .set_overlay((i % 5) as u32, &pinned)
                .unwrap_or_else(|e| panic!("{}", message(e)));
            drop(pinned); // what `run.free()` does from JavaScript
            if i % 7 == 0 {
                figure.clear_overlays();
            }
            figure
                .draw(&shown)
                .unwrap_or_else(|e| panic!("draw: {}", message(e)));
        }
    });
}

#[wasm_bindgen_test]
fn presets_and_settings_change_the_run() {
    let mut model = Model::new();
    model
        .set_param("t_end", 4.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    model
        .load_preset("trial-a")
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(model.get_param("ke").ok(), Some(40.0));
    assert_eq!(model.get_param("fd").ok(), Some(0.25));
    assert_eq!(text(&model.settings().into(), "preset"), "trial-a");
    // The horizon stays as chosen.
    assert_eq!(model.get_param("t_end").ok(), Some(4.0));
    model
        .set_param("t_end", 5.0)
        .unwrap_or_else(|e| panic!("{}", message(e)));
    model
        .set_controller("frozen")
        .unwrap_or_else(|e| panic!("{}", message(e)));
    assert_eq!(text(&model.settings().into(), "controller"), "frozen");
    let run = simulate_model(&mut model);
    // docs/model.md: frozen estimates settle at 0.31975 N in trial A, +27.9 %.
    assert!((number(&run.finals().into(), "f_e") - 0.31975).abs() < 1e-3);
    assert_eq!(text(&run.settings().into(), "preset"), "trial-a");
    assert!(model.load_preset("trial-c").is_err());
}

#[wasm_bindgen_test]
fn simulating_and_drawing_into_reused_runs_does_not_grow_wasm_memory() {
    let mut model = Model::new();
    let mut figure = new_figure();
    let (mut shown, mut next, mut baseline) = (Run::new(), Run::new(), Run::new());
    assert_memory_flat(20, 300, |count| {
        for i in 0..count {
            let k_e = if i % 2 == 0 { 51.0 } else { 50.0 };
            model
                .set_param("ke", k_e)
                .unwrap_or_else(|e| panic!("{}", message(e)));
            model
                .simulate_into(&mut next)
                .unwrap_or_else(|e| panic!("{}", message(e)));
            std::mem::swap(&mut shown, &mut next);
            model
                .simulate_baseline_into(&mut baseline)
                .unwrap_or_else(|e| panic!("{}", message(e)));
            figure
                .set_overlay(Figure::overlay_slots() - 1, &baseline)
                .unwrap_or_else(|e| panic!("overlay: {}", message(e)));
            figure
                .draw(&shown)
                .unwrap_or_else(|e| panic!("draw: {}", message(e)));
        }
    });
}

#[wasm_bindgen_test]
fn the_schema_reaches_javascript_whole() {
    let schema = Model::schema();
    assert_eq!(schema.length() as usize, PARAMS.len());
    for (i, spec) in PARAMS.iter().enumerate() {
        let entry = schema.get(i as u32);
        assert_eq!(text(&entry, "name"), spec.name);
        assert_eq!(text(&entry, "symbol"), spec.symbol);
        assert_eq!(text(&entry, "unit"), spec.unit);
        assert_eq!(number(&entry, "min"), spec.min);
        assert_eq!(number(&entry, "max"), spec.max);
        assert_eq!(text(&entry, "group"), spec.group.name());
        let slider = field(&entry, "slider");
        match spec.slider {
            Some(s) => {
                assert_eq!(number(&slider, "min"), s.min, "{}", spec.name);
                assert_eq!(number(&slider, "step"), s.step, "{}", spec.name);
                assert_eq!(text(&slider, "scale"), s.scale.name(), "{}", spec.name);
            }
            None => assert!(slider.is_null(), "{}", spec.name),
        }
        match spec.default {
            SchemaDefault::Value(v) => assert_eq!(number(&entry, "default"), v),
            SchemaDefault::Derived(how) => {
                assert!(field(&entry, "default").is_null());
                assert_eq!(text(&entry, "derived"), how);
            }
        }
    }
}

fn attribute(element: &Element, name: &str) -> Option<f64> {
    element.get_attribute(name).and_then(|v| v.parse().ok())
}

/// Equal up to rounding (`log10(1e-9)` is not exactly −9), relatively.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// Every `input[data-param]` of `www/index.html` against the schema: the
/// name exists; a slider's min/max/step/scale are the schema's slider (log
/// sliders in log₁₀ units) and it starts at the default; a number box's
/// min/max are the allowed range; the label shows the unit; and every
/// parameter with a slider has both controls.
#[wasm_bindgen_test]
fn the_pages_controls_agree_with_the_schema() {
    let parser = DomParser::new().expect("DOMParser");
    let page = parser
        .parse_from_string(INDEX_HTML, SupportedType::TextHtml)
        .expect("index.html parses");
    let inputs = page.query_selector_all("input[data-param]").expect("query");
    let mut problems = Vec::new();
    let mut seen: Vec<(String, String)> = Vec::new();
    for i in 0..inputs.length() {
        let Some(input) = inputs.get(i).and_then(|n| n.dyn_into::<Element>().ok()) else {
            continue;
        };
        let name = input.get_attribute("data-param").unwrap_or_default();
        let kind = input.get_attribute("type").unwrap_or_default();
        let Some(spec) = PARAMS.iter().find(|s| s.name == name) else {
            problems.push(format!("data-param=\"{name}\" is not in the schema"));
            continue;
        };
        seen.push((name.clone(), kind.clone()));
        let differs = |what: &str, found: Option<f64>, wanted: f64| {
            (!found.is_some_and(|f| close(f, wanted)))
                .then(|| format!("{name} {kind}: {what} is {found:?}, the schema says {wanted:?}"))
        };
        match kind.as_str() {
            "range" => {
                let Some(slider) = spec.slider else {
                    problems.push(format!("{name} has a slider, the schema none"));
                    continue;
                };
                let log = slider.scale == Scale::Log;
                let position = |v: f64| if log { v.log10() } else { v };
                let scale = input
                    .get_attribute("data-scale")
                    .unwrap_or_else(|| "linear".into());
                if scale != slider.scale.name() {
                    problems.push(format!(
                        "{name}: data-scale {scale}, the schema {}",
                        slider.scale.name()
                    ));
                }
                problems.extend(differs(
                    "min",
                    attribute(&input, "min"),
                    position(slider.min),
                ));
                problems.extend(differs(
                    "max",
                    attribute(&input, "max"),
                    position(slider.max),
                ));
                problems.extend(differs("step", attribute(&input, "step"), slider.step));
                if let SchemaDefault::Value(v) = spec.default {
                    problems.extend(differs("value", attribute(&input, "value"), position(v)));
                }
                problems.extend(unit_problem(&page, &input, spec.name, spec.unit));
            }
            "number" => {
                problems.extend(differs("min", attribute(&input, "min"), spec.min));
                problems.extend(differs("max", attribute(&input, "max"), spec.max));
                if let SchemaDefault::Value(v) = spec.default {
                    problems.extend(differs("value", attribute(&input, "value"), v));
                }
            }
            other => problems.push(format!("{name}: input of type {other}")),
        }
    }
    for spec in PARAMS.iter().filter(|s| s.slider.is_some()) {
        for kind in ["range", "number"] {
            if !seen.iter().any(|(n, k)| n == spec.name && k == kind) {
                problems.push(format!("{} has no {kind} input", spec.name));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The `.unit` of the slider's label: the schema's unit, first (`(N/mⁿ)`,
/// `(% of the truth)`, `(s²·m²ⁿ, log slider)`), or "no unit" when it has none.
fn unit_problem(
    page: &web_sys::Document,
    input: &Element,
    name: &str,
    unit: &str,
) -> Option<String> {
    let selector = format!("label[for=\"{}\"] .unit", input.id());
    let Some(shown) = page
        .query_selector(&selector)
        .ok()
        .flatten()
        .and_then(|e| e.text_content())
    else {
        return Some(format!("{name}: no label with a .unit for #{}", input.id()));
    };
    let inner = shown
        .trim()
        .trim_start_matches('(')
        .trim_end_matches(')')
        .to_owned();
    let ok = if unit.is_empty() {
        inner.starts_with("no unit")
    } else {
        inner == unit
            || inner.starts_with(&format!("{unit} "))
            || inner.starts_with(&format!("{unit},"))
    };
    (!ok).then(|| format!("{name}: label shows unit \"{shown}\", the schema \"{unit}\""))
}

/// The native record of a noisy sampled run (`tests/data/noisy-run.txt`,
/// checked natively by tests/sampled.rs): trial B sampled at 1 ms, noise
/// 1e-4 m and 1e-3 m/s, seed 42, 1 s, a row every 0.1 s; `t`, then the bits
/// of `x` and `F_in`. One seed must give one run in wasm too.
const NOISY_RUN: &str = include_str!("../../tests/data/noisy-run.txt");

#[wasm_bindgen_test]
fn a_seed_gives_the_same_noisy_run_as_natively() {
    let mut params = Params::preset(Preset::TrialB);
    for (name, value) in [
        ("ts", 0.001),
        ("seed", 42.0),
        ("noise_x", 1e-4),
        ("noise_v", 1e-3),
        ("t_end", 1.0),
    ] {
        params.set(name, value).unwrap();
    }
    let trace = simulate(
        &params,
        &SimConfig {
            dt: 0.1,
            ..SimConfig::default()
        },
    )
    .unwrap()
    .trace;
    let record: Vec<&str> = NOISY_RUN.lines().collect();
    assert_eq!(record.len(), trace.len());
    for (i, line) in record.iter().enumerate() {
        let fields: Vec<&str> = line.split(' ').collect();
        let bits = |j: usize| f64::from_bits(u64::from_str_radix(fields[j], 16).unwrap());
        let (x, f_in) = (bits(1), bits(2));
        // Within a few ulps of x and of F_in's scale (7 N): the noise stream
        // is the same; the arithmetic may differ in the last bit.
        assert!(
            (trace.x[i] - x).abs() <= 1e-14 * x.abs(),
            "row {i}: x {} vs {x}",
            trace.x[i]
        );
        assert!(
            (trace.f_in[i] - f_in).abs() <= 1e-12 * 7.0,
            "row {i}: F_in {} vs {f_in}",
            trace.f_in[i]
        );
    }
}

#[wasm_bindgen_test]
fn the_figure_publishes_its_plot_areas_and_exports_svg_and_a_2x_bitmap() {
    let mut model = Model::new();
    let run = simulate_model(&mut model);
    let mut figure = new_figure();
    figure
        .draw(&run)
        .unwrap_or_else(|e| panic!("draw: {}", message(e)));
    let areas = figure.plot_areas();
    assert_eq!(areas.length(), 5);
    for (i, area) in areas.iter().enumerate() {
        let (left, top) = (number(&area, "left"), number(&area, "top"));
        let (width, height) = (number(&area, "width"), number(&area, "height"));
        // Inside the 480×300 canvas, with room left for the axes and the legend.
        assert!(left > 20.0 && top > 20.0, "{i}: {left}, {top}");
        assert!(
            left + width < 480.0 && top + height < 300.0,
            "{i}: {width} × {height}"
        );
        assert!(width > 250.0 && height > 120.0, "{i}: {width} × {height}");
        assert_eq!((number(&area, "t0"), number(&area, "t1")), (0.0, 5.0));
    }
    assert_eq!(text(&areas.get(3), "panel"), "actuator");

    let svg = figure
        .svg(&run, "all", 640, 260)
        .unwrap_or_else(|e| panic!("svg: {}", message(e)));
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for caption in [
        "Position",
        "Stiffness estimate",
        "Contact force",
        "Actuator force",
    ] {
        assert!(svg.contains(caption), "{caption} missing from the SVG");
    }
    assert!(
        svg.contains("height=\"1300\""),
        "five panels of 260 px stacked"
    );
    let one = figure
        .svg(&run, "force", 640, 260)
        .unwrap_or_else(|e| panic!("svg: {}", message(e)));
    assert!(one.contains("Contact force") && !one.contains("Position"));
    let refused = figure
        .svg(&run, "velocity", 640, 260)
        .map(drop)
        .map_err(message);
    assert!(refused.unwrap_err().contains("\"velocity\""));

    let document = web_sys::window()
        .and_then(|w| w.document())
        .expect("a document");
    let canvas: HtmlCanvasElement = document
        .create_element("canvas")
        .expect("create canvas")
        .dyn_into()
        .expect("a canvas");
    figure
        .draw_export(&canvas, &run, "energy", 640, 260, 2.0)
        .unwrap_or_else(|e| panic!("draw_export: {}", message(e)));
    assert_eq!((canvas.width(), canvas.height()), (1280, 520));
    assert!(ink(&canvas) > 0.01);
    let too_big = figure
        .draw_export(&canvas, &run, "all", 640, 260, 40.0)
        .map_err(message);
    assert!(too_big.unwrap_err().contains("scale 40"));

    figure
        .set_theme("dark")
        .unwrap_or_else(|e| panic!("theme: {}", message(e)));
    assert_eq!(figure.theme(), "dark");
    assert!(figure
        .set_theme("neon")
        .map_err(message)
        .unwrap_err()
        .contains("projector"));
}
