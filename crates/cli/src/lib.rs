//! rlpath: the command-line front end of the project, as a library so that its pieces are
//! testable on their own.
//!
//! - [`fonts`]: the bundled DejaVu Sans font, registered once with plotters
//!   ([`fonts::register_fonts`]) so figures render text without system fonts.
//! - [`render`]: map figures ([`render::render_map`]): obstacles, clearance outlines, start,
//!   goal and [`render::PathOverlay`] paths, as PNG or SVG, written atomically; errors are
//!   [`render::RenderError`]; [`render::render_figure`] renders any [`render::Drawable`].
//! - [`curves`]: a run's learning curves (return and steps per episode, evaluations).

pub mod curves;
pub mod fonts;
pub mod render;
