//! What a person tuning gains looks at, computed from a trace.

use crate::sim::Trace;

/// Band of the settling time: `|F_e − F_d| ≤ 2 % of F_d`.
pub const SETTLING_BAND: f64 = 0.02;

/// Summary numbers of one run. Times are read on the output grid, so their
/// resolution is the output interval `dt`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Metrics {
    /// First time `x` reaches `x_e` (located as an integrator event, not on
    /// the grid), s; `None` if the robot never touches the tissue.
    pub contact_time: Option<f64>,
    /// First output time after which `F_e` stays within 2 % of `F_d(t)`, s;
    /// `None` if it is outside the band at `t_end`.
    pub settling_time: Option<f64>,
    /// Largest `F_e` on the grid, N.
    pub peak_force: f64,
    /// Largest `(F_e − F_d)/F_d` on the grid, %, or 0 if `F_e` never exceeds `F_d`.
    pub overshoot_pct: f64,
    /// `F_e(t_end) − F_d(t_end)`, N.
    pub final_force_error: f64,
    /// `k̂_e(t_end) − k_e`, N/mⁿ.
    pub final_k_hat_error: f64,
}

impl Metrics {
    /// Computes the metrics of a trace; `k_e` is the true stiffness, N/mⁿ.
    pub fn from_trace(trace: &Trace, k_e: f64, contact_time: Option<f64>) -> Self {
        let n = trace.len();
        if n == 0 {
            return Metrics {
                contact_time,
                ..Metrics::default()
            };
        }
        let outside =
            |i: usize| (trace.f_e[i] - trace.f_d[i]).abs() > SETTLING_BAND * trace.f_d[i].abs();
        let settling_time = match (0..n).rev().find(|&i| outside(i)) {
            None => Some(trace.t[0]),
            Some(last) if last + 1 < n => Some(trace.t[last + 1]),
            Some(_) => None,
        };
        let peak_force = trace.f_e.iter().copied().fold(0.0, f64::max);
        let overshoot = (0..n)
            .map(|i| (trace.f_e[i] - trace.f_d[i]) / trace.f_d[i])
            .fold(0.0, f64::max);
        Metrics {
            contact_time,
            settling_time,
            peak_force,
            overshoot_pct: 100.0 * overshoot,
            final_force_error: trace.f_e[n - 1] - trace.f_d[n - 1],
            final_k_hat_error: trace.k_hat[n - 1] - k_e,
        }
    }

    /// `(name, value)` pairs, `NaN`-free: a missing time is `None`.
    pub fn entries(&self) -> [(&'static str, Option<f64>); 6] {
        [
            ("contact_time", self.contact_time),
            ("settling_time", self.settling_time),
            ("peak_force", Some(self.peak_force)),
            ("overshoot_pct", Some(self.overshoot_pct)),
            ("final_force_error", Some(self.final_force_error)),
            ("final_k_hat_error", Some(self.final_k_hat_error)),
        ]
    }
}
