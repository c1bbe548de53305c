//! The figure pipeline: a [`Drawable`] drawn in memory on plotters' bitmap (with the
//! bundled font) or SVG backend, chosen by the output's extension, then written atomically
//! (a temporary file in the same directory, then a rename), so a failed or interrupted
//! render never leaves a half-written figure behind.

use std::{io, path::Path, path::PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, DrawingBackend, IntoDrawingArea, SVGBackend};

use crate::fonts::{register_fonts, FontError, TextBackend};

/// The file extensions [`render_figure`] accepts, matched case-insensitively.
pub const ALLOWED_EXTENSIONS: [&str; 2] = ["png", "svg"];

/// Why a figure could not be rendered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The output's extension names no supported format.
    #[error(
        "cannot render to {}: unsupported file extension (expected .png or .svg)",
        path.display()
    )]
    UnsupportedExtension { path: PathBuf },
    /// An animation's extension names no supported format.
    #[error(
        "cannot animate to {}: unsupported file extension (expected .gif or .svg)",
        path.display()
    )]
    UnsupportedAnimation { path: PathBuf },
    /// An overlay point is not finite or lies outside the world.
    #[error(
        "overlay `{label}`: point {index} ({x}, {y}) is not a finite point inside the world \
         [0, {width}] x [0, {height}]"
    )]
    InvalidPoint {
        label: String,
        index: usize,
        x: f64,
        y: f64,
        width: f64,
        height: f64,
    },
    /// Creating, writing or renaming the output (or its temporary file) failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// plotters failed while drawing.
    #[error("cannot draw the figure for {}: {message}", path.display())]
    Draw { path: PathBuf, message: String },
    /// The PNG encoder failed.
    #[error("cannot encode {} as PNG: {source}", path.display())]
    Encode {
        path: PathBuf,
        #[source]
        source: png::EncodingError,
    },
    #[error(transparent)]
    Font(#[from] FontError),
}

/// A figure that can draw itself on any plotters backend.
pub trait Drawable {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Renders `figure` at `size` pixels to `out` (.png with the bundled font, or .svg), in
/// memory first and then written atomically.
pub fn render_figure(
    figure: &impl Drawable,
    size: (u32, u32),
    out: &Path,
) -> Result<(), RenderError> {
    let format = Format::of(out)?;
    register_fonts()?;
    let draw_err = |message: String| RenderError::Draw {
        path: out.to_path_buf(),
        message,
    };
    let bytes = match format {
        Format::Png => {
            let rgb = draw_rgb(figure, size).map_err(draw_err)?;
            encode_png(&rgb, size).map_err(|source| RenderError::Encode {
                path: out.to_path_buf(),
                source,
            })?
        }
        Format::Svg => draw_svg(figure, size).map_err(draw_err)?.into_bytes(),
    };
    write_atomically(out, &bytes)
}

/// `figure` drawn in memory as RGB pixels (the bundled font registered first by the
/// caller).
pub(crate) fn draw_rgb(figure: &impl Drawable, size: (u32, u32)) -> Result<Vec<u8>, String> {
    let (w, h) = size;
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let backend = TextBackend::new(BitMapBackend::with_buffer(&mut rgb, size))
            .map_err(|e| e.to_string())?;
        let root = backend.into_drawing_area();
        figure.draw_on(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(rgb)
}

/// `figure` drawn as an SVG document.
pub(crate) fn draw_svg(figure: &impl Drawable, size: (u32, u32)) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        figure.draw_on(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
    Png,
    Svg,
}

impl Format {
    pub(crate) fn of(path: &Path) -> Result<Self, RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(RenderError::UnsupportedExtension {
                path: path.to_path_buf(),
            }),
        }
    }
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(bytes)
}

pub(crate) fn write_atomically(out: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    rlpath_core::write_atomic(out, bytes).map_err(|source| RenderError::Io {
        path: out.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_follow_the_extension_case_insensitively() {
        assert_eq!(Format::of(Path::new("a/b.PNG")).unwrap(), Format::Png);
        assert_eq!(Format::of(Path::new("b.Svg")).unwrap(), Format::Svg);
        for ext in ALLOWED_EXTENSIONS {
            assert!(
                Format::of(&Path::new("f").with_extension(ext)).is_ok(),
                "{ext}"
            );
        }
        for bad in ["b.jpg", "b", "b.png.txt", "dir/"] {
            assert!(Format::of(Path::new(bad)).is_err(), "{bad}");
        }
    }
}
