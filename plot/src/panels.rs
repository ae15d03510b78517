//! The five panels of a run (the paper's figs. 2/3 and the actuator force),
//! drawn with plotters on any backend: the page's canvas, SVG, a bitmap.

use std::borrow::Cow;
use std::ops::Range;

use forcetrack_core::plausibility::FORCE_RATIO;
use forcetrack_core::{Params, SimResult};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::marks::{held_intervals, rising_intervals, LYAPUNOV_RISE_TOLERANCE};
use crate::series::{
    axis_range, decade_axis, decade_label, decimate_reach_into, format_tick, padded_range,
    simplify_into, tick_format, SimplifyScratch,
};
use crate::style::{parse_hex, Look, OverlayStyle, OVERLAY_STYLES};
use crate::text;

/// One panel of the figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panel {
    /// x, x_r, x*_r and the tissue boundary x_e.
    Position,
    /// k̂_e against the true k_e, with the projection's bounds when active.
    Stiffness,
    /// F_e, F̂_e, F_d.
    Force,
    /// The actuator force F_in, eq. (6), with ±f_max when set.
    Actuator,
    /// The Lyapunov function V (log) and the sliding variable σ.
    Energy,
}

impl Panel {
    /// In the page's order (top left to bottom right) and a report's.
    pub const ALL: [Panel; 5] = [
        Panel::Position,
        Panel::Stiffness,
        Panel::Force,
        Panel::Actuator,
        Panel::Energy,
    ];

    /// Its name in the page and the CLI (`--panel`).
    pub fn name(self) -> &'static str {
        match self {
            Panel::Position => "position",
            Panel::Stiffness => "stiffness",
            Panel::Force => "force",
            Panel::Actuator => "actuator",
            Panel::Energy => "energy",
        }
    }

    /// The panel called `name`, or an error naming the choices.
    pub fn named(name: &str) -> Result<Panel, String> {
        Panel::ALL
            .into_iter()
            .find(|panel| panel.name() == name)
            .ok_or_else(|| {
                format!(
                    "unknown panel {name:?}: the panels are position, stiffness, force, actuator and energy"
                )
            })
    }
}

/// The curves of a run drawn over the current one: its main curve of each
/// panel (`x`, `k̂_e`, `F_e`, `F_in`, `V`). A copy, so a figure keeps it for
/// every redraw (a resize) without holding the run; its buffers are reused
/// when the slot is set again.
#[derive(Debug, Default, Clone)]
pub struct Overlay {
    pub shown: bool,
    pub t_end: f64,
    t: Vec<f64>,
    x: Vec<f64>,
    k_hat: Vec<f64>,
    f_e: Vec<f64>,
    f_in: Vec<f64>,
    f_in_low: Vec<f64>,
    f_in_high: Vec<f64>,
    lyapunov: Vec<f64>,
}

impl Overlay {
    /// Copies the plotted columns of `result`'s trace, and `F_in`'s reach
    /// (no allocation once the buffers have grown to its length).
    pub fn copy_from(&mut self, result: &SimResult, t_end: f64) {
        let trace = &result.trace;
        self.t.clone_from(&trace.t);
        self.x.clone_from(&trace.x);
        self.k_hat.clone_from(&trace.k_hat);
        self.f_e.clone_from(&trace.f_e);
        self.f_in.clone_from(&trace.f_in);
        let (low, high) = f_in_reach(result);
        self.f_in_low.clear();
        self.f_in_low.extend_from_slice(low);
        self.f_in_high.clear();
        self.f_in_high.extend_from_slice(high);
        self.lyapunov.clone_from(&trace.lyapunov);
        self.t_end = t_end;
        self.shown = true;
    }

    /// Stops drawing it (the buffers stay for the next copy).
    pub fn clear(&mut self) {
        self.shown = false;
    }
}

/// What to draw: the run, the inputs that made it, and the overlays (slot
/// `i` in `OVERLAY_STYLES[i]`; those not shown are skipped).
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    pub result: &'a SimResult,
    pub params: &'a Params,
    pub overlays: &'a [Overlay],
    /// The time axis' end: the longest horizon of the run and its overlays.
    pub t_end: f64,
}

impl<'a> Frame<'a> {
    /// A frame of one run alone, its own horizon on the time axis.
    pub fn single(result: &'a SimResult, params: &'a Params) -> Frame<'a> {
        Frame {
            result,
            params,
            overlays: &[],
            t_end: params.t_end,
        }
    }

    /// The overlays shown, with their styles.
    fn shown_overlays(&self) -> impl Iterator<Item = (&'a Overlay, OverlayStyle)> {
        self.overlays
            .iter()
            .zip(OVERLAY_STYLES)
            .filter(|(overlay, _)| overlay.shown)
    }

    /// One column of every shown overlay (for the axis ranges).
    fn overlay_columns(&self, column: OverlayColumn) -> impl Iterator<Item = &'a [f64]> {
        self.shown_overlays()
            .map(move |(overlay, _)| column(overlay))
    }
}

/// Strokes a dashed polyline. The page's canvas does it natively
/// (`setLineDash`, one path, the dashes running on along it); other
/// backends get [`SegmentDasher`], which cuts the dashes itself.
pub trait Dasher {
    /// Strokes `path` (backend pixels, as `DrawingArea::map_coordinate`
    /// gives them) in `colour`, `width` px wide, with the on/off lengths
    /// `pattern` (backend px).
    fn stroke<DB: DrawingBackend>(
        &mut self,
        root: &DrawingArea<DB, Shift>,
        path: &[(f64, f64)],
        colour: RGBColor,
        width: u32,
        pattern: &[f64],
    ) -> Result<(), String>;

