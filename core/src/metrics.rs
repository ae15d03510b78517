//! What a person tuning gains looks at, computed while the run is integrated
//! (an observer): at the resolution of the integrator's steps, not of an
//! output grid, so a run with no trace at all costs one solve.
//!
//! How, per accepted step `[t₀, t₁]` (nothing here evaluates the closed loop):
//! - `F_e − F_d` between the step's ends is the cubic Hermite interpolant of
//!   its values and slopes there (`dF_e/dt` from the tissue law and the
//!   acceleration the integrator already has, [`crate::tissue::Tissue::force_rate`]),
//!   sampled at 8 sub-intervals.
//! - The settling time is the located last entry into the ±2 % band: the
//!   crossing is bracketed on those samples and found on the integrator's
//!   interpolant of the state by [`crate::events::locate_root`].
//! - The peak force: where the cubic of `F_e` peaks inside a step above every
//!   value so far, the maximum of `F_e` on the integrator's interpolant is
//!   found by golden-section search.
//! - IAE `∫|F_e − F_d| dt`: the cubic's integral in closed form where a
//!   coarse look (quarters) sees no sign change, no band crossing and no
//!   interior peak (most steps); else trapezoids on the 8 samples, split
//!   where the sign changes.

use std::ops::ControlFlow;

use crate::events::{locate_root, Event, EventKind};
use crate::observer::{Observer, Point, StepView};
use crate::plant::ClosedLoop;
use crate::setpoint::{Setpoint, Shape};

/// Band of the settling time: `|F_e − F_d| ≤ 2 % of F_d`.
pub const SETTLING_BAND: f64 = 0.02;

/// Sub-intervals of each step on which `F_e − F_d` is sampled.
const SUBSTEPS: usize = 8;

/// Name, unit and meaning of each metric, in the order of [`Metrics::entries`].
pub const METRICS: [(&str, &str, &str); 10] = [
    (
        "contact_time",
        "s",
        "first time x reaches the tissue boundary x_e",
    ),
    (
        "settling_time",
        "s",
        "time after which F_e stays within 2 % of F_d",
    ),
    ("peak_force", "N", "largest contact force F_e"),
    (
        "overshoot_pct",
        "%",
        "largest (F_e − F_d)/F_d, 0 if F_e never exceeds F_d",
    ),
    ("final_force_error", "N", "F_e − F_d at the end of the run"),
    (
        "final_k_hat_error",
        "N/mⁿ",
        "k̂_e − the stiffness the controller can identify, at the end",
    ),
    ("iae", "N·s", "integral of |F_e − F_d| over the run"),
    ("peak_abs_f_in", "N", "largest actuator force |F_in|"),
    (
        "tracking_rms",
        "N",
        "RMS of F_e − F_d after a sine's first period or a ramp's end (none for a constant or step F_d)",
    ),
    (
        "tracking_max",
        "N",
        "largest |F_e − F_d| after a sine's first period or a ramp's end (none for a constant or step F_d)",
    ),
];

