use std::fmt::Display;
use std::ops::Range;

use forcetrack_core::{Params, SimResult};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use web_sys::HtmlCanvasElement;

use crate::canvas::MeasuredCanvas;
use crate::series::{decade_range, decimate_into, padded_range, tick_decimals, tick_label};

// Okabe–Ito colours: distinguishable with the common colour-vision deficiencies.
const BLUE: RGBColor = RGBColor(0, 114, 178);
const ORANGE: RGBColor = RGBColor(230, 159, 0);
const GREEN: RGBColor = RGBColor(0, 158, 115);
const VERMILION: RGBColor = RGBColor(213, 94, 0);
const PURPLE: RGBColor = RGBColor(204, 121, 167);
const INK: RGBColor = RGBColor(40, 40, 40);
const GRID: RGBColor = RGBColor(238, 238, 238);
const GRID_BOLD: RGBColor = RGBColor(214, 214, 214);

/// V spans decades; deeper than this would squash its interesting part.
const LYAPUNOV_MAX_DECADES: i32 = 7;
/// Tick labels asked of plotters per axis.
const X_TICKS: usize = 8;
const Y_TICKS: usize = 6;

/// The canvases, one per panel.
#[derive(Debug, Clone)]
pub struct Panels {
    /// x, x_r, x*_r and the tissue boundary x_e.
    pub position: HtmlCanvasElement,
    /// k̂_e against the true k_e.
    pub stiffness: HtmlCanvasElement,
    /// F_e, F̂_e, F_d (and the frozen-estimate baseline).
    pub force: HtmlCanvasElement,
    /// Lyapunov function V (log) and sliding variable σ.
    pub energy: HtmlCanvasElement,
}

/// Device pixels per CSS pixel, and the sizes derived from it.
#[derive(Debug, Clone, Copy)]
pub struct Look {
    /// `window.devicePixelRatio` (1 when the canvas is not laid out).
    pub scale: f64,
}

impl Look {
    fn px(self, css: f64) -> u32 {
        (css * self.scale).round().max(1.0) as u32
    }

    fn ipx(self, css: f64) -> i32 {
        self.px(css) as i32
    }

    fn font(self, css: f64) -> TextStyle<'static> {
        ("sans-serif", css * self.scale).into_font().color(&INK)
    }

    fn line(self, color: RGBColor) -> ShapeStyle {
        color.stroke_width(self.px(2.0))
    }

    fn thin(self, color: RGBColor) -> ShapeStyle {
        color.stroke_width(self.px(1.5))
    }
}

/// Reusable buffers, so a redraw allocates nothing once warmed up.
#[derive(Debug, Default)]
pub struct Scratch {
    points: Vec<(f64, f64)>,
    values: Vec<f64>,
}

/// What to draw: the run and, optionally, the frozen-estimate run.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    pub result: &'a SimResult,
    pub baseline: Option<&'a SimResult>,
    pub params: &'a Params,
    pub t_end: f64,
}

type Area = DrawingArea<MeasuredCanvas, Shift>;
type LinearChart<'a> =
    ChartContext<'a, MeasuredCanvas, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws all four panels; the error says which panel failed.
pub fn draw_all(
    panels: &Panels,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    draw_position(&area(&panels.position)?, look, frame, scratch)
        .map_err(|e| format!("position panel: {e}"))?;
    draw_stiffness(&area(&panels.stiffness)?, look, frame, scratch)
        .map_err(|e| format!("stiffness panel: {e}"))?;
    draw_force(&area(&panels.force)?, look, frame, scratch)
        .map_err(|e| format!("force panel: {e}"))?;
    draw_energy(&area(&panels.energy)?, look, frame, scratch)
        .map_err(|e| format!("Lyapunov panel: {e}"))
}

fn area(canvas: &HtmlCanvasElement) -> Result<Area, String> {
    let backend = MeasuredCanvas::new(canvas).ok_or("the canvas has no 2D context")?;
    Ok(backend.into_drawing_area())
}

fn failed(error: impl Display) -> String {
    error.to_string()
}

