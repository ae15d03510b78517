//! The output grid (`t = i·dt`, plus `t_end`) and what is sampled on it: the
//! columnar [`Trace`] and any other per-row consumer (the CLI's streaming
//! CSV writer), both observers of a run.

use std::ops::ControlFlow;

use crate::observer::{Observer, Point, StepView};
use crate::plant::{
    AnyCase, Case, ClosedLoop, PaperCase, RowInput, RowLaw, RowPowers, Sample, State,
};

/// The output times `t = i·dt` for `i·dt ≤ t_end`, plus `t_end` itself when
/// it is not on that grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputGrid {
    /// Horizon, s.
    pub t_end: f64,
    /// Interval, s.
    pub dt: f64,
    /// Number of rows.
    pub rows: u64,
}

impl OutputGrid {
    /// The grid of `t_end` and `dt` (both positive, checked by the caller).
    pub fn new(t_end: f64, dt: f64) -> Self {
        let steps = t_end / dt;
        // Tolerate rounding: 5 / 0.001 may be 4999.999…
        let whole = (steps + 1e-9 * steps.max(1.0)).floor();
        let on_grid = (whole * dt - t_end).abs() <= 1e-9 * t_end;
        OutputGrid {
            t_end,
            dt,
            rows: whole as u64 + 1 + u64::from(!on_grid),
        }
    }

    /// The first row at or after time `t` (s): the row whose interval
    /// `(t_{i−1}, t_i]` holds `t`; the last row for `t` past the horizon.
    pub fn row_at_or_after(&self, t: f64) -> u64 {
        let last = self.rows.saturating_sub(1);
        // ⌈t/dt⌉ is that row but for the rounding of t/dt: step to it.
        let mut i = ((t / self.dt).ceil().max(0.0) as u64).min(last);
        while i > 0 && self.time(i - 1) >= t {
            i -= 1;
        }
        while i < last && self.time(i) < t {
            i += 1;
        }
        i
    }

    /// The `i`-th output time.
    #[inline]
    pub fn time(&self, i: u64) -> f64 {
        if i + 1 == self.rows {
            self.t_end
        } else {
            // Through i64: the same value for every row count allowed (at
            // most 10⁸, far below 2^53), and one instruction on x86-64
            // where a u64's conversion takes a branch and several.
            i as i64 as f64 * self.dt
        }
    }
}

/// The columns of `forcetrack simulate`'s CSV, in that order: the twelve of
/// the reference trajectories, then the set-point `f_d`.
pub const CSV_COLUMNS: [&str; 13] = [
    "t", "x", "v", "x_r", "x_r_star", "k_hat", "b_hat", "f_e", "f_e_hat", "f_in", "sigma",
    "lyapunov", "f_d",
];

/// Appends one CSV line of `values` as `forcetrack simulate` writes it
/// (and the page's CSV export): each value by `{:?}`, the shortest text that
/// reads back as the same `f64` (an exponent for tiny and huge values),
/// comma separated, then a newline.
pub fn push_csv_line(values: &[f64], out: &mut String) {
    use std::fmt::Write as _;
    for (j, value) in values.iter().enumerate() {
        let separator = if j == 0 { "" } else { "," };
        // Writing into a String cannot fail.
        let _ = write!(out, "{separator}{value:?}");
    }
    out.push('\n');
}

/// Symbol and unit of each of [`CSV_COLUMNS`], in that order (for a
/// readout or a legend: `("F_e", "N")`).
pub const CSV_COLUMN_UNITS: [(&str, &str); 13] = [
    ("t", "s"),
    ("x", "m"),
    ("ẋ", "m/s"),
    ("x_r", "m"),
    ("x*_r", "m"),
    ("k̂_e", "N/mⁿ"),
    ("b̂_e", "N·s/mⁿ⁺¹"),
    ("F_e", "N"),
    ("F̂_e", "N"),
    ("F_in", "N"),
    ("σ", "N·s"),
    ("V", "N²·s²"),
    ("F_d", "N"),
];

