//! `forcetrack`: simulate the paper's adaptive impedance controller from the
//! command line (CSV traces, metrics, sweeps, poles, figures, the parameter
//! table, timing).
//!
//! Exit codes: 0 success (also when stdout's reader closes early), 2 bad
//! input (one line on stderr naming what was wrong, the value and the
//! allowed range), 1 a simulation that failed (its reason and the time
//! reached) or an output that could not be written; 130 or 143 stopped by
//! SIGINT or SIGTERM (an `--output` file's temporary removed). No command
//! panics.

mod bench;
mod output;
mod plot;
mod sweep;

use std::io::{self, Write};
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use forcetrack_core::error::number;
use forcetrack_core::implementation::Velocity;
use forcetrack_core::plausibility::warnings;
use forcetrack_core::remedy::{working_remedies, Remedy};
use forcetrack_core::sampled_linear::{sampled_stability, StabilityLimit};
use forcetrack_core::schema::{self, Default as SchemaDefault};
use forcetrack_core::{
    push_csv_line, run, ControllerKind, Error, GridSampler, Metrics, MetricsRecorder, Params,
    Preset, RowSink, Shape, SimConfig, TissueKind, Tolerance, CSV_COLUMNS, MAX_STREAMED_ROWS,
};

use output::{Output, OutputError};