/// Columns available for data, in device pixels (for decimation).
fn plot_columns<CT: CoordTranslate>(plot: &DrawingArea<MeasuredCanvas, CT>) -> usize {
    plot.dim_in_pixel().0.max(1) as usize
}

/// One panel's frame: caption, axes with titles and the grid.
fn linear_chart<'a>(
    root: &'a Area,
    look: Look,
    caption: &str,
    y_desc: &str,
    t_end: f64,
    y_range: Range<f64>,
) -> Result<LinearChart<'a>, String> {
    root.fill(&WHITE).map_err(failed)?;
    let y_decimals = tick_decimals(&y_range, Y_TICKS);
    let mut chart = ChartBuilder::on(root)
        .caption(caption, look.font(15.0))
        .margin(look.px(8.0))
        .margin_right(look.px(16.0))
        .x_label_area_size(look.px(40.0))
        .y_label_area_size(look.px(66.0))
        .build_cartesian_2d(0.0..t_end, y_range)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc(y_desc)
        .label_style(look.font(12.0))
        .axis_desc_style(look.font(13.0))
        .light_line_style(GRID)
        .bold_line_style(GRID_BOLD)
        .max_light_lines(1)
        .x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .y_label_formatter(&|v| tick_label(*v, y_decimals))
        .draw()
        .map_err(failed)?;
    Ok(chart)
}

/// One legend line: the series' label and how its line looks.
#[derive(Debug, Clone, Copy)]
struct Key {
    label: &'static str,
    style: ShapeStyle,
    dashed: bool,
}

const fn key(label: &'static str, style: ShapeStyle) -> Key {
    Key {
        label,
        style,
        dashed: false,
    }
}

const fn dashed_key(label: &'static str, style: ShapeStyle) -> Key {
    Key {
        label,
        style,
        dashed: true,
    }
}

/// Where a legend sits along the right edge of its plot: where the curves
/// of that panel leave room once they have settled.
#[derive(Debug, Clone, Copy)]
enum Corner {
    Middle,
    Bottom,
}

/// A legend box inside the plotting area. Drawn here rather than by plotters
/// so its text is measured with the fast canvas measurement (plotters'
/// legend measures through the DOM).
fn draw_legend(
    root: &Area,
    plot: (Range<i32>, Range<i32>),
    look: Look,
    keys: &[Key],
    corner: Corner,
) -> Result<(), String> {
    let font = look.font(12.0);
    let (pad, swatch, gap, row) = (look.ipx(6.0), look.ipx(20.0), look.ipx(6.0), look.ipx(17.0));
    let mut text_width = 0;
    for key in keys {
        text_width =
            text_width.max(root.estimate_text_size(key.label, &font).map_err(failed)?.0 as i32);
    }
    let (width, height) = (
        pad + swatch + gap + text_width + pad,
        2 * pad + row * keys.len() as i32,
    );
    let inset = look.ipx(8.0);
    let x1 = plot.0.end - inset;
    let x0 = (x1 - width).max(plot.0.start);
    let y0 = match corner {
        Corner::Middle => (plot.1.start + plot.1.end - height) / 2,
        Corner::Bottom => plot.1.end - inset - height,
    };
    let y1 = y0 + height;
    root.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        WHITE.mix(0.9).filled(),
    ))
    .map_err(failed)?;
    root.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        INK.mix(0.3).stroke_width(1),
    ))
    .map_err(failed)?;
    let label_font = font.pos(Pos::new(HPos::Left, VPos::Center));
    for (i, key) in keys.iter().enumerate() {
        let y = y0 + pad + row * i as i32 + row / 2;
        let x = x0 + pad;
        if key.dashed {
            let dash = swatch / 3;
            root.draw(&PathElement::new(vec![(x, y), (x + dash, y)], key.style))
                .map_err(failed)?;
            root.draw(&PathElement::new(
                vec![(x + 2 * dash, y), (x + swatch, y)],
                key.style,
            ))
            .map_err(failed)?;
        } else {
            root.draw(&PathElement::new(vec![(x, y), (x + swatch, y)], key.style))
                .map_err(failed)?;
        }
        root.draw(&Text::new(
            key.label,
            (x + swatch + gap, y),
            label_font.clone(),
        ))
        .map_err(failed)?;
    }
    Ok(())
}

