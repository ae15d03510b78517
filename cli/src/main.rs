//! `forcetrack`: simulate the paper's adaptive impedance controller from the
//! command line (CSV traces, metrics, timing).
//!
//! Exit codes: 0 success, 2 bad input (one line on stderr naming what was
//! wrong), 1 a simulation that failed (step budget, divergence).

use std::hint::black_box;
use std::io::{self, BufWriter, Write};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand, ValueEnum};
use forcetrack_core::{
    simulate, simulate_into, ClosedLoop, ControllerKind, Error, Params, Preset, SimConfig,
    SimResult, State, TissueKind, Tolerance,
};

#[derive(Parser, Debug)]
#[command(
    name = "forcetrack",
    version,
    about = "Adaptive impedance force tracking on Hunt–Crossley tissue"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Write the traces as CSV to stdout, one row per output time.
    Simulate(RunArgs),
    /// Print the metrics, one `name=value` a line.
    Metrics(RunArgs),
    /// Time whole simulations and one right-hand-side evaluation.
    Bench {
        #[command(flatten)]
        run: RunArgs,
        /// Number of timed simulations.
        #[arg(long, default_value_t = 2000)]
        runs: usize,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum PresetArg {
    TrialA,
    TrialB,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ControllerArg {
    Adaptive,
    Fixed,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum TissueArg {
    HuntCrossley,
    KelvinVoigt,
}

#[derive(Args, Debug)]
struct RunArgs {
    /// Start from one of the paper's trials (trial A is a reconstruction).
    #[arg(long, value_enum, default_value = "trial-b")]
    preset: PresetArg,
    /// Override a parameter: NAME=VALUE, NAME one of
    /// m b ke be n mt bt kt alpha beta k xe fd x0 v0 k_hat0 b_hat0.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Horizon, s.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    t_end: f64,
    /// Output interval, s.
    #[arg(long, default_value_t = 0.001, allow_negative_numbers = true)]
    dt: f64,
    /// Relative tolerance (default: the accurate 1e-9).
    #[arg(long, allow_negative_numbers = true)]
    rtol: Option<f64>,
    /// Absolute tolerance (default: the accurate 1e-12).
    #[arg(long, allow_negative_numbers = true)]
    atol: Option<f64>,
    /// MATLAB ode45's defaults, rtol 1e-3 and atol 1e-6 (as the paper's figures).
    #[arg(long, conflicts_with_all = ["rtol", "atol"])]
    ode45: bool,
    /// Adaptive controller or the frozen-estimate baseline.
    #[arg(long, value_enum, default_value = "adaptive")]
    controller: ControllerArg,
    /// Tissue contact law.
    #[arg(long, value_enum, default_value = "hunt-crossley")]
    tissue: TissueArg,
}

/// Bad input (exit 2) or a failed run (exit 1).
enum Failure {
    Input(String),
    Run(String),
    /// stdout was closed by its reader: stop quietly.
    ReaderClosed,
}

impl From<Error> for Failure {
    fn from(error: Error) -> Self {
        match error {
            Error::Param(e) => Failure::Input(e.to_string()),
            other => Failure::Run(other.to_string()),
        }
    }
}

impl RunArgs {
    fn build(&self) -> Result<(Params, SimConfig), Failure> {
        let mut params = Params::preset(match self.preset {
            PresetArg::TrialA => Preset::TrialA,
            PresetArg::TrialB => Preset::TrialB,
        });
        for assignment in &self.set {
            let (name, value) = assignment.split_once('=').ok_or_else(|| {
                Failure::Input(format!("--set {assignment}: expected NAME=VALUE"))
            })?;
            let value: f64 = value.trim().parse().map_err(|_| {
                Failure::Input(format!("--set {name}={value}: '{value}' is not a number"))
            })?;
            params
                .set(name.trim(), value)
                .map_err(|e| Failure::Input(e.to_string()))?;
        }
        let default = SimConfig::default();
        let (accurate_rtol, accurate_atol) = Tolerance::Accurate.rtol_atol();
        let tolerance = if self.ode45 {
            Tolerance::Ode45
        } else if self.rtol.is_none() && self.atol.is_none() {
            Tolerance::Accurate
        } else {
            Tolerance::Custom {
                rtol: self.rtol.unwrap_or(accurate_rtol),
                atol: self.atol.unwrap_or(accurate_atol),
            }
        };
        let config = SimConfig {
            t_end: self.t_end,
            dt: self.dt,
            tolerance,
            controller: match self.controller {
                ControllerArg::Adaptive => ControllerKind::Adaptive,
                ControllerArg::Fixed => ControllerKind::Fixed,
            },
            tissue: match self.tissue {
                TissueArg::HuntCrossley => TissueKind::HuntCrossley,
                TissueArg::KelvinVoigt => TissueKind::KelvinVoigt,
            },
            ..default
        };
        // `simulate` validates both; its parameter errors become exit code 2.
        Ok((params, config))
    }
}

fn write_csv(result: &SimResult) -> io::Result<()> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let columns = result.trace.csv_columns();
    let header: Vec<&str> = columns.iter().map(|(name, _)| *name).collect();
    writeln!(out, "{}", header.join(","))?;
    for row in 0..result.trace.len() {
        for (j, (_, values)) in columns.iter().enumerate() {
            let separator = if j == 0 { "" } else { "," };
            // `{:?}` prints the shortest string that round-trips the f64
            // (exponent for tiny values).
            write!(out, "{separator}{:?}", values[row])?;
        }
        writeln!(out)?;
    }
    out.flush()
}

fn write_metrics(result: &SimResult) -> io::Result<()> {
    let stdout = io::stdout();
    let mut out = stdout.lock();
    for (name, value) in result.metrics.entries() {
        match value {
            Some(v) => writeln!(out, "{name}={v}")?,
            None => writeln!(out, "{name}=none")?,
        }
    }
    let stats = result.stats;
    writeln!(out, "steps={}", stats.steps)?;
    writeln!(out, "rejected_steps={}", stats.rejected_steps)?;
    writeln!(out, "rhs_evals={}", stats.rhs_evals)?;
    out.flush()
}

/// A reader that stops early (`forcetrack simulate | head`) is not an error.
fn output_error(error: io::Error) -> Failure {
    if error.kind() == io::ErrorKind::BrokenPipe {
        Failure::ReaderClosed
    } else {
        Failure::Run(format!("writing to stdout: {error}"))
    }
}

/// Median of wall-clock samples, µs.
fn median(samples: &mut [f64]) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn bench(params: &Params, config: &SimConfig, runs: usize) -> Result<(), Failure> {
    if runs == 0 {
        return Err(Failure::Input(
            "--runs 0 is out of range: allowed at least 1".into(),
        ));
    }
    let mut result = simulate(params, config)?; // warm-up, and sizes the buffers
    let mut per_run = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        simulate_into(black_box(params), black_box(config), &mut result)?;
        per_run.push(start.elapsed().as_secs_f64() * 1e6);
    }
    let per_run_us = median(&mut per_run);

    // One right-hand-side evaluation alone, in contact (the expensive branch),
    // at the state the trial reaches at t = 1 s.
    let system = ClosedLoop::new(params, config.controller, config.tissue);
    let mid = result.trace.len() / 5;
    let state = State {
        x: result.trace.x[mid].max(params.x_e + 0.01),
        v: result.trace.v[mid],
        k_hat: result.trace.k_hat[mid],
        b_hat: result.trace.b_hat[mid],
    };
    // Each evaluation takes its input from the previous one's output (by a
    // negligible 1e-30 nudge), as the stages of a Runge–Kutta step do: this
    // times the latency of one evaluation, not the throughput of many
    // independent ones overlapped by the processor.
    let evals = 1_000_000;
    let mut batches = Vec::with_capacity(9);
    for _ in 0..9 {
        let start = Instant::now();
        let mut input = state;
        for i in 0..evals {
            let (rate, _, _) = system.rates(black_box(i as f64 * 1e-9), black_box(&input));
            input.v = state.v + 1e-30 * rate.v;
        }
        black_box(input);
        batches.push(start.elapsed().as_secs_f64() * 1e9 / evals as f64);
    }
    let rhs_ns = median(&mut batches);
    let stats = result.stats;
    println!(
        "runs={runs} per_run_us={per_run_us:.2} steps={} rejected_steps={} rhs_evals={} rhs_ns={rhs_ns:.2} rows={} overhead={:.2}",
        stats.steps,
        stats.rejected_steps,
        stats.rhs_evals,
        result.trace.len(),
        per_run_us * 1e3 / (stats.rhs_evals as f64 * rhs_ns)
    );
    Ok(())
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Simulate(args) => {
            let (params, config) = args.build()?;
            // The whole run finishes before the first byte is written: a failed
            // run never leaves a partial CSV behind.
            let result = simulate(&params, &config)?;
            write_csv(&result).map_err(output_error)
        }
        Command::Metrics(args) => {
            let (params, config) = args.build()?;
            write_metrics(&simulate(&params, &config)?).map_err(output_error)
        }
        Command::Bench { run, runs } => {
            let (params, config) = run.build()?;
            bench(&params, &config, runs)
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Bad input is one line on stderr; `--help` has the rest.
            let rendered = e.render().to_string();
            eprintln!(
                "{}",
                rendered.lines().next().unwrap_or("error: bad arguments")
            );
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) | Err(Failure::ReaderClosed) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Run(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}
