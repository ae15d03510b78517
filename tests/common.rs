//! Shared helpers of the native tests: the reference trajectories and runs of
//! the paper's trials.

use forcetrack_core::{simulate, Params, Preset, SimConfig, SimResult, Trace};

/// Column names of `forcetrack simulate`'s CSV, written out here so that a
/// change of the core's list is seen by a test.
pub const COLUMNS: [&str; 13] = [
    "t", "x", "v", "x_r", "x_r_star", "k_hat", "b_hat", "f_e", "f_e_hat", "f_in", "sigma",
    "lyapunov", "f_d",
];

/// Column names of the reference CSVs: the CLI's first twelve.
pub const REFERENCE_COLUMNS: [&str; 12] = [
    "t", "x", "v", "x_r", "x_r_star", "k_hat", "b_hat", "f_e", "f_e_hat", "f_in", "sigma",
    "lyapunov",
];

/// A CSV of named columns (the CLI's or the reference's), parsed into columns.
#[derive(Debug, Clone)]
pub struct Table {
    /// The header's names, in order.
    pub names: Vec<String>,
    /// `columns[j][i]`: column `j` of `names`, row `i`.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Parses CSV text whose header is [`COLUMNS`] or [`REFERENCE_COLUMNS`].
    pub fn parse(text: &str) -> Table {
        let mut lines = text.lines();
        let header = lines.next().expect("a header line");
        assert!(
            header == COLUMNS.join(",") || header == REFERENCE_COLUMNS.join(","),
            "CSV header {header}"
        );
        let names: Vec<String> = header.split(',').map(str::to_string).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for line in lines.filter(|l| !l.is_empty()) {
            let fields: Vec<f64> = line
                .split(',')
                .map(|f| f.parse().unwrap_or_else(|_| panic!("bad number {f:?}")))
                .collect();
            assert_eq!(fields.len(), names.len(), "row {line}");
            for (column, value) in columns.iter_mut().zip(fields) {
                column.push(value);
            }
        }
        Table { names, columns }
    }

    /// The reference trajectory of a trial, `tests/data/trial-{a,b}.csv`.
    pub fn reference(preset: Preset) -> Table {
        let path = format!("{}/data/{}.csv", env!("CARGO_MANIFEST_DIR"), preset.name());
        Table::parse(&std::fs::read_to_string(&path).expect("reference CSV"))
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> &[f64] {
        let j = self
            .names
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        &self.columns[j]
    }

    /// The trace's CSV columns, checked to be [`COLUMNS`] in that order.
    pub fn from_trace(trace: &Trace) -> Table {
        let named = trace.csv_columns();
        let names: Vec<&str> = named.iter().map(|(name, _)| *name).collect();
        assert_eq!(names, COLUMNS, "the trace's CSV columns");
        Table {
            names: COLUMNS.iter().map(|name| name.to_string()).collect(),
            columns: named.iter().map(|(_, values)| values.to_vec()).collect(),
        }
    }
}

/// Largest rise of a column (V) from one output time to the next; −∞ for
/// fewer than two rows, NaN if any value is NaN (so `rise <= bound` fails).
pub fn largest_rise(column: &[f64]) -> f64 {
    column
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, |worst, rise| {
            if rise.is_nan() || rise > worst {
                rise
            } else {
                worst
            }
        })
}

/// Largest magnitude in a column.
pub fn max_abs(column: &[f64]) -> f64 {
    column.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Runs a preset with a configuration, panicking with the error if it fails.
pub fn run(params: &Params, config: &SimConfig) -> SimResult {
    simulate(params, config).unwrap_or_else(|e| panic!("simulation failed: {e}"))
}

/// Composite Simpson's rule on an equally spaced grid with an even number of
/// intervals.
pub fn simpson(values: &[f64], dt: f64) -> f64 {
    let intervals = values.len() - 1;
    assert!(
        intervals % 2 == 0,
        "Simpson needs an even number of intervals"
    );
    let mut sum = values[0] + values[intervals];
    for (i, v) in values.iter().enumerate().take(intervals).skip(1) {
        sum += if i % 2 == 1 { 4.0 * v } else { 2.0 * v };
    }
    sum * dt / 3.0
}

/// A trace as exact text, one row a line: `t`, then the bits of `x` and
/// `f_in` in hex (for a record that native and wasm runs must both match).
pub fn golden_lines(trace: &Trace) -> Vec<String> {
    (0..trace.len())
        .map(|i| {
            format!(
                "{} {:016x} {:016x}",
                trace.t[i],
                trace.x[i].to_bits(),
                trace.f_in[i].to_bits()
            )
        })
        .collect()
}