    /// Whether `stroke` joins segments round. Only then are curves thinned
    /// to a few vertices: at the kinks thinning leaves, a mitred join (what
    /// plotters' SVG and bitmap paths draw) reaches far past the values.
    fn joins_round(&self) -> bool {
        false
    }
}

/// Dashes cut into plotters paths: one path per dash.
#[derive(Debug, Default, Clone, Copy)]
pub struct SegmentDasher;

impl Dasher for SegmentDasher {
    fn stroke<DB: DrawingBackend>(
        &mut self,
        root: &DrawingArea<DB, Shift>,
        path: &[(f64, f64)],
        colour: RGBColor,
        width: u32,
        pattern: &[f64],
    ) -> Result<(), String> {
        let (base_x, base_y) = root.get_base_pixel();
        let local = |(x, y): (f64, f64)| {
            (
                (x - f64::from(base_x)).round() as i32,
                (y - f64::from(base_y)).round() as i32,
            )
        };
        let style = colour.stroke_width(width);
        for dash in dashes(path, pattern) {
            let points: Vec<(i32, i32)> = dash.into_iter().map(local).collect();
            root.draw(&PathElement::new(points, style))
                .map_err(failed)?;
        }
        Ok(())
    }
}

/// The "on" pieces of `path` under the repeating on/off `pattern` (lengths
/// in the path's units, measured along it). A pattern with no positive
/// length draws the path solid.
pub fn dashes(path: &[(f64, f64)], pattern: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let period: f64 = pattern.iter().filter(|l| **l > 0.0).sum();
    if path.len() < 2 || period <= 0.0 {
        return if path.len() >= 2 {
            vec![path.to_vec()]
        } else {
            Vec::new()
        };
    }
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = vec![path[0]];
    let (mut index, mut left) = (0, pattern[0].max(0.0));
    let mut on = true;
    for segment in path.windows(2) {
        let (mut from, to) = (segment[0], segment[1]);
        let mut length = ((to.0 - from.0).powi(2) + (to.1 - from.1).powi(2)).sqrt();
        while length > left {
            let fraction = left / length;
            let cut = (
                from.0 + fraction * (to.0 - from.0),
                from.1 + fraction * (to.1 - from.1),
            );
            if on {
                current.push(cut);
                pieces.push(std::mem::take(&mut current));
            } else {
                current = vec![cut];
            }
            length -= left;
            from = cut;
            on = !on;
            index = (index + 1) % pattern.len();
            left = pattern[index].max(0.0);
        }
        left -= length;
        if on {
            current.push(to);
        }
    }
    if on && current.len() >= 2 {
        pieces.push(current);
    }
    pieces
}

/// Reusable buffers, so a redraw allocates nothing once warmed up.
#[derive(Debug, Default)]
pub struct Scratch {
    values: Vec<f64>,
    stroke: StrokeScratch,
}

/// Buffers of [`stroke_curve`].
#[derive(Debug, Default)]
struct StrokeScratch {
    points: Vec<(f64, f64)>,
    pixels: Vec<(f64, f64)>,
    simplified: Vec<(f64, f64)>,
    simplify: SimplifyScratch,
}

/// Where a panel's data went: its plotting area in backend pixels and the
/// time it spans, so a cursor line or a crosshair can be drawn over it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotArea {
    pub x: Range<i32>,
    pub y: Range<i32>,
    pub t: Range<f64>,
}

/// How far a thinned curve may pass from its decimated points, device px.
/// Small enough that its vertices turn by a few degrees at most on the
/// panels' curves: at 1 px a thick line showed facets (seen at 2×).
const SIMPLIFY_TOLERANCE_PX: f64 = 0.1;
/// V spans decades; deeper than this would squash its interesting part.
const LYAPUNOV_MAX_DECADES: i32 = 7;
/// At least this many decades on V's axis, so it has three labelled ticks.
const LYAPUNOV_MIN_DECADES: i32 = 2;
/// Tick labels asked of plotters per axis.
const X_TICKS: usize = 8;
const Y_TICKS: usize = 6;

type LinearChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn failed(error: impl std::fmt::Display) -> String {
    error.to_string()
}

