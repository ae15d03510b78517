//! `x^q` to a few millionths, for the step-size controller of
//! [`crate::integrator`]: `err^-0.17` and `err^0.04` (Hairer's `dopri5.f`
//! with its PI stabilisation, HNW II §IV.2), raised from `err²`.
//!
//! # Why not [`Power`]
//! These two powers are raised once or twice in every step attempt.
//! [`Power`]'s half-ulp accuracy costs a double-double exponent and a
//! table-driven `exp2` (a chain of about 21 ns), and the negative power
//! needed a division after it. The
//! factor they make is a heuristic (a safety factor of 0.9 in front,
//! clamped to `[0.2, 10]`): a few millionths change the next step size by a
//! few millionths of itself, and the test that accepts or rejects a step
//! (`err² ≤ 1`) is exact. Measured on trial B at ode45's tolerances (both in one binary,
//! alternating run by run; docs/benchmarks.md says how):
//! the bare solve 4.5 % faster, a run with its trace and metrics 8.7 %.
//! The gain is the work removed, not a shorter wait for the step size: 80
//! cycles added to that chain later cost nothing (measured the same way).
//!
//! # Algorithm
//! `x = 2^e m`, `m` in `[1, 2)`, read from the bits. `m` falls in one of 64
//! cells of width 1/64 with centre `c`; `r = (m − c)/c`, `|r| ≤ 2^-7`. Then
//!
//! `x^q = 2^(q e) · c^q · (1 + r)^q ≈ 2^(q e) · c^q · (1 + q r)`,
//!
//! with `2^(q e)`, `c^q` and `q/c` from tables built once by [`Power`] (so
//! the same bits on every target). The first neglected term,
//! `q(q − 1)/2 · r²`, is below `|q(q − 1)|/2 · 2^-14`: 2.8e-6 for
//! `q = −0.085`, 6.0e-7 for `q = 0.02`; `tests/power.rs` measures 2.78e-6
//! and 5.92e-7 over 100,000 bases and every cell's edges. After the bits,
//! the chain is a subtract, two multiplies and an add (the table loads go
//! beside the subtract).
//!
//! # Domain
//! `x` positive and finite, or `+0`. Binary exponents outside `[−64, 63]`
//! are clamped to it (`x` below 2^-64, zero and subnormals included, is
//! raised as if it were `2^-64 m`; from 2^64 on as `2^63 m`): for
//! `q = −0.085` that still gives a factor above 40 below 2^-64 and at most
//! 0.025 from 2^64 on, which the controller clamps to its bounds as it
//! would the exact power. The controller's other power takes `err²` in
//! `[10^-8, 1]`, inside the tables.

use crate::power::Power;

/// Bits of the mantissa that pick a cell.
const CELL_BITS: u32 = 6;
const CELLS: usize = 1 << CELL_BITS;
/// The lowest binary exponent held, and how many are.
const EXPONENT_MIN: i64 = -64;
const EXPONENTS: usize = 128;
const MANTISSA_MASK: u64 = (1 << 52) - 1;
const ONE_BITS: u64 = 0x3ff0_0000_0000_0000;

/// One cell of the mantissa: its centre `c`, `q/c` and `c^q`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cell {
    centre: f64,
    slope: f64,
    power: f64,
}

/// `x ↦ x^q` for one fixed `q`, to `|q(q − 1)|/2 · 2^-14` (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TablePower {
    /// `2^(q e)` for `e = EXPONENT_MIN + index`.
    binary: [f64; EXPONENTS],
    cells: [Cell; CELLS],
}

impl TablePower {
    /// The tables of `x^q`, `q` with `|q|` in the domain of [`Power`]
    /// (`2^-10 ≤ |q| ≤ 4`); negative `q` by the reciprocal of `x^|q|`.
    ///
    /// # Panics
    /// If `|q|` is outside that domain (only fixed exponents are passed).
    pub fn new(exponent: f64) -> TablePower {
        let magnitude = Power::new(exponent.abs());
        let raise = |x: f64| {
            let value = magnitude.pow(x);
            if exponent < 0.0 {
                1.0 / value
            } else {
                value
            }
        };
        let mut binary = [0.0; EXPONENTS];
        for (index, value) in binary.iter_mut().enumerate() {
            let e = EXPONENT_MIN + index as i64;
            *value = raise(f64::from_bits(((e + 1023) as u64) << 52));
        }
        let cells = std::array::from_fn(|i| {
            let centre = 1.0 + (i as f64 + 0.5) / CELLS as f64;
            Cell {
                centre,
                slope: exponent / centre,
                power: raise(centre),
            }
        });
        TablePower { binary, cells }
    }

    /// `x^q`, within about `|q(q − 1)|/2 · 2^-14` relative (module docs;
    /// `x` positive and finite or `+0`, binary exponents clamped to
    /// `[−64, 63]`).
    #[inline(always)]
    pub fn pow(&self, x: f64) -> f64 {
        let bits = x.to_bits();
        let e =
            ((bits >> 52) as i64 - 1023).clamp(EXPONENT_MIN, EXPONENT_MIN + EXPONENTS as i64 - 1);
        let cell = &self.cells[((bits >> (52 - CELL_BITS)) as usize) % CELLS];
        let mantissa = f64::from_bits((bits & MANTISSA_MASK) | ONE_BITS);
        // q·r, r = (m − c)/c.
        let q_r = (mantissa - cell.centre) * cell.slope;
        (self.binary[(e - EXPONENT_MIN) as usize] * cell.power) * (1.0 + q_r)
    }
}
