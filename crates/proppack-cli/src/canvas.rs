//! An 8-bit RGB image in memory, a few drawing primitives for charts, and
//! its PNG encoding (shared by `render` and `analyze --plot`).

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::errors::CliError;
use crate::font;

/// An sRGB colour.
pub type Rgb = [u8; 3];

/// White.
pub const WHITE: Rgb = [255, 255, 255];

/// An RGB image, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Canvas {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `width * height` pixels, row by row.
    pub pixels: Vec<Rgb>,
}

impl Canvas {
    /// A canvas filled with `background`.
    pub fn new(width: usize, height: usize, background: Rgb) -> Self {
        Self { width, height, pixels: vec![background; width * height] }
    }

    /// Sets a pixel; coordinates outside the canvas are ignored.
    pub fn set(&mut self, x: i64, y: i64, color: Rgb) {
        self.blend(x, y, color, 1.0);
    }

    /// Mixes `color` into a pixel with weight `alpha` in `[0, 1]`.
    pub fn blend(&mut self, x: i64, y: i64, color: Rgb, alpha: f64) {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return;
        }
        let p = &mut self.pixels[y as usize * self.width + x as usize];
        let a = alpha.clamp(0.0, 1.0);
        for (c, &new) in p.iter_mut().zip(&color) {
            *c = (f64::from(*c) * (1.0 - a) + f64::from(new) * a).round() as u8;
        }
    }

    /// Fills the rectangle `[x0, x1) x [y0, y1)`.
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, color: Rgb) {
        for y in y0..y1 {
            for x in x0..x1 {
                self.set(x, y, color);
            }
        }
    }

    /// An anti-aliased line of the given width (pixels) from `(x0, y0)` to
    /// `(x1, y1)`, pixel centres at half-integers.
    pub fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), width: f64, color: Rgb) {
        let half = 0.5 * width;
        let (lx, hx) = (x0.min(x1) - half - 1.0, x0.max(x1) + half + 1.0);
        let (ly, hy) = (y0.min(y1) - half - 1.0, y0.max(y1) + half + 1.0);
        let (dx, dy) = (x1 - x0, y1 - y0);
        let len2 = dx * dx + dy * dy;
        for y in ly.floor() as i64..=hy.ceil() as i64 {
            for x in lx.floor() as i64..=hx.ceil() as i64 {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let t = if len2 > 0.0 { (((px - x0) * dx + (py - y0) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let (ex, ey) = (px - (x0 + t * dx), py - (y0 + t * dy));
                let distance = (ex * ex + ey * ey).sqrt();
                let coverage = (half + 0.5 - distance).clamp(0.0, 1.0);
                if coverage > 0.0 {
                    self.blend(x, y, color, coverage);
                }
            }
        }
    }

    /// Draws `text` with its top-left corner at `(x, y)`, each font pixel a
    /// `scale` x `scale` square. Returns the width drawn.
    pub fn text(&mut self, x: i64, y: i64, text: &str, scale: i64, color: Rgb) -> i64 {
        let mut pen = x;
        for ch in text.chars() {
            let glyph = font::glyph(ch);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..font::WIDTH {
                    if bits & (1 << (font::WIDTH - 1 - col)) != 0 {
                        let (gx, gy) = (pen + col as i64 * scale, y + row as i64 * scale);
                        self.fill_rect(gx, gy, gx + scale, gy + scale, color);
                    }
                }
            }
            pen += font::ADVANCE as i64 * scale;
        }
        pen - x
    }

    /// The width of `text` drawn at `scale`.
    pub fn text_width(text: &str, scale: i64) -> i64 {
        text.chars().count() as i64 * font::ADVANCE as i64 * scale
    }

    /// Writes the canvas as an 8-bit RGB PNG.
    ///
    /// # Errors
    /// A file that cannot be created or written.
    pub fn write_png(&self, path: &Path) -> Result<(), CliError> {
        let fail = |e: &dyn std::fmt::Display| CliError::Other(format!("{}: {e}", path.display()));
        let (Ok(w), Ok(h)) = (u32::try_from(self.width), u32::try_from(self.height)) else {
            return Err(CliError::Other(format!("{}: image too large", path.display())));
        };
        let file = File::create(path).map_err(|e| fail(&e))?;
        let mut encoder = png::Encoder::new(BufWriter::new(file), w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // fdeflate: several times faster than the default for a few per cent more bytes.
        encoder.set_compression(png::Compression::Fast);
        let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
        let data: Vec<u8> = self.pixels.iter().flatten().copied().collect();
        writer.write_image_data(&data).map_err(|e| fail(&e))?;
        writer.finish().map_err(|e| fail(&e))
    }
}

/// Checks, before any work, that `path` names a PNG file in an existing folder.
///
/// # Errors
/// Another extension, or a missing folder.
pub fn check_png_path(path: &Path, flag: &str) -> Result<(), CliError> {
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(CliError::invalid(flag, path.display().to_string(), "must be a .png file"));
    }
    crate::input::check_folder(path)
}