/// Draws `panel` of `frame` on `root`, which it fills; returns where the
/// data went. The error says what failed.
pub fn draw_panel<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    panel: Panel,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Result<PlotArea, String> {
    root.fill(&look.theme.background).map_err(failed)?;
    let drawn = match panel {
        Panel::Position => draw_position(root, look, frame, scratch, dasher),
        Panel::Stiffness => draw_stiffness(root, look, frame, scratch, dasher),
        Panel::Force => draw_force(root, look, frame, scratch, dasher),
        Panel::Actuator => draw_actuator(root, look, frame, scratch, dasher),
        Panel::Energy => draw_energy(root, look, frame, scratch, dasher),
    };
    let (x, y) = drawn.map_err(|e| format!("{} panel: {e}", panel.name()))?;
    Ok(PlotArea {
        x,
        y,
        t: 0.0..frame.t_end,
    })
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
enum Swatch {
    Line(ShapeStyle),
    Dashed(ShapeStyle),
    /// A shaded band (a mark of where the proof's assumptions fail).
    Band(RGBColor),
    /// None: a text entry (an exported figure's inputs).
    Text,
}

/// One legend entry: a label with `_` subscripts (see `text`) and its swatch.
#[derive(Debug, Clone)]
struct Key {
    label: Cow<'static, str>,
    swatch: Swatch,
}

fn key(label: &'static str, style: ShapeStyle) -> Key {
    Key {
        label: Cow::Borrowed(label),
        swatch: Swatch::Line(style),
    }
}

fn dashed_key(label: &'static str, style: ShapeStyle) -> Key {
    Key {
        label: Cow::Borrowed(label),
        swatch: Swatch::Dashed(style),
    }
}

fn band_key(label: impl Into<Cow<'static, str>>, colour: RGBColor) -> Key {
    Key {
        label: label.into(),
        swatch: Swatch::Band(colour),
    }
}

/// Draws the caption and the legend above the data (never over a curve),
/// the legend's entries flowing into as many rows as the width needs, and
/// returns the area left for the chart.
fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    caption: &str,
    keys: &[Key],
) -> Result<DrawingArea<DB, Shift>, String> {
    let (caption_font, label_font) = (look.caption_font(), look.label_font());
    let margin = look.ipx(8.0);
    let swatch = look.ipx(22.0);
    let gap = look.ipx(5.0);
    let spacing = look.ipx(14.0);
    let row = look.ipx(look.theme.label_size * 1.45).max(1);
    let caption_row = look.ipx(look.theme.caption_size * 1.5);
    let width = root.dim_in_pixel().0 as i32;
    let caption_width = text::width(root, caption, &caption_font)?;

    // Entries after the caption on its row while they fit, then in rows
    // below, those indented past the column of the rotated y-axis title: in
    // a short panel (the projector's large text) that title is longer than
    // the plot and reaches up into these rows.
    let indent = margin + look.ipx(look.theme.axis_size * 1.6);
    let mut places = Vec::with_capacity(keys.len());
    let (mut x, mut y) = (margin + caption_width + 2 * spacing, caption_row / 2);
    let mut bottom = caption_row;
    for key in keys {
        // Where the label starts after the entry's swatch (none for text).
        let mark = if matches!(key.swatch, Swatch::Text) {
            0
        } else {
            swatch + gap
        };
        let entry = mark + text::width(root, &key.label, &label_font)?;
        if x + entry > width - margin && x > indent {
            x = indent;
            y = if y == caption_row / 2 {
                caption_row + row / 2
            } else {
                y + row
            };
        }
        places.push((x, y, mark));
        bottom = bottom.max(y + row / 2 + look.ipx(2.0));
        x += entry + spacing;
    }
    text::draw(
        root,
        caption,
        (margin, caption_row / 2),
        &caption_font,
        look.hand_marks,
    )?;
    for (key, &(x, y, mark)) in keys.iter().zip(&places) {
        draw_swatch(root, look, key.swatch, (x, y), swatch)?;
        text::draw(
            root,
            &key.label,
            (x + mark, y),
            &label_font,
            look.hand_marks,
        )?;
    }
    Ok(root.split_vertically(bottom).1)
}

/// For an exported figure (a slide, a report): a strip above its panels
/// with `inputs` (what made the run: the `forcetrack simulate` command),
/// one entry per option so that a long command flows into rows as a legend
/// does, then a key of the overlays shown, `labels[i]` naming slot `i` (on
/// screen the page's own legend names them, outside the canvases). Returns
/// the area left for the panels.
#[inline(never)] // exports only: kept out of the on-screen draw
pub fn export_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    inputs: &str,
    frame: Frame<'_>,
    labels: &[String],
) -> Result<DrawingArea<DB, Shift>, String> {
    // The strip's own background (each panel fills its own area).
    root.fill(&look.theme.background).map_err(failed)?;
    let mut keys: Vec<Key> = Vec::new();
    for word in inputs.split(' ') {
        match keys.last_mut() {
            // A word that is not an option goes with the option before it.
            Some(last) if !word.starts_with("--") => {
                last.label.to_mut().push(' ');
                last.label.to_mut().push_str(word);
            }
            _ => keys.push(Key {
                label: Cow::Owned(word.to_owned()),
                swatch: Swatch::Text,
            }),
        }
    }
    keys.extend(
        frame
            .overlays
            .iter()
            .zip(OVERLAY_STYLES)
            .zip(labels)
            .filter(|((overlay, _), _)| overlay.shown)
            .map(|((_, style), label)| Key {
                label: Cow::Owned(label.clone()),
                swatch: Swatch::Dashed(look.medium(parse_hex(style.colour_for(look.theme)))),
            }),
    );
    header(root, look, "", &keys)
}

fn draw_swatch<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    swatch: Swatch,
    (x, y): (i32, i32),
    width: i32,
) -> Result<(), String> {
    match swatch {
        Swatch::Line(style) => root
            .draw(&PathElement::new(vec![(x, y), (x + width, y)], style))
            .map_err(failed),
        Swatch::Dashed(style) => {
            let dash = width / 3;
            for (from, to) in [(x, x + dash), (x + 2 * dash, x + width)] {
                root.draw(&PathElement::new(vec![(from, y), (to, y)], style))
                    .map_err(failed)?;
            }
            Ok(())
        }
        Swatch::Band(colour) => {
            let half = look.ipx(5.0);
            root.draw(&Rectangle::new(
                [(x, y - half), (x + width, y + half)],
                colour.mix(look.theme.band_alpha * 1.6).filled(),
            ))
            .map_err(failed)
        }
        Swatch::Text => Ok(()),
    }
}

/// Tick and title sizes scale with the theme's text.
fn label_areas(look: Look) -> (u32, u32) {
    let grow = look.theme.label_size / 12.0;
    (look.px(40.0 * grow), look.px(66.0 * grow))
}