impl Sample {
    /// This instant's values in the order of [`CSV_COLUMNS`].
    pub fn csv_values(&self) -> [f64; 13] {
        [
            self.t,
            self.state.x,
            self.state.v,
            self.control.x_r,
            self.x_r_star,
            self.state.k_hat,
            self.state.b_hat,
            self.f_e,
            self.control.f_e_hat,
            self.control.f_in,
            self.control.sigma,
            self.lyapunov,
            self.control.f_d,
        ]
    }
}

/// Takes the rows of an output grid, one at a time or the rows of one step
/// together; a row is its values in the order of [`CSV_COLUMNS`]
/// ([`Sample::csv_values`]).
pub trait RowSink {
    /// The sink only collects the rows of a run that is kept whole or not
    /// at all (a [`Trace`]): a [`GridSampler`] may then hand them over in
    /// larger batches, rows of several steps together, the last of them
    /// when the run finishes. A sink that streams (the CLI's CSV writer,
    /// which keeps the rows before a failure) gets each step's rows at the
    /// end of that step.
    const COLLECTS_WHOLE_RUNS: bool = false;

    /// One row; `Break` stops the run (an output that failed).
    fn row(&mut self, values: &[f64; 13]) -> ControlFlow<()>;

    /// Consecutive rows, in order (by default one [`Self::row`] each).
    fn rows(&mut self, batch: &RowBatch) -> ControlFlow<()> {
        for i in 0..batch.len() {
            self.row(&batch.row(i))?;
        }
        ControlFlow::Continue(())
    }
}

impl RowSink for Trace {
    const COLLECTS_WHOLE_RUNS: bool = true;

    fn row(&mut self, values: &[f64; 13]) -> ControlFlow<()> {
        for (column, &value) in self.csv_columns_mut().into_iter().zip(values) {
            column.push(value);
        }
        ControlFlow::Continue(())
    }

    fn rows(&mut self, batch: &RowBatch) -> ControlFlow<()> {
        for (j, column) in self.csv_columns_mut().into_iter().enumerate() {
            column.extend_from_slice(batch.column(j));
        }
        ControlFlow::Continue(())
    }
}

impl<S: RowSink + ?Sized> RowSink for &mut S {
    const COLLECTS_WHOLE_RUNS: bool = S::COLLECTS_WHOLE_RUNS;

    fn row(&mut self, values: &[f64; 13]) -> ControlFlow<()> {
        (**self).row(values)
    }

    fn rows(&mut self, batch: &RowBatch) -> ControlFlow<()> {
        (**self).rows(batch)
    }
}

/// Rows a [`RowBatch`] holds: a [`GridSampler`] hands a sink that
/// collects whole runs ([`RowSink::COLLECTS_WHOLE_RUNS`]) a full batch at a
/// time (each hand-over appends 13 columns, whatever its length). 128 gave
/// the same instructions for a 5,001-row trace, and zeroing its 13 KB cost
/// every run (10k instructions by callgrind for a 2-row run).
const ROW_BATCH: usize = 32;

/// Rows a [`GridSampler`] interpolates before it evaluates any of them.
const ROW_CHUNK: usize = 32;

/// Consecutive rows of an output grid gathered column by column, in the
/// order of [`CSV_COLUMNS`]: a row is written straight into the columns (no
/// [`Sample`] kept), and a [`Trace`] appends each column at once.
#[derive(Debug, Clone)]
pub struct RowBatch {
    columns: [[f64; ROW_BATCH]; 13],
    len: usize,
}

