//! Reading a [`Run`] at one instant and around its end, for the page's time
//! cursor, schematic, readout and pole plot: small arrays and objects only.

use forcetrack_core::linear::linearise_at;
use forcetrack_core::setpoint::Shape;
use forcetrack_core::{push_csv_line, State, CSV_COLUMNS, CSV_COLUMN_UNITS};
use js_sys::{Array, Float64Array, Object};
use wasm_bindgen::prelude::*;

use crate::js::{js_error, optional, put};
use crate::run::Run;
use crate::state::{cli_command, file_stem};

#[wasm_bindgen]
impl Run {
    /// The run's trace as CSV, exactly as `forcetrack simulate` writes it
    /// (the same header and number formatting; the core's `push_csv_line`).
    pub fn csv(&self) -> String {
        let mut text = CSV_COLUMNS.join(",");
        text.push('\n');
        if !self.is_filled() {
            return text;
        }
        let columns = self.result.trace.csv_columns();
        let mut values = [0.0; CSV_COLUMNS.len()];
        for i in 0..self.result.trace.len() {
            for (value, (_, column)) in values.iter_mut().zip(&columns) {
                *value = column[i];
            }
            push_csv_line(&values, &mut text);
        }
        text
    }

    /// The `forcetrack simulate …` command whose CSV is this run's (the
    /// page's output grid `--dt` included): "Run this in the CLI".
    pub fn cli_command(&self) -> String {
        cli_command(&self.params, &self.config, self.preset)
    }

    /// A file name for what this run holds: `forcetrack-trial-b-k40.csv`
    /// (the preset, what differs from it, the shapes, integrator and
    /// controller when not the defaults; `state::file_stem`).
    pub fn file_stem(&self) -> String {
        file_stem(&self.params, &self.config, self.preset)
    }

    /// Number of output rows (0 for an empty Run).
    pub fn rows(&self) -> usize {
        if self.is_filled() {
            self.result.trace.len()
        } else {
            0
        }
    }

    /// The row nearest to time `t` (s), clamped to the run.
    pub fn row_at(&self, t: f64) -> usize {
        let times = &self.result.trace.t;
        if times.is_empty() || !t.is_finite() {
            return 0;
        }
        let after = times.partition_point(|&row_t| row_t < t);
        if after == 0 {
            return 0;
        }
        if after >= times.len() {
            return times.len() - 1;
        }
        if t - times[after - 1] <= times[after] - t {
            after - 1
        } else {
            after
        }
    }

    /// Every CSV column at row `i` (clamped), in the order of
    /// [`Run::columns`]: 13 numbers, as `forcetrack simulate` prints them.
    pub fn row(&self, i: usize) -> Float64Array {
        let columns = self.result.trace.csv_columns();
        let out = Float64Array::new_with_length(columns.len() as u32);
        let rows = self.rows();
        if rows == 0 {
            return out;
        }
        let i = i.min(rows - 1);
        for (j, (_, column)) in columns.iter().enumerate() {
            out.set_index(j as u32, column[i]);
        }
        out
    }

    /// The columns of [`Run::row`]: an array of `{name, symbol, unit}`.
    pub fn columns() -> Array {
        CSV_COLUMNS
            .iter()
            .zip(CSV_COLUMN_UNITS)
            .map(|(name, (symbol, unit))| {
                let object = Object::new();
                put(&object, "name", (*name).into());
                put(&object, "symbol", symbol.into());
                put(&object, "unit", unit.into());
                JsValue::from(object)
            })
            .collect()
    }

    /// The schematic's scale over the whole run: `low`, `high` (the least
    /// and largest of x, x_r, x*_r and both boundaries, m) and `force` (the
    /// largest |F_in| or F_e, N; at least 1e-9).
    pub fn extent(&self) -> Object {
        let trace = &self.result.trace;
        let params = &self.params;
        let boundary = params.x_e.min(params.model_x_e());
        let (mut low, mut high) = (boundary, params.x_e.max(params.model_x_e()));
        // Comparisons, not `f64::min`/`max`, whose NaN handling wasm32 has
        // no instruction for (a NaN is skipped either way).
        for column in [&trace.x, &trace.x_r, &trace.x_r_star] {
            for &value in column.iter() {
                if value < low {
                    low = value;
                }
                if value > high {
                    high = value;
                }
            }
        }
        let mut force = 1e-9_f64;
        for value in trace.f_in.iter().chain(&trace.f_e) {
            if value.abs() > force {
                force = value.abs();
            }
        }
        let object = Object::new();
        put(&object, "low", low.into());
        put(&object, "high", high.into());
        put(&object, "force", force.into());
        object
    }

    /// What the schematic needs besides a row: `x_e` (the tissue's boundary,
    /// m), `x_e_model` (the controller's, m), `f_max` (N, `null` when
    /// unbounded), `t_end` (s) and `sampled` (the controller's period, s, 0
    /// for continuous).
    pub fn geometry(&self) -> Object {
        let object = Object::new();
        let params = &self.params;
        put(&object, "x_e", params.x_e.into());
        put(&object, "x_e_model", params.model_x_e().into());
        put(&object, "f_max", optional(params.implementation.f_max));
        put(&object, "t_end", params.t_end.into());
        put(&object, "sampled", params.implementation.ts.into());
        object
    }

    /// The closed loop linearised at the equilibrium this run approaches
    /// (Newton from its final state, `b̂_e` held; `forcetrack poles` for
    /// the same inputs): `{poles: [[re, im], …] (1/s), x, k_hat, b_hat,
    /// predicted_settling_time (s, null if nothing decays)}`. Throws why
    /// there is none (no contact, a time-varying set-point, a sampled
    /// controller).
    pub fn poles(&self) -> Result<Object, JsError> {
        if !self.is_filled() {
            return Err(JsError::new("no poles: the run holds no result"));
        }
        if self.params.setpoint.shape == Shape::Sine {
            return Err(JsError::new(
                "no poles: a sine set-point never comes to rest (choose a constant, step or ramp)",
            ));
        }
        let trace = &self.result.trace;
        let last = trace.len() - 1;
        let final_state = State {
            x: trace.x[last],
            v: trace.v[last],
            k_hat: trace.k_hat[last],
            b_hat: trace.b_hat[last],
        };
        let found = linearise_at(&self.params, &self.config, final_state, trace.f_d[last])
            .map_err(js_error)?;
        let object = Object::new();
        let list: Array = found
            .poles
            .iter()
            .map(|pole| JsValue::from(Array::of2(&pole.re.into(), &pole.im.into())))
            .collect();
        put(&object, "poles", list.into());
        put(&object, "x", found.equilibrium.x.into());
        put(&object, "k_hat", found.equilibrium.k_hat.into());
        put(&object, "b_hat", found.equilibrium.b_hat.into());
        put(
            &object,
            "predicted_settling_time",
            optional(found.predicted_settling_time()),
        );
        Ok(object)
    }
}