/// Summary numbers of one run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Metrics {
    /// First time `x` reaches `x_e` (an integrator event), s; `None` if the
    /// robot never touches the tissue.
    pub contact_time: Option<f64>,
    /// Time after which `F_e` stays within 2 % of `F_d(t)` (the located last
    /// entry into the band), s; `None` if it is outside the band at `t_end`.
    pub settling_time: Option<f64>,
    /// Largest `F_e`, N, located on the integrator's interpolant.
    pub peak_force: f64,
    /// Largest `(F_e − F_d)/F_d`, %, at the step ends and force peaks; 0 if
    /// `F_e` never exceeds `F_d`.
    pub overshoot_pct: f64,
    /// `F_e(t_end) − F_d(t_end)`, N.
    pub final_force_error: f64,
    /// `k̂_e(t_end)` minus the stiffness the controller can identify
    /// (`k_e` for the paper's Hunt–Crossley tissue; for a tissue it models
    /// wrongly, [`crate::tissue::Tissue::identifiable`]), N/mⁿ; `None` where
    /// no such stiffness exists.
    pub final_k_hat_error: Option<f64>,
    /// Integral of absolute error `∫₀ᵀ |F_e − F_d| dt`, N·s.
    pub iae: f64,
    /// Largest actuator force `|F_in|`, N: at the step ends, and located on
    /// the interpolant inside a step where it may be larger (so it bounds
    /// every row of the run's trace).
    pub peak_abs_f_in: f64,
    /// For a moving set-point (a sine after its first period, a ramp after
    /// its end): the RMS of `F_e − F_d` over the rest of the run, N. Against
    /// a moving `F_d(t)` the overshoot and the settling time measure the
    /// lag, not the tracking. `None` for a constant or step set-point, or
    /// when the run ends before.
    pub tracking_rms: Option<f64>,
    /// The largest `|F_e − F_d|` over the same time, N.
    pub tracking_max: Option<f64>,
    /// Position at the end of the run, m (what
    /// [`crate::plausibility::warnings`] judges beside the peak `|F_in|`).
    pub final_x: f64,
    /// Whether `k̂_e` ends held at a bound of its projection interval: a run
    /// that does settles where that bound puts it, not at `F_d`.
    pub k_hat_at_bound: HeldAt,
}

/// Where the projection holds `k̂_e` at the end of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HeldAt {
    /// Inside the interval (or not adapted at all: the frozen controller).
    #[default]
    None,
    /// At the floor `k_hat_min`.
    Floor,
    /// At the ceiling `k_hat_max`.
    Ceiling,
}

impl HeldAt {
    /// `none`, `floor` or `ceiling`, as `forcetrack metrics` prints it.
    pub fn name(self) -> &'static str {
        match self {
            HeldAt::None => "none",
            HeldAt::Floor => "floor",
            HeldAt::Ceiling => "ceiling",
        }
    }

    /// What a run that ends held at a bound means, for a note beside its
    /// results (`bound`: the floor and ceiling in use, N/mⁿ); `None` inside,
    /// and `None` when the force `settled` within the band all the same (a
    /// bound where `k_e` is: `k_hat_max = 50` on trial B).
    pub fn note(self, (floor, ceiling): (f64, f64), settled: bool) -> Option<String> {
        let (name, value, remedy) = match self {
            HeldAt::None => return None,
            _ if settled => return None,
            HeldAt::Floor => ("floor k_hat_min", floor, "lower k_hat_min"),
            HeldAt::Ceiling => ("ceiling k_hat_max", ceiling, "raise k_hat_max"),
        };
        Some(format!(
            "k̂_e ends held at its {name} = {} N/mⁿ by the projection: while it is held \
             there, the force cannot settle at F_d ({remedy}, or start k̂_e(0) nearer k_e)",
            crate::error::number(value)
        ))
    }
}

impl Metrics {
    /// `(name, value)` pairs in the order of [`METRICS`], `NaN`-free: a
    /// missing value is `None`.
    pub fn entries(&self) -> [(&'static str, Option<f64>); 10] {
        let values = [
            self.contact_time,
            self.settling_time,
            Some(self.peak_force),
            Some(self.overshoot_pct),
            Some(self.final_force_error),
            self.final_k_hat_error,
            Some(self.iae),
            Some(self.peak_abs_f_in),
            self.tracking_rms,
            self.tracking_max,
        ];
        let mut out = [("", None); 10];
        for (slot, ((name, _, _), value)) in out.iter_mut().zip(METRICS.iter().zip(values)) {
            *slot = (*name, value);
        }
        out
    }
}

/// Values and slopes of `F_e` and `F_d` at one point.
#[derive(Debug, Clone, Copy)]
struct ForceTerms {
    t: f64,
    f_e: f64,
    f_e_rate: f64,
    f_d: f64,
    f_d_rate: f64,
}

impl ForceTerms {
    #[inline]
    fn of(system: &ClosedLoop, point: &Point) -> Self {
        ForceTerms {
            t: point.t,
            f_e: point.eval.f_e,
            f_e_rate: system
                .plant
                .tissue
                .force_rate(&point.eval.deformation, point.rate[1]),
            f_d: point.eval.control.f_d,
            f_d_rate: system.controller.setpoint().rate(point.t),
        }
    }
}

/// Cubic Hermite interpolation at `theta ∈ [0, 1]` of a step of length `h`.
#[inline]
fn hermite(theta: f64, h: f64, y0: f64, slope0: f64, y1: f64, slope1: f64) -> f64 {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + theta) * h * slope0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * h * slope1
}

