//! Figures to files: any [`Drawable`] rendered to PNG (with the bundled font) or SVG,
//! chosen by the output's extension, drawn in memory and written atomically
//! ([`pipeline`]); map figures ([`map`]: [`render_map`], [`PathOverlay`]), with their
//! [`layout`], [`legend`] placement and [`style`].

pub mod layout;
pub mod legend;
pub mod map;
pub mod pipeline;
pub mod style;

pub use map::{render_map, PathOverlay};
pub use pipeline::{render_figure, Drawable, RenderError, ALLOWED_EXTENSIONS};
