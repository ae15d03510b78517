//! A Model's whole state as a short query string, and back: what the gain
//! map's workers start from (and, next, the page's URL).
//!
//! `preset=trial-b&k=40&bt=3&integrator=ode45`: the preset the parameters
//! started from, then every parameter whose value differs from that preset's
//! (a derived parameter only when set explicitly: `k_hat0=30` pins it, its
//! absence lets it follow), by schema name, in schema order, each number
//! printed in the shortest form that parses back to the same `f64`; then the
//! integrator, the controller, the set-point shape and the velocity source
//! when they are not the default (`accurate`, `adaptive`, `constant`,
//! `measured`). [`parse`] of [`query`] gives back the same state, bit for bit.

use forcetrack_core::implementation::Velocity;
use forcetrack_core::schema::{self, PARAMS};
use forcetrack_core::{
    ControllerKind, ParamError, ParamValue, Params, Preset, Shape, SimConfig, Tolerance,
};
use wasm_bindgen::prelude::*;

use js_sys::{Array, Object};

use crate::js::{js_error, put};
use crate::model::{controller_name, integrator_name, Model};
use crate::run::Run;

/// The parameters of `params` that differ from `preset`'s, in schema
/// order: a derived one only when set explicitly.
fn differing(params: &Params, preset: Preset) -> Vec<(&'static str, f64)> {
    let start = Params::preset(preset);
    let mut out = Vec::new();
    for spec in PARAMS {
        let (Ok(ours), Ok(theirs)) = (params.get(spec.name), start.get(spec.name)) else {
            continue;
        };
        let same = match (ours, theirs) {
            (ParamValue::Explicit(a), ParamValue::Explicit(b)) => a.to_bits() == b.to_bits(),
            (ParamValue::Derived(_), ParamValue::Derived(_)) => true,
            _ => false,
        };
        if !same {
            out.push((spec.name, ours.value()));
        }
    }
    out
}

/// The set-point shape and the velocity source where they are not the
/// defaults, as `(key, name)`: the same words in the CLI (`--setpoint step`)
/// and in the link (`setpoint=step`).
fn chosen_shapes(params: &Params) -> impl Iterator<Item = (&'static str, &'static str)> {
    let setpoint = (params.setpoint.shape != Shape::Constant)
        .then(|| ("setpoint", params.setpoint.shape.name()));
    let velocity = (params.implementation.velocity != Velocity::Measured)
        .then(|| ("velocity", params.implementation.velocity.name()));
    setpoint.into_iter().chain(velocity)
}

/// The `forcetrack simulate` command that writes the CSV of a run made by
/// the page with these inputs (its output grid `dt` included).
pub(crate) fn cli_command(params: &Params, config: &SimConfig, preset: Preset) -> String {
    let mut words = vec![
        "forcetrack simulate".to_string(),
        format!("--preset {}", preset.name()),
    ];
    for (name, value) in differing(params, preset) {
        words.push(format!("--set {name}={}", shortest(value)));
    }
    match config.tolerance {
        Tolerance::Accurate => {}
        Tolerance::Ode45 => words.push("--ode45".into()),
        Tolerance::Custom { rtol, atol } => words.push(format!(
            "--rtol {} --atol {}",
            shortest(rtol),
            shortest(atol)
        )),
    }
    if config.controller == ControllerKind::Fixed {
        words.push("--controller fixed".into());
    }
    if config.tissue != forcetrack_core::TissueKind::HuntCrossley {
        words.push(format!("--tissue {}", config.tissue.name()));
    }
    for (key, value) in chosen_shapes(params) {
        words.push(format!("--{key} {value}"));
    }
    words.push(format!("--dt {}", shortest(config.dt)));
    words.join(" ")
}

/// Longest file stem before its parameters are cut short (`-and3more`):
/// far below the 255 bytes a file name may have on common file systems.
const STEM_CHARS: usize = 100;

