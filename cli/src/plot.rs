//! `forcetrack plot`: the run's panels as an SVG or PNG file, drawn by
//! `forcetrack-plot`, the code that draws them in the page.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use forcetrack_core::{simulate, Params, SimConfig};
use forcetrack_plot::export::{self, Size};
use forcetrack_plot::{Frame, Panel, Theme};

use crate::output::{Output, OutputError};
use crate::{Failure, RunArgs};

/// Rows a figure is simulated at, at most: min/max decimation to the plot's
/// pixel columns keeps every peak, so more rows change nothing drawn and
/// cost memory (13 columns of 8 bytes a row).
const MAX_PLOT_ROWS: u64 = 1_000_000;

#[derive(Args, Debug)]
pub struct PlotArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// The figure's file; its extension chooses the format: .svg or .png.
    /// Written atomically (nothing is left there unless it was drawn).
    #[arg(long, value_name = "FIG.svg|FIG.png")]
    output: PathBuf,
    /// Draw only these panels, in this order (comma-separated: position,
    /// stiffness, force, actuator, energy); default all five.
    #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
    panel: Vec<String>,
    /// light (default), dark, or projector (thick lines, large text).
    #[arg(long, default_value = "light")]
    theme: String,
    /// Figure width, px (100 to 8000).
    #[arg(long, default_value_t = Size::REPORT.width, allow_hyphen_values = true, value_parser = crate::whole_number::<u32>(100, 8000))]
    width: u32,
    /// Height of each panel, px (80 to 4000).
    #[arg(long, default_value_t = Size::REPORT.panel_height, allow_hyphen_values = true, value_parser = crate::whole_number::<u32>(80, 4000))]
    panel_height: u32,
    /// Device pixels per px, 0.5 to 4 (default 2 for PNG, for slides; 1 for SVG).
    // A value starting with '-' (`-1`, `-inf`) reaches the range check.
    #[arg(long, allow_hyphen_values = true)]
    scale: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    Svg,
    Png,
}

fn format_of(path: &Path) -> Result<Format, String> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("svg") => Ok(Format::Svg),
        Some("png") => Ok(Format::Png),
        _ => Err(format!(
            "--output {}: the figure's format comes from its extension, .svg or .png",
            path.display()
        )),
    }
}

pub fn plot(args: &PlotArgs, params: &Params, config: &SimConfig) -> Result<(), Failure> {
    let format = format_of(&args.output).map_err(Failure::Input)?;
    let panels = if args.panel.is_empty() {
        Panel::ALL.to_vec()
    } else {
        args.panel
            .iter()
            .map(|name| Panel::named(name.trim()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| Failure::Input(format!("--panel: {e}")))?
    };
    let theme = Theme::named(&args.theme).map_err(|e| Failure::Input(format!("--theme: {e}")))?;
    let size = Size {
        width: args.width,
        panel_height: args.panel_height,
        scale: args.scale.unwrap_or(match format {
            Format::Svg => 1.0,
            Format::Png => 2.0,
        }),
    };
    // The scale checked with the project's wording (value, allowed range;
    // NaN and ±∞ named), before the drawing code's own check.
    forcetrack_core::schema::check_range("scale", size.scale, 0.5, 4.0, "")
        .map_err(|e| Failure::Input(format!("--{e}")))?;
    size.pixels(panels.len()).map_err(Failure::Input)?;
    config
        .grid(params.t_end, MAX_PLOT_ROWS)
        .map_err(|e| Failure::Input(e.to_string()))?;
    // Before the run, so an unwritable path fails before any work.
    let mut out = Output::open(Some(&args.output)).map_err(Failure::Input)?;
    let result = match simulate(params, config) {
        Ok(result) => result,
        Err(error) => {
            out.discard();
            return Err(error.into());
        }
    };
    let frame = Frame::single(&result, params);
    let drawn = match format {
        Format::Svg => export::svg(frame, &panels, theme, size).map(String::into_bytes),
        Format::Png => export::png(frame, &panels, theme, size),
    };
    let bytes = match drawn {
        Ok(bytes) => bytes,
        Err(error) => {
            out.discard();
            return Err(Failure::Run(format!("drawing the figure: {error}")));
        }
    };
    let name = out.name();
    if let Err(error) = out.write_all(&bytes) {
        out.discard();
        return Err(OutputError::from_io(&error, &name).into());
    }
    Ok(out.commit()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_comes_from_the_extension() {
        assert_eq!(format_of(Path::new("fig.svg")), Ok(Format::Svg));
        assert_eq!(format_of(Path::new("a/b/FIG.PNG")), Ok(Format::Png));
        for bad in ["fig", "fig.pdf", "fig.svg.txt"] {
            let error = format_of(Path::new(bad)).unwrap_err();
            assert!(
                error.contains(bad) && error.contains(".svg or .png"),
                "{error}"
            );
        }
    }
}