impl RowBatch {
    const fn new() -> Self {
        RowBatch {
            columns: [[0.0; ROW_BATCH]; 13],
            len: 0,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no row.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Column `j` of [`CSV_COLUMNS`] over the rows held.
    pub fn column(&self, j: usize) -> &[f64] {
        &self.columns[j][..self.len]
    }

    /// Row `i`, in the order of [`CSV_COLUMNS`].
    pub fn row(&self, i: usize) -> [f64; 13] {
        self.columns.map(|column| column[i])
    }

    /// Writes row `i`'s time and state (the columns `t`, `x`, `v`, `k_hat`,
    /// `b_hat`), as [`Sample::csv_values`] orders them.
    #[inline(always)]
    fn set_time_and_state(&mut self, i: usize, t: f64, state: &State) {
        let c = &mut self.columns;
        c[0][i] = t;
        c[1][i] = state.x;
        c[2][i] = state.v;
        c[5][i] = state.k_hat;
        c[6][i] = state.b_hat;
    }

    /// Row `i`'s time and state, as [`Self::set_time_and_state`] wrote them.
    #[inline(always)]
    fn time_and_state(&self, i: usize) -> (f64, State) {
        let c = &self.columns;
        (
            c[0][i],
            State {
                x: c[1][i],
                v: c[2][i],
                k_hat: c[5][i],
                b_hat: c[6][i],
            },
        )
    }

    /// Writes the rest of row `i` from the sample at its time and state.
    #[inline(always)]
    fn set_derived(&mut self, i: usize, sample: &Sample) {
        let c = &mut self.columns;
        c[3][i] = sample.control.x_r;
        c[4][i] = sample.x_r_star;
        c[7][i] = sample.f_e;
        c[8][i] = sample.control.f_e_hat;
        c[9][i] = sample.control.f_in;
        c[10][i] = sample.control.sigma;
        c[11][i] = sample.lyapunov;
        c[12][i] = sample.control.f_d;
    }
}

/// Hands a sink the values of the [`Sample`] at every output time, as the
/// run passes it: rows are produced while integrating, so memory does not
/// depend on their number.
#[derive(Debug)]
pub struct GridSampler<S> {
    grid: OutputGrid,
    next_row: u64,
    /// `next_row`'s time, s (`+∞` once every row is out): most steps of a
    /// coarse grid end before it, and leave after one comparison.
    next_time: f64,
    sink: S,
    /// The rows' powers, anchored at the previous row's bases (set by `start`).
    powers: Option<RowPowers>,
    /// The rows not yet handed over (a column appends many values at once
    /// faster than one at a time): those of the current step, or for a sink
    /// that collects whole runs, up to a full batch.
    batch: RowBatch,
}

impl<S: RowSink> GridSampler<S> {
    /// A sampler on `grid` handing each row to `sink`.
    pub fn new(grid: OutputGrid, sink: S) -> Self {
        GridSampler {
            grid,
            next_row: 0,
            next_time: 0.0,
            sink,
            powers: None,
            batch: RowBatch::new(),
        }
    }

    /// Rows computed so far (a sink that collects whole runs has them all
    /// once the run finished).
    pub fn rows_emitted(&self) -> u64 {
        self.next_row
    }

    /// The sink (to recover what it collected, or its error).
    pub fn into_sink(self) -> S {
        self.sink
    }

    /// Sets `next_time` from `next_row`.
    fn note_next_time(&mut self) {
        self.next_time = if self.next_row < self.grid.rows {
            self.grid.time(self.next_row)
        } else {
            f64::INFINITY
        };
    }

    /// Hands the rows held to the sink.
    fn flush(&mut self) -> ControlFlow<()> {
        if self.batch.len > 0 {
            self.sink.rows(&self.batch)?;
            self.batch.len = 0;
        }
        ControlFlow::Continue(())
    }
}

impl<S: RowSink> Observer for GridSampler<S> {
    fn start(&mut self, system: &ClosedLoop, first: &Point) -> ControlFlow<()> {
        self.next_row = 0;
        self.batch.len = 0;
        self.powers = Some(RowPowers::new(system));
        if self.grid.rows > 0 && self.grid.time(0) <= first.t {
            let mut y = first.y;
            y[2] = system.controller.project(y[2]);
            self.sink
                .row(&system.sample(first.t, &State::from_array(&y)).csv_values())?;
            self.next_row = 1;
        }
        self.note_next_time();
        ControlFlow::Continue(())
    }

    fn step(&mut self, step: &StepView) -> ControlFlow<()> {
        // Most steps of a coarse grid hold no row: leave at once.
        if self.next_time > step.end.t {
            return ControlFlow::Continue(());
        }
        self.rows_in(step)
    }

    fn finish(&mut self, _system: &ClosedLoop, _last: &Point) -> ControlFlow<()> {
        self.flush()
    }
}

impl<S: RowSink> GridSampler<S> {
    /// The rows in `step` (there is at least one). Out of line, so that a
    /// step with none is a comparison and a return.
    #[inline(never)]
    fn rows_in(&mut self, step: &StepView) -> ControlFlow<()> {
        // The paper's case has its own compiled rows (natively).
        let flow = match step.system.compiled_paper_case() {
            Some(case) => self.gather_rows(step, case),
            None => self.gather_rows(step, AnyCase),
        };
        self.note_next_time();
        flow
    }

    /// The rows in `step` (there is at least one), written into the batch
    /// and handed to the sink when it is full, or for a sink that streams,
    /// at the end of the step; evaluated in `case` (one that holds for the
    /// step's system).
    #[inline]
    fn gather_rows(&mut self, step: &StepView, case: impl RowCase) -> ControlFlow<()> {
        let powers = self
            .powers
            .get_or_insert_with(|| RowPowers::new(step.system));
        loop {
            // First the times and interpolated states of up to a chunk of
            // rows (independent of each other, so the processor overlaps
            // them), then the closed loop at each: a row's chain of
            // dependent operations no longer starts with its interpolation.
            let first = self.batch.len;
            let chunk_end = (first + ROW_CHUNK).min(ROW_BATCH);
            let mut end = first;
            while end < chunk_end && self.next_row < self.grid.rows {
                let t = self.grid.time(self.next_row);
                if t > step.end.t {
                    break;
                }
                self.batch.set_time_and_state(end, t, &step.state_at(t));
                end += 1;
                self.next_row += 1;
            }
            case.evaluate_rows(step.system, &mut self.batch, first..end, powers);
            self.batch.len = end;
            // Stopped before the chunk was full: no more rows in this step.
            let step_done = end < chunk_end;
            if (end == ROW_BATCH || (step_done && !S::COLLECTS_WHOLE_RUNS)) && end > 0 {
                self.sink.rows(&self.batch)?;
                self.batch.len = 0;
            }
            if step_done {
                return ControlFlow::Continue(());
            }
        }
    }
}

/// How the rows of a chunk are evaluated in a [`Case`].
trait RowCase: Case {
    /// Fills the rows `rows` of `batch` (their time and state written)
    /// with the closed loop evaluated there, the powers by `powers`.
    fn evaluate_rows(
        self,
        system: &ClosedLoop,
        batch: &mut RowBatch,
        rows: std::ops::Range<usize>,
        powers: &mut RowPowers,
    );
}

/// Each row by [`ClosedLoop::sample_near`] in `case`.
#[inline(always)]
fn evaluate_each(
    case: impl Case,
    system: &ClosedLoop,
    batch: &mut RowBatch,
    rows: std::ops::Range<usize>,
    powers: &mut RowPowers,
) {
    for i in rows {
        let (t, state) = batch.time_and_state(i);
        let sample = system.sample_near(case, t, &state, powers);
        batch.set_derived(i, &sample);
    }
}

impl RowCase for AnyCase {
    #[inline(always)]
    fn evaluate_rows(
        self,
        system: &ClosedLoop,
        batch: &mut RowBatch,
        rows: std::ops::Range<usize>,
        powers: &mut RowPowers,
    ) {
        evaluate_each(self, system, batch, rows, powers);
    }
}

impl RowCase for PaperCase {
    /// When the paper's case has [`RowLaw`]'s form: first each row's two
    /// powers (one row after another: an anchored power depends on its
    /// last anchor), then the rest of the law a column at a time over the
    /// chunk, with no branch, which the compiler vectorises. The same bits
    /// as [`evaluate_each`] (`the_row_law_is_the_evaluation_bit_for_bit`).
    #[inline(always)]
    fn evaluate_rows(
        self,
        system: &ClosedLoop,
        batch: &mut RowBatch,
        rows: std::ops::Range<usize>,
        powers: &mut RowPowers,
    ) {
        let Some(law) = RowLaw::of(system, self) else {
            return evaluate_each(self, system, batch, rows, powers);
        };
        let n = rows.len();
        let [_, x, v, x_r, x_r_star, k_hat, b_hat, f_e, f_e_hat, f_in, sigma, lyapunov, f_d] =
            &mut batch.columns;
        let (x, v, k_hat, b_hat) = (
            &x[rows.clone()],
            &v[rows.clone()],
            &k_hat[rows.clone()],
            &b_hat[rows.clone()],
        );
        let mut depth_pow_n = [0.0; ROW_CHUNK];
        let mut reference = [0.0; ROW_CHUNK];
        for j in 0..n {
            (depth_pow_n[j], reference[j]) = powers.raise_for(&law, x[j], k_hat[j]);
        }
        let (constant_f_d, constant_x_r_star) = law.constant_columns();
        let (x_r, x_r_star, f_e, f_e_hat) = (
            &mut x_r[rows.clone()],
            &mut x_r_star[rows.clone()],
            &mut f_e[rows.clone()],
            &mut f_e_hat[rows.clone()],
        );
        let (f_in, sigma, lyapunov, f_d) = (
            &mut f_in[rows.clone()],
            &mut sigma[rows.clone()],
            &mut lyapunov[rows.clone()],
            &mut f_d[rows],
        );
        for j in 0..n {
            let out = law.row(&RowInput {
                x: x[j],
                v: v[j],
                k_hat: k_hat[j],
                b_hat: b_hat[j],
                depth_pow_n: depth_pow_n[j],
                reference: reference[j],
            });
            x_r[j] = out.x_r;
            x_r_star[j] = constant_x_r_star;
            f_e[j] = out.f_e;
            f_e_hat[j] = out.f_e_hat;
            f_in[j] = out.f_in;
            sigma[j] = out.sigma;
            lyapunov[j] = out.lyapunov;
            f_d[j] = constant_f_d;
        }
    }
}

/// Columnar traces at the output times; every column has the same length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Time, s.
    pub t: Vec<f64>,
    /// Position `x`, m.
    pub x: Vec<f64>,
    /// Velocity `ẋ`, m/s.
    pub v: Vec<f64>,
    /// Online reference `x_r`, eq. (28), m.
    pub x_r: Vec<f64>,
    /// Ideal reference `x*_r = x_e + (F_d/k_e)^(1/n)`, eq. (27), m.
    pub x_r_star: Vec<f64>,
    /// Stiffness estimate `k̂_e`, N/mⁿ.
    pub k_hat: Vec<f64>,
    /// Damping estimate `b̂_e`, N·s/mⁿ⁺¹.
    pub b_hat: Vec<f64>,
    /// Contact force `F_e`, N.
    pub f_e: Vec<f64>,
    /// Estimated contact force `F̂_e`, N.
    pub f_e_hat: Vec<f64>,
    /// Set-point `F_d(t)`, N.
    pub f_d: Vec<f64>,
    /// Actuator force `F_in`, eq. (6), N.
    pub f_in: Vec<f64>,
    /// Sliding variable `σ`, eq. (9), N·s.
    pub sigma: Vec<f64>,
    /// Lyapunov function `V`, eq. (13), N²·s².
    pub lyapunov: Vec<f64>,
}

impl Trace {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The columns of `forcetrack simulate`'s CSV, by name, in that order.
    pub fn csv_columns(&self) -> [(&'static str, &[f64]); 13] {
        let columns: [&[f64]; 13] = [
            &self.t,
            &self.x,
            &self.v,
            &self.x_r,
            &self.x_r_star,
            &self.k_hat,
            &self.b_hat,
            &self.f_e,
            &self.f_e_hat,
            &self.f_in,
            &self.sigma,
            &self.lyapunov,
            &self.f_d,
        ];
        let mut out: [(&'static str, &[f64]); 13] = [("", &[]); 13];
        for (slot, (name, column)) in out.iter_mut().zip(CSV_COLUMNS.iter().zip(columns)) {
            *slot = (name, column);
        }
        out
    }

    /// The CSV columns, mutable, in the order of [`CSV_COLUMNS`].
    fn csv_columns_mut(&mut self) -> [&mut Vec<f64>; 13] {
        [
            &mut self.t,
            &mut self.x,
            &mut self.v,
            &mut self.x_r,
            &mut self.x_r_star,
            &mut self.k_hat,
            &mut self.b_hat,
            &mut self.f_e,
            &mut self.f_e_hat,
            &mut self.f_in,
            &mut self.sigma,
            &mut self.lyapunov,
            &mut self.f_d,
        ]
    }

    /// Empties every column, keeping the allocations for the next run.
    pub fn clear_and_reserve(&mut self, rows: usize) {
        for column in self.csv_columns_mut() {
            column.clear();
            column.reserve(rows);
        }
    }

    /// Appends one row.
    pub fn push(&mut self, sample: &Sample) {
        for (column, value) in self.csv_columns_mut().into_iter().zip(sample.csv_values()) {
            column.push(value);
        }
    }
}

/// Where `F_in` went between the output rows: for row `i`, the least and
/// the greatest of its row value and of its values at the integrator's points
/// (the first point, each accepted step's end) in `(t_{i−1}, t_i]`, N.
///
/// Why: the rows are the dense output sampled at the output times, so a
/// spike of `F_in` narrower than `dt` (eq. (6) while `k̂_e` dives to its
/// floor: above 100 N for 1.6 ms, up to 1.7 kN, in trial B at α = 1e-10)
/// falls between them, while the metrics' peak `|F_in|` is taken at the
/// integrator's points. The plots draw this reach, so what the actuator
/// panel shows agrees with the strip's figure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Reach {
    /// Least value in each row's interval, N.
    pub low: Vec<f64>,
    /// Greatest value in each row's interval, N.
    pub high: Vec<f64>,
}

impl Reach {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.low.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.low.is_empty()
    }

    /// Rows up to `rows` (exclusive) that no point fell in yet: `+∞` low,
    /// `−∞` high. (Pushed, not `resize`d: 0.7 KB less of the page's wasm.)
    fn extend_to(&mut self, rows: usize) {
        while self.low.len() < rows {
            self.low.push(f64::INFINITY);
            self.high.push(f64::NEG_INFINITY);
        }
    }

    /// Folds each row's own value in (`values`, the trace's column), so
    /// that the reach has one entry per row.
    pub fn include_rows(&mut self, values: &[f64]) {
        self.low.truncate(values.len());
        self.high.truncate(values.len());
        self.extend_to(values.len());
        for ((low, high), &value) in self.low.iter_mut().zip(&mut self.high).zip(values) {
            // Comparisons, not `f64::min`/`max`: wasm32 has no instruction
            // for their NaN handling (and the state is checked finite).
            if value < *low {
                *low = value;
            }
            if value > *high {
                *high = value;
            }
        }
    }
}

/// Records the [`Reach`] of `F_in` on an output grid while observing a run;
/// the rows' own values are folded in afterwards ([`Reach::include_rows`]).
///
/// The current row's interval and extremes are held here and written to the
/// reach when a point falls in a later row (and at the end): most steps of
/// a coarse grid end in the row the last one did, and then a point costs two
/// comparisons of its time and two of its value.
#[derive(Debug)]
pub struct ReachRecorder<'a> {
    grid: OutputGrid,
    reach: &'a mut Reach,
    /// The row the last point fell in.
    row: u64,
    /// Its interval `(after, until]`, s (`−∞` before the first row, `+∞`
    /// after the last: the last row takes every later point).
    after: f64,
    until: f64,
    /// Its least and greatest `F_in` so far, N.
    low: f64,
    high: f64,
}

impl<'a> ReachRecorder<'a> {
    /// A recorder on `grid` writing into `reach`.
    pub fn new(grid: OutputGrid, reach: &'a mut Reach) -> Self {
        let mut recorder = ReachRecorder {
            grid,
            reach,
            row: 0,
            after: 0.0,
            until: 0.0,
            low: f64::INFINITY,
            high: f64::NEG_INFINITY,
        };
        recorder.enter(0);
        recorder
    }