/// One panel's chart on `body`: axes with titles and the grid.
fn linear_chart<'a, DB: DrawingBackend>(
    body: &'a DrawingArea<DB, Shift>,
    look: Look,
    y_desc: &str,
    t_end: f64,
    y_range: Range<f64>,
) -> Result<LinearChart<'a, DB>, String> {
    // Sane before plotters sees them: its tick loop misbehaves on a NaN, ∞ or ulps-wide range.
    let y_range = axis_range(y_range);
    let y_format = tick_format(&y_range, Y_TICKS);
    let (x_area, y_area) = label_areas(look);
    let mut chart = ChartBuilder::on(body)
        .margin(look.px(8.0))
        .margin_top(look.px(2.0))
        .margin_right(look.px(16.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(axis_range(0.0..t_end), y_range)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc(y_desc)
        .label_style(look.label_font())
        .axis_desc_style(look.axis_font())
        .axis_style(look.theme.ink.mix(0.8))
        .light_line_style(look.theme.grid)
        .bold_line_style(look.theme.grid_bold)
        .max_light_lines(1)
        .x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .y_label_formatter(&|v| format_tick(*v, y_format))
        .draw()
        .map_err(failed)?;
    Ok(chart)
}

/// Columns available for data, in backend pixels (for decimation).
fn plot_columns<DB: DrawingBackend, CT: CoordTranslate>(plot: &DrawingArea<DB, CT>) -> usize {
    plot.dim_in_pixel().0.max(1) as usize
}

/// Decimates the column `(t, y)` to `area`'s pixel columns (min/max, time
/// order kept) and strokes it in `style`, dashed by `dash` (CSS px; empty:
/// solid), through `dasher`. Where it joins round (the page's canvas) the
/// curve is placed at sub-pixel positions and thinned within 0.1 px: about
/// a thousand vertices a frame instead of two per pixel column and curve
/// (9,241 before), every kink and peak kept. Elsewhere (the SVG and PNG
/// exports) every decimated point is kept.
#[allow(clippy::too_many_arguments)]
fn stroke_curve<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    dasher: &mut D,
    look: Look,
    (t, y): (&[f64], &[f64]),
    style: ShapeStyle,
    dash: &[f64],
    scratch: &mut StrokeScratch,
) -> Result<(), String> {
    stroke_reach_curve(
        root,
        area,
        dasher,
        look,
        (t, y, (y, y)),
        style,
        dash,
        scratch,
    )
}

/// [`stroke_curve`] for rows with their reach between rows (`F_in`'s,
/// [`forcetrack_core::Reach`]; `(y, y)` for none): a spike the rows miss is
/// drawn as well.
#[allow(clippy::too_many_arguments)]
fn stroke_reach_curve<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    dasher: &mut D,
    look: Look,
    (t, y, reach): (&[f64], &[f64], ReachColumns<'_>),
    style: ShapeStyle,
    dash: &[f64],
    scratch: &mut StrokeScratch,
) -> Result<(), String> {
    decimate_reach_into(t, y, reach, plot_columns(area), &mut scratch.points);
    let points = &scratch.points;
    scratch.pixels.clear();
    let path = if dasher.joins_round() {
        // Sub-pixel positions: thinned curves with whole-pixel vertices
        // show facets. plotters' own mapping is linear and floors to whole
        // pixels, so its ends give the exact line.
        let (t, y) = (area.get_x_range(), area.get_y_range());
        let (low, high) = (
            area.map_coordinate(&(t.start, y.start)),
            area.map_coordinate(&(t.end, y.end)),
        );
        let along = |value: f64, range: &Range<f64>, from: i32, to: i32| {
            let span = range.end - range.start;
            let fraction = if span != 0.0 {
                (value - range.start) / span
            } else {
                0.5
            };
            f64::from(from) + fraction * f64::from(to - from)
        };
        scratch.pixels.extend(points.iter().map(|&(time, value)| {
            (
                along(time, &t, low.0, high.0),
                along(value, &y, low.1, high.1),
            )
        }));
        simplify_into(
            &scratch.pixels,
            SIMPLIFY_TOLERANCE_PX,
            &mut scratch.simplify,
            &mut scratch.simplified,
        );
        &scratch.simplified
    } else {
        scratch.pixels.extend(points.iter().map(|point| {
            let (x, y) = area.map_coordinate(point);
            (f64::from(x), f64::from(y))
        }));
        &scratch.pixels
    };
    let RGBAColor(red, green, blue, _) = style.color;
    let pattern: Vec<f64> = dash.iter().map(|l| l * look.scale).collect();
    dasher.stroke(
        root,
        path,
        RGBColor(red, green, blue),
        style.stroke_width,
        &pattern,
    )
}

/// The on/off lengths of the main curves' dashes (F_d, k_e, x_e, ±f_max), CSS px.
const CURVE_DASH: [f64; 2] = [6.0, 4.0];

/// `curves` (values over `t`, style, dash pattern) on the chart's main
/// area, in order (a later curve over an earlier one).
fn stroke_columns<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    chart: &LinearChart<'_, DB>,
    dasher: &mut D,
    look: Look,
    t: &[f64],
    curves: &[(&[f64], ShapeStyle, &[f64])],
    scratch: &mut Scratch,
) -> Result<(), String> {
    for &(values, style, dash) in curves {
        stroke_curve(
            root,
            chart.plotting_area(),
            dasher,
            look,
            (t, values),
            style,
            dash,
            &mut scratch.stroke,
        )?;
    }
    Ok(())
}

