use std::fmt::Display;
use std::ops::Range;

use forcetrack_core::{Params, SimResult, Trace};
use js_sys::Array;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use wasm_bindgen::JsValue;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::canvas::MeasuredCanvas;
use crate::series::{
    decade_range, decimate_into, padded_range, simplify_into, tick_decimals, tick_label,
    SimplifyScratch,
};

// Okabe–Ito colours: distinguishable with the common colour-vision deficiencies.
const BLUE: RGBColor = RGBColor(0, 114, 178);
const ORANGE: RGBColor = RGBColor(230, 159, 0);
const GREEN: RGBColor = RGBColor(0, 158, 115);
const VERMILION: RGBColor = RGBColor(213, 94, 0);
const INK: RGBColor = RGBColor(40, 40, 40);
const GRID: RGBColor = RGBColor(238, 238, 238);
const GRID_BOLD: RGBColor = RGBColor(214, 214, 214);

/// Runs that can be drawn over the current one: five pinned runs and the
/// frozen-estimate baseline.
pub const OVERLAY_SLOTS: usize = 6;

/// How an overlay looks in every panel: a colour and a dash pattern (on/off
/// lengths in CSS px), each its own, so overlays differ in both (readable
/// with a colour-vision deficiency, and in grey). The pins' colours are from
/// Paul Tol's "muted" scheme, apart from the current run's Okabe–Ito colours;
/// the baseline is a neutral grey (a reference, as it was). Overlays are
/// drawn on top of the current run, which shows through their gaps.
///
/// Curves that coincide exactly (a pin of the current run, two runs apart
/// only in `K_t`, which cancels) must all stay visible, whichever is on top.
/// So every pattern has the same period, 39 px: its first 18 px are
/// the slot's own shape (long dash, dots, dash-dot, …), drawn over each
/// other; then each slot has a 3 px window where it alone is on (slot `i` at
/// `18 + 3i`), and the last 3 px are left to the current run.
#[derive(Debug, Clone, Copy)]
pub struct OverlayStyle {
    /// A CSS colour, `#rrggbb`.
    pub colour: &'static str,
    pub dash: &'static [f64],
}

pub const OVERLAY_STYLES: [OverlayStyle; OVERLAY_SLOTS] = [
    OverlayStyle {
        colour: "#882255", // wine: a long dash (its window joins it)
        dash: &[21.0, 18.0],
    },
    OverlayStyle {
        colour: "#332288", // indigo: dots
        dash: &[2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 15.0],
    },
    OverlayStyle {
        colour: "#999933", // olive: dash-dot
        dash: &[10.0, 3.0, 2.0, 9.0, 3.0, 12.0],
    },
    OverlayStyle {
        colour: "#cc6677", // rose: two dashes
        dash: &[6.0, 3.0, 6.0, 12.0, 3.0, 9.0],
    },
    OverlayStyle {
        colour: "#44aa99", // teal: three short dashes
        dash: &[4.0, 2.0, 4.0, 2.0, 4.0, 14.0, 3.0, 6.0],
    },
    OverlayStyle {
        colour: "#777777", // grey, the frozen-estimate baseline: dash and tick
        dash: &[14.0, 19.0, 3.0, 3.0],
    },
];

/// Overlay line width, CSS px (the current run's main curves are 2).
const OVERLAY_WIDTH: f64 = 2.0;

/// How far an overlay's drawn polyline may pass from its decimated points,
/// CSS px: invisible under a 2 px line (plotters rounds to whole pixels anyway).
const SIMPLIFY_TOLERANCE_PX: f64 = 0.5;

/// The curves of a run drawn over the current one: its main curve of each
/// panel (`x`, `k̂_e`, `F_e`, `V`). A copy, so the Figure keeps it for every
/// redraw (a resize) without holding the Run; its buffers are reused when
/// the slot is set again.
#[derive(Debug, Default, Clone)]
pub struct Overlay {
    pub shown: bool,
    pub t_end: f64,
    t: Vec<f64>,
    x: Vec<f64>,
    k_hat: Vec<f64>,
    f_e: Vec<f64>,
    lyapunov: Vec<f64>,
}

impl Overlay {
    /// Copies the plotted columns of `trace` (no allocation once the buffers
    /// have grown to its length).
    pub fn copy_from(&mut self, trace: &Trace, t_end: f64) {
        self.t.clone_from(&trace.t);
        self.x.clone_from(&trace.x);
        self.k_hat.clone_from(&trace.k_hat);
        self.f_e.clone_from(&trace.f_e);
        self.lyapunov.clone_from(&trace.lyapunov);
        self.t_end = t_end;
        self.shown = true;
    }

    /// Stops drawing it (the buffers stay for the next copy).
    pub fn clear(&mut self) {
        self.shown = false;
    }
}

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
    /// F_e, F̂_e, F_d.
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
    pixels: Vec<(f64, f64)>,
    simplified: Vec<(f64, f64)>,
    simplify: SimplifyScratch,
}