fn draw_line(
    chart: &mut LinearChart<'_>,
    points: &[(f64, f64)],
    style: ShapeStyle,
) -> Result<(), String> {
    chart
        .draw_series(LineSeries::new(points.iter().copied(), style))
        .map(drop)
        .map_err(failed)
}

/// Decimates one trace column to the plot's pixel columns and draws it.
fn draw_trace(
    chart: &mut LinearChart<'_>,
    (t, y): (&[f64], &[f64]),
    columns: usize,
    points: &mut Vec<(f64, f64)>,
    style: ShapeStyle,
) -> Result<(), String> {
    decimate_into(t, y, columns, points);
    draw_line(chart, points, style)
}

fn draw_dashed(
    chart: &mut LinearChart<'_>,
    look: Look,
    points: &[(f64, f64)],
    style: ShapeStyle,
) -> Result<(), String> {
    chart
        .draw_series(DashedLineSeries::new(
            points.iter().copied(),
            look.px(6.0),
            look.px(4.0),
            style,
        ))
        .map(drop)
        .map_err(failed)
}

/// Panel 1: robot position, the online and ideal references, the boundary.
fn draw_position(
    root: &Area,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let trace = &frame.result.trace;
    let x_e = frame.params.x_e;
    let y_range = padded_range([
        &trace.x[..],
        &trace.x_r[..],
        &trace.x_r_star[..],
        &[x_e][..],
    ]);
    let mut chart = linear_chart(root, look, "Position", "position (m)", frame.t_end, y_range)?;
    let columns = plot_columns(chart.plotting_area());
    let boundary = look.thin(INK);
    draw_dashed(
        &mut chart,
        look,
        &[(0.0, x_e), (frame.t_end, x_e)],
        boundary,
    )?;
    let (ideal, online, robot) = (look.thin(GREEN), look.line(ORANGE), look.line(BLUE));
    // Drawn back to front: the robot's own position on top.
    for (values, style) in [
        (&trace.x_r_star, ideal),
        (&trace.x_r, online),
        (&trace.x, robot),
    ] {
        draw_trace(
            &mut chart,
            (&trace.t, values),
            columns,
            &mut scratch.points,
            style,
        )?;
    }
    let keys = [
        key("x  robot", robot),
        key("x_r  online reference (28)", online),
        key("x*_r  ideal reference (27)", ideal),
        dashed_key("x_e  tissue boundary", boundary),
    ];
    draw_legend(
        root,
        chart.plotting_area().get_pixel_range(),
        look,
        &keys,
        Corner::Middle,
    )
}

/// Panel 2: the stiffness estimate converging to the truth.
fn draw_stiffness(
    root: &Area,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let trace = &frame.result.trace;
    let k_e = frame.params.k_e;
    let y_range = padded_range([&trace.k_hat[..], &[k_e][..]]);
    let mut chart = linear_chart(
        root,
        look,
        "Stiffness estimate",
        "stiffness (N/mⁿ)",
        frame.t_end,
        y_range,
    )?;
    let columns = plot_columns(chart.plotting_area());
    let truth = look.thin(INK);
    draw_dashed(&mut chart, look, &[(0.0, k_e), (frame.t_end, k_e)], truth)?;
    let estimate = look.line(VERMILION);
    draw_trace(
        &mut chart,
        (&trace.t, &trace.k_hat),
        columns,
        &mut scratch.points,
        estimate,
    )?;
    let keys = [
        key("k̂_e  estimate, law (22)", estimate),
        dashed_key("k_e  true stiffness", truth),
    ];
    draw_legend(
        root,
        chart.plotting_area().get_pixel_range(),
        look,
        &keys,
        Corner::Bottom,
    )
}

