//! `analyze --plot FILE.png`: the exact porosity profiles along x, y and z
//! as a line chart, one panel per axis, with the bulk and whole-pack
//! porosities as dashed lines. Drawn with the CLI's own canvas and 5 x 7
//! font, so it needs no plotting library (the Python side uses matplotlib).

use std::path::Path;

use proppack_core::analysis::{Profile, Report};

use crate::canvas::{Canvas, Rgb, WHITE};
use crate::errors::CliError;

const WIDTH: i64 = 1000;
const PANEL_HEIGHT: i64 = 300;
const TOP: i64 = 44;
const LEFT: i64 = 90;
const RIGHT: i64 = 30;
/// Space under each panel's plot area for the tick labels and axis name.
const BELOW: i64 = 62;
const FONT_SCALE: i64 = 2;

const INK: Rgb = [40, 40, 40];
const GRID: Rgb = [225, 225, 225];
const PROFILE: Rgb = [0x1f, 0x77, 0xb4];
const BULK: Rgb = [0xff, 0x7f, 0x0e];
const PACK: Rgb = [0x7f, 0x7f, 0x7f];

/// Draws the three profiles of `report` to `path`; `unit` labels the axes.
///
/// # Errors
/// A file that cannot be written.
pub fn plot_profiles(report: &Report, unit: &str, path: &Path) -> Result<(), CliError> {
    let profiles = [(&report.profiles.x, "x"), (&report.profiles.y, "y"), (&report.profiles.z, "z")];
    let height = TOP + profiles.len() as i64 * (PANEL_HEIGHT + BELOW);
    let mut canvas = Canvas::new(WIDTH as usize, height as usize, WHITE);

    // Legend.
    let mut x = LEFT;
    let legend_y = 14;
    let mut item = |canvas: &mut Canvas, color: Rgb, dashed: bool, label: &str| {
        let mid = legend_y as f64 + 7.0;
        if dashed {
            dashed_line(canvas, (x as f64, mid), (x as f64 + 36.0, mid), color);
        } else {
            canvas.line((x as f64, mid), (x as f64 + 36.0, mid), 2.0, color);
        }
        x += 44;
        x += canvas.text(x, legend_y, label, FONT_SCALE, INK) + 30;
    };
    item(&mut canvas, PROFILE, false, "porosity profile");
    if let Some(b) = report.porosity.bulk {
        item(&mut canvas, BULK, true, &format!("bulk {b:.4}"));
    }
    if let Some(p) = report.porosity.pack {
        item(&mut canvas, PACK, true, &format!("pack {p:.4}"));
    }

    for (k, (profile, axis)) in profiles.into_iter().enumerate() {
        let top = TOP + k as i64 * (PANEL_HEIGHT + BELOW);
        panel(&mut canvas, profile, &format!("{axis} ({unit})"), top, report);
    }
    canvas.write_png(path)
}

/// One panel: frame, grid, ticks, the profile and the reference lines.
fn panel(canvas: &mut Canvas, profile: &Profile, label: &str, top: i64, report: &Report) {
    let (x0, x1) = (LEFT as f64, (WIDTH - RIGHT) as f64);
    let (y0, y1) = (top as f64, (top + PANEL_HEIGHT) as f64);
    let lo = profile.edges.first().copied().unwrap_or(0.0);
    let hi = profile.edges.last().copied().unwrap_or(1.0);
    let span = if hi > lo { hi - lo } else { 1.0 };
    let sx = |v: f64| x0 + (v - lo) / span * (x1 - x0);
    let sy = |p: f64| y1 - p.clamp(0.0, 1.0) * (y1 - y0);
    let char_h = (crate::font::HEIGHT as i64) * FONT_SCALE;

    // Porosity grid and labels: 0 to 1 by 0.2.
    for i in 0..=5 {
        let p = f64::from(i) * 0.2;
        let y = sy(p);
        canvas.line((x0, y), (x1, y), 1.0, GRID);
        let text = format!("{p:.1}");
        let w = Canvas::text_width(&text, FONT_SCALE);
        canvas.text(LEFT - 10 - w, y.round() as i64 - char_h / 2, &text, FONT_SCALE, INK);
    }
    // Position ticks.
    let (ticks, decimals) = nice_ticks(lo, hi);
    for t in ticks {
        let x = sx(t);
        canvas.line((x, y0), (x, y1), 1.0, GRID);
        canvas.line((x, y1), (x, y1 + 6.0), 1.5, INK);
        let text = format!("{t:.decimals$}");
        let w = Canvas::text_width(&text, FONT_SCALE);
        canvas.text(x.round() as i64 - w / 2, top + PANEL_HEIGHT + 10, &text, FONT_SCALE, INK);
    }
    let w = Canvas::text_width(label, FONT_SCALE);
    canvas.text(((x0 + x1) * 0.5) as i64 - w / 2, top + PANEL_HEIGHT + 14 + char_h, label, FONT_SCALE, INK);
    canvas.text(LEFT + 8, top + 6, "porosity", FONT_SCALE, INK);

    // Reference lines, then the profile on top.
    if let Some(b) = report.porosity.bulk {
        dashed_line(canvas, (x0, sy(b)), (x1, sy(b)), BULK);
    }
    if let Some(p) = report.porosity.pack {
        dashed_line(canvas, (x0, sy(p)), (x1, sy(p)), PACK);
    }
    let points: Vec<(f64, f64)> =
        profile.centers.iter().zip(&profile.porosity).map(|(&c, &p)| (sx(c), sy(p))).collect();
    for pair in points.windows(2) {
        canvas.line(pair[0], pair[1], 2.0, PROFILE);
    }
    // Frame.
    for (a, b) in [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))] {
        canvas.line(a, b, 1.5, INK);
    }
}

/// A dashed horizontal or sloped line.
fn dashed_line(canvas: &mut Canvas, a: (f64, f64), b: (f64, f64), color: Rgb) {
    let length = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let (dash, gap) = (10.0, 6.0);
    let mut s = 0.0;
    while s < length {
        let e = (s + dash).min(length);
        let at = |t: f64| (a.0 + (b.0 - a.0) * t / length, a.1 + (b.1 - a.1) * t / length);
        canvas.line(at(s), at(e), 2.0, color);
        s += dash + gap;
    }
}

/// Round tick positions covering `[lo, hi]` (about six), and the decimals to print them with.
fn nice_ticks(lo: f64, hi: f64) -> (Vec<f64>, usize) {
    if hi <= lo || !(hi - lo).is_finite() {
        return (vec![lo], 2);
    }
    let raw = (hi - lo) / 6.0;
    let magnitude = 10_f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * magnitude).find(|&s| s >= raw).unwrap_or(10.0 * magnitude);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    ((first..=last).map(|k| k as f64 * step).collect(), decimals)
}

#[cfg(test)]
mod tests {
    use super::nice_ticks;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (t, d) = nice_ticks(0.0, 5.0);
        assert_eq!(t, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(d, 0);
        let (t, d) = nice_ticks(0.0, 0.6);
        assert_eq!(t.len(), 7);
        assert_eq!(d, 1);
        let (t, _) = nice_ticks(0.0, 20.0);
        assert_eq!(t, vec![0.0, 5.0, 10.0, 15.0, 20.0]);
    }
}
