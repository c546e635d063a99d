//! Text: Noto Sans (embedded from the `ttf-noto-sans` crate) rasterised with
//! `ab_glyph` into a coverage bitmap, then blended onto the canvas, optionally
//! rotated by 90° for vertical axis labels.

use ab_glyph::{point, Font, FontRef, GlyphId, PxScale, ScaleFont};

use crate::raster::{Canvas, Rgb};
use crate::PlotError;

/// Regular and bold faces.
pub struct Fonts {
    regular: FontRef<'static>,
    bold: FontRef<'static>,
}

/// Which face to use.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Face {
    Regular,
    Bold,
}

/// A text style: face and pixel size.
#[derive(Clone, Copy, Debug)]
pub struct TextStyle {
    pub face: Face,
    pub size: f32,
}

/// Horizontal anchor of a text box.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum HAlign {
    Left,
    Center,
    Right,
}

/// Vertical anchor of a text box.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum VAlign {
    Top,
    Center,
    Bottom,
}

/// Rasterised text: coverage, `w × h`, the box spans ascent to descent.
pub struct TextBitmap {
    pub w: i32,
    pub h: i32,
    cov: Vec<f32>,
}

impl Fonts {
    pub fn load() -> Result<Fonts, PlotError> {
        let regular = FontRef::try_from_slice(ttf_noto_sans::REGULAR)
            .map_err(|_| PlotError::Font("embedded Noto Sans Regular"))?;
        let bold =
            FontRef::try_from_slice(ttf_noto_sans::BOLD).map_err(|_| PlotError::Font("embedded Noto Sans Bold"))?;
        Ok(Fonts { regular, bold })
    }

    fn font(&self, face: Face) -> &FontRef<'static> {
        match face {
            Face::Regular => &self.regular,
            Face::Bold => &self.bold,
        }
    }

    /// Height of a line box (ascent − descent), rounded up to whole pixels.
    pub fn line_height(&self, st: TextStyle) -> i32 {
        let sf = self.font(st.face).as_scaled(PxScale::from(st.size));
        (sf.ascent().ceil() - sf.descent()).ceil() as i32
    }

    fn glyph_ids(&self, st: TextStyle, text: &str) -> Vec<GlyphId> {
        let font = self.font(st.face);
        text.chars()
            .filter(|c| !c.is_control())
            .map(|c| font.glyph_id(c))
            .collect()
    }

    /// Advance width of `text` in pixels.
    pub fn width(&self, st: TextStyle, text: &str) -> f32 {
        let sf = self.font(st.face).as_scaled(PxScale::from(st.size));
        let mut x = 0.0;
        let mut prev: Option<GlyphId> = None;
        for id in self.glyph_ids(st, text) {
            if let Some(p) = prev {
                x += sf.kern(p, id);
            }
            x += sf.h_advance(id);
            prev = Some(id);
        }
        x
    }

    /// `text`, shortened with an ellipsis if wider than `max_w` pixels.
    pub fn fit(&self, st: TextStyle, text: &str, max_w: f32) -> String {
        if self.width(st, text) <= max_w {
            return text.to_string();
        }
        // Even the narrowest glyphs are wider than a fifth of the size, so
        // longer prefixes can never fit; this bounds the work below.
        let max_chars = (max_w / (st.size * 0.2)).max(0.0) as usize + 1;
        let mut chars: Vec<char> = text.chars().take(max_chars).collect();
        while !chars.is_empty() {
            chars.pop();
            let s: String = chars.iter().collect::<String>().trim_end().to_string() + "…";
            if self.width(st, &s) <= max_w {
                return s;
            }
        }
        String::new()
    }

    /// Rasterises one line of text.
    pub fn render(&self, st: TextStyle, text: &str) -> TextBitmap {
        let font = self.font(st.face);
        let scale = PxScale::from(st.size);
        let sf = font.as_scaled(scale);
        let baseline = sf.ascent().ceil();
        let w = (self.width(st, text).ceil() as i32 + 2).max(1);
        let h = self.line_height(st).max(1);
        let mut cov = vec![0.0f32; (w * h) as usize];
        let mut x = 1.0f32;
        let mut prev: Option<GlyphId> = None;
        for id in self.glyph_ids(st, text) {
            if let Some(p) = prev {
                x += sf.kern(p, id);
            }
            let g = id.with_scale_and_position(scale, point(x, baseline));
            x += sf.h_advance(id);
            prev = Some(id);
            if let Some(og) = font.outline_glyph(g) {
                let b = og.px_bounds();
                let (bx, by) = (b.min.x as i32, b.min.y as i32);
                og.draw(|gx, gy, c| {
                    let px = bx + gx as i32;
                    let py = by + gy as i32;
                    if px >= 0 && py >= 0 && px < w && py < h {
                        let cell = &mut cov[(py * w + px) as usize];
                        *cell = (*cell + c).min(1.0);
                    }
                });
            }
        }
        TextBitmap { w, h, cov }
    }

    /// Draws `text` anchored at `(x, y)`.  With `vertical` the text reads
    /// bottom-to-top (rotated 90° counter-clockwise); the anchors then refer
    /// to the rotated box.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &self,
        canvas: &mut Canvas,
        st: TextStyle,
        text: &str,
        x: i32,
        y: i32,
        ha: HAlign,
        va: VAlign,
        color: Rgb,
        vertical: bool,
    ) {
        if text.is_empty() {
            return;
        }
        let bm = self.render(st, text);
        let (bw, bh) = if vertical { (bm.h, bm.w) } else { (bm.w, bm.h) };
        let x0 = match ha {
            HAlign::Left => x,
            HAlign::Center => x - bw / 2,
            HAlign::Right => x - bw,
        };
        let y0 = match va {
            VAlign::Top => y,
            VAlign::Center => y - bh / 2,
            VAlign::Bottom => y - bh,
        };
        for j in 0..bm.h {
            for i in 0..bm.w {
                let c = bm.cov[(j * bm.w + i) as usize];
                if c <= 0.0 {
                    continue;
                }
                // Slight gamma lift keeps thin strokes of small text crisp.
                let a = c.powf(0.8);
                if vertical {
                    canvas.blend(x0 + j, y0 + (bm.w - 1 - i), color, a);
                } else {
                    canvas.blend(x0 + i, y0 + j, color, a);
                }
            }
        }
    }
}
