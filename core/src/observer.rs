//! What a run produces is made by observers: each is fed the start, every
//! accepted step with its dense output, every event, and the end. The
//! output-grid [`crate::Trace`], the streaming [`crate::Metrics`] and the
//! CLI's CSV writer are observers; a gain-map cell attaches only the metrics.

use std::ops::ControlFlow;

use crate::events::Event;
use crate::integrator::DenseStep;
use crate::plant::{Case, ClosedLoop, Evaluation, RowPowers, Sample, State};

/// The state, its rate and what the evaluation there computed, at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Time, s.
    pub t: f64,
    /// State (with `k̂_e` inside its projection interval).
    pub y: [f64; 4],
    /// `dy/dt`.
    pub rate: [f64; 4],
    /// Contact force, controller outputs, deformation.
    pub eval: Evaluation,
}

impl Point {
    /// The full [`Sample`] (ideal reference, V) at this point, without
    /// another evaluation.
    pub fn sample(&self, system: &ClosedLoop) -> Sample {
        system.sample_from(
            self.t,
            &State::from_array(&self.y),
            State::from_array(&self.rate),
            &self.eval,
        )
    }
}

/// One accepted step as observers see it: `[start.t, end.t]`, with its
/// interpolant. A step cut short by an event ends at the event.
#[derive(Debug, Clone, Copy)]
pub struct StepView<'a> {
    /// The closed loop being integrated.
    pub system: &'a ClosedLoop,
    /// Start of the step.
    pub start: &'a Point,
    /// End of the step.
    pub end: &'a Point,
    /// The integrator's continuous extension over the whole step.
    pub dense: &'a DenseStep<4>,
}

impl StepView<'_> {
    /// The state at `t` in the step: the end point itself at its time, else
    /// the interpolant, with `k̂_e` projected (the interpolant between two
    /// projected ends can dip outside the interval).
    // Forced natively: the rows of both cases call it, and LLVM then kept it
    // out of line (+10 instructions a row).
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn state_at(&self, t: f64) -> State {
        let mut y = self.interpolated(t);
        y[2] = self.system.controller.project(y[2]);
        State::from_array(&y)
    }

    /// The raw state at `t` in the step: the end point itself at its time
    /// (exact), else the interpolant.
    #[inline]
    fn interpolated(&self, t: f64) -> [f64; 4] {
        if t == self.end.t {
            self.end.y
        } else {
            self.dense.at(t)
        }
    }

    /// Everything at `t` in the step (one evaluation of the closed loop).
    pub fn sample_at(&self, t: f64) -> Sample {
        self.system.sample(t, &self.state_at(t))
    }

    /// [`Self::sample_at`] with the powers anchored at the previous row's
    /// ([`ClosedLoop::sample_near`]).
    /// `case` is one known to hold for the step's system.
    #[inline]
    pub fn sample_near(&self, case: impl Case, t: f64, powers: &mut RowPowers) -> Sample {
        self.system.sample_near(case, t, &self.state_at(t), powers)
    }

    /// The contact force `F_e` at `t` in the step (only the tissue's law on
    /// the interpolated state, not a whole evaluation), N.
    #[inline]
    pub fn force_at(&self, t: f64) -> f64 {
        let y = self.interpolated(t);
        let tissue = &self.system.plant.tissue;
        tissue.force(&tissue.deform(y[0], y[1]))
    }
}

/// Fed with a run as it is integrated. `Break` from any call stops the run
/// (for a writer whose output failed); the driver then returns
/// [`crate::Error::Stopped`].
pub trait Observer {
    /// The initial point, before any step.
    fn start(&mut self, system: &ClosedLoop, first: &Point) -> ControlFlow<()>;
    /// One accepted step.
    fn step(&mut self, step: &StepView) -> ControlFlow<()>;
    /// An event located at the end of the step just reported.
    fn event(&mut self, _event: &Event) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// The run reached `t_end`; `last` is the final point.
    fn finish(&mut self, _system: &ClosedLoop, _last: &Point) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}
