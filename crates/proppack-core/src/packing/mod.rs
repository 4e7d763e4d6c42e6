//! The simulation: the paper's bottom layer, then the upper layers, each
//! sphere at the lowest valid position.
//!
//! Internally every length is divided by the particle diameter, so the
//! tolerances are plain numbers and a scene scaled by any factor gives the
//! same pack scaled by that factor (up to the rounding of the division).

mod bottom;
mod candidates;
mod deposit;
pub(crate) mod grid;

use std::ops::ControlFlow;
use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::Error;
use crate::geometry::PLACEMENT_TOLERANCE;
use crate::math::{Point, Real};
use crate::pack::{Packing, Rule, StopReason, Summary, Supports, Wall, solid_fraction};
use crate::scene::{self, Options, Scene, TopRule};
use grid::{Entry, Grid};

/// How far a simulation has come, for progress bars and interruption.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Spheres placed so far.
    pub placed: usize,
    /// Estimated total when the box is full (never below `placed`).
    pub estimated_total: usize,
}

/// How often (in placed spheres) the progress observer is called. At the
/// speeds measured here that is every few milliseconds, so an interruption
/// is seen well within the half second users expect.
pub const PROGRESS_INTERVAL: usize = 1024;

/// Builds a packing of `scene` with `options`.
///
/// # Errors
/// Any invalid parameter (see [`Error`]), before anything is allocated.
///
/// # Example
/// ```
/// use proppack_core::{simulate, check, Options, Scene};
/// let pack = simulate(&Scene::new(3.0, 3.0, 3.0, 0.6), &Options::with_seed(1)).unwrap();
/// assert!(pack.len() > 50);
/// check(&pack).unwrap();
/// ```
pub fn simulate(scene: &Scene, options: &Options) -> Result<Packing, Error> {
    simulate_with(scene, options, |_| ControlFlow::Continue(()))
}

