//! [`Canvas`]: a drawing backend that letters text itself, in the bundled font, and passes
//! every other shape to the backend it wraps (a PNG or GIF bitmap).
//!
//! The drawing crate's own text support either loads system fonts or places glyphs without
//! their side bearings (letters of a word drift apart or overlap); here each glyph is placed at
//! its pen position from the font's advances and kerning, and rasterised with coverage-based
//! anti-aliasing. A text style's size is its em size in pixels (as in CSS). Rotated styles
//! (vertical axis labels) are drawn by rotating each pixel about the anchor. Costs: laying out
//! a label touches each glyph once; rasterising is proportional to the pixels the glyphs cover.

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont, point};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use super::PlotError;

/// The bundled font file (Noto Sans Regular, SIL Open Font License 1.1).
const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/NotoSans-Regular.ttf");

/// A backend `B` whose text is drawn in the bundled font.
pub struct Canvas<B> {
    inner: B,
    font: FontRef<'static>,
}

impl<B: DrawingBackend> Canvas<B> {
    /// Wrap `inner`.
    ///
    /// ```
    /// use plotters::prelude::*;
    /// let mut pixels = vec![255u8; 120 * 40 * 3];
    /// let canvas = bolt::plot::Canvas::new(BitMapBackend::with_buffer(&mut pixels, (120, 40)))?;
    /// let area = canvas.into_drawing_area();
    /// area.draw(&Text::new("n = 12", (4, 4), (bolt::plot::FONT, 20)))?;
    /// area.present()?;
    /// # drop(area);
    /// assert!(pixels.iter().any(|&c| c < 100)); // the letters are dark
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(inner: B) -> Result<Self, PlotError> {
        let font = FontRef::try_from_slice(FONT_BYTES).map_err(|_| PlotError::Font)?;
        Ok(Canvas { inner, font })
    }

    /// The scale that makes an em `size` pixels tall.
    fn scale(&self, size: f64) -> PxScale {
        let em = self.font.units_per_em().unwrap_or(1000.0);
        PxScale::from(size as f32 * self.font.height_unscaled() / em)
    }

    /// Pen positions of the glyphs of `text` and the size of its box (baseline at `ascent`).
    fn layout(&self, text: &str, size: f64) -> (Vec<(GlyphId, f32)>, f32, f32) {
        let font = self.font.as_scaled(self.scale(size));
        let mut caret = 0.0f32;
        let mut prev: Option<GlyphId> = None;
        let mut glyphs = Vec::with_capacity(text.len());
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                caret += font.kern(p, id);
            }
            glyphs.push((id, caret));
            caret += font.h_advance(id);
            prev = Some(id);
        }
        (glyphs, caret, font.ascent() - font.descent())
    }
}