/// Computes [`Metrics`] while observing a run.
#[derive(Debug, Clone, Default)]
pub struct MetricsRecorder {
    metrics: Metrics,
    /// Inside the band since this time (`None`: outside at the last point).
    settled_since: Option<f64>,
    /// The run reached its end.
    finished: bool,
    /// Tracking of a moving set-point from this time on, s (`None`: it
    /// does not move).
    tracking_from: Option<f64>,
    /// `∫(F_e − F_d)² dt` and the largest `|F_e − F_d|` since then.
    tracking_square: f64,
    tracking_largest: f64,
}

impl MetricsRecorder {
    /// A recorder for one run.
    pub fn new() -> Self {
        MetricsRecorder::default()
    }

    /// The metrics of the observed run (complete once it finished).
    pub fn metrics(&self) -> Metrics {
        self.metrics
    }

    fn note_point(&mut self, point: &Point) {
        self.note_force(point.eval.f_e, point.eval.control.f_d);
        let f_in = point.eval.control.f_in.abs();
        if f_in > self.metrics.peak_abs_f_in {
            self.metrics.peak_abs_f_in = f_in;
        }
    }

    fn note_force(&mut self, f_e: f64, f_d: f64) {
        if f_e > self.metrics.peak_force {
            self.metrics.peak_force = f_e;
        }
        let overshoot = 100.0 * (f_e - f_d) / f_d;
        if overshoot > self.metrics.overshoot_pct {
            self.metrics.overshoot_pct = overshoot;
        }
    }
}

/// When the tracking of a moving set-point is measured from, s: after a
/// sine's first period, after a ramp's end; `None` for a constant or step.
fn tracking_start(setpoint: &Setpoint) -> Option<f64> {
    match setpoint.shape {
        Shape::Sine => Some(1.0 / setpoint.frequency),
        Shape::Ramp => Some(setpoint.t1 + setpoint.rise),
        Shape::Constant | Shape::Step => None,
    }
}

impl MetricsRecorder {
    /// Folds `F_e − F_d` (`errors`, at increasing `times` of one step) into
    /// the tracking metrics: trapezoids of its square, its largest
    /// magnitude, from `tracking_from` on (an interval across it is cut there).
    fn note_tracking(&mut self, times: &[f64], errors: &[f64]) {
        let Some(from) = self.tracking_from else {
            return;
        };
        for i in 0..times.len() - 1 {
            let (mut t0, t1, mut e0, e1) = (times[i], times[i + 1], errors[i], errors[i + 1]);
            if t1 <= from {
                continue;
            }
            if t0 < from {
                e0 += (e1 - e0) * (from - t0) / (t1 - t0);
                t0 = from;
            }
            self.tracking_square += 0.5 * (e0 * e0 + e1 * e1) * (t1 - t0);
            self.tracking_largest = self.tracking_largest.max(e0.abs()).max(e1.abs());
        }
    }
}

/// `|F_e − F_d| − 2 % |F_d|`: positive outside the settling band.
#[inline]
fn band_excess(error: f64, f_d: f64) -> f64 {
    error.abs() - SETTLING_BAND * f_d.abs()
}

