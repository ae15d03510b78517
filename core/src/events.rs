//! Events of a run: state events (a boundary in `x` crossed, located on the
//! dense output) and time events (set-point breakpoints; controller sample
//! instants next), at each of which the driver restarts the integrator so
//! that no step straddles a kink of the right-hand side.

use crate::integrator::{smallest_step, DenseStep};

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// `x` rose through the tissue's boundary `x_e`: contact begins.
    ContactOnset,
    /// `x` fell back through `x_e`: contact ends.
    ContactLoss,
    /// `x` crossed the boundary the controller assumes (when it differs
    /// from the tissue's): a kink of the control law.
    ModelBoundary,
    /// `k̂_e` fell to the floor of its projection interval: from here it is
    /// held there while the law (22) pushes it down.
    FloorReached,
    /// The law turned to push `k̂_e` up from the floor: it is free again.
    FloorReleased,
    /// `k̂_e` rose to the ceiling of its projection interval.
    CeilingReached,
    /// The law turned to push `k̂_e` down from the ceiling.
    CeilingReleased,
    /// A time given in advance (a set-point breakpoint).
    Time,
}

/// Where `k̂_e` is with respect to its projection interval `[k_min, k_max]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// Inside: the law (22) acts.
    Free,
    /// Held at `k_min` while the law pushes it down.
    AtFloor,
    /// Held at `k_max` while the law pushes it up.
    AtCeiling,
}

/// One located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// Time, s.
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
}

/// A boundary `x = boundary` and which side of it the state is on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    /// Position of the boundary, m.
    pub at: f64,
    /// The state is beyond it (`x > at`).
    pub beyond: bool,
    /// The tissue's own boundary (contact), or the controller's assumed one.
    pub is_tissue: bool,
}

impl Boundary {
    /// The event a crossing of this boundary is, given the side it ends on.
    fn kind(&self) -> EventKind {
        match (self.is_tissue, self.beyond) {
            (false, _) => EventKind::ModelBoundary,
            // `beyond` is the side before the crossing.
            (true, false) => EventKind::ContactOnset,
            (true, true) => EventKind::ContactLoss,
        }
    }
}

/// The state events of a run: the boundaries in `x`, and the projection of
/// `k̂_e` (reaching a bound, and being released from it, are events: the
/// right-hand side has a kink at each, and locating them keeps the
/// integrator's order, so the run does not depend on the tolerance there).
#[derive(Debug, Clone, PartialEq)]
pub struct StateEvents {
    boundaries: [Boundary; 2],
    boundary_count: usize,
    /// Projection interval of `k̂_e`, N/mⁿ.
    k_bounds: (f64, f64),
    /// Where `k̂_e` is now.
    pub projection: Projection,
}

impl StateEvents {
    /// The events of a run starting from `y0`, with the tissue's boundary,
    /// the controller's (when it assumes another) and the projection
    /// interval `k_bounds` of `k̂_e`. `law0` is the law's `k̂̇_e` at the start.
    pub fn new(
        y0: &[f64; 4],
        tissue_boundary: f64,
        model_boundary: Option<f64>,
        k_bounds: (f64, f64),
        law0: f64,
    ) -> Self {
        let boundary = |at: f64, is_tissue| Boundary {
            at,
            beyond: y0[0] > at,
            is_tissue,
        };
        let projection = if y0[2] <= k_bounds.0 && law0 <= 0.0 {
            Projection::AtFloor
        } else if y0[2] >= k_bounds.1 && law0 >= 0.0 {
            Projection::AtCeiling
        } else {
            Projection::Free
        };
        StateEvents {
            boundaries: [
                boundary(tissue_boundary, true),
                boundary(model_boundary.unwrap_or(tissue_boundary), false),
            ],
            boundary_count: if model_boundary.is_some() { 2 } else { 1 },
            k_bounds,
            projection,
        }
    }