/// `forcetrack-<preset>[-<name><value>…][-<shape>…][-ode45][-frozen]`:
/// every differing parameter while the stem stays within [`STEM_CHARS`]
/// (then `-andNmore`), the chosen shapes, the integrator and controller when
/// not the defaults, in characters a file name can hold
/// (`forcetrack-trial-b-k40-bt3-ramp-ode45`). Runs that differ only in
/// those last were given the same name when it took three parameters only.
pub(crate) fn file_stem(params: &Params, config: &SimConfig, preset: Preset) -> String {
    // Pushed piece by piece, no `format!`: the page's wasm is near its budget.
    let mut stem = String::from("forcetrack-");
    stem.push_str(preset.name());
    let differing = differing(params, preset);
    let total = differing.len();
    for (written, (name, value)) in differing.into_iter().enumerate() {
        if stem.len() >= STEM_CHARS {
            stem.push_str("-and");
            stem.push_str(&(total - written).to_string());
            stem.push_str("more");
            break;
        }
        stem.push('-');
        stem.extend(name.chars().filter(|&c| c != '_'));
        stem.extend(shortest(value).chars().map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        }));
    }
    let settings = [
        (config.tolerance != Tolerance::Accurate).then(|| integrator_name(config.tolerance)),
        (config.controller != ControllerKind::Adaptive).then(|| controller_name(config.controller)),
    ];
    for token in chosen_shapes(params)
        .map(|(_, shape)| shape)
        .chain(settings.into_iter().flatten())
    {
        stem.push('-');
        stem.push_str(token);
    }
    stem
}

/// The query of a state (see the module docs).
pub(crate) fn query(params: &Params, settings: &SimConfig, preset: Preset) -> String {
    let mut parts = vec![format!("preset={}", preset.name())];
    for (name, value) in differing(params, preset) {
        parts.push(format!("{name}={}", shortest(value)));
    }
    if settings.tolerance != Tolerance::Accurate {
        parts.push(format!(
            "integrator={}",
            integrator_name(settings.tolerance)
        ));
    }
    if settings.controller != ControllerKind::Adaptive {
        parts.push(format!(
            "controller={}",
            controller_name(settings.controller)
        ));
    }
    for (key, value) in chosen_shapes(params) {
        parts.push(format!("{key}={value}"));
    }
    parts.join("&")
}

/// The state a query describes: parameters, the integrator and controller
/// (over `settings`, whose other fields are kept), the preset. Each key is
/// checked as [`Params::set`] checks it (an unknown key, a repeated key, a
/// value that is not a number or out of its range is an error naming it);
/// like `set`, it does not check combinations (`k_hat_min` above `k̂_e(0)`):
/// a run does, so a map over such a base fails only its bad cells.
pub(crate) fn parse(
    text: &str,
    settings: SimConfig,
) -> Result<(Params, SimConfig, Preset), ParamError> {
    let bad = |what: String| ParamError::Inconsistent { what };
    let mut pairs: Vec<(&str, &str)> = Vec::new();
    for part in text
        .trim_start_matches('?')
        .split('&')
        .filter(|p| !p.is_empty())
    {
        let (key, value) = part
            .split_once('=')
            .ok_or_else(|| bad(format!("state '{part}': expected NAME=VALUE")))?;
        pairs.push((key, value));
    }
    parse_pairs(&pairs, None, settings)
}

/// A pinned run's code (see [`pin_code`]) read back over `page_preset`.
pub(crate) fn parse_pin(
    code: &str,
    page_preset: Preset,
    settings: SimConfig,
) -> Result<(Params, SimConfig, Preset), ParamError> {
    let mut pairs: Vec<(&str, &str)> = Vec::new();
    for item in code.split(',').filter(|p| !p.is_empty()) {
        let (key, value) = item
            .split_once(':')
            .ok_or_else(|| ParamError::Inconsistent {
                what: format!("'{}': expected NAME:VALUE", clip(item)),
            })?;
        pairs.push((key, value));
    }
    parse_pairs(&pairs, Some(page_preset), settings)
}

/// At most 40 characters of what was read, for a message.
fn clip(text: &str) -> String {
    let mut clipped: String = text.chars().take(40).collect();
    if clipped.len() < text.len() {
        clipped.push('…');
    }
    clipped
}