/// Panel 3: tissue force, its estimate, the set-point, and the baseline.
fn draw_force(
    root: &Area,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let trace = &frame.result.trace;
    let baseline_force = frame.baseline.map(|b| &b.trace.f_e[..]).unwrap_or(&[]);
    let y_range = padded_range([
        &trace.f_e[..],
        &trace.f_e_hat[..],
        &trace.f_d[..],
        baseline_force,
        &[0.0][..],
    ]);
    let mut chart = linear_chart(
        root,
        look,
        "Contact force",
        "force (N)",
        frame.t_end,
        y_range,
    )?;
    let columns = plot_columns(chart.plotting_area());
    let desired = look.thin(INK);
    decimate_into(&trace.t, &trace.f_d, columns, &mut scratch.points);
    draw_dashed(&mut chart, look, &scratch.points, desired)?;
    let frozen = look.thin(PURPLE);
    if let Some(baseline) = frame.baseline {
        draw_trace(
            &mut chart,
            (&baseline.trace.t, &baseline.trace.f_e),
            columns,
            &mut scratch.points,
            frozen,
        )?;
    }
    let (estimate, force) = (look.thin(GREEN), look.line(BLUE));
    for (values, style) in [(&trace.f_e_hat, estimate), (&trace.f_e, force)] {
        draw_trace(
            &mut chart,
            (&trace.t, values),
            columns,
            &mut scratch.points,
            style,
        )?;
    }
    let all_keys = [
        key("F_e  tissue force", force),
        key("F̂_e  estimated force", estimate),
        dashed_key("F_d  desired force", desired),
        key("F_e with frozen estimates", frozen),
    ];
    let shown = if frame.baseline.is_some() { 4 } else { 3 };
    draw_legend(
        root,
        chart.plotting_area().get_pixel_range(),
        look,
        &all_keys[..shown],
        Corner::Bottom,
    )
}

/// Panel 4: V on a log axis (left), σ on a linear one (right).
fn draw_energy(
    root: &Area,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let trace = &frame.result.trace;
    let v_range = decade_range(&trace.lyapunov, LYAPUNOV_MAX_DECADES);
    let v_floor = v_range.start;
    let sigma_range = padded_range([&trace.sigma[..], &[0.0][..]]);
    let sigma_decimals = tick_decimals(&sigma_range, Y_TICKS);

    root.fill(&WHITE).map_err(failed)?;
    let mut chart = ChartBuilder::on(root)
        .caption("Lyapunov function and sliding variable", look.font(15.0))
        .margin(look.px(8.0))
        .x_label_area_size(look.px(40.0))
        .y_label_area_size(look.px(66.0))
        .right_y_label_area_size(look.px(58.0))
        .build_cartesian_2d(0.0..frame.t_end, v_range.log_scale())
        .map_err(failed)?
        .set_secondary_coord(0.0..frame.t_end, sigma_range);
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc("V (N²·s²), log scale")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(look.font(12.0))
        .axis_desc_style(look.font(13.0))
        .light_line_style(GRID)
        .bold_line_style(GRID_BOLD)
        .max_light_lines(1)
        .x_labels(X_TICKS)
        .draw()
        .map_err(failed)?;
    chart
        .configure_secondary_axes()
        .y_desc("σ (N·s)")
        .label_style(look.font(12.0))
        .axis_desc_style(look.font(13.0))
        .y_labels(Y_TICKS)
        .y_label_formatter(&|v| tick_label(*v, sigma_decimals))
        .draw()
        .map_err(failed)?;

    let columns = plot_columns(chart.plotting_area());
    let sigma_style = look.thin(ORANGE);
    decimate_into(&trace.t, &trace.sigma, columns, &mut scratch.points);
    chart
        .draw_secondary_series(LineSeries::new(scratch.points.iter().copied(), sigma_style))
        .map_err(failed)?;
    // V can reach 0 exactly (or below the shown decades): pin it to the floor.
    scratch.values.clear();
    scratch
        .values
        .extend(trace.lyapunov.iter().map(|&v| v.max(v_floor)));
    decimate_into(&trace.t, &scratch.values, columns, &mut scratch.points);
    let v_style = look.line(BLUE);
    chart
        .draw_series(LineSeries::new(scratch.points.iter().copied(), v_style))
        .map_err(failed)?;
    let keys = [
        key("V  Lyapunov (13), left axis", v_style),
        key("σ = M_t ẋ + B_t e, right axis", sigma_style),
    ];
    draw_legend(
        root,
        chart.plotting_area().get_pixel_range(),
        look,
        &keys,
        Corner::Middle,
    )
}