impl Observer for MetricsRecorder {
    fn start(&mut self, system: &ClosedLoop, first: &Point) -> ControlFlow<()> {
        *self = MetricsRecorder {
            tracking_from: tracking_start(system.controller.setpoint()),
            ..MetricsRecorder::default()
        };
        if first.y[0] > system.plant.tissue.x_e {
            self.metrics.contact_time = Some(first.t);
        }
        let f_d = first.eval.control.f_d;
        if band_excess(first.eval.f_e - f_d, f_d) <= 0.0 {
            self.settled_since = Some(first.t);
        }
        self.note_point(first);
        ControlFlow::Continue(())
    }

    fn step(&mut self, step: &StepView) -> ControlFlow<()> {
        let system = step.system;
        let (a, b) = (
            ForceTerms::of(system, step.start),
            ForceTerms::of(system, step.end),
        );
        let h = b.t - a.t;
        if h <= 0.0 {
            return ControlFlow::Continue(());
        }
        self.note_f_in_inside(step, &a, &b);
        let constant_target = a.f_d_rate == 0.0 && b.f_d_rate == 0.0 && a.f_d == b.f_d;
        // A bound decides whether the step needs the fine look: the cubic
        // stays within D = h/4 · max|slope − chord slope| of its chord, so
        // ends farther than D from zero (on one side), from the band (on one
        // side) and a monotone rise (Fritsch–Carlson: end slopes between 0
        // and 3× the chord's) or a peak bound below the peak so far leave no
        // sign change, band crossing or new peak inside.
        let (e0, e1) = (a.f_e - a.f_d, b.f_e - b.f_d);
        let excess_end = band_excess(e1, b.f_d);
        let chord = (b.f_e - a.f_e) / h;
        let deviation = 0.25 * h * (a.f_e_rate - chord).abs().max((b.f_e_rate - chord).abs());
        let clear_of =
            |g0: f64, g1: f64| (g0 > 0.0) == (g1 > 0.0) && g0.abs().min(g1.abs()) > deviation;
        let monotone_rise = chord > 0.0
            && (0.0..=3.0 * chord).contains(&a.f_e_rate)
            && (0.0..=3.0 * chord).contains(&b.f_e_rate);
        let smooth = clear_of(e0, e1)
            && clear_of(band_excess(e0, a.f_d), excess_end)
            && (monotone_rise || a.f_e.max(b.f_e) + deviation <= self.metrics.peak_force);
        if smooth && constant_target {
            // No sign change and no band crossing: the integral of |e| is the
            // Hermite cubic's, in closed form.
            let integral = h * 0.5 * (e0 + e1) + h * h * (a.f_e_rate - b.f_e_rate) / 12.0;
            self.metrics.iae += integral.abs();
            if excess_end > 0.0 {
                self.settled_since = None;
            } else if self.settled_since.is_none() {
                self.settled_since = Some(a.t);
            }
            if self.tracking_from.is_some() {
                let middle = hermite(0.5, h, a.f_e, a.f_e_rate, b.f_e, b.f_e_rate) - a.f_d;
                let mid_t = a.t + 0.5 * h;
                self.note_tracking(&[a.t, mid_t, b.t], &[e0, middle, e1]);
            }
            self.note_point(step.end);
            return ControlFlow::Continue(());
        }

        self.fine_step(step, &a, &b, constant_target)
    }

    fn event(&mut self, event: &Event) -> ControlFlow<()> {
        if event.kind == EventKind::ContactOnset && self.metrics.contact_time.is_none() {
            self.metrics.contact_time = Some(event.t);
        }
        ControlFlow::Continue(())
    }