/// What to draw: the run, and the overlays (slot `i` in
/// `OVERLAY_STYLES[i]`; those not shown are skipped).
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    pub result: &'a SimResult,
    pub overlays: &'a [Overlay],
    pub params: &'a Params,
    /// The time axis' end: the longest horizon of the run and its overlays.
    pub t_end: f64,
}

impl<'a> Frame<'a> {
    /// The overlays shown, with their styles.
    fn shown_overlays(&self) -> impl Iterator<Item = (&'a Overlay, OverlayStyle)> {
        self.overlays
            .iter()
            .zip(OVERLAY_STYLES)
            .filter(|(overlay, _)| overlay.shown)
    }

    /// One column of every shown overlay (for the axis ranges).
    fn overlay_columns(&self, column: fn(&Overlay) -> &[f64]) -> impl Iterator<Item = &'a [f64]> {
        self.shown_overlays()
            .map(move |(overlay, _)| column(overlay))
    }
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
    draw_position(&panel(&panels.position)?, look, frame, scratch)
        .map_err(|e| format!("position panel: {e}"))?;
    draw_stiffness(&panel(&panels.stiffness)?, look, frame, scratch)
        .map_err(|e| format!("stiffness panel: {e}"))?;
    draw_force(&panel(&panels.force)?, look, frame, scratch)
        .map_err(|e| format!("force panel: {e}"))?;
    draw_energy(&panel(&panels.energy)?, look, frame, scratch)
        .map_err(|e| format!("Lyapunov panel: {e}"))
}

/// One canvas to draw on: plotters' drawing area, and the canvas's own 2D
/// context for what plotters does not set (the line dash of overlays).
struct Panel {
    root: Area,
    context: CanvasRenderingContext2d,
}

fn panel(canvas: &HtmlCanvasElement) -> Result<Panel, String> {
    let backend = MeasuredCanvas::new(canvas).ok_or("the canvas has no 2D context")?;
    let context = backend.context().clone();
    Ok(Panel {
        root: backend.into_drawing_area(),
        context,
    })
}