/// A dashed horizontal line at `level` across the whole horizon.
fn draw_level<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    chart: &LinearChart<'_, DB>,
    dasher: &mut D,
    look: Look,
    (level, t_end): (f64, f64),
    style: ShapeStyle,
    scratch: &mut Scratch,
) -> Result<(), String> {
    let curve = (&[level, level][..], style, &CURVE_DASH[..]);
    stroke_columns(root, chart, dasher, look, &[0.0, t_end], &[curve], scratch)
}

/// Shades `intervals` of time over the whole height of the plot, each at
/// least one pixel wide.
fn draw_bands<DB: DrawingBackend>(
    chart: &mut LinearChart<'_, DB>,
    look: Look,
    intervals: &[Range<f64>],
    colour: RGBColor,
) -> Result<(), String> {
    let area = chart.plotting_area();
    let (t, y) = (area.get_x_range(), area.get_y_range());
    let pixel = (t.end - t.start) / plot_columns(area) as f64;
    let fill = colour.mix(look.theme.band_alpha).filled();
    chart
        .draw_series(intervals.iter().map(|band| {
            let end = band.end.max(band.start + pixel);
            Rectangle::new([(band.start, y.start), (end, y.end)], fill)
        }))
        .map(drop)
        .map_err(failed)
}

/// Which of an overlay's columns a panel draws.
type OverlayColumn = fn(&Overlay) -> &[f64];

/// The least and the greatest value of each row's interval
/// ([`forcetrack_core::Reach`]'s `low` and `high`).
type ReachColumns<'a> = (&'a [f64], &'a [f64]);

/// The reach of an overlay's column between rows (`F_in`'s).
type OverlayReach = fn(&Overlay) -> ReachColumns<'_>;

/// `result`'s reach of `F_in` between rows, or its rows where it has none (a
/// result made elsewhere than `simulate_into`).
fn f_in_reach(result: &SimResult) -> ReachColumns<'_> {
    let (reach, rows) = (&result.f_in_reach, &result.trace.f_in);
    if reach.len() == rows.len() {
        (&reach.low, &reach.high)
    } else {
        (rows, rows)
    }
}

/// Draws `column` of every shown overlay over the current run, each in its
/// colour and dash, its values passed through `value` (the log axis' map).
fn draw_overlays<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    look: Look,
    frame: Frame<'_>,
    (column, value, reach): (OverlayColumn, &dyn Fn(f64) -> f64, Option<OverlayReach>),
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Result<(), String> {
    let width = look.px(look.theme.medium.max(2.0));
    for (overlay, style) in frame.shown_overlays() {
        scratch.values.clear();
        scratch
            .values
            .extend(column(overlay).iter().map(|&v| value(v)));
        let values = &scratch.values[..];
        stroke_reach_curve(
            root,
            area,
            dasher,
            look,
            (
                &overlay.t,
                values,
                reach.map_or((values, values), |reach| reach(overlay)),
            ),
            parse_hex(style.colour_for(look.theme)).stroke_width(width),
            style.dash,
            &mut scratch.stroke,
        )?;
    }
    Ok(())
}

fn same(value: f64) -> f64 {
    value
}

/// The end of a linear panel: the overlays' `column` over the current run,
/// and where the data went.
fn finish_linear<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    chart: &LinearChart<'_, DB>,
    look: Look,
    frame: Frame<'_>,
    (column, reach): (OverlayColumn, Option<OverlayReach>),
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Drawn {
    let area = chart.plotting_area();
    draw_overlays(
        root,
        area,
        look,
        frame,
        (column, &same, reach),
        scratch,
        dasher,
    )?;
    Ok(area.get_pixel_range())
}

type Drawn = Result<(Range<i32>, Range<i32>), String>;

/// Panel 1: robot position, the online and ideal references, the boundary.
/// Each curve drawn over the one before is thinner, so where they coincide
/// (x on x_r once settled, both on x*_r) every one stays visible.
fn draw_position<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Drawn {
    let theme = look.theme;
    let trace = &frame.result.trace;
    let x_e = frame.params.x_e;
    let (robot, online, ideal) = (
        look.thick(theme.blue),
        look.medium(theme.orange),
        look.thin(theme.green),
    );
    let boundary = look.thin(theme.ink);
    let keys = [
        key("x  robot", robot),
        key("x_r  online reference (28)", online),
        key("x*_r  ideal reference (27)", ideal),
        dashed_key("x_e  tissue boundary", boundary),
    ];
    let body = header(root, look, "Position", &keys)?;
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
    let chart = linear_chart(&body, look, "position (m)", frame.t_end, y_range)?;
    draw_level(
        root,
        &chart,
        dasher,
        look,
        (x_e, frame.t_end),
        boundary,
        scratch,
    )?;
    let curves = [
        (&trace.x[..], robot, &[][..]),
        (&trace.x_r[..], online, &[][..]),
        (&trace.x_r_star[..], ideal, &[][..]),
    ];
    stroke_columns(root, &chart, dasher, look, &trace.t, &curves, scratch)?;
    finish_linear(root, &chart, look, frame, (|o| &o.x, None), scratch, dasher)
}

