//! The bundled font: DejaVu Sans (`assets/DejaVuSans.ttf`, license in
//! `assets/DejaVuSans.LICENSE`), compiled into the binary and registered with plotters'
//! `ab_glyph` text support as the `"sans-serif"` family.
//!
//! plotters is built without its `ttf` feature, so it never looks for system fonts and the
//! binary links neither fontconfig nor freetype: figures render the same on a fresh machine
//! with no fonts installed. Every figure-drawing function calls [`register_fonts`] first;
//! it is cheap after the first call.
//!
//! plotters 0.3.7 measures text with the registered font correctly but, when rasterising it
//! into a bitmap, drops each glyph's side bearing and rounds the pen position down, so
//! letters sit unevenly ("len gth"). [`TextBackend`] wraps a pixel backend and draws text
//! itself with `ab_glyph` (sub-pixel pen positions, kerning, bearings); every other call
//! goes straight to the wrapped backend. Vector backends (SVG) keep text as text and need
//! no wrapper.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, VPos};
use plotters::style::{register_font, FontStyle};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use std::sync::OnceLock;

/// The font family every figure uses for its text; the only one registered.
pub const FONT_FAMILY: &str = "sans-serif";

/// The bytes of `assets/DejaVuSans.ttf`.
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The bundled font could not be parsed (a broken build, never a user error).
#[derive(Debug, thiserror::Error)]
#[error("the bundled font DejaVuSans.ttf could not be parsed")]
pub struct FontError {
    _priv: (),
}

/// Registers the bundled font as [`FONT_FAMILY`] (normal style; plotters falls back to it
/// for bold and italic). Runs once per process; later calls return the first call's result.
pub fn register_fonts() -> Result<(), FontError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| register_font(FONT_FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok {
        Ok(())
    } else {
        Err(FontError { _priv: () })
    }
}

/// The bundled font, parsed once.
fn font() -> Result<&'static FontRef<'static>, FontError> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).ok())
        .as_ref()
        .ok_or(FontError { _priv: () })
}

/// A pixel backend whose text is drawn with the bundled font by `ab_glyph` directly
/// (see the module documentation). All text is set in DejaVu Sans, whatever family the
/// style names; size, colour, anchor and rotation are honoured.
pub struct TextBackend<DB> {
    inner: DB,
    font: &'static FontRef<'static>,
}

impl<DB: DrawingBackend> TextBackend<DB> {
    pub fn new(inner: DB) -> Result<Self, FontError> {
        Ok(Self {
            inner,
            font: font()?,
        })
    }

    /// Lays `text` out at pixel height `size` (ascent to descent, as plotters sizes
    /// fonts): calls `glyph(x, y, coverage)` for every covered pixel relative to the
    /// top-left of the text's box, and returns the box's (width, height).
    fn layout(&self, text: &str, size: f64, mut glyph: impl FnMut(i32, i32, f32)) -> (f32, f32) {
        let font = self.font.as_scaled(PxScale::from(size as f32));
        let ascent = font.ascent();
        let mut pen = 0.0f32;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += font.kern(p, id);
            }
            prev = Some(id);
            let g = id.with_scale_and_position(font.scale(), point(pen, ascent));
            pen += font.h_advance(id);
            if let Some(outline) = self.font.outline_glyph(g) {
                let b = outline.px_bounds();
                let (bx, by) = (b.min.x as i32, b.min.y as i32);
                outline.draw(|x, y, c| glyph(bx + x as i32, by + y as i32, c));
            }
        }
        (pen, ascent - font.descent())
    }
}

impl<DB: DrawingBackend> DrawingBackend for TextBackend<DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let (w, h) = self.layout(text, style.size(), |_, _, _| {});
        Ok((w.ceil() as u32, h.ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let mut pixels = Vec::new();
        let (w, h) = self.layout(text, style.size(), |x, y, c| {
            if c > 0.0 {
                pixels.push((x, y, c));
            }
        });
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Center => -(w / 2.0).round() as i32,
            HPos::Right => -w.round() as i32,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -(h / 2.0).round() as i32,
            VPos::Bottom => -h.round() as i32,
        };
        let trans = style.transform();
        let (bw, bh) = self.inner.get_size();
        for (x, y, c) in pixels {
            let (x, y) = trans.transform(x + dx, y + dy);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && y >= 0 && (x as u32) < bw && (y as u32) < bh {
                let alpha = color.alpha * f64::from(c.min(1.0));
                self.inner.draw_pixel(
                    (x, y),
                    BackendColor {
                        alpha,
                        rgb: color.rgb,
                    },
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::style::IntoFont;

    #[test]
    fn registration_is_idempotent_and_gives_the_family_real_metrics() {
        register_fonts().unwrap();
        register_fonts().unwrap();
        let font = (FONT_FAMILY, 20).into_font();
        let (w_narrow, _) = font.box_size("iiii").unwrap();
        let (w_wide, h) = font.box_size("WWWW").unwrap();
        // A proportional font: "W" is far wider than "i".
        assert!(w_wide > 2 * w_narrow, "{w_wide} vs {w_narrow}");
        assert!(h > 0);
    }
}
