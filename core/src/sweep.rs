//! A sweep over the plane of two schema parameters: a grid of cells, each
//! one run with the streaming metrics and no trace ([`run_metrics`]), or the
//! reason it failed. A cell is exactly the single run with its two values set
//! by [`Params::set`], so it gives the numbers `forcetrack metrics --set
//! NAME=VALUE` prints for that setting, bit for bit.
//!
//! Cells are numbered row-major, `y` outer and `x` inner (the order of the
//! sweep's CSV): cell `i` has `x` index `i % x.count` and `y` index
//! `i / x.count`. Rows (one `y` value each) are the unit of sharding.

use std::ops::Range;

use crate::driver::{run_metrics, SimConfig};
use crate::error::{number, Error, ParamError};
use crate::metrics::Metrics;
use crate::params::Params;
use crate::schema::{self, check, Scale};

/// Fewest points an axis may have (its two ends).
pub const MIN_POINTS: usize = 2;
/// Most points an axis may have.
pub const MAX_POINTS: usize = 1024;

/// One axis of a sweep: `count` values of a schema parameter from `lo` to
/// `hi`, both included, evenly spaced in the value (linear) or in its
/// logarithm (log).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// The parameter's schema name (`k`, `bt`, …).
    pub name: &'static str,
    /// First value, in the parameter's unit.
    pub lo: f64,
    /// Last value, in the parameter's unit; `lo < hi`.
    pub hi: f64,
    /// Number of values, [`MIN_POINTS`] to [`MAX_POINTS`].
    pub count: usize,
    /// Even steps in the value or in its logarithm.
    pub spacing: Scale,
}

impl Axis {
    /// An axis, checked: a schema name, `lo` and `hi` inside the parameter's
    /// allowed range with `lo < hi`, `count` in 2–1024, `lo > 0` for log.
    pub fn new(
        name: &str,
        lo: f64,
        hi: f64,
        count: usize,
        spacing: Scale,
    ) -> Result<Axis, ParamError> {
        let spec = schema::spec(name)?;
        check(spec, lo)?;
        check(spec, hi)?;
        let inconsistent = |what: String| Err(ParamError::Inconsistent { what });
        if lo >= hi {
            return inconsistent(format!(
                "axis {name}: LO = {} must be below HI = {}",
                number(lo),
                number(hi)
            ));
        }
        if !(MIN_POINTS..=MAX_POINTS).contains(&count) {
            return inconsistent(format!(
                "axis {name}: N = {count} is out of range: allowed {MIN_POINTS} to {MAX_POINTS}"
            ));
        }
        if spacing == Scale::Log && lo <= 0.0 {
            return inconsistent(format!(
                "axis {name}: a log axis needs LO > 0, got {}",
                number(lo)
            ));
        }
        Ok(Axis {
            name: spec.name,
            lo,
            hi,
            count,
            spacing,
        })
    }

    /// Parses `NAME=LO:HI:N` or `NAME=LO:HI:N:log` (`:lin` also accepted).
    pub fn parse(text: &str) -> Result<Axis, ParamError> {
        let bad = |why: &str| ParamError::Inconsistent {
            what: format!("axis '{text}': {why}; expected NAME=LO:HI:N or NAME=LO:HI:N:log"),
        };
        let (name, range) = text.split_once('=').ok_or_else(|| bad("no '='"))?;
        let parts: Vec<&str> = range.split(':').collect();
        if !(3..=4).contains(&parts.len()) {
            return Err(bad("wrong number of ':' fields"));
        }
        let value = |field: &str, what: &str| -> Result<f64, ParamError> {
            field
                .trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("{what} '{field}' is not a number")))
        };
        let lo = value(parts[0], "LO")?;
        let hi = value(parts[1], "HI")?;
        let count: usize = parts[2].trim().parse().map_err(|_| {
            bad(&format!(
                "N '{}' is not a whole number from {MIN_POINTS} to {MAX_POINTS}",
                parts[2]
            ))
        })?;
        let spacing = match parts.get(3).map(|s| s.trim()) {
            None | Some("lin") | Some("linear") => Scale::Linear,
            Some("log") => Scale::Log,
            Some(other) => return Err(bad(&format!("spacing '{other}' is not lin or log"))),
        };
        Axis::new(name.trim(), lo, hi, count, spacing)
    }

    /// The `i`-th value (`i < count`): `lo` and `hi` exactly at the ends.
    pub fn value(&self, i: usize) -> f64 {
        let last = self.count - 1;
        if i == 0 {
            return self.lo;
        }
        if i >= last {
            return self.hi;
        }
        let fraction = i as f64 / last as f64;
        let value = match self.spacing {
            Scale::Linear => self.lo + (self.hi - self.lo) * fraction,
            Scale::Log => (self.lo.ln() + (self.hi.ln() - self.lo.ln()) * fraction).exp(),
        };
        // Rounding can never step outside [lo, hi] (the range was checked there).
        value.clamp(self.lo, self.hi)
    }
}

/// The grid of a sweep: two axes on different parameters, the base setting
/// every cell starts from, and how each run is made.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Horizontal axis (inner index).
    pub x: Axis,
    /// Vertical axis (outer index).
    pub y: Axis,
    /// The setting each cell starts from before its two values are set.
    pub base: Params,
    /// Tolerance, controller, tissue, budget of every run.
    pub config: SimConfig,
}