/// [`simulate`], calling `observer` every [`PROGRESS_INTERVAL`] spheres and
/// at the end. When the observer breaks, the simulation stops and returns
/// the spheres placed so far, with [`StopReason::Interrupted`].
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with(
    scene: &Scene,
    options: &Options,
    mut observer: impl FnMut(Progress) -> ControlFlow<()>,
) -> Result<Packing, Error> {
    let start = Instant::now();
    let estimate = scene::validate(scene, options)?;
    let unit = scene.diameter;
    let size = scene.fracture.size().map(|s| s / unit);
    let radius = 0.5;
    let top = match options.top {
        TopRule::Contained => size[2] - radius,
        TopRule::CentreInside => size[2],
    };
    let max_count = options.max_particles.unwrap_or(usize::MAX);
    let mut engine = Engine {
        unit,
        size,
        radius,
        top,
        max_count,
        estimated_total: (estimate.ceil() as usize).min(max_count),
        centers: Vec::with_capacity(reserve(estimate, max_count)),
        radii: Vec::with_capacity(reserve(estimate, max_count)),
        rules: Vec::with_capacity(reserve(estimate, max_count)),
        supports: Vec::with_capacity(reserve(estimate, max_count)),
        // Cells of two diameters: a neighbour query (reach up to 2 d) visits 27 cells.
        grid: Grid::new(size, 2.0),
        stop: None,
        observer: &mut observer,
        neighbours: Vec::new(),
        caps: Vec::new(),
        containers: Vec::new(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let seed_dependent = engine.lay_bottom(&options.bottom, &mut rng)?;
    let bottom_count = engine.len();
    if engine.stop.is_none() {
        engine.deposit();
    }
    let stop = engine.stop.unwrap_or(StopReason::Full);
    let count = engine.len();
    // The run is over either way; a break here has nothing left to stop.
    let _ = (engine.observer)(Progress { placed: count, estimated_total: count });
    let centers: Vec<Point> = engine.centers.iter().map(|&c| c * unit).collect();
    let radii: Vec<Real> = engine.radii.iter().map(|&r| r * unit).collect();
    let fracture = scene.fracture;
    let summary = Summary {
        count,
        bottom_count,
        solid_fraction: solid_fraction(&fracture, &radii),
        elapsed_seconds: start.elapsed().as_secs_f64(),
        seed: options.seed,
        seed_dependent,
        stop,
    };
    Ok(Packing { fracture, centers, radii, rules: engine.rules, supports: engine.supports, top: options.top, summary })
}

/// Capacity to reserve: the estimate with a margin, so vectors rarely double.
fn reserve(estimate: Real, max_count: usize) -> usize {
    ((estimate * 1.05) as usize + 64).min(max_count)
}

/// A side wall as the packer sees it, for the current sphere radius.
#[derive(Debug, Clone, Copy)]
struct Plane {
    wall: Wall,
    axis: usize,
    /// The centre coordinate along `axis` of a sphere touching the wall.
    value: Real,
    /// Unit normal into the box.
    normal: Point,
}

/// A neighbour of the sphere whose candidates are being made, in that sphere's frame.
#[derive(Debug, Clone, Copy)]
struct Near {
    /// Centre relative to the sphere.
    rel: Point,
    /// `|rel|^2`.
    rr: Real,
    radius: Real,
    id: u32,
}

/// The state of one simulation, in units of the particle diameter.
struct Engine<'o> {
    /// The caller's length of one internal unit (the particle diameter).
    unit: Real,
    size: [Real; 3],
    /// Radius of the spheres being placed.
    radius: Real,
    /// Highest allowed centre z.
    top: Real,
    max_count: usize,
    estimated_total: usize,
    centers: Vec<Point>,
    radii: Vec<Real>,
    rules: Vec<Rule>,
    supports: Vec<Supports>,
    grid: Grid,
    stop: Option<StopReason>,
    observer: &'o mut dyn FnMut(Progress) -> ControlFlow<()>,
    /// Scratch buffer for neighbour lists.
    neighbours: Vec<Near>,
    /// Scratch buffer for the neighbours' caps (axis, cos, sin).
    caps: Vec<(Point, Real, Real)>,
    /// Scratch buffer for the caps large enough to hide others.
    containers: Vec<(Point, Real, Real)>,
}

impl Engine<'_> {
    fn len(&self) -> usize {
        self.centers.len()
    }

    /// Adds a sphere; records why the simulation must stop, if it must.
    fn place(&mut self, center: Point, radius: Real, rule: Rule, supports: Supports) {
        let id = self.len() as u32;
        self.centers.push(center);
        self.radii.push(radius);
        self.rules.push(rule);
        self.supports.push(supports);
        self.grid.insert(Entry { center, radius, id });
        let placed = self.len();
        if placed >= self.max_count {
            self.stop = Some(StopReason::MaxParticles);
        } else if placed % PROGRESS_INTERVAL == 0 {
            let estimated_total = self.estimated_total.max(placed);
            if (self.observer)(Progress { placed, estimated_total }).is_break() {
                self.stop = Some(StopReason::Interrupted);
            }
        }
    }

    /// The four side walls for spheres of radius `r`.
    fn side_walls(&self, r: Real) -> [Plane; 4] {
        Wall::SIDES.map(|wall| {
            let axis = wall.axis();
            let value = if wall.is_max() { self.size[axis] - r } else { r };
            Plane { wall, axis, value, normal: wall.inward_normal() }
        })
    }

    /// Whether a sphere of radius `r` at `c` lies inside the box sideways and
    /// above the floor (within the placement tolerance).
    fn inside_sideways(&self, c: Point, r: Real) -> bool {
        let t = PLACEMENT_TOLERANCE;
        c.x >= r - t && c.x <= self.size[0] - r + t && c.y >= r - t && c.y <= self.size[1] - r + t && c.z >= r - t
    }

    /// Fills `self.neighbours` with every sphere (other than `id`) that a new
    /// sphere of radius `r` could touch together with the sphere `(p, rp)`,
    /// as seen from `p`. These are also all the spheres that could overlap
    /// such a new sphere.
    fn gather(&mut self, id: u32, p: Point, rp: Real, r: Real) {
        let max_radius = 0.5;
        let reach = rp + 2.0 * r + max_radius;
        let mut neighbours = std::mem::take(&mut self.neighbours);
        neighbours.clear();
        let _ = self.grid.visit::<()>(p, reach, |e| {
            let limit = rp + e.radius + 2.0 * r;
            let rel = e.center - p;
            let rr = rel.length_squared();
            if e.id != id && rr < limit * limit {
                neighbours.push(Near { rel, rr, radius: e.radius, id: e.id });
            }
            ControlFlow::Continue(())
        });
        self.neighbours = neighbours;
    }

    /// Whether a sphere of radius `r` at `c` (relative to the centre the
    /// neighbours were gathered around) overlaps none of them.
    fn clear_of_neighbours(&self, c: Point, r: Real) -> bool {
        self.neighbours.iter().all(|e| {
            let limit = r + e.radius - PLACEMENT_TOLERANCE;
            (e.rel - c).length_squared() >= limit * limit
        })
    }

    /// Whether a sphere `(c, r)` overlaps no sphere placed at or after index `since`.
    fn clear_since(&self, c: Point, r: Real, since: u32) -> bool {
        let max_radius = 0.5;
        self.grid
            .visit_since(c, r + max_radius, since, |e| {
                let limit = r + e.radius - PLACEMENT_TOLERANCE;
                if (e.center - c).length_squared() < limit * limit {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_continue()
    }
}
