//! `proppack render FILE -o pack.png`: a picture of a pack like the paper's
//! Figure 10.
//!
//! A software renderer: orthographic projection along a chosen view, each
//! sphere splatted pixel by pixel into a depth buffer (so the cost is the
//! number of pixels the spheres cover, not spheres times pixels), Lambert
//! shading with ambient light and a faint highlight, the box's edges drawn
//! thin around the spheres, and supersampling for smooth edges. Spheres are drawn
//! nearest first, so most hidden pixels fail the depth test before being
//! shaded. The output depends only on the pack and the flags.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use proppack_core::{Packing, Rule};

use crate::canvas::{self, Canvas, Rgb, WHITE};
use crate::errors::{CliError, stdout_error};
use crate::input::PackFile;
use crate::values;

/// The largest image side in pixels.
const MAX_SIDE_PX: u64 = 16_384;
/// The most samples (pixels times supersampling squared) rendered at once:
/// 7 bytes a sample, so 1.9 GB.
const MAX_SAMPLES: usize = 1 << 28;
/// Image width when neither size is given.
const DEFAULT_WIDTH_PX: usize = 1200;

/// `proppack render`: draw a pack file as a PNG picture.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pack: PackFile,
    /// The PNG file to write [default: FILE with the extension .png].
    #[arg(short, long, value_name = "FILE.png")]
    out: Option<PathBuf>,
    /// Image width in pixels [default: 1200, or from --height-px and the view's aspect].
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = values::count(1, MAX_SIDE_PX))]
    width_px: Option<u64>,
    /// Image height in pixels [default: from the width and the view's aspect].
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = values::count(1, MAX_SIDE_PX))]
    height_px: Option<u64>,
    /// Colour by height (z, the deposition direction; viridis from the lowest
    /// to the highest centre) or by placement rule (corner red, edge orange,
    /// floor fill yellow, seed layer brown, three spheres blue, two spheres
    /// and a wall teal, one sphere and two walls green, one sphere and a wall
    /// purple, imported grey).
    #[arg(long, visible_alias = "colour", value_enum, default_value_t = ColorBy::Height)]
    color: ColorBy,
    /// The view: along x (the fracture face: y right, z up), along y (x right,
    /// z up), along z (from the top: x right, y up), or iso (from the +x, -y,
    /// +z corner).
    #[arg(long, value_enum, default_value_t = View::Iso)]
    view: View,
    /// Samples per pixel along each axis, for smooth edges (lowered for very
    /// large images to bound memory).
    #[arg(long, value_name = "N", default_value_t = 2, allow_hyphen_values = true, value_parser = values::count(1, 4))]
    supersample: u64,
}

/// How spheres are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorBy {
    /// By centre z, with the viridis colormap.
    Height,
    /// By the rule that placed each sphere.
    Rule,
}

/// Where the camera looks from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum View {
    /// From +x: the fracture face, y to the right, z up.
    X,
    /// From -y: x to the right, z up.
    Y,
    /// From +z, looking down: x to the right, y up.
    Z,
    /// From the (+x, -y, +z) diagonal, z up.
    Iso,
}

/// What to draw and how big.
#[derive(Debug, Clone, Copy)]
pub struct RenderOptions {
    /// Image width in pixels (`None`: from the height and the aspect, or 1200).
    pub width: Option<usize>,
    /// Image height in pixels (`None`: from the width and the aspect).
    pub height: Option<usize>,
    /// The view.
    pub view: View,
    /// The colouring.
    pub color: ColorBy,
    /// Samples per pixel along each axis.
    pub supersample: usize,
}

/// Runs `proppack render`.
///
/// # Errors
/// An unreadable pack or an unwritable image.
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let out = args.out.clone().unwrap_or_else(|| args.pack.file.with_extension("png"));
    canvas::check_png_path(&out, "out")?;
    let (pack, _) = args.pack.read()?;
    let start = Instant::now();
    let options = RenderOptions {
        width: args.width_px.map(values::to_usize),
        height: args.height_px.map(values::to_usize),
        view: args.view,
        color: args.color,
        supersample: values::to_usize(args.supersample),
    };
    let image = render(&pack, &options);
    image.write_png(&out)?;
    writeln!(
        std::io::stdout().lock(),
        "wrote {} ({} x {} px, {} spheres, {:.2} s)",
        out.display(),
        image.width,
        image.height,
        pack.len(),
        start.elapsed().as_secs_f64()
    )
    .map_err(|e| stdout_error(&e))?;
    Ok(ExitCode::SUCCESS)
}