#[derive(Parser, Debug)]
#[command(
    name = "forcetrack",
    version,
    about = "Adaptive impedance force tracking on Hunt–Crossley tissue",
    arg_required_else_help = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Write the traces as CSV, one row per output time, streamed as the run
    /// goes (to stdout, or atomically to --output).
    Simulate {
        #[command(flatten)]
        run: RunArgs,
        /// Write to FILE instead of stdout: nothing is left there unless the
        /// whole run succeeded.
        #[arg(long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Print the metrics, one `name=value` a line (computed at the
    /// integrator's resolution: --dt does not change them).
    Metrics(RunArgs),
    /// Print the metrics of every cell of a grid over two parameters as CSV
    /// (`x,y,status,` then the metric names; rows y outer, x inner), the
    /// cells computed in parallel; the output is the same for any --threads.
    Sweep {
        #[command(flatten)]
        run: RunArgs,
        /// Horizontal axis: NAME=LO:HI:N or NAME=LO:HI:N:log (N from 2 to 1024).
        #[arg(long, value_name = "NAME=LO:HI:N[:log]", allow_hyphen_values = true)]
        x: String,
        /// Vertical axis (the outer loop of the rows), as --x.
        #[arg(long, value_name = "NAME=LO:HI:N[:log]", allow_hyphen_values = true)]
        y: String,
        /// Worker threads, 1 to 1024 (default: every core).
        #[arg(long, allow_hyphen_values = true, value_parser = whole_number::<usize>(1, sweep::MAX_THREADS as u64))]
        threads: Option<usize>,
        /// Compute only the I-th of N contiguous blocks of rows (1-based; the
        /// header is in shard 1, so the shards concatenated are the whole).
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Write to FILE instead of stdout: nothing is left there unless the
        /// whole sweep was written.
        #[arg(long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Linearise the closed loop at the equilibrium the run approaches:
    /// `name=value` lines (the equilibrium, the predicted and measured
    /// settling times, the sampled loop's stability limit
    /// `ts_stability_limit` and its map's `spectral_radius` at the run's
    /// `ts`), then one eigenvalue a line as `re,im` (1/s). All but the
    /// last two are the continuous controller's (its run, `ts` set to 0):
    /// the sampled loop rests where it does.
    Poles(RunArgs),
    /// Draw the run's panels (position, stiffness estimate, contact force,
    /// actuator force, Lyapunov function with σ) into an SVG or PNG file, with
    /// the page's drawing code: the paper's figure for a report.
    Plot(plot::PlotArgs),
    /// Print the parameter table: name, unit, allowed min and max, default, meaning.
    Params,
    /// Time whole simulations (with trace, metrics only, bare solve) and one
    /// right-hand-side evaluation.
    Bench {
        #[command(flatten)]
        run: RunArgs,
        /// Number of timed simulations of each kind, 1 to 1,000,000.
        #[arg(long, default_value_t = 2000, allow_hyphen_values = true, value_parser = whole_number::<u64>(1, bench::MAX_RUNS))]
        runs: u64,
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
enum SetpointArg {
    Constant,
    Step,
    Ramp,
    Sine,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum TissueArg {
    HuntCrossley,
    KelvinVoigt,
}

/// The `--set` help: every name of the schema.
fn set_help() -> String {
    format!(
        "Override a parameter: NAME=VALUE, NAME one of {} (`forcetrack params` lists units, ranges and meanings)",
        schema::known_names()
    )
}

// The numeric options take values starting with '-' (`-1`, `-inf`, `-nan`):
// they reach the range checks, which name the value and the range allowed,
// instead of clap's "unexpected argument '-i'".
#[derive(Args, Debug)]
pub(crate) struct RunArgs {
    /// Start from one of the paper's trials (trial A is a reconstruction).
    #[arg(long, value_enum, default_value = "trial-b")]
    preset: PresetArg,
    #[arg(long = "set", value_name = "NAME=VALUE", help = set_help())]
    set: Vec<String>,
    /// Horizon, s (the same as --set t_end=S; default 5).
    #[arg(long, allow_hyphen_values = true)]
    t_end: Option<f64>,
    /// Output interval, s.
    #[arg(long, default_value_t = 0.001, allow_hyphen_values = true)]
    dt: f64,
    /// Relative tolerance (default: the accurate 1e-9).
    #[arg(long, allow_hyphen_values = true)]
    rtol: Option<f64>,
    /// Absolute tolerance (default: the accurate 1e-12).
    #[arg(long, allow_hyphen_values = true)]
    atol: Option<f64>,
    /// MATLAB ode45's defaults, rtol 1e-3 and atol 1e-6 (as the paper's figures).
    #[arg(long, conflicts_with_all = ["rtol", "atol"])]
    ode45: bool,
    /// Adaptive controller or the frozen-estimate baseline.
    #[arg(long, value_enum, default_value = "adaptive")]
    controller: ControllerArg,
    /// Tissue contact law of the plant (the controller always assumes Hunt–Crossley).
    #[arg(long, value_enum, default_value = "hunt-crossley")]
    tissue: TissueArg,
    /// Shape of the set-point F_d(t): constant fd; a smooth (C¹) step or a
    /// ramp from fd to fd2 between fd_t1 and fd_t1 + fd_rise; fd plus a sine
    /// of fd_amplitude at fd_frequency (set those with --set).
    #[arg(long, value_enum, default_value = "constant")]
    setpoint: SetpointArg,
    /// The sampled controller's velocity: its sensor (with noise_v), or the
    /// backward difference of measured positions (set ts with --set).
    #[arg(long, value_enum, default_value = "measured")]
    velocity: VelocityArg,
    /// Seed of the measurement noise (the same as --set seed=N).
    #[arg(long, allow_hyphen_values = true, value_parser = whole_number::<u32>(0, u32::MAX.into()))]
    seed: Option<u32>,
    /// Step budget, accepted + rejected steps, before the run fails (1 to
    /// 10⁸; default the larger of 200,000 and 100 per simulated second).
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole_number::<usize>(1, forcetrack_core::driver::BUDGET_MAX_STEPS as u64))]
    max_steps: Option<usize>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum VelocityArg {
    Measured,
    Difference,
}

/// Why a command did not succeed.
pub(crate) enum Failure {
    /// Bad input: exit 2.
    Input(String),
    /// A failed run or output: exit 1.
    Run(String),
    /// stdout was closed by its reader: stop quietly, exit 0.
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

/// A failed run's failure, with the numerical remedies that were tried and
/// complete it ([`working_remedies`]) in this CLI's options.
fn failed_run(error: Error, params: &Params, config: &SimConfig) -> Failure {
    let Error::Sim(sim) = &error else {
        return error.into();
    };
    let remedies: Vec<String> = working_remedies(params, config, sim)
        .into_iter()
        .map(|remedy| match remedy {
            Remedy::MaxSteps(steps) => format!("--max-steps {steps}"),
            Remedy::Ode45 => "--ode45".to_string(),
            Remedy::Ode45WithMaxSteps(steps) => format!("--ode45 --max-steps {steps}"),
        })
        .collect();
    let mut message = error.to_string();
    if !remedies.is_empty() {
        message.push_str("; tried, it completes with ");
        message.push_str(&remedies.join(", or with "));
    }
    Failure::Run(message)
}

impl From<OutputError> for Failure {
    fn from(error: OutputError) -> Self {
        match error.0 {
            None => Failure::ReaderClosed,
            Some(message) => Failure::Run(message),
        }
    }
}

/// The parameters a continuous controller (`ts = 0`) does not use: the
/// sampled controller's measurement noise, delay and noise seed.
pub(crate) const SAMPLED_ONLY: [&str; 4] = ["noise_x", "noise_v", "delay_samples", "seed"];

/// One line on stderr when `given` (option names as the user wrote them)
/// set something only a sampled controller uses while `params` has none:
/// they change nothing, which is easy to miss. The output is unchanged.
pub(crate) fn note_sampled_only(given: &[String], params: &Params) {
    if given.is_empty() || params.implementation.is_sampled() {
        return;
    }
    let _ = writeln!(
        io::stderr(),
        "note: {} take{} effect only with a sampled controller (--set ts=…, e.g. ts=0.001); with ts = 0 {} nothing",
        given.join(", "),
        if given.len() == 1 { "s" } else { "" },
        if given.len() == 1 { "it changes" } else { "they change" },
    );
}

impl RunArgs {
    /// The names `--set` assigns, in order (malformed assignments skipped:
    /// [`RunArgs::build`] refuses them).
    fn set_names(&self) -> impl Iterator<Item = &str> {
        self.set
            .iter()
            .filter_map(|assignment| assignment.split_once('=').map(|(name, _)| name.trim()))
    }

    /// The first `--set` assignment of `name`, as written.
    fn assignment_of(&self, name: &str) -> Option<&String> {
        self.set.iter().find(|assignment| {
            assignment
                .split_once('=')
                .is_some_and(|(n, _)| n.trim() == name)
        })
    }

    /// The option that sets parameter `name`, as written (`--set k=50`,
    /// `--t-end 3`, `--seed 7`), if one does: a sweep's axis of it would
    /// override it.
    pub(crate) fn option_setting(&self, name: &str) -> Option<String> {
        if let Some(assignment) = self.assignment_of(name) {
            return Some(format!("--set {assignment}"));
        }
        match name {
            "t_end" => self.t_end.map(|t_end| format!("--t-end {}", number(t_end))),
            "seed" => self.seed.map(|seed| format!("--seed {seed}")),
            _ => None,
        }
    }

    /// The run's parameters and settings from the options, checked; bad
    /// input is `Failure::Input`, naming the option, value and range.
    fn build(&self) -> Result<(Params, SimConfig), Failure> {
        // Two options for one value: which should win is a guess, so neither does.
        for (option, given, name) in [
            ("--t-end", self.t_end.map(number), "t_end"),
            ("--seed", self.seed.map(|seed| seed.to_string()), "seed"),
        ] {
            if let (Some(value), Some(assignment)) = (given, self.assignment_of(name)) {
                return Err(Failure::Input(format!(
                    "{option} {value} and --set {assignment} both set {name}: give one of them"
                )));
            }
        }
        let mut params = Params::preset(match self.preset {
            PresetArg::TrialA => Preset::TrialA,
            PresetArg::TrialB => Preset::TrialB,
        });
        if let Some(t_end) = self.t_end {
            params
                .set("t_end", t_end)
                .map_err(|e| Failure::Input(e.to_string()))?;
        }
        for assignment in &self.set {
            let (name, value) = assignment.split_once('=').ok_or_else(|| {
                Failure::Input(format!("--set {assignment}: expected NAME=VALUE"))
            })?;
            let (name, value) = (name.trim(), value.trim());
            // The name first, so an unknown one is reported as such.
            schema::spec(name).map_err(|e| Failure::Input(e.to_string()))?;
            // The same name twice: as with two options, neither value wins.
            if let Some(first) = self
                .assignment_of(name)
                .filter(|first| !std::ptr::eq(*first, assignment))
            {
                return Err(Failure::Input(format!(
                    "--set {first} and --set {assignment} both set {name}: give one of them"
                )));
            }
            let value: f64 = value.parse().map_err(|_| {
                Failure::Input(format!("--set {name}={value}: '{value}' is not a number"))
            })?;
            params
                .set(name, value)
                .map_err(|e| Failure::Input(e.to_string()))?;
        }
        if let Some(seed) = self.seed {
            params
                .set("seed", f64::from(seed))
                .map_err(|e| Failure::Input(e.to_string()))?;
        }
        params.implementation.velocity = match self.velocity {
            VelocityArg::Measured => Velocity::Measured,
            VelocityArg::Difference => Velocity::Difference,
        };
        params.setpoint.shape = match self.setpoint {
            SetpointArg::Constant => Shape::Constant,
            SetpointArg::Step => Shape::Step,
            SetpointArg::Ramp => Shape::Ramp,
            SetpointArg::Sine => Shape::Sine,
        };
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
            max_steps: self.max_steps,
        };
        // Checked here, before any output is opened or header written (the
        // run checks again, once per command: negligible).
        params
            .validate()
            .map_err(|e| Failure::Input(e.to_string()))?;
        config
            .validate()
            .map_err(|e| Failure::Input(e.to_string()))?;
        // The output interval, checked as `simulate` checks it (the number
        // of rows only where rows are written): `metrics`, `sweep` and
        // `poles` do not use it, but a value that is not one is still bad input.
        config
            .grid(params.t_end, u64::MAX)
            .map_err(|e| Failure::Input(e.to_string()))?;
        let mut sampled_only: Vec<String> = self
            .set_names()
            .filter(|name| SAMPLED_ONLY.contains(name))
            .map(|name| format!("--set {name}"))
            .collect();
        if self.seed.is_some() {
            sampled_only.push("--seed".to_string());
        }
        if matches!(self.velocity, VelocityArg::Difference) {
            sampled_only.push("--velocity difference".to_string());
        }
        note_sampled_only(&sampled_only, &params);
        if self.set_names().any(|name| name == "anti_windup")
            && params.implementation.f_max.is_none()
        {
            note("--set anti_windup takes effect only with an actuator limit (--set f_max=…); without one it changes nothing");
        }
        Ok((params, config))
    }
}

/// Streams CSV rows; the first write error stops the run and is kept.
struct CsvRows<'a> {
    out: &'a mut Output,
    line: String,
    error: Option<io::Error>,
}

impl RowSink for CsvRows<'_> {
    fn row(&mut self, values: &[f64; 13]) -> ControlFlow<()> {
        self.line.clear();
        push_csv_line(values, &mut self.line);
        match self.out.write_all(self.line.as_bytes()) {
            Ok(()) => ControlFlow::Continue(()),
            Err(error) => {
                self.error = Some(error);
                ControlFlow::Break(())
            }
        }
    }
}

fn simulate(args: &RunArgs, path: Option<PathBuf>) -> Result<(), Failure> {
    let (params, config) = args.build()?;
    let grid = config
        .grid(params.t_end, MAX_STREAMED_ROWS)
        .map_err(|e| Failure::Input(e.to_string()))?;
    let mut out = Output::open(path.as_deref()).map_err(Failure::Input)?;
    let name = out.name();
    let header = writeln!(out, "{}", CSV_COLUMNS.join(","));
    if let Err(error) = header {
        out.discard();
        return Err(OutputError::from_io(&error, &name).into());
    }
    let mut rows = GridSampler::new(
        grid,
        CsvRows {
            out: &mut out,
            line: String::new(),
            error: None,
        },
    );
    let mut recorder = MetricsRecorder::new();
    let result = run(&params, &config, &mut [&mut rows, &mut recorder]);
    let write_error = rows.into_sink().error;
    match (result, write_error) {
        (Ok(_), _) => {
            out.commit()?;
            note_about(&params, &config, &recorder.metrics());
            Ok(())
        }
        (Err(_), Some(error)) => {
            out.discard();
            Err(OutputError::from_io(&error, &name).into())
        }
        (Err(error), None) => {
            // On stdout the rows so far stay (they were streamed); a file is removed.
            let _ = out.flush();
            out.discard();
            Err(failed_run(error, &params, &config))
        }
    }
}

fn metrics(args: &RunArgs) -> Result<(), Failure> {
    let (params, config) = args.build()?;
    let mut recorder = MetricsRecorder::new();
    let stats = run(&params, &config, &mut [&mut recorder])
        .map_err(|error| failed_run(error, &params, &config))?;
    let metrics = recorder.metrics();
    let mut out = Output::open(None).map_err(Failure::Input)?;
    let mut text = String::new();
    for (name, value) in metrics.entries() {
        match value {
            Some(v) => text.push_str(&format!("{name}={}\n", float(v))),
            None => text.push_str(&format!("{name}=none\n")),
        }
    }
    text.push_str(&format!(
        "k_hat_at_bound={}\n",
        metrics.k_hat_at_bound.name()
    ));
    text.push_str(&format!(
        "steps={}\nrejected_steps={}\nrhs_evals={}\n",
        stats.steps, stats.rejected_steps, stats.rhs_evals
    ));
    out.write_all(text.as_bytes())
        .map_err(|e| OutputError::from_io(&e, "stdout"))?;
    out.commit()?;
    note_about(&params, &config, &metrics);
    Ok(())
}

/// A note on stderr for what a run of `params` with these `metrics` means
/// that its numbers do not say (the output is unchanged): `k̂_e` ending
/// held at a bound, and each thing physically absurd about it. The sampled
/// loop's limit takes a continuous run to find, made only for a sampled
/// run; where it has none (the continuous run does not settle) the limit
/// is not judged.
fn note_about(params: &Params, config: &SimConfig, metrics: &Metrics) {
    if let Some(held) = metrics
        .k_hat_at_bound
        .note(params.k_hat_bounds(), metrics.settling_time.is_some())
    {
        note(&held);
    }
    let limit = params
        .implementation
        .is_sampled()
        .then(|| sampled_stability(params, config).ok())
        .flatten()
        .map(|(stability, _)| stability.limit);
    for warning in warnings(params, metrics, limit) {
        note(&format!("{warning}"));
    }
}

fn poles(args: &RunArgs) -> Result<(), Failure> {
    let (params, config) = args.build()?;
    let (sampled, metrics) = sampled_stability(&params, &config)?;
    let found = &sampled.linearisation;
    // The zero pole is ~1e-35: `float` gives it an exponent.
    let optional = |value: Option<f64>| value.map_or("none".to_string(), float);
    let state = found.equilibrium;
    let mut text = format!(
        "f_d={}\nx={}\nv={}\nk_hat={}\nb_hat={}\nnewton_iterations={}\npredicted_settling_time={}\nmeasured_settling_time={}\n",
        float(found.f_d),
        float(state.x),
        float(state.v),
        float(state.k_hat),
        float(state.b_hat),
        found.newton_iterations,
        optional(found.predicted_settling_time()),
        optional(metrics.settling_time),
    );
    text.push_str(&format!(
        "ts_stability_limit={}\nspectral_radius={}\n",
        optional(sampled.limit.value()),
        optional(sampled.spectral_radius),
    ));
    match sampled.limit {
        StabilityLimit::At(_) => {}
        StabilityLimit::Always(longest) => note(&format!(
            "the sampled loop is stable at every ts allowed, up to {} s: ts_stability_limit=none",
            float(longest)
        )),
        StabilityLimit::Never => note(
            "the sampled loop is unstable even at the shortest ts allowed: ts_stability_limit=none",
        ),
    }
    for pole in &found.poles {
        text.push_str(&format!("{},{}\n", float(pole.re), float(pole.im)));
    }
    let mut out = Output::open(None).map_err(Failure::Input)?;
    out.write_all(text.as_bytes())
        .map_err(|e| OutputError::from_io(&e, "stdout"))?;
    Ok(out.commit()?)
}

fn params_table() -> Result<(), Failure> {
    let mut out = Output::open(None).map_err(Failure::Input)?;
    let mut text = String::from("name unit min max default meaning\n");
    for spec in schema::PARAMS {
        let unit = if spec.unit.is_empty() { "-" } else { spec.unit };
        let default = match spec.default {
            SchemaDefault::Value(v) => number(v),
            SchemaDefault::Derived(how) => format!("({how})"),
        };
        text.push_str(&format!(
            "{} {unit} {} {} {default} {}\n",
            spec.name,
            number(spec.min),
            number(spec.max),
            spec.meaning
        ));
    }
    out.write_all(text.as_bytes())
        .map_err(|e| OutputError::from_io(&e, "stdout"))?;
    Ok(out.commit()?)
}

fn dispatch(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Simulate { run, output } => simulate(&run, output),
        Command::Metrics(args) => metrics(&args),
        Command::Sweep {
            run,
            x,
            y,
            threads,
            shard,
            output,
        } => {
            let (params, config) = run.build()?;
            let set_by_options = schema::PARAMS
                .iter()
                .filter_map(|spec| run.option_setting(spec.name).map(|o| (spec.name, o)))
                .collect();
            let args = sweep::SweepArgs {
                x,
                y,
                threads,
                shard,
                output,
                set_by_options,
            };
            sweep::sweep(&args, params, config)
        }
        Command::Poles(args) => poles(&args),
        Command::Plot(args) => {
            let (params, config) = args.run.build()?;
            plot::plot(&args, &params, &config)
        }
        Command::Params => params_table(),
        Command::Bench { run, runs } => {
            let (params, config) = run.build()?;
            bench::bench(&params, &config, runs)
        }
    }
}