/// A pinned run in the link: its state as [`query`] writes it, with `,`
/// between the pairs and `:` in each (`k:40,bt:3`), and without its preset
/// when that is `page_preset` (the link's own). [`parse_pin`] gives back the
/// same state bit for bit; an empty code is the page's preset unchanged.
pub(crate) fn pin_code(
    params: &Params,
    settings: &SimConfig,
    preset: Preset,
    page_preset: Preset,
) -> String {
    query(params, settings, preset)
        .split('&')
        .filter(|pair| preset != page_preset || !pair.starts_with("preset="))
        .map(|pair| pair.replacen('=', ":", 1))
        .collect::<Vec<_>>()
        .join(",")
}

/// What a key of a link asked that was not done (the rest of the link
/// still applies, see [`read_pairs`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    /// The key, at most 40 characters of it.
    pub key: String,
    /// What kind of problem it is.
    pub kind: ProblemKind,
    /// Why, in the words a strict reading fails with.
    pub error: ParamError,
}

/// The kinds of [`Problem`], each said in its own way on the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ProblemKind {
    /// No parameter, selection or page key has this name.
    Unknown,
    /// Given again: the first value is used.
    Repeated,
    /// A parameter's value is not a number or outside its range.
    Refused,
    /// A preset or selection that is not one of its names.
    Choice,
}

/// A link read as far as it goes: the state of its pairs (see
/// [`read_pairs`]), the page's own keys it holds and what was not done.
#[derive(Debug, Clone)]
pub(crate) struct Reading {
    pub params: Params,
    pub settings: SimConfig,
    pub preset: Preset,
    /// The pairs whose keys are in `page_keys`, in the link's order.
    pub page: Vec<(String, String)>,
    pub problems: Vec<Problem>,
}

/// The state of `pairs` over `preset` (or their own `preset` key, else
/// trial B), as [`parse`] describes, read as far as it goes: each key
/// that cannot be applied is a [`Problem`] and the others still apply;
/// a repeated key's first value is used. Keys in `page_keys` are handed
/// back untouched. The order of the pairs never matters: each names
/// one value, and an explicit value beats a derived one
/// ([`Params::set`]).
pub(crate) fn read_pairs(
    pairs: &[(&str, &str)],
    preset: Option<Preset>,
    settings: SimConfig,
    page_keys: &[&str],
) -> Reading {
    let bad = |what: String| ParamError::Inconsistent { what };
    let mut problems = Vec::new();
    let mut problem = |key: &str, kind, error| {
        problems.push(Problem {
            key: clip(key),
            kind,
            error,
        })
    };
    let mut first: Vec<(&str, &str)> = Vec::with_capacity(pairs.len());
    for &(key, value) in pairs {
        if key.chars().count() > 40 {
            let error = bad(format!("state: unknown key '{}'", clip(key)));
            problem(key, ProblemKind::Unknown, error);
        } else if first.iter().any(|(seen, _)| *seen == key) {
            let error = bad(format!("state: '{}' is given twice", clip(key)));
            problem(key, ProblemKind::Repeated, error);
        } else {
            first.push((key, value));
        }
    }
    let named = first.iter().find(|(key, _)| *key == "preset");
    let preset = match named.map(|(_, name)| Preset::from_name(name)) {
        Some(Ok(named)) => named,
        Some(Err(error)) => {
            problem("preset", ProblemKind::Choice, error);
            preset.unwrap_or(Preset::TrialB)
        }
        None => preset.unwrap_or(Preset::TrialB),
    };
    let mut reading = Reading {
        params: Params::preset(preset),
        settings: SimConfig {
            tolerance: Tolerance::Accurate,
            controller: ControllerKind::Adaptive,
            ..settings
        },
        preset,
        page: Vec::new(),
        problems: Vec::new(),
    };
    for &(key, value) in &first {
        if key == "preset" {
            continue;
        }
        if page_keys.contains(&key) {
            reading.page.push((key.to_string(), value.to_string()));
            continue;
        }
        let (kind, result) = match apply_choice(&mut reading, key, value) {
            Some(result) => (ProblemKind::Choice, result),
            None => match (schema::spec(key), parse_number(value)) {
                (Err(error), _) => (ProblemKind::Unknown, Err(error)),
                (Ok(_), None) => (
                    ProblemKind::Refused,
                    Err(bad(format!("{key} = '{}' is not a number", clip(value)))),
                ),
                (Ok(_), Some(number)) => (ProblemKind::Refused, reading.params.set(key, number)),
            },
        };
        if let Err(error) = result {
            problem(key, kind, error);
        }
    }
    reading.problems = problems;
    reading
}