/// A 3D vector as an array.
type V3 = [f64; 3];

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// An orthographic camera: screen right, screen up, and the direction
/// towards the viewer (a right-handed frame).
struct Camera {
    right: V3,
    up: V3,
    toward: V3,
}

impl Camera {
    fn of(view: View) -> Camera {
        let (toward, up_hint) = match view {
            View::X => ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            View::Y => ([0.0, -1.0, 0.0], [0.0, 0.0, 1.0]),
            View::Z => ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
            View::Iso => (normalize([1.0, -1.0, 1.0]), [0.0, 0.0, 1.0]),
        };
        let right = normalize(cross(up_hint, toward));
        let up = cross(toward, right);
        Camera { right, up, toward }
    }

    /// Screen coordinates (right, up) and depth (larger: nearer).
    fn project(&self, p: V3) -> V3 {
        [dot(p, self.right), dot(p, self.up), dot(p, self.toward)]
    }
}

/// The viridis colormap at `t` in `[0, 1]` (a polynomial fit of matplotlib's
/// table, within about 1 % of it).
pub fn viridis(t: f64) -> Rgb {
    const C: [V3; 7] = [
        [0.277_727_327_223_417_7, 0.005_407_344_544_966_578, 0.334_099_805_335_306_1],
        [0.105_093_043_108_577_4, 1.404_613_529_898_575, 1.384_590_162_594_685],
        [-0.330_861_828_725_556_3, 0.214_847_559_468_213, 0.095_095_163_028_236_59],
        [-4.634_230_498_983_486, -5.799_100_973_351_585, -19.332_440_956_279_87],
        [6.228_269_936_347_081, 14.179_933_366_805_09, 56.690_552_600_681_05],
        [4.776_384_997_670_288, -13.745_145_377_746_01, -65.353_032_633_372_34],
        [-5.435_455_855_934_631, 4.645_852_612_178_535, 26.312_435_249_583_2],
    ];
    let t = t.clamp(0.0, 1.0);
    let mut out = [0_u8; 3];
    for (channel, o) in out.iter_mut().enumerate() {
        let v = C.iter().rev().fold(0.0, |acc, c| acc * t + c[channel]);
        *o = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    }
    out
}

/// The categorical colour of a placement rule (Tableau 10).
pub fn rule_color(rule: Rule) -> Rgb {
    match rule {
        Rule::Corner => [0xE1, 0x57, 0x59],
        Rule::Edge => [0xF2, 0x8E, 0x2B],
        Rule::FloorFill => [0xED, 0xC9, 0x48],
        Rule::SeedLayer => [0x9C, 0x75, 0x5F],
        Rule::ThreeSpheres => [0x4E, 0x79, 0xA7],
        Rule::TwoSpheresWall => [0x76, 0xB7, 0xB2],
        Rule::SphereTwoWalls => [0x59, 0xA1, 0x4F],
        Rule::SphereWall => [0xB0, 0x7A, 0xA1],
        Rule::Imported => [0xBA, 0xB0, 0xAC],
    }
}

const AMBIENT: f64 = 0.28;
const HIGHLIGHT: f64 = 0.22;
const BOX_EDGE: Rgb = [80, 80, 80];

/// Lambert shading with ambient light and a faint Blinn-Phong highlight.
struct Shading {
    /// Direction towards the light, in camera space (from the upper left, in front).
    light: V3,
    /// Halfway between the light and the viewer.
    halfway: V3,
}

impl Shading {
    fn new() -> Self {
        let light = normalize([-0.6, 0.8, 0.86]);
        let halfway = normalize([light[0], light[1], light[2] + 1.0]);
        Self { light, halfway }
    }

    /// The colour of a surface point with unit normal `n` (camera space).
    fn shade(&self, base: Rgb, n: V3) -> Rgb {
        let diffuse = dot(n, self.light).max(0.0);
        let light = AMBIENT + (1.0 - AMBIENT) * diffuse;
        let highlight = HIGHLIGHT * dot(n, self.halfway).max(0.0).powi(40) * 255.0;
        base.map(|c| (f64::from(c) * light + highlight).round().min(255.0) as u8)
    }
}

/// The image size for a scene `du` wide and `dv` tall on screen.
fn image_size(options: &RenderOptions, du: f64, dv: f64) -> (usize, usize) {
    let aspect = if du > 0.0 && dv > 0.0 { dv / du } else { 1.0 };
    let side = |x: f64| (x.round() as usize).clamp(16, MAX_SIDE_PX as usize);
    match (options.width, options.height) {
        (Some(w), Some(h)) => (w, h),
        (Some(w), None) => (w, side(w as f64 * aspect)),
        (None, Some(h)) => (side(h as f64 / aspect), h),
        (None, None) => {
            let w = DEFAULT_WIDTH_PX;
            let h = side(w as f64 * aspect);
            // Tall scenes: keep the height reasonable and narrow the image.
            if h > 1600 { (side(1600.0 / aspect), 1600) } else { (w, h) }
        }
    }
}