    /// Has any event function changed side at `(t, y)`? Returns the first
    /// index that did.
    fn flipped(&self, t: f64, y: &[f64; 4], law: &impl Fn(f64, &[f64; 4]) -> f64) -> Option<usize> {
        for (i, boundary) in self.boundaries[..self.boundary_count].iter().enumerate() {
            if (y[0] > boundary.at) != boundary.beyond {
                return Some(i);
            }
        }
        let projection_flipped = match self.projection {
            Projection::Free => y[2] < self.k_bounds.0 || y[2] > self.k_bounds.1,
            Projection::AtFloor => law(t, y) > 0.0,
            Projection::AtCeiling => law(t, y) < 0.0,
        };
        projection_flipped.then_some(2)
    }

    /// The signed event function `i` at `(t, y)`, positive on the side the
    /// run is on now.
    fn event_function(
        &self,
        i: usize,
        t: f64,
        y: &[f64; 4],
        law: &impl Fn(f64, &[f64; 4]) -> f64,
    ) -> f64 {
        if i < 2 {
            let boundary = &self.boundaries[i];
            let gap = y[0] - boundary.at;
            return if boundary.beyond { gap } else { -gap };
        }
        match self.projection {
            Projection::Free => {
                // Distance to the nearer bound, positive inside.
                (y[2] - self.k_bounds.0).min(self.k_bounds.1 - y[2])
            }
            Projection::AtFloor => -law(t, y),
            Projection::AtCeiling => law(t, y),
        }
    }

    /// Records that event `i` happened (in state `y`) and names it.
    fn cross(&mut self, i: usize, y: &[f64; 4]) -> EventKind {
        if i < 2 {
            let kind = self.boundaries[i].kind();
            self.boundaries[i].beyond = !self.boundaries[i].beyond;
            return kind;
        }
        let (kind, projection) = match self.projection {
            Projection::Free if y[2] <= self.k_bounds.0 => {
                (EventKind::FloorReached, Projection::AtFloor)
            }
            Projection::Free => (EventKind::CeilingReached, Projection::AtCeiling),
            Projection::AtFloor => (EventKind::FloorReleased, Projection::Free),
            Projection::AtCeiling => (EventKind::CeilingReleased, Projection::Free),
        };
        self.projection = projection;
        kind
    }

    /// The value `k̂_e` takes right after an event of this kind: exactly the
    /// bound when it was reached or released.
    pub fn k_hat_after(&self, kind: EventKind, k_hat: f64) -> f64 {
        match kind {
            EventKind::FloorReached | EventKind::FloorReleased => self.k_bounds.0,
            EventKind::CeilingReached | EventKind::CeilingReleased => self.k_bounds.1,
            _ => k_hat,
        }
    }

    /// True when no quarter sample of the step below can show a flipped
    /// event function while `k̂_e` is free: bounds on the interpolant's `x`
    /// and `k̂_e` over the whole step ([`DenseStep::component_bounds`], with
    /// the end state `end`) lie strictly on the current side of every
    /// boundary and inside `[k_min, k_max]`. Most steps end here, without
    /// the three interpolations.
    fn surely_none(&self, dense: &DenseStep<4>, end: &[f64; 4]) -> bool {
        let (x_lo, x_hi) = dense.component_bounds(0);
        let (x_lo, x_hi) = (x_lo.min(end[0]), x_hi.max(end[0]));
        let boundaries_clear = self.boundaries[..self.boundary_count].iter().all(|b| {
            if b.beyond {
                x_lo > b.at
            } else {
                x_hi < b.at
            }
        });
        let (k_lo, k_hi) = dense.component_bounds(2);
        let (k_lo, k_hi) = (k_lo.min(end[2]), k_hi.max(end[2]));
        boundaries_clear && k_lo >= self.k_bounds.0 && k_hi <= self.k_bounds.1
    }