/// Panel 2: the stiffness estimate converging to the truth, and where the
/// projection of law (22) holds it at a bound.
fn draw_stiffness<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Drawn {
    let theme = look.theme;
    let trace = &frame.result.trace;
    let k_e = frame.params.k_e;
    let (k_min, k_max) = frame.params.k_hat_bounds();
    let mut held = held_intervals(&trace.t, &trace.k_hat, k_min);
    let at_floor = !held.is_empty();
    let at_ceiling = held_intervals(&trace.t, &trace.k_hat, k_max);
    let at_ceiling_any = !at_ceiling.is_empty();
    held.extend(at_ceiling);
    let (estimate, truth) = (look.thick(theme.vermilion), look.thin(theme.ink));
    let mut keys = vec![
        key("k̂_e  estimate, law (22)", estimate),
        dashed_key("k_e  true stiffness", truth),
    ];
    if at_floor || at_ceiling_any {
        let bound = match (at_floor, at_ceiling_any) {
            (true, false) => format!("k̂_e held at its floor {}", short(k_min)),
            (false, true) => format!("k̂_e held at its ceiling {}", short(k_max)),
            _ => "k̂_e held at a bound of its projection".to_owned(),
        };
        keys.push(band_key(bound, theme.warning));
    }
    let body = header(root, look, "Stiffness estimate", &keys)?;
    let y_range = padded_range(
        [&trace.k_hat[..], &[k_e][..]]
            .into_iter()
            .chain(frame.overlay_columns(|o| &o.k_hat)),
    );
    let mut chart = linear_chart(&body, look, "stiffness (N/mⁿ)", frame.t_end, y_range)?;
    draw_bands(&mut chart, look, &held, theme.warning)?;
    let curve = (&trace.k_hat[..], estimate, &[][..]);
    stroke_columns(root, &chart, dasher, look, &trace.t, &[curve], scratch)?;
    draw_level(
        root,
        &chart,
        dasher,
        look,
        (k_e, frame.t_end),
        truth,
        scratch,
    )?;
    finish_linear(
        root,
        &chart,
        look,
        frame,
        (|o| &o.k_hat, None),
        scratch,
        dasher,
    )
}

/// How far the force axis reaches, in multiples of the largest `F_d`, when
/// the run's `|F_in|` is absurd (beyond [`FORCE_RATIO`] × `F_d`): F_d stays
/// readable (about a tenth of the axis or more) and what lies beyond is drawn on
/// the axis's edge.
const FORCE_AXIS_REACH: f64 = 5.0;

/// The force panel's axis: the padded range of `columns` (and 0), or, when
/// `|F_in|` reached `peak_abs_f_in` (N) over [`FORCE_RATIO`] × the largest
/// `F_d` (N) `f_d_peak` and the columns reach beyond ±[`FORCE_AXIS_REACH`]
/// × `f_d_peak`, the padded range of the columns clamped there, with that
/// bound (N): the run is absurd, and `F̂_e` (1e6 N at T_s = 50 ms) would
/// leave `F_d` a flat line on the floor.
fn force_axis(columns: &[&[f64]], f_d_peak: f64, peak_abs_f_in: f64) -> (Range<f64>, Option<f64>) {
    let full = padded_range(columns.iter().copied().chain([&[0.0][..]]));
    let bound = FORCE_AXIS_REACH * f_d_peak;
    let absurd = f_d_peak > 0.0 && peak_abs_f_in > FORCE_RATIO * f_d_peak;
    if !absurd || (full.start >= -bound && full.end <= bound) {
        return (full, None);
    }
    let clamped: Vec<f64> = columns
        .iter()
        .copied()
        .flatten()
        .filter(|v| v.is_finite())
        .map(|v| v.clamp(-bound, bound))
        .chain([0.0])
        .collect();
    (padded_range([&clamped[..]]), Some(bound))
}

/// Panel 3: tissue force, its estimate and the set-point; F̂_e and F_d are
/// drawn over F_e, thinner, since they coincide with it once settled.
fn draw_force<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Drawn {
    let theme = look.theme;
    let trace = &frame.result.trace;
    let (force, estimate, desired) = (
        look.thick(theme.blue),
        look.medium(theme.green),
        look.thin(theme.ink),
    );
    let columns: Vec<&[f64]> = [&trace.f_e[..], &trace.f_e_hat[..], &trace.f_d[..]]
        .into_iter()
        .chain(frame.overlay_columns(|o| &o.f_e))
        .collect();
    let f_d_peak = trace.f_d.iter().copied().fold(0.0, f64::max);
    let (y_range, bound) = force_axis(&columns, f_d_peak, frame.result.metrics.peak_abs_f_in);
    let mut keys = vec![
        key("F_e  tissue force", force),
        key("F̂_e  estimated force", estimate),
        dashed_key("F_d  desired force", desired),
    ];
    if let Some(bound) = bound {
        keys.push(band_key(
            format!(
                "beyond ±{} N ({FORCE_AXIS_REACH} F_d) drawn on the edge",
                short(bound)
            ),
            theme.grid_bold,
        ));
    }
    let body = header(root, look, "Contact force", &keys)?;
    let chart = linear_chart(&body, look, "force (N)", frame.t_end, y_range)?;
    let edge = bound.unwrap_or(f64::INFINITY);
    let on_axis = |v: f64| v.clamp(-edge, edge);
    let (f_e, f_e_hat): (Cow<'_, [f64]>, Cow<'_, [f64]>) = if bound.is_some() {
        let clamped = |column: &[f64]| column.iter().map(|&v| on_axis(v)).collect();
        (
            Cow::Owned(clamped(&trace.f_e)),
            Cow::Owned(clamped(&trace.f_e_hat)),
        )
    } else {
        (
            Cow::Borrowed(&trace.f_e[..]),
            Cow::Borrowed(&trace.f_e_hat[..]),
        )
    };
    let curves = [
        (&f_e[..], force, &[][..]),
        (&f_e_hat[..], estimate, &[][..]),
        (&trace.f_d[..], desired, &CURVE_DASH[..]),
    ];
    stroke_columns(root, &chart, dasher, look, &trace.t, &curves, scratch)?;
    let area = chart.plotting_area();
    draw_overlays(
        root,
        area,
        look,
        frame,
        (|o| &o.f_e, &on_axis, None),
        scratch,
        dasher,
    )?;
    Ok(area.get_pixel_range())
}