    fn finish(&mut self, system: &ClosedLoop, last: &Point) -> ControlFlow<()> {
        let f_d = last.eval.control.f_d;
        self.metrics.final_force_error = last.eval.f_e - f_d;
        self.metrics.final_x = last.y[0];
        let k_hat = system.controller.project(last.y[2]);
        self.metrics.final_k_hat_error = system.identifiable_stiffness(f_d).map(|k| k_hat - k);
        let (floor, ceiling) = system.controller.k_hat_bounds();
        let adapts = system.controller.adapts();
        self.metrics.k_hat_at_bound = if adapts && k_hat <= floor {
            HeldAt::Floor
        } else if adapts && k_hat >= ceiling {
            HeldAt::Ceiling
        } else {
            HeldAt::None
        };
        self.metrics.settling_time = self.settled_since;
        if let Some(from) = self.tracking_from.filter(|&from| from < last.t) {
            self.metrics.tracking_rms = Some((self.tracking_square / (last.t - from)).sqrt());
            self.metrics.tracking_max = Some(self.tracking_largest);
        }
        self.finished = true;
        ControlFlow::Continue(())
    }
}

impl MetricsRecorder {
    /// The rest of [`Observer::step`] for a step that needs the fine look
    /// (a sign change, a band crossing or a new peak may lie inside, or
    /// `F_d` moves): most steps do not, and this is kept out of line so
    /// that theirs is short.
    #[inline(never)]
    fn fine_step(
        &mut self,
        step: &StepView,
        a: &ForceTerms,
        b: &ForceTerms,
        constant_target: bool,
    ) -> ControlFlow<()> {
        let setpoint = step.system.controller.setpoint();
        let h = b.t - a.t;
        // F_e (Hermite) and F_d (exact) at θ = k/SUBSTEPS.
        let sample = |k: usize| -> (f64, f64, f64) {
            match k {
                0 => (a.t, a.f_e, a.f_d),
                SUBSTEPS => (b.t, b.f_e, b.f_d),
                _ => {
                    let theta = k as f64 / SUBSTEPS as f64;
                    let t = a.t + theta * h;
                    let f_e = hermite(theta, h, a.f_e, a.f_e_rate, b.f_e, b.f_e_rate).max(0.0);
                    let f_d = if constant_target {
                        a.f_d
                    } else {
                        setpoint.value(t)
                    };
                    (t, f_e, f_d)
                }
            }
        };
        let mut times = [0.0; SUBSTEPS + 1];
        let mut forces = [0.0; SUBSTEPS + 1];
        let mut targets = [0.0; SUBSTEPS + 1];
        for k in 0..=SUBSTEPS {
            (times[k], forces[k], targets[k]) = sample(k);
        }

        // IAE: trapezoids on |e|, split at sign changes.
        for k in 0..SUBSTEPS {
            let (e0, e1) = (forces[k] - targets[k], forces[k + 1] - targets[k + 1]);
            let width = times[k + 1] - times[k];
            self.metrics.iae += if (e0 >= 0.0) == (e1 >= 0.0) {
                0.5 * (e0.abs() + e1.abs()) * width
            } else {
                let root = e0 / (e0 - e1);
                0.5 * (e0.abs() * root + e1.abs() * (1.0 - root)) * width
            };
        }

        if self.tracking_from.is_some() {
            let mut errors = [0.0; SUBSTEPS + 1];
            for k in 0..=SUBSTEPS {
                errors[k] = forces[k] - targets[k];
            }
            self.note_tracking(&times, &errors);
        }

        // Peak force: refine on the interpolant where the cubic peaks inside.
        let (peak_k, peak_sampled) =
            forces[1..SUBSTEPS]
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (i, &f)| {
                    if f > best.1 {
                        (i + 1, f)
                    } else {
                        best
                    }
                });
        // Refined only where the samples beat the peak so far. (A slack of
        // 1e-9 below it made every step of a settled run refine: there F_e
        // wanders by ~1e-11 around a peak set by that wandering, and each
        // refinement is ~45 evaluations of the interpolant, 70 % of a 60 s
        // run's time at α = 1e-9. The peaks it changed moved by 3e-13 N.)
        if peak_sampled > a.f_e.max(b.f_e) && peak_sampled > self.metrics.peak_force {
            let (t_peak, f_peak) =
                maximise(|t| step.force_at(t), times[peak_k - 1], times[peak_k + 1]);
            self.note_force(f_peak, setpoint.value(t_peak));
        }