/// Applies `key=value` when `key` chooses a setting by name (integrator,
/// controller, set-point shape, velocity source); `None` for other keys.
fn apply_choice(reading: &mut Reading, key: &str, value: &str) -> Option<Result<(), ParamError>> {
    let unknown = |what: &str, known: &str| ParamError::Inconsistent {
        what: format!("unknown {what} '{}': known names are {known}", clip(value)),
    };
    let result = match key {
        "integrator" => match value {
            "accurate" => Ok(Tolerance::Accurate),
            "ode45" => Ok(Tolerance::Ode45),
            _ => Err(unknown("integrator", "accurate ode45")),
        }
        .map(|tolerance| reading.settings.tolerance = tolerance),
        "controller" => ControllerKind::from_name(value)
            .ok_or_else(|| unknown("controller", "adaptive frozen"))
            .map(|kind| reading.settings.controller = kind),
        "setpoint" => Shape::from_name(value).map(|shape| reading.params.setpoint.shape = shape),
        "velocity" => Velocity::from_name(value)
            .ok_or_else(|| unknown("velocity source", "measured difference"))
            .map(|velocity| reading.params.implementation.velocity = velocity),
        _ => return None,
    };
    Some(result)
}

/// The state of `pairs` read strictly: the first [`Problem`] is the error.
fn parse_pairs(
    pairs: &[(&str, &str)],
    preset: Option<Preset>,
    settings: SimConfig,
) -> Result<(Params, SimConfig, Preset), ParamError> {
    let reading = read_pairs(pairs, preset, settings, &[]);
    match reading.problems.into_iter().next() {
        Some(problem) => Err(problem.error),
        None => Ok((reading.params, reading.settings, reading.preset)),
    }
}

/// A decimal number (`25`, `-1.5e-7`), or `None`: Rust's correctly
/// rounded parser, after a check that the text is decimal (it would also
/// take `inf`, `NaN` and `infinity`).
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let decimal = !text.is_empty()
        && text
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-'));
    let value = text.parse::<f64>().ok().filter(|_| decimal)?;
    value.is_finite().then_some(value)
}

/// The shorter of Rust's two shortest-round-trip spellings of `value`
/// (`25`, `1e-7`, `0.05`, `1e9`).
pub(crate) fn shortest(value: f64) -> String {
    let plain = format!("{value}");
    let exponent = format!("{value:e}");
    if exponent.len() < plain.len() {
        exponent
    } else {
        plain
    }
}

#[wasm_bindgen]
impl Model {
    /// The whole state as a query string, explicit values only:
    /// `preset=trial-b&k=40&integrator=ode45` (the preset, the parameters
    /// that differ from it by schema name in shortest round-trip form, the
    /// integrator and controller when not `accurate`/`adaptive`).
    /// [`Model::apply_state_query`] of it gives back this state exactly.
    pub fn state_query(&self) -> String {
        query(&self.params, &self.settings, self.preset)
    }

    /// Replaces the whole state by the one a [`Model::state_query`] string
    /// describes (missing keys take the preset's values, `trial-b` without a
    /// preset). On error nothing changes and the message names the key.
    pub fn apply_state_query(&mut self, query: &str) -> Result<(), JsError> {
        let (params, settings, preset) = parse(query, self.settings).map_err(js_error)?;
        self.params = params;
        self.settings = settings;
        self.preset = preset;
        Ok(())
    }