    /// Makes `row` the current one, with no point in it yet.
    fn enter(&mut self, row: u64) {
        let last = self.grid.rows.saturating_sub(1);
        self.row = row;
        self.after = if row == 0 {
            f64::NEG_INFINITY
        } else {
            self.grid.time(row - 1)
        };
        self.until = if row >= last {
            f64::INFINITY
        } else {
            self.grid.time(row)
        };
        self.low = f64::INFINITY;
        self.high = f64::NEG_INFINITY;
    }

    /// Writes the current row's extremes into the reach (the rows before it
    /// that no point fell in get `±∞`).
    fn store(&mut self) {
        let i = self.row as usize;
        self.reach.extend_to(i + 1);
        if let (Some(low), Some(high)) = (self.reach.low.get_mut(i), self.reach.high.get_mut(i)) {
            *low = self.low;
            *high = self.high;
        }
    }

    /// Folds `point`'s `F_in` into the row whose interval holds its time.
    #[inline]
    fn note(&mut self, point: &Point) {
        let t = point.t;
        // Points come in time order: a later row means this one is done.
        if !(t > self.after && t <= self.until) {
            self.move_to(t);
        }
        let f_in = point.eval.control.f_in;
        // Comparisons, not `f64::min`/`max` (see `include_rows`).
        if f_in < self.low {
            self.low = f_in;
        }
        if f_in > self.high {
            self.high = f_in;
        }
    }