        // Settling: the last entry into the band.
        let excess = |k: usize| band_excess(forces[k] - targets[k], targets[k]);
        if excess(SUBSTEPS) > 0.0 {
            self.settled_since = None;
        } else if let Some(last_out) = (0..SUBSTEPS).rev().find(|&k| excess(k) > 0.0) {
            let real =
                |t: f64| band_excess(step.force_at(t) - setpoint.value(t), setpoint.value(t));
            let (lo, hi) = (times[last_out], times[last_out + 1]);
            let entry = match (real(lo) > 0.0, real(hi) > 0.0) {
                (true, false) => locate_root(real, lo, hi),
                (false, _) => lo,
                (true, true) => hi,
            };
            self.settled_since = Some(entry);
        } else if self.settled_since.is_none() {
            self.settled_since = Some(a.t);
        }

        self.note_point(step.end);
        ControlFlow::Continue(())
    }
}

impl MetricsRecorder {
    /// Folds in the largest `|F_in|` inside the step where it may exceed
    /// both ends: the rows of a trace are the law on the interpolant, and a
    /// spike of eq. (6) between two ends of a coarse step (contact onset
    /// under ode45) reached 241.6 N where the ends gave 208.3 N.
    ///
    /// Two looks, each cheap where it finds nothing:
    /// - a spike: the force the robot feels, `m·ẍ + b·ẋ + F_e` (eq. 3), on
    ///   the cubic Hermite interpolants of `ẋ` and `F_e` from the ends'
    ///   values and slopes, at the 7 inner eighths (no evaluation of the
    ///   law). Where it rises above both ends and half the peak so far, the
    ///   law is evaluated at those eighths;
    /// - a gentle hump near the peak: where an end is within 0.1 % of the
    ///   peak so far, the law's slope at each end (its value just inside):
    ///   rising from the higher end, or falling into it, it has a maximum
    ///   above both inside.
    ///
    /// Where either shows a maximum inside above the ends, it is located on
    /// the law along the integrator's interpolant by golden-section search.
    /// A sampled controller holds `F_in` over the step: its ends are all.
    fn note_f_in_inside(&mut self, step: &StepView, a: &ForceTerms, b: &ForceTerms) {
        if step.system.actuator.held.is_some() {
            return;
        }
        let (start, end) = (step.start, step.end);
        let h = b.t - a.t;
        let (f0, f1) = (start.eval.control.f_in.abs(), end.eval.control.f_in.abs());
        let ends = f0.max(f1);
        let law = |t: f64| step.sample_at(t).control.f_in.abs();
        let at = |theta: f64| a.t + h * theta;
        let eighth = |k: usize| at(k as f64 / SUBSTEPS as f64);
        let threshold = ends.max(0.5 * self.metrics.peak_abs_f_in);
        // The bound first: most steps end there, without the seven samples.
        let spike = (felt_bound(step, a, b) > threshold && felt_peak(step, a, b) > threshold)
            .then(|| {
                (1..SUBSTEPS).map(|k| (k, law(eighth(k)))).fold(
                    (0, f64::NEG_INFINITY),
                    |m, (k, v)| if v > m.1 { (k, v) } else { m },
                )
            })
            .filter(|&(_, value)| value > ends)
            .map(|(best, _)| (eighth(best - 1), eighth(best + 1)));
        let hump = || {
            if ends < (1.0 - 1e-3) * self.metrics.peak_abs_f_in {
                return None;
            }
            // The law's slope at each end, by its value just inside: a rise
            // from the higher end (or a fall into it) puts a maximum above
            // both ends inside the step.
            let near = 1e-6;
            let rounding = 8.0 * f64::EPSILON * ends;
            let rises = law(at(near)) - f0 > rounding;
            let falls = f1 - law(at(1.0 - near)) < -rounding;
            ((rises && (f0 >= f1 || falls)) || (falls && f1 >= f0)).then_some((a.t, b.t))
        };
        let bracket = spike.or_else(hump);
        if let Some((lo, hi)) = bracket {
            let (_, peak) = maximise(law, lo, hi);
            if peak > self.metrics.peak_abs_f_in {
                self.metrics.peak_abs_f_in = peak;
            }
        }
    }
}

