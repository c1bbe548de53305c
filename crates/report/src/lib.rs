//! rlpath-report: figures and reports, drawn from what runs and experiments wrote (never
//! from a live trainer).
//!
//! - [`fonts`]: the bundled DejaVu Sans font, registered once with plotters
//!   ([`fonts::register_fonts`]) so figures render text without system fonts.
//! - [`render`]: the figure pipeline ([`render::render_figure`] of any
//!   [`render::Drawable`], PNG or SVG, written atomically; [`render::RenderError`]) and
//!   map figures ([`render::render_map`]: obstacles, clearance outlines, start, goal and
//!   [`render::PathOverlay`] paths).
//! - [`curves`]: a run's learning curves (return and steps per episode, evaluations).
//! - [`figures`]: a comparison's figures over seeds (reward, steps, success, greedy paths).
//! - [`generate()`]: a results directory's table, figures and self-contained `report.html`;
//!   [`select`]: which runs it covers; [`html`]: the page; [`ReportError`].

pub mod curves;
pub mod error;
pub mod figures;
pub mod fonts;
pub mod generate;
pub mod html;
pub mod render;
pub mod select;

pub use error::ReportError;
pub use generate::{file_stem, generate, Report, REPORT_HTML};
pub use html::FigureFile;