/// Panel 4: the actuator force F_in, eq. (6), and the saturation limits
/// ±f_max when set (on the axis when they are within 3× of what F_in
/// reaches; otherwise the legend gives the limit, off scale).
fn draw_actuator<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Drawn {
    let theme = look.theme;
    let trace = &frame.result.trace;
    let (actuator, limit) = (look.thick(theme.blue), look.thin(theme.warning));
    // What F_in reaches: the run's metric (at the integrator's resolution).
    let peak = frame.result.metrics.peak_abs_f_in;
    let f_max = frame.params.implementation.f_max;
    let limit_on_axis = f_max.filter(|&f_max| f_max <= 3.0 * peak.max(f64::MIN_POSITIVE));
    let mut keys = vec![key("F_{in}  actuator force (6)", actuator)];
    match (f_max, limit_on_axis) {
        (Some(_), Some(_)) => keys.push(dashed_key("±f_{max}  saturation", limit)),
        (Some(f_max), None) => keys.push(band_key(
            format!("±f_{{max}} = {} N, off scale", short(f_max)),
            theme.grid_bold,
        )),
        _ => {}
    }
    let body = header(root, look, "Actuator force", &keys)?;
    let bounds = limit_on_axis.map_or([0.0, 0.0], |f_max| [f_max, -f_max]);
    // The reach, not the rows alone: the range holds what F_in did between
    // rows (the strip's peak |F_in|), the overlays' too.
    let (low, high) = f_in_reach(frame.result);
    let y_range = padded_range(
        [low, high, &bounds[..]]
            .into_iter()
            .chain(frame.overlay_columns(|o| &o.f_in_low))
            .chain(frame.overlay_columns(|o| &o.f_in_high)),
    );
    let chart = linear_chart(&body, look, "force (N)", frame.t_end, y_range)?;
    if let Some(f_max) = limit_on_axis {
        for level in [f_max, -f_max] {
            draw_level(
                root,
                &chart,
                dasher,
                look,
                (level, frame.t_end),
                limit,
                scratch,
            )?;
        }
    }
    let curve = (&trace.t[..], &trace.f_in[..], (low, high));
    let area = chart.plotting_area();
    stroke_reach_curve(
        root,
        area,
        dasher,
        look,
        curve,
        actuator,
        &[],
        &mut scratch.stroke,
    )?;
    let overlay_reach: OverlayReach = |o| (&o.f_in_low, &o.f_in_high);
    finish_linear(
        root,
        &chart,
        look,
        frame,
        (|o| &o.f_in, Some(overlay_reach)),
        scratch,
        dasher,
    )
}