    /// The first event inside the step `[t0, t1]` whose interpolant is
    /// `dense` and whose end state is `end`, also one that goes in and out
    /// again within it (the interpolant is sampled at quarter steps), located
    /// to ~1e-13 s; the event's side is flipped. `law(t, y)` is the law's
    /// `k̂̇_e` (22) before projection. `None` if nothing happened.
    pub fn first_crossing(
        &mut self,
        dense: &DenseStep<4>,
        t0: f64,
        t1: f64,
        end: &[f64; 4],
        law: impl Fn(f64, &[f64; 4]) -> f64,
    ) -> Option<Event> {
        if self.projection == Projection::Free && self.surely_none(dense, end) {
            return None;
        }
        let mut t_prev = t0;
        for quarter in 1..=4 {
            let t = if quarter == 4 {
                t1
            } else {
                t0 + (t1 - t0) * quarter as f64 / 4.0
            };
            // Only x and k̂_e are looked at while nothing is held: interpolate
            // those two, the whole state only when a held bound needs the law.
            let y = if quarter == 4 {
                *end
            } else if self.projection == Projection::Free {
                [dense.component(t, 0), 0.0, dense.component(t, 2), 0.0]
            } else {
                dense.at(t)
            };
            if self.flipped(t, &y, &law).is_none() {
                t_prev = t;
                continue;
            }
            let y = if quarter == 4 { y } else { dense.at(t) };
            // Locate every function that flipped in [t_prev, t]; the earliest wins.
            let mut first: Option<(usize, f64)> = None;
            for i in 0..3 {
                if i < 2 && i >= self.boundary_count {
                    continue;
                }
                if self.event_function(i, t, &y, &law) >= 0.0 {
                    continue;
                }
                let t_event =
                    locate_root(|s| self.event_function(i, s, &dense.at(s), &law), t_prev, t);
                if first.is_none_or(|(_, best)| t_event < best) {
                    first = Some((i, t_event));
                }
            }
            if let Some((i, t_event)) = first {
                let kind = self.cross(i, &dense.at(t_event));
                return Some(Event { t: t_event, kind });
            }
            t_prev = t;
        }
        None
    }
}

