//! Figures to files: any [`Drawable`] rendered to PNG (with the bundled font) or SVG,
//! chosen by the output's extension, drawn in memory and written atomically
//! ([`pipeline`]); map figures ([`map`]: [`render_map`], [`PathOverlay`]), with their
//! [`layout`], [`legend`] placement and [`style`]; episodes step by step ([`animate`]:
//! [`render_animation`], GIF or SVG, movers included, drawn by [`movers`]).

pub mod animate;
pub mod layout;
pub mod legend;
pub mod map;
pub mod markup;
pub mod movers;
pub mod pipeline;
pub mod style;

pub use animate::{render_animation, render_frame_rgb};
pub use map::{render_map, render_map_shaded, Instant, PathOverlay, Shading};
pub use markup::escape;
pub use pipeline::{render_figure, Drawable, RenderError, ALLOWED_EXTENSIONS};
pub use style::SENSED_COLOR;