impl<B: DrawingBackend> DrawingBackend for Canvas<B> {
    type ErrorType = B::ErrorType;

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
        let (_, w, h) = self.layout(text, style.size());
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
        let (glyphs, w, h) = self.layout(text, style.size());
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -w / 2.0,
            HPos::Right => -w,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.0,
            VPos::Center => -h / 2.0,
            VPos::Bottom => -h,
        };
        let scale = self.scale(style.size());
        let ascent = self.font.as_scaled(scale).ascent();
        let transform = style.transform();
        let (width, height) = self.get_size();
        let mut ink = Vec::new();
        for (id, x) in glyphs {
            let glyph = id.with_scale_and_position(scale, point(x + dx, ascent + dy));
            let Some(outline) = self.font.outline_glyph(glyph) else {
                continue; // a space
            };
            let bounds = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                if coverage > 0.0 {
                    let x = bounds.min.x as i32 + gx as i32;
                    let y = bounds.min.y as i32 + gy as i32;
                    ink.push((transform.transform(x, y), coverage));
                }
            });
        }
        for ((x, y), coverage) in ink {
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && y >= 0 && (x as u32) < width && (y as u32) < height {
                let alpha = color.alpha * f64::from(coverage.min(1.0));
                self.inner
                    .draw_pixel((x, y), BackendColor { alpha, ..color })?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    use super::*;

    /// Columns of `buf` (width `w`, RGB) that hold a dark pixel.
    fn inked_columns(buf: &[u8], w: usize) -> Vec<bool> {
        let mut cols = vec![false; w];
        for (i, p) in buf.chunks(3).enumerate() {
            if p.iter().all(|&c| c < 128) {
                cols[i % w] = true;
            }
        }
        cols
    }

    fn draw(text: &str, size: u32, (w, h): (u32, u32)) -> Vec<u8> {
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let canvas = Canvas::new(BitMapBackend::with_buffer(&mut buf, (w, h))).unwrap();
            let area = canvas.into_drawing_area();
            area.draw(&Text::new(text, (10, 10), (super::super::FONT, size)))
                .unwrap();
            area.present().unwrap();
        }
        buf
    }

    #[test]
    fn a_glyph_starts_at_its_left_side_bearing() {
        // At an em of 200 px, the side bearing of `m` in the font's metrics is over 8 px: the
        // ink must start that far right of the pen, as the font designer spaced it.
        let font = FontRef::try_from_slice(FONT_BYTES).unwrap();
        let mut pixel = [0u8; 3];
        let canvas = Canvas::new(BitMapBackend::with_buffer(&mut pixel, (1, 1))).unwrap();
        let scaled = font.as_scaled(canvas.scale(200.0));
        let lsb = scaled.h_side_bearing(font.glyph_id('m'));
        assert!(lsb > 8.0, "{lsb}");
        let cols = inked_columns(&draw("m", 200, (400, 300)), 400);
        let first = cols.iter().position(|&b| b).unwrap() as f32;
        assert!(
            (first - (10.0 + lsb)).abs() <= 2.0,
            "ink at {first}, pen 10 + {lsb}"
        );
    }

    #[test]
    fn a_word_is_as_wide_as_its_measured_box() {
        let mut pixel = [0u8; 3];
        let canvas = Canvas::new(BitMapBackend::with_buffer(&mut pixel, (1, 1))).unwrap();
        let style = TextStyle::from((super::super::FONT, 24).into_font());
        let (w1, _) = canvas.estimate_text_size("m", &style).unwrap();
        let (w3, _) = canvas.estimate_text_size("mmm", &style).unwrap();
        assert!((3 * w1).abs_diff(w3) <= 2, "{w1} {w3}");
        // Three letters, three runs of ink, each an advance after the last.
        let one = inked_columns(&draw("m", 24, (200, 40)), 200);
        let three = inked_columns(&draw("mmm", 24, (200, 40)), 200);
        let last = |c: &[bool]| c.iter().rposition(|&b| b).unwrap();
        let advance = (last(&three) - last(&one)) as f64 / 2.0;
        assert!((advance - f64::from(w1)).abs() <= 1.5, "{advance} vs {w1}");
        let runs = three.windows(2).filter(|p| !p[0] && p[1]).count();
        assert_eq!(runs, 3);
    }

    #[test]
    fn vertical_text_is_taller_than_wide() {
        let (w, h) = (60u32, 200u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let canvas = Canvas::new(BitMapBackend::with_buffer(&mut buf, (w, h))).unwrap();
            let area = canvas.into_drawing_area();
            let style = TextStyle::from((super::super::FONT, 20).into_font())
                .transform(FontTransform::Rotate270);
            area.draw(&Text::new("seconds", (20, 180), style)).unwrap();
            area.present().unwrap();
        }
        let dark: Vec<(usize, usize)> = buf
            .chunks(3)
            .enumerate()
            .filter(|(_, p)| p.iter().all(|&c| c < 128))
            .map(|(i, _)| (i % w as usize, i / w as usize))
            .collect();
        let xs = dark.iter().map(|p| p.0);
        let ys = dark.iter().map(|p| p.1);
        let x_span = xs.clone().max().unwrap() - xs.min().unwrap();
        let y_span = ys.clone().max().unwrap() - ys.min().unwrap();
        assert!(y_span > 3 * x_span, "{x_span} × {y_span}");
    }
}