/// Panel 5: V on a log axis (left), σ on a linear one (right), and where V
/// rises (outside what eq. (17) proves).
fn draw_energy<DB: DrawingBackend, D: Dasher>(
    root: &DrawingArea<DB, Shift>,
    look: Look,
    frame: Frame<'_>,
    scratch: &mut Scratch,
    dasher: &mut D,
) -> Drawn {
    let theme = look.theme;
    let trace = &frame.result.trace;
    let rises = rising_intervals(&trace.t, &trace.lyapunov, LYAPUNOV_RISE_TOLERANCE);
    let (v_style, sigma_style) = (look.thick(theme.blue), look.medium(theme.orange));

    // The log axis as a linear axis of log₁₀ V with integer decades, so its
    // ticks are whole decades and there are always at least three.
    let Range {
        start: bottom,
        end: top,
    } = decade_axis(
        [&trace.lyapunov[..]]
            .into_iter()
            .chain(frame.overlay_columns(|o| &o.lyapunov)),
        LYAPUNOV_MAX_DECADES,
        LYAPUNOV_MIN_DECADES,
    );
    // The axis is at most LYAPUNOV_MAX_DECADES deep: a V below its floor is
    // drawn on the floor, and the key says so (else it read as V = 10).
    let floor = 10f64.powf(bottom);
    let clipped = [&trace.lyapunov[..]]
        .into_iter()
        .chain(frame.overlay_columns(|o| &o.lyapunov))
        .flatten()
        .any(|&v| v < floor);
    let v_key = if clipped {
        Key {
            label: Cow::Owned(format!(
                "V  Lyapunov (13), left axis; below {} drawn on the axis's floor",
                decade_label(bottom)
            )),
            swatch: Swatch::Line(v_style),
        }
    } else {
        key("V  Lyapunov (13), left axis", v_style)
    };
    let mut keys = vec![v_key, key("σ = M_t ẋ + B_t e, right axis", sigma_style)];
    if !rises.is_empty() {
        keys.push(band_key(
            "V rising: outside what (17) proves",
            theme.warning,
        ));
    }
    let body = header(root, look, "Lyapunov function and sliding variable", &keys)?;
    let sigma_range = axis_range(padded_range([&trace.sigma[..], &[0.0][..]]));
    let t_range = axis_range(0.0..frame.t_end);
    let sigma_format = tick_format(&sigma_range, Y_TICKS);
    let (x_area, y_area) = label_areas(look);
    let mut chart = ChartBuilder::on(&body)
        .margin(look.px(8.0))
        .margin_top(look.px(2.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .right_y_label_area_size(look.px(58.0 * look.theme.label_size / 12.0))
        .build_cartesian_2d(t_range.clone(), bottom..top)
        .map_err(failed)?
        .set_secondary_coord(t_range, sigma_range);
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc("V (N²·s²), log scale")
        .y_labels((top - bottom) as usize + 1)
        .y_label_formatter(&|v| decade_label(*v))
        .label_style(look.label_font())
        .axis_desc_style(look.axis_font())
        .axis_style(look.theme.ink.mix(0.8))
        .light_line_style(look.theme.grid)
        .bold_line_style(look.theme.grid_bold)
        .max_light_lines(0)
        .x_labels(X_TICKS)
        .draw()
        .map_err(failed)?;
    chart
        .configure_secondary_axes()
        .y_desc("σ (N·s)")
        .label_style(look.label_font())
        .axis_desc_style(look.axis_font())
        .axis_style(look.theme.ink.mix(0.8))
        .y_labels(Y_TICKS)
        .y_label_formatter(&|v| format_tick(*v, sigma_format))
        .draw()
        .map_err(failed)?;

    let columns = plot_columns(chart.plotting_area());
    let pixel = frame.t_end / columns as f64;
    let band = theme.warning.mix(theme.band_alpha).filled();
    chart
        .draw_series(rises.iter().map(|rise| {
            Rectangle::new(
                [
                    (rise.start, bottom),
                    (rise.end.max(rise.start + pixel), top),
                ],
                band,
            )
        }))
        .map_err(failed)?;
    // V can reach 0 exactly (or below the shown decades): pin it to the floor.
    let floor = 10f64.powf(bottom);
    scratch.values.clear();
    scratch
        .values
        .extend(trace.lyapunov.iter().map(|&v| v.max(floor).log10()));
    stroke_curve(
        root,
        chart.plotting_area(),
        dasher,
        look,
        (&trace.t, &scratch.values),
        v_style,
        &[],
        &mut scratch.stroke,
    )?;
    stroke_curve(
        root,
        chart.secondary_plotting_area(),
        dasher,
        look,
        (&trace.t, &trace.sigma),
        sigma_style,
        &[],
        &mut scratch.stroke,
    )?;
    let area = chart.plotting_area();
    draw_overlays(
        root,
        area,
        look,
        frame,
        (|o| &o.lyapunov, &|v| v.max(floor).log10(), None),
        scratch,
        dasher,
    )?;
    Ok(area.get_pixel_range())
}

/// A number for a legend: four significant digits, no trailing zeros.
fn short(value: f64) -> String {
    let text = format!("{value:.4}");
    if value.abs() >= 1e5 || (value != 0.0 && value.abs() < 1e-3) {
        format!("{value:.3e}")
    } else {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_follow_the_pattern_along_the_path_and_across_its_corners() {
        // 30 px along, then 30 down: an 8-on 4-off pattern.
        let path = [(0.0, 0.0), (30.0, 0.0), (30.0, 30.0)];
        let pieces = dashes(&path, &[8.0, 4.0]);
        let lengths: Vec<f64> = pieces
            .iter()
            .map(|piece| {
                piece
                    .windows(2)
                    .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
                    .sum()
            })
            .collect();
        // 0–8, 12–20, 24–32 (the corner inside it), 36–44, 48–56.
        assert_eq!(pieces.len(), 5, "{pieces:?}");
        for length in &lengths {
            assert!((length - 8.0).abs() < 1e-9, "{lengths:?}");
        }
        assert_eq!(pieces[2], vec![(24.0, 0.0), (30.0, 0.0), (30.0, 2.0)]);
        assert_eq!(dashes(&path, &[0.0, 0.0]), vec![path.to_vec()]);
        assert!(dashes(&path[..1], &[1.0, 1.0]).is_empty());
    }

    #[test]
    fn the_force_axis_keeps_f_d_readable_when_f_in_is_absurd() {
        // T_s = 50 ms: F̂_e reaches 1.26e6 N and F_in 2e5 N for F_d = 1 N.
        let (f_e, f_e_hat, f_d) = ([0.0, 23.4, 0.5], [-1.45e5, 1.26e6, 0.8], [1.0; 3]);
        let columns = [&f_e[..], &f_e_hat[..], &f_d[..]];
        let (range, bound) = force_axis(&columns, 1.0, 2.05e5);
        assert_eq!(bound, Some(FORCE_AXIS_REACH));
        assert!(range.start >= -1.15 * FORCE_AXIS_REACH && range.end <= 1.15 * FORCE_AXIS_REACH);
        // F_d about a tenth of the axis or more (the range is padded by 6 %).
        assert!(1.0 / (range.end - range.start) >= 0.085, "{range:?}");
        // The same columns with a plausible F_in keep their whole range, as
        // does an absurd F_in whose forces stay within reach (F_d = 1000 N).
        assert_eq!(
            force_axis(&columns, 1.0, 50.0),
            (
                padded_range(columns.iter().copied().chain([&[0.0][..]])),
                None
            )
        );
        let hard = [&[0.0, 594.0][..], &[-364.0, 594.0][..], &[1000.0; 2][..]];
        assert_eq!(force_axis(&hard, 1000.0, 9.8e5).1, None);
    }

    #[test]
    fn panels_are_found_by_name() {
        for panel in Panel::ALL {
            assert_eq!(Panel::named(panel.name()).unwrap(), panel);
        }
        let error = Panel::named("velocity").unwrap_err();
        assert!(
            error.contains("\"velocity\"") && error.contains("actuator"),
            "{error}"
        );
    }

    #[test]
    fn legend_numbers_are_short() {
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(100.0), "100");
        assert_eq!(short(2.5e6), "2.500e6");
        assert_eq!(short(1.0e-4), "1.000e-4");
    }
}