    /// Replaces the whole state by the one a link's query describes (a
    /// page's URL, `application/x-www-form-urlencoded`), read as far as it
    /// goes: a key that cannot be applied is reported and the rest apply
    /// (`read_pairs`). Returns `{notes, refused, page}`: notes for the
    /// page (unknown and repeated keys, a preset or selection that is not
    /// one of its names), `[[name, message], …]` for refused parameter
    /// values, and `[[key, value], …]` for the keys of `page_keys` (the
    /// page's own: pins, the map's axes), in the link's order.
    pub fn read_link(&mut self, query: &str, page_keys: Vec<String>) -> Object {
        let decoded: Vec<(String, String)> =
            form_urlencoded::parse(query.trim_start_matches('?').as_bytes())
                .map(|(key, value)| (key.into_owned(), value.into_owned()))
                .collect();
        let pairs: Vec<(&str, &str)> = decoded
            .iter()
            .map(|(key, value)| (key.as_str(), value.as_str()))
            .collect();
        let page_keys: Vec<&str> = page_keys.iter().map(String::as_str).collect();
        let reading = read_pairs(&pairs, None, self.settings, &page_keys);
        self.params = reading.params;
        self.settings = reading.settings;
        self.preset = reading.preset;
        link_report(&reading.problems, &reading.page)
    }

    /// Replaces the whole state by a pinned run's, from its code in the
    /// link (`k:40,bt:3`, over `page_preset` unless it names its own; see
    /// [`Run::pin_code`]). On error nothing changes and the message names
    /// the key, the value and the allowed range.
    pub fn apply_pin_code(&mut self, code: &str, page_preset: &str) -> Result<(), JsError> {
        let page_preset = Preset::from_name(page_preset).map_err(js_error)?;
        let (params, settings, preset) =
            parse_pin(code, page_preset, self.settings).map_err(js_error)?;
        self.params = params;
        self.settings = settings;
        self.preset = preset;
        Ok(())
    }

    /// Makes a parameter that can follow others (or be unbounded) do so
    /// again: `f_max` unbounded, `k_hat0` following `k_e`, … A plain
    /// parameter is refused by name.
    pub fn unset_param(&mut self, name: &str) -> Result<(), JsError> {
        self.params.unset(name).map_err(js_error)
    }
}

/// [`Model::read_link`]'s answer for the page, the notes in the page's words.
fn link_report(problems: &[Problem], page: &[(String, String)]) -> Object {
    let pair = |a: &str, b: &str| Array::of2(&a.into(), &b.into());
    let keys_of = |kind| -> Vec<&str> {
        problems
            .iter()
            .filter(|p| p.kind == kind)
            .map(|p| p.key.as_str())
            .collect()
    };
    let listed = |keys: Vec<&str>| {
        let mut text = keys[..keys.len().min(10)].join(", ");
        if keys.len() > 10 {
            text.push_str(", …");
        }
        text
    };
    let notes = Array::new();
    for problem in problems.iter().filter(|p| p.kind == ProblemKind::Choice) {
        notes.push(&format!("{}: {}", problem.key, problem.error).into());
    }
    let unknown = keys_of(ProblemKind::Unknown);
    if !unknown.is_empty() {
        notes.push(&format!("ignored unknown keys: {}", listed(unknown)).into());
    }
    let mut repeated: Vec<&str> = Vec::new();
    for key in keys_of(ProblemKind::Repeated) {
        if !repeated.contains(&key) {
            repeated.push(key);
        }
    }
    if !repeated.is_empty() {
        notes.push(&format!("given twice, the first used: {}", listed(repeated)).into());
    }
    let refused: Array = problems
        .iter()
        .filter(|p| p.kind == ProblemKind::Refused)
        .map(|p| pair(&p.key, &p.error.to_string()))
        .collect();
    let report = Object::new();
    put(&report, "notes", notes.into());
    put(&report, "refused", refused.into());
    let page: Array = page.iter().map(|(key, value)| pair(key, value)).collect();
    put(&report, "page", page.into());
    report
}