/// Root of `g` in `[a, b]`, where `g(a)` and `g(b)` differ in sign, by the
/// Illinois variant of regula falsi (bisection when a secant step leaves the
/// bracket), to ~1e-13 of `max(|b|, 1)`. Returns the end of the final bracket
/// on `b`'s side, so that what follows the root starts across it.
pub fn locate_root(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let (mut ga, mut gb) = (g(a), g(b));
    let mut side = 0;
    for _ in 0..100 {
        if (b - a).abs() <= 1e-13 * b.abs().max(1.0) {
            break;
        }
        let c = if ga != gb {
            (a * gb - b * ga) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        let c = if c > a && c < b { c } else { 0.5 * (a + b) };
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if (gc > 0.0) == (gb > 0.0) {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    b
}

/// Times given in advance, in increasing order, consumed as the run passes
/// them: set-point breakpoints, and the instants `k·T_s` of a sampled
/// controller (generated as the run goes, not stored: 10⁴ s at 10 µs would
/// be 10⁹ of them).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeEvents {
    times: Vec<f64>,
    next: usize,
    /// Sample period, s, and the index `k` of the next instant `k·T_s`.
    period: Option<(f64, u64)>,
    t_end: f64,
}

/// What a time event is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeEvent {
    /// A set-point breakpoint.
    pub breakpoint: bool,
    /// An instant of the sampled controller.
    pub sample: bool,
}

impl TimeEvents {
    /// The times strictly inside `(0, t_end)`, sorted, duplicates removed,
    /// and, with `period = Some(T_s)`, every `k·T_s` (k ≥ 1) inside it.
    ///
    /// `k·T_s` is a rounded product (`10000 × 0.0006 = 5.999999999999999`):
    /// an instant closer to `t_end` or to a breakpoint than the shortest
    /// step *is* that time, so no such step is ever asked for. The same holds
    /// for a breakpoint that close to `t_end`.
    pub fn new(times: &[f64], t_end: f64, period: Option<f64>) -> Self {
        // Each inserted in order (a set-point has at most two breakpoints):
        // with the benchmarks' median a selection, no sort is compiled into
        // the page's wasm (1.6 KB).
        let mut sorted: Vec<f64> = Vec::with_capacity(times.len());
        for &t in times
            .iter()
            .filter(|&&t| t > 0.0 && t < t_end && !same_instant(t, t_end))
        {
            let at = sorted.partition_point(|&earlier| earlier < t);
            if sorted.get(at) != Some(&t) {
                sorted.insert(at, t);
            }
        }
        let times = sorted;
        TimeEvents {
            times,
            next: 0,
            period: period.filter(|&ts| ts > 0.0).map(|ts| (ts, 1)),
            t_end,
        }
    }

    fn next_sample(&self) -> Option<f64> {
        self.period
            .map(|(ts, k)| k as f64 * ts)
            .filter(|&t| t < self.t_end && !same_instant(t, self.t_end))
    }

    /// The next time event, if any is left. A sample instant within a few
    /// ulps of a breakpoint is reported at the breakpoint.
    pub fn peek(&self) -> Option<f64> {
        match (self.times.get(self.next).copied(), self.next_sample()) {
            (Some(a), Some(b)) if same_instant(a, b) => Some(a),
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Marks the next time event as passed and says what it was (both
    /// kinds when a breakpoint falls on a sample instant).
    pub fn pop(&mut self) -> TimeEvent {
        let Some(t) = self.peek() else {
            return TimeEvent {
                breakpoint: false,
                sample: false,
            };
        };
        let breakpoint = self.times.get(self.next) == Some(&t);
        if breakpoint {
            self.next += 1;
        }
        let sample = self.next_sample().is_some_and(|s| same_instant(s, t));
        if let (true, Some((_, k))) = (sample, self.period.as_mut()) {
            *k += 1;
        }
        TimeEvent { breakpoint, sample }
    }
}

/// Two times closer than the shortest step the integrators take
/// ([`smallest_step`]): `k·T_s` is a rounded product of a rounded `T_s`,
/// and a breakpoint or `t_end` a rounded decimal, so instants meant to be
/// equal land a few ulps apart, and a step between them would fail.
fn same_instant(a: f64, b: f64) -> bool {
    (a - b).abs() <= smallest_step(a.abs().max(b.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every event time of `events`, in order, with its kinds.
    fn drain(mut events: TimeEvents) -> Vec<(f64, bool, bool)> {
        let mut seen = Vec::new();
        while let Some(t) = events.peek() {
            let kind = events.pop();
            seen.push((t, kind.breakpoint, kind.sample));
        }
        seen
    }

    #[test]
    fn an_instant_a_few_ulps_before_the_end_is_the_end() {
        // 10000 × 0.0006 = 5.999999999999999, one ulp before t_end = 6.
        let seen = drain(TimeEvents::new(&[], 6.0, Some(0.0006)));
        assert_eq!(seen.len(), 9999);
        let last = seen.last().unwrap().0;
        assert!(6.0 - last > 5e-4, "last instant {last}");
        // 3000 × 0.0045 = 13.499999999999998.
        let seen = drain(TimeEvents::new(&[], 13.5, Some(0.0045)));
        assert_eq!(seen.len(), 2999);
        // A breakpoint an ulp before t_end is t_end too.
        let seen = drain(TimeEvents::new(&[5.999999999999999], 6.0, None));
        assert!(seen.is_empty(), "{seen:?}");
    }

    #[test]
    fn an_instant_a_few_ulps_from_a_breakpoint_is_the_breakpoint() {
        // 12000 × 0.0003 = 3.5999999999999996, an ulp before fd_t1 = 3.6.
        assert_ne!(12000.0 * 0.0003, 3.6);
        let seen = drain(TimeEvents::new(&[3.6], 5.0, Some(0.0003)));
        let at = seen.iter().position(|e| e.0 == 3.6).unwrap();
        assert_eq!(seen[at], (3.6, true, true));
        assert!(seen.iter().all(|e| e.0 != 12000.0 * 0.0003));
        assert_eq!(seen.len(), 16666);
        assert!(seen.windows(2).all(|w| w[1].0 - w[0].0 > 1e-4));
    }

    #[test]
    fn breakpoints_and_sample_instants_merge_in_order() {
        let seen = drain(TimeEvents::new(&[0.25, 0.1, 0.25, 2.0], 0.45, Some(0.1)));
        let expected = [
            (0.1, true, true),
            (0.2, false, true),
            (0.25, true, false),
            (0.30000000000000004, false, true),
            (0.4, false, true),
        ];
        assert_eq!(seen, expected);
    }
}
