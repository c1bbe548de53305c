//! rlpath: the command-line front end of the project, as a library so that its pieces are
//! testable on their own.
//!
//! - [`fonts`]: the bundled DejaVu Sans font, registered once with plotters
//!   ([`fonts::register_fonts`]) so figures render text without system fonts.
//! - [`render`]: map figures ([`render::render_map`]): obstacles, clearance outlines, start,
//!   goal and [`render::PathOverlay`] paths, as PNG or SVG, written atomically; errors are
//!   [`render::RenderError`]; [`render::render_figure`] renders any [`render::Drawable`].
//! - [`curves`]: a run's learning curves (return and steps per episode, evaluations).
//! - [`figures`]: a comparison's figures over seeds (reward, steps, success, greedy paths).
//! - [`report`]: a results directory's table, figures and self-contained `report.html`
//!   ([`report::generate`]), and its manifest `compare.json`.
//! - [`interrupt`]: stopping cleanly on SIGINT / SIGTERM (exit status 130 / 143).

pub mod curves;
pub mod figures;
pub mod fonts;
pub mod interrupt;
pub mod render;
pub mod report;