#[wasm_bindgen]
impl Run {
    /// This run's inputs for the link, relative to `page_preset` (the
    /// link's own preset): the parameters that differ from its preset and
    /// its settings, `name:value` pairs joined by `,` (`k:40,bt:3`; its
    /// preset only when it is another). Lossless: [`Model::apply_pin_code`]
    /// of it gives back these inputs bit for bit.
    pub fn pin_code(&self, page_preset: &str) -> Result<String, JsError> {
        let page_preset = Preset::from_name(page_preset).map_err(js_error)?;
        Ok(pin_code(
            &self.params,
            &self.config,
            self.preset,
            page_preset,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip(params: &Params, settings: SimConfig, preset: Preset) -> String {
        let text = query(params, &settings, preset);
        let (back, back_settings, back_preset) = parse(&text, SimConfig::default()).unwrap();
        assert_eq!(&back, params, "{text}");
        assert_eq!(back_settings.tolerance, settings.tolerance, "{text}");
        assert_eq!(back_settings.controller, settings.controller, "{text}");
        assert_eq!(back_preset, preset, "{text}");
        text
    }

    #[test]
    fn a_preset_alone_is_one_key() {
        let text = round_trip(
            &Params::preset(Preset::TrialB),
            SimConfig::default(),
            Preset::TrialB,
        );
        assert_eq!(text, "preset=trial-b");
    }

    #[test]
    fn only_what_differs_is_written_in_shortest_form() {
        let mut params = Params::preset(Preset::TrialA);
        params.set("k", 40.0).unwrap();
        params.set("alpha", 1.122_018_454_301_963_3e-7).unwrap();
        params.set("t_end", 12.5).unwrap();
        let settings = SimConfig {
            tolerance: Tolerance::Ode45,
            controller: ControllerKind::Fixed,
            ..SimConfig::default()
        };
        let text = round_trip(&params, settings, Preset::TrialA);
        assert_eq!(
            text,
            "preset=trial-a&k=40&alpha=1.1220184543019633e-7&t_end=12.5&integrator=ode45&controller=frozen"
        );
    }

    #[test]
    fn derived_values_are_written_only_when_pinned_and_beat_k_hat0_pct() {
        let mut params = Params::preset(Preset::TrialB);
        params.set("k_hat0_pct", 80.0).unwrap();
        params.set("k_hat0", 37.5).unwrap(); // equal to the derived value, but pinned
        params.set("k_hat_min", 2.0).unwrap();
        let text = round_trip(&params, SimConfig::default(), Preset::TrialB);
        assert_eq!(text, "preset=trial-b&k_hat_min=2&k_hat0=37.5&k_hat0_pct=80");
        // A value that does not fit in few digits still round-trips.
        let mut params = Params::preset(Preset::TrialB);
        params.set("bt", 0.1 + 0.2).unwrap();
        params.set("ke", 5.0 + 95.0 * (17.0 / 63.0)).unwrap();
        round_trip(&params, SimConfig::default(), Preset::TrialB);
    }

    #[test]
    fn the_setpoint_shape_and_the_sampled_controller_are_part_of_the_state() {
        let mut params = Params::preset(Preset::TrialB);
        params.setpoint.shape = Shape::Ramp;
        params.set("fd2", 1.5).unwrap();
        params.set("ts", 0.002).unwrap();
        params.set("seed", 7.0).unwrap();
        params.implementation.velocity = Velocity::Difference;
        let text = round_trip(&params, SimConfig::default(), Preset::TrialB);
        assert_eq!(
            text,
            "preset=trial-b&fd2=1.5&ts=2e-3&seed=7&setpoint=ramp&velocity=difference"
        );
    }

    /// Every order of `keys` (all permutations, by swapping).
    fn permutations<'a>(keys: &mut Vec<&'a str>, k: usize, out: &mut Vec<Vec<&'a str>>) {
        if k == keys.len() {
            out.push(keys.clone());
            return;
        }
        for i in k..keys.len() {
            keys.swap(k, i);
            permutations(keys, k + 1, out);
            keys.swap(k, i);
        }
    }

    #[test]
    fn every_order_of_a_links_keys_gives_the_same_state() {
        let mut pairs = vec![
            "k_hat0_pct=50",
            "k_hat0=30",
            "b_hat0=2",
            "preset=trial-a",
            "integrator=ode45",
            "k=12",
        ];
        let mut orders = Vec::new();
        permutations(&mut pairs, 0, &mut orders);
        assert_eq!(orders.len(), 720);
        let first = parse(&orders[0].join("&"), SimConfig::default()).unwrap();
        assert_eq!(first.0.get("k_hat0").unwrap(), ParamValue::Explicit(30.0));
        for order in &orders {
            let text = order.join("&");
            let state = parse(&text, SimConfig::default()).unwrap();
            assert_eq!(state.0, first.0, "{text}");
            assert_eq!(state.1.tolerance, first.1.tolerance, "{text}");
            assert_eq!(state.2, first.2, "{text}");
            // What is written reads back as the same state.
            let written = query(&state.0, &state.1, state.2);
            assert_eq!(parse(&written, SimConfig::default()).unwrap().0, state.0);
        }
    }

    #[test]
    fn a_link_is_read_as_far_as_it_goes() {
        let pairs = [
            ("k", "abc"),
            ("bt", "3"),
            ("q", "1"),
            ("bt", "4"),
            ("integrator", "rk4"),
            ("pins", "k:40"),
            ("alpha", "1e9"),
            ("controller", "frozen"),
        ];
        let reading = read_pairs(&pairs, None, SimConfig::default(), &["pins"]);
        assert_eq!(reading.params.b_t, 3.0);
        assert_eq!(reading.params.k, Params::preset(Preset::TrialB).k);
        assert_eq!(reading.settings.controller, ControllerKind::Fixed);
        assert_eq!(reading.settings.tolerance, Tolerance::Accurate);
        assert_eq!(reading.page, [("pins".to_string(), "k:40".to_string())]);
        let kinds: Vec<(&str, ProblemKind)> = reading
            .problems
            .iter()
            .map(|p| (p.key.as_str(), p.kind))
            .collect();
        assert_eq!(
            kinds,
            [
                ("bt", ProblemKind::Repeated),
                ("k", ProblemKind::Refused),
                ("q", ProblemKind::Unknown),
                ("integrator", ProblemKind::Choice),
                ("alpha", ProblemKind::Refused),
            ]
        );
        assert!(reading.problems[1]
            .error
            .to_string()
            .contains("'abc' is not a number"));
        assert!(reading.problems[4].error.to_string().contains("allowed"));
    }

    #[test]
    fn bad_queries_name_what_is_wrong() {
        for (text, needle) in [
            ("preset=trial-c", "trial-c"),
            ("k=abc", "k = 'abc' is not a number"),
            ("k=0x10", "k = '0x10' is not a number"),
            ("k=", "k = '' is not a number"),
            ("k=1e", "k = '1e' is not a number"),
            ("k=1e9", "out of range"),
            ("q=1", "unknown parameter 'q'"),
            ("k=1&k=2", "'k' is given twice"),
            ("integrator=rk4", "unknown integrator 'rk4'"),
            ("controller=pid", "unknown controller 'pid'"),
            ("k", "expected NAME=VALUE"),
        ] {
            let error = parse(text, SimConfig::default()).unwrap_err().to_string();
            assert!(error.contains(needle), "{text}: {error}");
        }
    }

    #[test]
    fn a_pin_code_round_trips_over_the_page_preset() {
        let mut params = Params::preset(Preset::TrialB);
        params.set("k", 40.0).unwrap();
        params.set("bt", 0.1 + 0.2).unwrap();
        params.set("f_max", 2.5).unwrap();
        params.setpoint.shape = Shape::Sine;
        let settings = SimConfig {
            tolerance: Tolerance::Ode45,
            ..SimConfig::default()
        };
        let code = pin_code(&params, &settings, Preset::TrialB, Preset::TrialB);
        assert_eq!(
            code,
            "bt:0.30000000000000004,k:40,f_max:2.5,integrator:ode45,setpoint:sine"
        );
        let (back, back_settings, preset) =
            parse_pin(&code, Preset::TrialB, SimConfig::default()).unwrap();
        assert_eq!(back, params);
        assert_eq!(back_settings.tolerance, Tolerance::Ode45);
        assert_eq!(preset, Preset::TrialB);
        // Over another page preset the pin names its own.
        let code = pin_code(&params, &settings, Preset::TrialB, Preset::TrialA);
        assert!(code.starts_with("preset:trial-b,"), "{code}");
        let (back, _, preset) = parse_pin(&code, Preset::TrialA, SimConfig::default()).unwrap();
        assert_eq!((back, preset), (params, Preset::TrialB));
        // An empty code is the page's preset as it is.
        let (back, _, preset) = parse_pin("", Preset::TrialA, SimConfig::default()).unwrap();
        assert_eq!(
            (back, preset),
            (Params::preset(Preset::TrialA), Preset::TrialA)
        );
    }

    #[test]
    fn bad_pin_codes_name_what_is_wrong() {
        let long = "k".repeat(10_000);
        for (code, needle) in [
            ("k:abc", "k = 'abc' is not a number"),
            ("k:1e9", "out of range"),
            ("k=40", "expected NAME:VALUE"),
            ("k:1,k:2", "'k' is given twice"),
            ("preset:trial-z", "trial-z"),
            (long.as_str(), "expected NAME:VALUE"),
        ] {
            let error = parse_pin(code, Preset::TrialB, SimConfig::default())
                .unwrap_err()
                .to_string();
            assert!(error.contains(needle), "{code}: {error}");
            assert!(error.len() < 400, "{code}: a long message {}", error.len());
        }
    }

    #[test]
    fn a_file_stem_names_what_differs_cut_short_only_past_its_length() {
        let mut params = Params::preset(Preset::TrialB);
        let accurate = SimConfig::default();
        assert_eq!(
            file_stem(&params, &accurate, Preset::TrialB),
            "forcetrack-trial-b"
        );
        for (name, value) in [
            ("ke", 120.0),
            ("n", 1.3),
            ("bt", 3.0),
            ("k", 40.0),
            ("alpha", 2e-7),
        ] {
            params.set(name, value).expect(name);
        }
        params.setpoint.shape = Shape::Ramp;
        let ode45_frozen = SimConfig {
            tolerance: Tolerance::Ode45,
            controller: ControllerKind::Fixed,
            ..accurate
        };
        // K and α were cut off when the stem took three parameters.
        assert_eq!(
            file_stem(&params, &ode45_frozen, Preset::TrialB),
            "forcetrack-trial-b-ke120-n1.3-bt3-k40-alpha2e-7-ramp-ode45-frozen"
        );
        // Every parameter changed: cut short, and says how many are left out.
        let mut all = Params::preset(Preset::TrialB);
        let mut changed = 0;
        for spec in forcetrack_core::schema::PARAMS {
            let moved = spec.min + 0.37 * (spec.max.min(spec.min + 1.0) - spec.min);
            if all.set(spec.name, moved).is_ok() {
                changed += 1;
            }
        }
        let stem = file_stem(&all, &accurate, Preset::TrialB);
        let left_out: usize = stem
            .rsplit_once("-and")
            .and_then(|(_, tail)| tail.strip_suffix("more"))
            .and_then(|count| count.parse().ok())
            .unwrap_or_else(|| panic!("not cut short: {stem}"));
        assert!(changed > 10 && left_out > 0 && left_out < changed, "{stem}");
        assert!(
            stem.len() < STEM_CHARS + 40,
            "{} characters: {stem}",
            stem.len()
        );
    }

    #[test]
    fn shortest_spellings() {
        assert_eq!(shortest(25.0), "25");
        assert_eq!(shortest(1e-7), "1e-7");
        assert_eq!(shortest(0.05), "0.05");
        assert_eq!(shortest(1e9), "1e9");
        assert_eq!(shortest(1.5e-3), "0.0015");
    }
}
