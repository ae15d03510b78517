//! Events of a run: state events (a boundary in `x` crossed, located on the
//! dense output) and time events (set-point breakpoints; controller sample
//! instants next), at each of which the driver restarts the integrator so
//! that no step straddles a kink of the right-hand side.

use crate::integrator::DenseStep;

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
    /// A time given in advance (a set-point breakpoint).
    Time,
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

/// The first crossing of any of `boundaries` inside the step `[t0, t1]`,
/// also one that goes in and out again within it (the interpolant is
/// sampled at quarter steps), located to ~1e-13 s; the crossed boundary's
/// side is flipped. `None` if no boundary is crossed.
pub fn first_crossing(
    dense: &DenseStep<4>,
    t0: f64,
    t1: f64,
    end: &[f64; 4],
    boundaries: &mut [Boundary],
) -> Option<Event> {
    let mut t_prev = t0;
    for quarter in 1..=4 {
        let (t, x) = if quarter == 4 {
            (t1, end[0])
        } else {
            let t = t0 + (t1 - t0) * quarter as f64 / 4.0;
            (t, dense.at(t)[0])
        };
        let mut first: Option<(usize, f64)> = None;
        for (i, boundary) in boundaries.iter().enumerate() {
            if (x > boundary.at) != boundary.beyond {
                let t_event = locate_root(|s| dense.at(s)[0] - boundary.at, t_prev, t);
                if first.is_none_or(|(_, best)| t_event < best) {
                    first = Some((i, t_event));
                }
            }
        }
        if let Some((i, t_event)) = first {
            let kind = boundaries[i].kind();
            boundaries[i].beyond = !boundaries[i].beyond;
            return Some(Event { t: t_event, kind });
        }
        t_prev = t;
    }
    None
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

/// Times given in advance, in increasing order, consumed as the run passes them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeEvents {
    times: Vec<f64>,
    next: usize,
}

impl TimeEvents {
    /// The times strictly inside `(0, t_end)`, sorted, duplicates removed.
    pub fn new(times: &[f64], t_end: f64) -> Self {
        let mut times: Vec<f64> = times
            .iter()
            .copied()
            .filter(|&t| t > 0.0 && t < t_end)
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        TimeEvents { times, next: 0 }
    }

    /// The next time event, if any is left.
    pub fn peek(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// Marks the next time event as passed.
    pub fn pop(&mut self) {
        self.next += 1;
    }
}