/// A bound on [`felt_peak`] from the ends alone: on `[0, 1]` the Hermite
/// basis derivatives reach at most 1.5 (the chord's) and 1 (each slope's),
/// the slope terms of the cubic at most 4/27 of `h` each.
fn felt_bound(step: &StepView, a: &ForceTerms, b: &ForceTerms) -> f64 {
    let (start, end) = (step.start, step.end);
    let h = b.t - a.t;
    let (m, damping) = (step.system.plant.m, step.system.plant.b);
    let (v0, a0, v1, a1) = (start.y[1], start.rate[1], end.y[1], end.rate[1]);
    let acceleration = 1.5 * (v1 - v0).abs() / h + a0.abs() + a1.abs();
    let slope_share = 4.0 / 27.0 * h;
    let velocity = v0.abs().max(v1.abs()) + slope_share * (a0.abs() + a1.abs());
    let f_e = a.f_e.max(b.f_e) + slope_share * (a.f_e_rate.abs() + b.f_e_rate.abs());
    m * acceleration + damping.abs() * velocity + f_e.max(0.0)
}

/// The largest `|m·ẍ + b·ẋ + F_e|` at the 7 inner eighths of a step, on
/// the cubic Hermite interpolants of `ẋ` (slopes `ẍ`) and `F_e` from the
/// ends: the force the robot feels (eq. 3), without evaluating the law.
fn felt_peak(step: &StepView, a: &ForceTerms, b: &ForceTerms) -> f64 {
    let (start, end) = (step.start, step.end);
    let h = b.t - a.t;
    let (m, damping) = (step.system.plant.m, step.system.plant.b);
    let (v0, a0, v1, a1) = (start.y[1], start.rate[1], end.y[1], end.rate[1]);
    let felt = |theta: f64| {
        let t2 = theta * theta;
        // The derivative of the Hermite cubic of ẋ.
        let acceleration = (6.0 * t2 - 6.0 * theta) * (v0 - v1) / h
            + (3.0 * t2 - 4.0 * theta + 1.0) * a0
            + (3.0 * t2 - 2.0 * theta) * a1;
        let velocity = hermite(theta, h, v0, a0, v1, a1);
        let f_e = hermite(theta, h, a.f_e, a.f_e_rate, b.f_e, b.f_e_rate).max(0.0);
        (m * acceleration + damping * velocity + f_e).abs()
    };
    (1..SUBSTEPS)
        .map(|k| felt(k as f64 / SUBSTEPS as f64))
        .fold(0.0, f64::max)
}

/// Maximum of `f` on `[a, b]` by golden-section search, to ~1e-9 of the
/// interval: `(argmax, max)`, the ends included.
fn maximise(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (lo, hi);
    let width = b - a;
    let (f_lo, f_hi) = (f(lo), f(hi));
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..60 {
        if (b - a) <= 1e-9 * width {
            break;
        }
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
    }
    [(lo, f_lo), (hi, f_hi), (c, fc), (d, fd)].into_iter().fold(
        (lo, f64::NEG_INFINITY),
        |best, (t, v)| {
            if v > best.1 {
                (t, v)
            } else {
                best
            }
        },
    )
}