/// Parses a whole-number option; what is not one (a sign, a fraction, more
/// digits than the type holds) is refused naming the range allowed, which
/// the command checks again with its own message for numbers that parse.
pub(crate) fn whole_number<T: std::str::FromStr + Clone + Send + Sync + 'static>(
    lo: u64,
    hi: u64,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
    move |text: &str| {
        text.parse::<T>()
            .map_err(|_| format!("{text} is not a whole number from {lo} to {hi}"))
    }
}

/// A number of `metrics`, `sweep` or `poles` output: the shortest text that
/// reads back as the same f64 (Rust's and JavaScript's float parsing), with
/// an exponent (`3.3306690738754696e-16`) below 1e-4 and from 1e16 in
/// magnitude, plainly (`0.0697`, `18320`) between. (`simulate`'s CSV has
/// its own format, shared with the page: not this.)
pub(crate) fn float(value: f64) -> String {
    let magnitude = value.abs();
    if value != 0.0 && !(1e-4..1e16).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// One note on stderr (the output is unchanged); a closed stderr is not
/// worth a panic.
pub(crate) fn note(message: &str) {
    let _ = writeln!(io::stderr(), "note: {message}");
}

/// One line on stderr; a closed stderr is not worth a panic.
fn report(message: &str) {
    let _ = writeln!(io::stderr(), "error: {message}");
}

fn main() -> ExitCode {
    output::remove_temporary_on_interrupt();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // `forcetrack` alone: the help, on stderr as for any bad input.
            let _ = write!(io::stderr(), "{}", e.render());
            return ExitCode::from(2);
        }
        Err(e) if !e.use_stderr() => {
            // --help, --version: a closed stdout is not an error, a full disk is.
            let mut stdout = io::stdout();
            let written = write!(stdout, "{}", e.render()).and_then(|()| stdout.flush());
            return match written.map_err(|error| OutputError::from_io(&error, "stdout")) {
                Err(OutputError(Some(message))) => {
                    report(&message);
                    ExitCode::from(1)
                }
                _ => ExitCode::SUCCESS,
            };
        }
        Err(e) => {
            // Bad input is one line on stderr: clap's message with its hint
            // (possible values, a similar name) folded in; `--help` has the rest.
            let rendered = e.render().to_string();
            let line = rendered
                .lines()
                .map(str::trim)
                .take_while(|line| !line.starts_with("Usage:") && !line.starts_with("For more"))
                .filter(|line| !line.is_empty())
                .collect::<Vec<_>>()
                .join(" ");
            let line = line.strip_prefix("error: ").unwrap_or(&line).to_string();
            report(if line.is_empty() {
                "bad arguments"
            } else {
                &line
            });
            return ExitCode::from(2);
        }
    };
    match dispatch(cli) {
        Ok(()) | Err(Failure::ReaderClosed) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            report(&message);
            ExitCode::from(2)
        }
        Err(Failure::Run(message)) => {
            report(&message);
            ExitCode::from(1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_read_back_with_an_exponent_only_when_tiny_or_huge() {
        for (value, text) in [
            (0.0, "0"),
            (-3.3306690738754696e-16, "-3.3306690738754696e-16"),
            (1e-12, "1e-12"),
            (1e-4, "0.0001"),
            (0.06968353194677074, "0.06968353194677074"),
            (18320.0, "18320"),
            (1e15, "1000000000000000"),
            (1e16, "1e16"),
        ] {
            assert_eq!(float(value), text);
            assert_eq!(float(value).parse::<f64>().unwrap(), value);
        }
    }

    #[test]
    fn the_set_help_names_every_schema_parameter() {
        let help = set_help();
        let listed: Vec<&str> = help
            .split_whitespace()
            .skip_while(|word| *word != "of")
            .collect();
        for spec in schema::PARAMS {
            assert!(listed.contains(&spec.name), "{}", spec.name);
        }
    }
}