    /// The point at `t` is past the current row: store it, enter `t`'s.
    #[inline(never)]
    fn move_to(&mut self, t: f64) {
        self.store();
        self.enter(self.grid.row_at_or_after(t));
    }
}

impl Observer for ReachRecorder<'_> {
    fn start(&mut self, _system: &ClosedLoop, first: &Point) -> ControlFlow<()> {
        self.reach.low.clear();
        self.reach.high.clear();
        self.enter(0);
        self.note(first);
        ControlFlow::Continue(())
    }

    fn step(&mut self, step: &StepView) -> ControlFlow<()> {
        self.note(step.end);
        ControlFlow::Continue(())
    }

    fn finish(&mut self, _system: &ClosedLoop, _last: &Point) -> ControlFlow<()> {
        self.store();
        ControlFlow::Continue(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::{simulate, SimConfig, Tolerance};
    use crate::params::{Params, Preset};

    /// A time goes to the row whose interval `(t_{i−1}, t_i]` holds it:
    /// row times to themselves, times just past one to the next row, times
    /// past the horizon to the last, on grids on and off `t_end`.
    #[test]
    fn a_time_goes_to_the_row_that_ends_its_interval() {
        for (t_end, dt) in [(5.0, 0.001), (60.0, 0.012), (1.0, 0.3), (0.7, 0.7)] {
            let grid = OutputGrid::new(t_end, dt);
            let last = grid.rows - 1;
            for i in 0..grid.rows {
                let t = grid.time(i);
                assert_eq!(
                    grid.row_at_or_after(t),
                    i,
                    "t_end {t_end}, dt {dt}: row {i}"
                );
                let after = t + 1e-9 * dt;
                assert_eq!(grid.row_at_or_after(after), (i + 1).min(last));
                if i > 0 {
                    let inside = grid.time(i - 1) + 0.5 * (t - grid.time(i - 1));
                    assert_eq!(grid.row_at_or_after(inside), i);
                }
            }
            assert_eq!(grid.row_at_or_after(2.0 * t_end), last);
            assert_eq!(grid.row_at_or_after(0.0), 0);
        }
    }

    /// The paper's case's rows by [`RowLaw`] (powers first, then the law a
    /// column at a time) against each row by [`ClosedLoop::sample_near`],
    /// at the states of whole runs (out of contact, in it, at the floor and
    /// the ceiling of `k̂_e`, losing contact), every column bit for bit.
    #[test]
    fn the_row_law_is_the_evaluation_bit_for_bit() {
        let overrides: [&[(&str, f64)]; 6] = [
            &[],
            &[("k_hat_min", 45.0)],
            &[("k_hat_max", 40.0), ("k_hat0", 30.0)],
            &[("x0", 0.11), ("v0", -0.1)],
            &[("n", 1.5)],
            &[("b_hat0", 0.0), ("be", 0.0)],
        ];
        let mut checked = 0;
        for preset in [Preset::TrialA, Preset::TrialB] {
            for set in overrides {
                let mut params = Params::preset(preset);
                for &(name, value) in set {
                    params.set(name, value).unwrap();
                }
                // (Trial A's k_e is another: not every bound fits it.)
                if params.validate().is_err() {
                    continue;
                }
                let config = SimConfig {
                    dt: 0.0007,
                    tolerance: Tolerance::Ode45,
                    ..SimConfig::default()
                };
                let trace = simulate(&params, &config).unwrap().trace;
                let system = ClosedLoop::new(&params, config.controller, config.tissue);
                let case = system.paper_case().unwrap();
                assert!(RowLaw::of(&system, case).is_some());
                let (mut by_law, mut by_row) = (RowBatch::new(), RowBatch::new());
                let (mut law_powers, mut row_powers) =
                    (RowPowers::new(&system), RowPowers::new(&system));
                for start in (0..trace.len()).step_by(ROW_CHUNK) {
                    let rows = 0..ROW_CHUNK.min(trace.len() - start);
                    for i in rows.clone() {
                        let state = State {
                            x: trace.x[start + i],
                            v: trace.v[start + i],
                            k_hat: trace.k_hat[start + i],
                            b_hat: trace.b_hat[start + i],
                        };
                        by_law.set_time_and_state(i, trace.t[start + i], &state);
                        by_row.set_time_and_state(i, trace.t[start + i], &state);
                    }
                    case.evaluate_rows(&system, &mut by_law, rows.clone(), &mut law_powers);
                    evaluate_each(case, &system, &mut by_row, rows.clone(), &mut row_powers);
                    by_law.len = rows.end;
                    by_row.len = rows.end;
                    for (j, name) in CSV_COLUMNS.iter().enumerate() {
                        for (i, (a, b)) in by_law.column(j).iter().zip(by_row.column(j)).enumerate()
                        {
                            assert_eq!(
                                a.to_bits(),
                                b.to_bits(),
                                "{name} at row {} of {preset:?} with {set:?}: {a} vs {b}",
                                start + i
                            );
                        }
                    }
                    checked += rows.len();
                }
            }
        }
        assert!(checked > 50_000, "{checked} rows");
    }

    /// The frozen controller, Kelvin–Voigt tissue and a controller with its
    /// own `x_e` or `n` take the general rows.
    #[test]
    fn the_row_law_only_where_it_holds() {
        use crate::controller::ControllerKind;
        use crate::tissue::TissueKind;
        let params = Params::preset(Preset::TrialB);
        let law_of = |params: &Params, controller, tissue| {
            let system = ClosedLoop::new(params, controller, tissue);
            RowLaw::of(&system, system.paper_case().unwrap()).is_some()
        };
        assert!(law_of(
            &params,
            ControllerKind::Adaptive,
            TissueKind::HuntCrossley
        ));
        assert!(!law_of(
            &params,
            ControllerKind::Fixed,
            TissueKind::HuntCrossley
        ));
        assert!(!law_of(
            &params,
            ControllerKind::Adaptive,
            TissueKind::KelvinVoigt
        ));
        for (name, value) in [("n_model", 1.6), ("xe_model", 0.101)] {
            let mut other = params.clone();
            other.set(name, value).unwrap();
            assert!(!law_of(
                &other,
                ControllerKind::Adaptive,
                TissueKind::HuntCrossley
            ));
        }
    }
}