/// One computed cell: its two values and its metrics, or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The `x` axis value.
    pub x: f64,
    /// The `y` axis value.
    pub y: f64,
    /// The run's metrics, or the reason it could not be run or finished.
    pub outcome: Result<Metrics, Error>,
}

impl Sweep {
    /// A sweep, checked: the axes name different parameters and the run
    /// settings are valid (a base that is invalid only with some cells'
    /// values fails those cells, not the sweep).
    pub fn new(x: Axis, y: Axis, base: Params, config: SimConfig) -> Result<Sweep, Error> {
        if x.name == y.name {
            return Err(ParamError::Inconsistent {
                what: format!("both axes are {}: choose two different parameters", x.name),
            }
            .into());
        }
        config.validate()?;
        Ok(Sweep { x, y, base, config })
    }

    /// Number of cells, `x.count × y.count`.
    pub fn cells(&self) -> usize {
        self.x.count * self.y.count
    }

    /// The `(x, y)` values of cell `index` (row-major, `y` outer).
    pub fn values(&self, index: usize) -> (f64, f64) {
        (
            self.x.value(index % self.x.count),
            self.y.value(index / self.x.count),
        )
    }

    /// Runs cell `index`: the single run of the base with the cell's two values.
    pub fn run_cell(&self, index: usize) -> Cell {
        let (x, y) = self.values(index);
        Cell {
            x,
            y,
            outcome: run_cell(&self.base, &self.config, (self.x.name, x), (self.y.name, y)),
        }
    }

    /// The cells of rows `rows` (a shard, see [`shard_rows`]), as a range
    /// of cell indices.
    pub fn cells_of_rows(&self, rows: Range<usize>) -> Range<usize> {
        rows.start * self.x.count..rows.end * self.x.count
    }
}

/// The metrics of the run of `base` with two parameters set: what a sweep's
/// cell, the page's gain map and `forcetrack metrics --set` all compute.
pub fn run_cell(
    base: &Params,
    config: &SimConfig,
    x: (&str, f64),
    y: (&str, f64),
) -> Result<Metrics, Error> {
    let mut params = base.clone();
    params.set(x.0, x.1)?;
    params.set(y.0, y.1)?;
    run_metrics(&params, config).map(|(metrics, _)| metrics)
}

/// The rows of shard `shard` of `shards` (1-based) of `rows` rows:
/// contiguous blocks whose sizes differ by at most one, the earlier ones
/// larger, so that the shards in order concatenate to all the rows.
pub fn shard_rows(rows: usize, shard: usize, shards: usize) -> Result<Range<usize>, ParamError> {
    if shards == 0 || shard == 0 || shard > shards {
        return Err(ParamError::Inconsistent {
            what: format!("shard {shard}/{shards} is out of range: allowed I from 1 to N, N ≥ 1"),
        });
    }
    let (base, extra) = (rows / shards, rows % shards);
    let start = |i: usize| i * base + i.min(extra);
    Ok(start(shard - 1)..start(shard))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_hit_their_ends_exactly_and_stay_inside() {
        let axis = Axis::parse("k=5:100:64").unwrap();
        assert_eq!((axis.value(0), axis.value(63)), (5.0, 100.0));
        let log = Axis::parse("alpha=1e-6:1e-2:9:log").unwrap();
        assert_eq!((log.value(0), log.value(8)), (1e-6, 1e-2));
        // The midpoint of a log axis is the geometric mean.
        assert!((log.value(4) / 1e-4 - 1.0).abs() < 1e-12);
        for i in 0..64 {
            assert!((5.0..=100.0).contains(&axis.value(i)));
        }
        let steps: Vec<f64> = (1..64).map(|i| axis.value(i) - axis.value(i - 1)).collect();
        assert!(steps.iter().all(|s| (s - 95.0 / 63.0).abs() < 1e-12));
    }

    #[test]
    fn bad_axes_are_refused_naming_what_is_wrong() {
        for (text, needle) in [
            ("q=1:2:3", "unknown parameter 'q'"),
            ("k=5:5:3", "LO = 5 must be below HI = 5"),
            ("k=6:5:3", "must be below"),
            ("k=5:100:1", "N = 1 is out of range: allowed 2 to 1024"),
            ("k=5:100:1025", "N = 1025"),
            ("k=5:100:-3", "not a whole number"),
            ("v0=-1:1:3:log", "log axis needs LO > 0"),
            ("k=5:1e9:3", "out of range"),
            ("k=5:100", "wrong number"),
            ("k5:100:4", "no '='"),
            ("k=a:100:4", "LO 'a' is not a number"),
            ("k=1:100:4:cubic", "spacing 'cubic'"),
            ("k=nan:100:4", "not a finite number"),
        ] {
            let error = Axis::parse(text).unwrap_err().to_string();
            assert!(error.contains(needle), "{text}: {error}");
        }
    }

    #[test]
    fn shards_are_contiguous_and_cover_every_row_once() {
        for rows in [1, 2, 7, 64, 1024] {
            for shards in 1..=9 {
                let mut next = 0;
                for shard in 1..=shards {
                    let range = shard_rows(rows, shard, shards).unwrap();
                    assert_eq!(range.start, next);
                    assert!(range.len() <= rows / shards + 1);
                    next = range.end;
                }
                assert_eq!(next, rows);
            }
        }
        assert!(shard_rows(4, 0, 3).is_err());
        assert!(shard_rows(4, 4, 3).is_err());
        assert!(shard_rows(4, 1, 0).is_err());
    }
}