/// Draws with the canvas's own line dash `pattern` (CSS px), then back to
/// solid lines. A curve is one canvas path, so its dashes run on along it
/// (plotters' dashed series would draw one segment per dash).
fn with_dash<T>(
    context: &CanvasRenderingContext2d,
    look: Look,
    pattern: &[f64],
    draw: impl FnOnce() -> Result<T, String>,
) -> Result<T, String> {
    let segments: Array = pattern
        .iter()
        .map(|length| JsValue::from_f64(length * look.scale))
        .collect();
    context
        .set_line_dash(&segments)
        .map_err(|_| "the canvas refused a line dash")?;
    let drawn = draw();
    // Back to solid whatever happened: the next panel's drawing must not inherit it.
    let _ = context.set_line_dash(&Array::new());
    drawn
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

/// Which of an overlay's columns a panel draws.
type OverlayColumn = fn(&Overlay) -> &[f64];

/// Draws `column` of every shown overlay over the current run, each in its
/// colour and dash; values below `floor` are drawn at it (a log axis).
fn draw_overlays<CT>(
    area: &DrawingArea<MeasuredCanvas, CT>,
    panel: &Panel,
    look: Look,
    frame: Frame<'_>,
    (column, floor): (OverlayColumn, Option<f64>),
    scratch: &mut Scratch,
) -> Result<(), String>
where
    CT: CoordTranslate<From = (f64, f64)>,
{
    let columns = plot_columns(area);
    for (overlay, style) in frame.shown_overlays() {
        let values = match floor {
            Some(floor) => {
                scratch.values.clear();
                scratch
                    .values
                    .extend(column(overlay).iter().map(|&v| v.max(floor)));
                &scratch.values[..]
            }
            None => column(overlay),
        };
        decimate_into(&overlay.t, values, columns, &mut scratch.points);
        scratch.pixels.clear();
        scratch.pixels.extend(scratch.points.iter().map(|point| {
            let (x, y) = area.map_coordinate(point);
            (f64::from(x), f64::from(y))
        }));
        // Up to six overlays of four panels: fewer vertices keep the
        // redraw and the browser's rasterising of the dashes cheap.
        simplify_into(
            &scratch.pixels,
            SIMPLIFY_TOLERANCE_PX * look.scale,
            &mut scratch.simplify,
            &mut scratch.simplified,
        );
        stroke_overlay(&panel.context, look, style, &scratch.simplified)?;
    }
    Ok(())
}

/// Strokes a polyline of device pixels in an overlay's colour, width and
/// dash, straight on the canvas: a plain path needs none of plotters' series
/// machinery (which the log axis would instantiate a second time).
fn stroke_overlay(
    context: &CanvasRenderingContext2d,
    look: Look,
    style: OverlayStyle,
    path: &[(f64, f64)],
) -> Result<(), String> {
    let Some((&(x, y), rest)) = path.split_first() else {
        return Ok(());
    };
    context.set_stroke_style_str(style.colour);
    context.set_line_width(f64::from(look.px(OVERLAY_WIDTH)));
    with_dash(context, look, style.dash, || {
        context.begin_path();
        context.move_to(x, y);
        for &(x, y) in rest {
            context.line_to(x, y);
        }
        context.stroke();
        Ok(())
    })
}

/// Panel 1: robot position, the online and ideal references, the boundary.
fn draw_position(
    panel: &Panel,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let root = &panel.root;
    let trace = &frame.result.trace;
    let x_e = frame.params.x_e;
    let y_range = padded_range(
        [
            &trace.x[..],
            &trace.x_r[..],
            &trace.x_r_star[..],
            &[x_e][..],
        ]
        .into_iter()
        .chain(frame.overlay_columns(|o| &o.x)),
    );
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
    draw_overlays(
        chart.plotting_area(),
        panel,
        look,
        frame,
        (|o| &o.x, None),
        scratch,
    )?;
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
    panel: &Panel,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let root = &panel.root;
    let trace = &frame.result.trace;
    let k_e = frame.params.k_e;
    let y_range = padded_range(
        [&trace.k_hat[..], &[k_e][..]]
            .into_iter()
            .chain(frame.overlay_columns(|o| &o.k_hat)),
    );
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
    draw_overlays(
        chart.plotting_area(),
        panel,
        look,
        frame,
        (|o| &o.k_hat, None),
        scratch,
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

/// Panel 3: tissue force, its estimate and the set-point.
fn draw_force(
    panel: &Panel,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let root = &panel.root;
    let trace = &frame.result.trace;
    let y_range = padded_range(
        [
            &trace.f_e[..],
            &trace.f_e_hat[..],
            &trace.f_d[..],
            &[0.0][..],
        ]
        .into_iter()
        .chain(frame.overlay_columns(|o| &o.f_e)),
    );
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
    draw_overlays(
        chart.plotting_area(),
        panel,
        look,
        frame,
        (|o| &o.f_e, None),
        scratch,
    )?;
    let keys = [
        key("F_e  tissue force", force),
        key("F̂_e  estimated force", estimate),
        dashed_key("F_d  desired force", desired),
    ];
    draw_legend(
        root,
        chart.plotting_area().get_pixel_range(),
        look,
        &keys,
        Corner::Bottom,
    )
}

/// Panel 4: V on a log axis (left), σ on a linear one (right).
fn draw_energy(
    panel: &Panel,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let root = &panel.root;
    let trace = &frame.result.trace;
    let v_range = decade_range(
        [&trace.lyapunov[..]]
            .into_iter()
            .chain(frame.overlay_columns(|o| &o.lyapunov)),
        LYAPUNOV_MAX_DECADES,
    );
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
    draw_overlays(
        chart.plotting_area(),
        panel,
        look,
        frame,
        (|o| &o.lyapunov, Some(v_floor)),
        scratch,
    )?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The common period of the overlays' dash patterns, CSS px.
    const DASH_PERIOD: f64 = 39.0;

    /// Whether a dash pattern is on at `at` px along its period.
    fn is_on(dash: &[f64], at: f64) -> bool {
        let mut start = 0.0;
        for (i, length) in dash.iter().enumerate() {
            if at < start + length {
                return i % 2 == 0;
            }
            start += length;
        }
        false
    }

    #[test]
    fn every_overlay_has_its_own_colour_and_a_pattern_of_the_common_period() {
        for (i, style) in OVERLAY_STYLES.iter().enumerate() {
            assert_eq!(style.dash.len() % 2, 0, "slot {i}: on/off pairs");
            assert_eq!(style.dash.iter().sum::<f64>(), DASH_PERIOD, "slot {i}");
            for other in &OVERLAY_STYLES[..i] {
                assert_ne!(style.colour, other.colour, "slot {i}'s colour");
                assert_ne!(style.dash, other.dash, "slot {i}'s dash");
            }
        }
    }

    #[test]
    fn coincident_overlays_each_keep_a_window_of_their_own_and_leave_one_to_the_run() {
        // Sample the middle of each pixel of the period.
        for step in 0..DASH_PERIOD as usize {
            let at = step as f64 + 0.5;
            let on: Vec<usize> = (0..OVERLAY_SLOTS)
                .filter(|&slot| is_on(OVERLAY_STYLES[slot].dash, at))
                .collect();
            let window = (at - 18.0) / 3.0;
            if (0.0..OVERLAY_SLOTS as f64).contains(&window) {
                assert_eq!(on, vec![window as usize], "at {at} px");
            } else if at >= 18.0 {
                assert!(on.is_empty(), "the current run's window at {at} px: {on:?}");
            }
        }
    }
}
