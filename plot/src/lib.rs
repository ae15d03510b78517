//! # forcetrack-plot
//!
//! The panels of a run — position, stiffness estimate, contact force,
//! actuator force, Lyapunov function with σ — drawn with plotters on any
//! `DrawingBackend`: the page draws them on its canvases (`forcetrack-web`),
//! `forcetrack plot` into SVG or PNG files ([`export`]), from the same code.
//!
//! - [`draw_panel`] draws one [`Panel`] of a [`Frame`] (a run, its inputs,
//!   the overlays of other runs) in a [`Look`] (a [`Theme`] at a device
//!   pixel ratio) and returns its [`PlotArea`] (for a time cursor over it).
//! - Legends sit above the data, never over a curve; labels write
//!   subscripts as the page does ([`text`]: `F_d` is F with a lowered d).
//! - [`marks`]: where a run leaves what the proof covers (V rising, k̂_e at a
//!   projection bound), shaded in the panels.
//! - Overlays' dashes go through a [`Dasher`]: the canvas strokes them with
//!   `setLineDash` (one path), other backends with [`SegmentDasher`].

pub mod marks;
mod panels;
pub mod series;
pub mod style;
pub mod text;

pub mod export;

pub use panels::{
    dashes, draw_panel, export_header, Dasher, Frame, Overlay, Panel, PlotArea, Scratch,
    SegmentDasher,
};
pub use style::{Look, OverlayStyle, Theme, OVERLAY_SLOTS, OVERLAY_STYLES};