/// Renders a pack.
pub fn render(pack: &Packing, options: &RenderOptions) -> Canvas {
    let camera = Camera::of(options.view);
    let size = pack.fracture.size();
    // The box, grown to hold spheres that poke out of it.
    let mut lo = [0.0_f64; 3];
    let mut hi = size;
    let finite: Vec<usize> =
        (0..pack.len()).filter(|&i| pack.centers[i].is_finite() && pack.radii[i].is_finite()).collect();
    for &i in &finite {
        let (c, r) = (pack.centers[i].to_array(), pack.radii[i]);
        for a in 0..3 {
            lo[a] = lo[a].min(c[a] - r);
            hi[a] = hi[a].max(c[a] + r);
        }
    }
    let corners: Vec<V3> = (0..8)
        .map(|k| [0, 1, 2].map(|a| if k >> a & 1 == 1 { hi[a] } else { lo[a] }))
        .map(|p| camera.project(p))
        .collect();
    let u0 = corners.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let u1 = corners.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    let v0 = corners.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let v1 = corners.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let (width, height) = image_size(options, u1 - u0, v1 - v0);

    let mut ss = options.supersample.max(1);
    while ss > 1 && width * height * ss * ss > MAX_SAMPLES {
        ss -= 1;
    }
    let (sw, sh) = (width * ss, height * ss);
    let margin = 0.04;
    let scale = ((sw as f64 * (1.0 - 2.0 * margin)) / (u1 - u0)).min((sh as f64 * (1.0 - 2.0 * margin)) / (v1 - v0));
    let scale = if scale.is_finite() && scale > 0.0 { scale } else { 1.0 };
    // Centre the scene on the image.
    let ox = 0.5 * (sw as f64 - scale * (u1 - u0));
    let oy = 0.5 * (sh as f64 - scale * (v1 - v0));
    let to_screen = |p: V3| -> V3 { [(p[0] - u0) * scale + ox, (v1 - p[1]) * scale + oy, p[2]] };

    let mut depth = vec![f32::NEG_INFINITY; sw * sh];
    let mut color = vec![WHITE; sw * sh];

    // Colours.
    let (zmin, zmax) = finite
        .iter()
        .map(|&i| pack.centers[i].z)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| (a.min(z), b.max(z)));
    let base = |i: usize| match options.color {
        ColorBy::Height => viridis(if zmax > zmin { (pack.centers[i].z - zmin) / (zmax - zmin) } else { 0.5 }),
        ColorBy::Rule => rule_color(pack.rules[i]),
    };

    // Depths relative to the scene's middle keep f32 precise.
    let mid = camera.project([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])])[2];
    // Spheres tile by tile (so that the buffers stay in cache), nearest
    // first within a tile (so that hidden samples fail the depth test early).
    // The order changes only the speed: the depth test decides what shows.
    let r_max = finite.iter().map(|&i| pack.radii[i]).fold(0.0, f64::max);
    let tile = (8.0 * r_max * scale).max(64.0);
    let mut order: Vec<(u64, f64, usize, V3)> = finite
        .iter()
        .map(|&i| {
            let p = to_screen(camera.project(pack.centers[i].to_array()));
            let cell = |v: f64| (v / tile).floor().clamp(0.0, f64::from(u32::MAX)) as u64;
            ((cell(p[1]) << 32) | cell(p[0]), p[2], i, p)
        })
        .collect();
    order.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)).then(a.2.cmp(&b.2)));

    let shading = Shading::new();
    for &(_, w, i, p) in &order {
        let r = pack.radii[i];
        let rp = r * scale;
        let colour = base(i);
        let (px, py) = (p[0], p[1]);
        if rp < 0.75 {
            // Smaller than a sample: one flat sample, so that the sphere shows.
            let (x, y) = (px.floor(), py.floor());
            if x >= 0.0 && y >= 0.0 && (x as usize) < sw && (y as usize) < sh {
                let k = y as usize * sw + x as usize;
                let d = (w + r - mid) as f32;
                if d > depth[k] {
                    depth[k] = d;
                    color[k] = shading.shade(colour, [0.0, 0.0, 1.0]);
                }
            }
            continue;
        }
        // No point of the sphere is nearer than its front: a sample already
        // nearer hides it without the square root.
        let front = (w + r - mid) as f32;
        let y0 = (py - rp).floor().max(0.0) as usize;
        let y1 = ((py + rp).ceil().max(0.0) as usize).min(sh);
        for y in y0..y1 {
            let dy = (py - (y as f64 + 0.5)) / rp;
            let rest = 1.0 - dy * dy;
            if rest <= 0.0 {
                continue;
            }
            let half = rest.sqrt() * rp;
            let x0 = (px - half - 0.5).ceil().max(0.0) as usize;
            let x1 = ((px + half - 0.5).floor() + 1.0).max(0.0) as usize;
            let row = y * sw;
            for x in x0..x1.min(sw) {
                let k = row + x;
                if front <= depth[k] {
                    continue;
                }
                let dx = ((x as f64 + 0.5) - px) / rp;
                let q = dx * dx + dy * dy;
                if q >= 1.0 {
                    continue;
                }
                let nz = (1.0 - q).sqrt();
                let d = (w + r * nz - mid) as f32;
                if d > depth[k] {
                    depth[k] = d;
                    color[k] = shading.shade(colour, [dx, dy, nz]);
                }
            }
        }
    }

    // The box edges, where no sphere is drawn: an outline of the box that
    // never crosses the spheres.
    let thickness = ss as i64;
    for a in 0..8_usize {
        for axis in 0..3 {
            if a >> axis & 1 == 1 {
                continue;
            }
            let b = a | 1 << axis;
            let corner = |k: usize| [0, 1, 2].map(|c| if k >> c & 1 == 1 { size[c] } else { 0.0 });
            let (pa, pb) = (to_screen(camera.project(corner(a))), to_screen(camera.project(corner(b))));
            let steps = ((pb[0] - pa[0]).abs().max((pb[1] - pa[1]).abs()) * 2.0).ceil() as usize + 1;
            for s in 0..=steps {
                let t = s as f64 / steps as f64;
                let (x, y) = (pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]));
                let (cx, cy) =
                    ((x - 0.5 * thickness as f64).round() as i64, (y - 0.5 * thickness as f64).round() as i64);
                for yy in cy..cy + thickness {
                    for xx in cx..cx + thickness {
                        if xx < 0 || yy < 0 || xx as usize >= sw || yy as usize >= sh {
                            continue;
                        }
                        let k = yy as usize * sw + xx as usize;
                        if depth[k] == f32::NEG_INFINITY {
                            color[k] = BOX_EDGE;
                        }
                    }
                }
            }
        }
    }

    // Down to the output size: the mean of each ss x ss block.
    let mut image = Canvas::new(width, height, WHITE);
    let samples = (ss * ss) as u32;
    let half = samples / 2;
    for y in 0..height {
        for x in 0..width {
            let mut sum = [0_u32; 3];
            for sy in 0..ss {
                let row = (y * ss + sy) * sw + x * ss;
                for c in &color[row..row + ss] {
                    for (s, &v) in sum.iter_mut().zip(c) {
                        *s += u32::from(v);
                    }
                }
            }
            image.pixels[y * width + x] = sum.map(|s| ((s + half) / samples) as u8);
        }
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;
    use proppack_core::{Fracture, math::point};

    #[test]
    fn viridis_matches_matplotlib_at_its_ends_and_middle() {
        // matplotlib's viridis: #440154, #21918c, #fde725.
        for (t, want) in [(0.0, [0x44, 0x01, 0x54]), (0.5, [0x21, 0x91, 0x8c]), (1.0, [0xfd, 0xe7, 0x25])] {
            let got = viridis(t);
            for (g, w) in got.iter().zip(want) {
                assert!((i32::from(*g) - w).abs() <= 5, "t = {t}: {got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn cameras_are_right_handed() {
        for view in [View::X, View::Y, View::Z, View::Iso] {
            let c = Camera::of(view);
            let t = cross(c.right, c.up);
            assert!(t.iter().zip(c.toward).all(|(a, b)| (a - b).abs() < 1e-12));
        }
    }

    #[test]
    fn a_sphere_is_drawn_in_the_middle_and_rendering_is_deterministic() {
        let pack = Packing::from_arrays(Fracture::new(2.0, 2.0, 2.0), vec![point(1.0, 1.0, 1.0)], vec![0.5]).unwrap();
        let options =
            RenderOptions { width: Some(64), height: Some(48), view: View::Z, color: ColorBy::Rule, supersample: 2 };
        let image = render(&pack, &options);
        assert_eq!((image.width, image.height), (64, 48));
        let centre = image.pixels[24 * 64 + 32];
        assert_ne!(centre, WHITE);
        assert_eq!(image.pixels[0], WHITE);
        assert_eq!(render(&pack, &options), image);
    }
}
