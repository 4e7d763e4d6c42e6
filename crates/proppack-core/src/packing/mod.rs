//! The simulation: the paper's bottom layer, then the upper layers, each
//! sphere at the lowest valid position.
//!
//! Internally every length is divided by the largest particle diameter, so
//! the tolerances are plain numbers. The scene is read in millimetres first,
//! as the same numbers whatever unit it was given in
//! (`LengthUnit::canonical_millimetres`): a scene in metres, micrometres
//! or inches gives the pack of the same scene in millimetres, converted,
//! decision for decision (an exact tie of geometry falls the same way).
//!
//! Several sizes: the class of each next sphere is drawn from the number
//! fractions (with the seeded stream); the sphere goes to the best valid
//! position for its own radius, taken from that class's own candidate
//! queue. A class with no valid position left is exhausted for the phase
//! (bottom layer, then upper layers) and the draw goes on among the others;
//! the phase ends when every class is exhausted. One size is the one-class
//! case of the same code.
//!
//! Periodic along y ([`Scene::periodic`]): there are no side walls at y = 0
//! and y = height. Every sphere is stored once, its centre y in
//! `[0, height)`; the neighbour grid wraps (`packing::grid`), so neighbours near
//! either end come with their images, every tangency is solved against the
//! image, and the resulting centre is wrapped back. Overlaps are tested
//! against images too, so validity is the minimum-image distance (a height
//! of at least two largest diameters makes the touching image unique). The
//! bottom layer is the paper's rule reduced to the two fracture faces
//! (`packing::bottom`).

mod bottom;
mod candidates;
mod concentration;
mod deposit;
pub(crate) mod grid;

use std::ops::ControlFlow;
use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Error;
use crate::geometry::{PLACEMENT_TOLERANCE, Wall};
use crate::math::{Point, Real, Vector};
use crate::pack::{ClassSummary, Packing, Rule, StopReason, Summary, Supports, size_class_indices, solid_fraction};
use crate::scene::{self, Options, Periodic, Scene, TopRule};
use crate::sizes::{SizeClasses, mass_fractions_from_number};
use crate::units::LengthUnit;
use grid::{Entry, Grid};

pub use concentration::{LoadedPacking, Loading, LoadingOptions, simulate_to_loading};

/// How far a simulation has come, for progress bars and interruption.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Spheres placed so far.
    pub placed: usize,
    /// Estimated total when the box is full (never below `placed`).
    pub estimated_total: usize,
}

/// How often (in placed spheres) the progress observer is called. At the
/// packer's speed that is every few milliseconds, so an interruption is seen
/// well within the half second users expect.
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
    let (sizes, estimate) = scene::validate(scene, options)?;
    let unit = sizes.max_diameter();
    // The packer reads the scene in millimetres, as the same numbers in any
    // unit (`canonical_millimetres`), so that its decisions, exact ties
    // included, do not depend on the unit; a millimetre scene is read as is.
    let unit_mm = scene.unit.canonical_millimetres(unit);
    let internal = |length: Real| internal_length(scene.unit, unit_mm, length);
    let size = scene.fracture.size().map(internal);
    let classes = sizes
        .diameters
        .iter()
        .zip(&sizes.number_fractions)
        .map(|(&d, &weight)| Class { radius: 0.5 * internal(d), weight, active: true })
        .collect();
    let max_count = options.max_particles.unwrap_or(usize::MAX);
    let mut engine = Engine {
        unit,
        scene_unit: scene.unit,
        unit_mm,
        size,
        classes,
        top: options.top,
        max_count,
        estimated_total: (estimate.ceil() as usize).min(max_count),
        centers: Vec::with_capacity(reserve(estimate, max_count)),
        radii: Vec::with_capacity(reserve(estimate, max_count)),
        rules: Vec::with_capacity(reserve(estimate, max_count)),
        supports: Vec::with_capacity(reserve(estimate, max_count)),
        periodic: scene.periodic,
        // Cells of two (largest) diameters: a neighbour query, whose reach is
        // at most 2 d, visits 27 cells.
        grid: Grid::new(size, 2.0, scene.periodic.is(1)),
        stop: None,
        observer: &mut observer,
        rng: ChaCha8Rng::seed_from_u64(options.seed),
        gathered: Vec::new(),
        caps: Vec::new(),
        containers: Vec::new(),
    };
    let seed_dependent = engine.lay_bottom(&options.bottom)? || engine.classes.len() > 1;
    let bottom_count = engine.len();
    if engine.stop.is_none() {
        engine.deposit();
    }
    let stop = engine.stop.unwrap_or(StopReason::Full);
    let count = engine.len();
    // The run is over either way; a break here has nothing left to stop.
    let _ = (engine.observer)(Progress { placed: count, estimated_total: count });
    let fracture = scene.fracture;
    let centers: Vec<Point> = engine.centers.iter().map(|&c| scene.periodic.wrap(c * unit, fracture.size())).collect();
    // Each internal radius is exactly its class's `0.5 d / unit`; give back
    // exactly `0.5 d` (not `(0.5 d / unit) * unit`, which can differ by an ulp).
    let radii: Vec<Real> = engine
        .radii
        .iter()
        .map(|&r| {
            let class = engine.classes.iter().position(|c| c.radius == r);
            class.map_or(r * unit, |i| 0.5 * sizes.diameters[i])
        })
        .collect();
    let summary = Summary {
        count,
        bottom_count,
        solid_fraction: solid_fraction(&fracture, &radii),
        elapsed_seconds: start.elapsed().as_secs_f64(),
        seed: options.seed,
        seed_dependent,
        stop,
        classes: class_summaries(&sizes, &radii),
    };
    Ok(Packing {
        fracture,
        centers,
        radii,
        rules: engine.rules,
        supports: engine.supports,
        top: options.top,
        unit: scene.unit,
        periodic: scene.periodic,
        summary,
    })
}

/// Requested and achieved fractions of each class (classes are told apart
/// by radius: every sphere has exactly its class's radius).
fn class_summaries(sizes: &SizeClasses, radii: &[Real]) -> Vec<ClassSummary> {
    let mut counts = vec![0usize; sizes.diameters.len()];
    for class in size_class_indices(&sizes.diameters, radii).unwrap_or_default() {
        counts[class] += 1;
    }
    let total = radii.len().max(1) as Real;
    let numbers: Vec<Real> = counts.iter().map(|&c| c as Real / total).collect();
    let masses =
        if radii.is_empty() { vec![0.0; counts.len()] } else { mass_fractions_from_number(&sizes.diameters, &numbers) };
    sizes
        .diameters
        .iter()
        .enumerate()
        .map(|(i, &diameter)| ClassSummary {
            diameter,
            requested_number_fraction: sizes.number_fractions[i],
            requested_mass_fraction: sizes.mass_fractions[i],
            count: counts[i],
            number_fraction: numbers[i],
            mass_fraction: masses[i],
        })
        .collect()
}

/// Capacity to reserve: the estimate with a margin, so vectors rarely double.
fn reserve(estimate: Real, max_count: usize) -> usize {
    ((estimate * 1.05) as usize + 64).min(max_count)
}

/// A size class as the packer sees it.
#[derive(Debug, Clone, Copy)]
struct Class {
    /// Radius in units of the largest diameter.
    radius: Real,
    /// Number fraction: the probability of drawing this class.
    weight: Real,
    /// Whether a sphere of this class may still fit (in the current phase).
    active: bool,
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
    /// Bit `c` set: this neighbour matters for a new sphere of class `c`
    /// (close enough to be touched together with the centre sphere, and not
    /// hidden; see `mark_class`).
    mask: u16,
}

/// The state of one simulation, in units of the largest particle diameter.
struct Engine<'o> {
    /// The caller's length of one internal unit (the largest diameter).
    unit: Real,
    /// The unit of the caller's lengths.
    scene_unit: LengthUnit,
    /// The largest diameter in millimetres as the packer reads it
    /// ([`LengthUnit::canonical_millimetres`]).
    unit_mm: Real,
    size: [Real; 3],
    /// [`Periodic::NONE`] or [`Periodic::Y`] (validated).
    periodic: Periodic,
    /// The size classes, largest first.
    classes: Vec<Class>,
    top: TopRule,
    max_count: usize,
    estimated_total: usize,
    centers: Vec<Point>,
    radii: Vec<Real>,
    rules: Vec<Rule>,
    supports: Vec<Supports>,
    grid: Grid,
    stop: Option<StopReason>,
    observer: &'o mut dyn FnMut(Progress) -> ControlFlow<()>,
    /// The one random stream: edge slack and class draws.
    rng: ChaCha8Rng,
    /// Scratch buffer: the neighbours of the newest sphere for any class.
    gathered: Vec<Near>,
    /// Scratch buffer for the neighbours' caps (axis, cos, sin).
    caps: Vec<(Point, Real, Real)>,
    /// Scratch buffer for the caps large enough to hide others.
    containers: Vec<(Point, Real, Real)>,
}

/// Containers smaller than this (cosine of the cap's angular radius: 0.6 is
/// about 53 degrees, a neighbour within 1.2 d for equal spheres) are not
/// tried: small caps rarely hide others, and a margin in angle is worth less
/// overlap on a small cap.
const MIN_CONTAINER_COS: f64 = 0.6;

/// Margin (on cosines) by which a cap must lie inside another to be dropped.
/// Every point of the dropped cap's rim then lies at least `delta = 1e-7`
/// rad inside the container, so a candidate there overlaps the container
/// by at least `rho_s |rel_k| sin(theta_k) delta / rho_k`. With
/// `sin(theta_k) >= 0.8` (from [`MIN_CONTAINER_COS`]) that is about 4e-8 d
/// for equal spheres and 1.7e-9 d at the largest size ratio (50): above the
/// placement tolerance of 1e-10 d in every case, so dropping is exact.
const CONTAINMENT_MARGIN: f64 = 1e-7;

const _: () = assert!(MIN_CONTAINER_COS <= 0.6 && CONTAINMENT_MARGIN >= 1e-7 && crate::scene::MAX_SIZE_RATIO <= 50.0);

/// Radius of the largest spheres, in internal units.
const MAX_RADIUS: Real = 0.5;

/// The one rule that reads a caller's `length` (in `unit`) in internal
/// units: as millimetres ([`LengthUnit::canonical_millimetres`]) over the
/// largest diameter in millimetres, `unit_mm`.
fn internal_length(unit: LengthUnit, unit_mm: Real, length: Real) -> Real {
    unit.canonical_millimetres(length) / unit_mm
}

impl Engine<'_> {
    /// A length of the caller's, in internal units (largest diameters), read
    /// as [`simulate_with`] reads the scene.
    fn internal(&self, length: Real) -> Real {
        internal_length(self.scene_unit, self.unit_mm, length)
    }

    fn len(&self) -> usize {
        self.centers.len()
    }

    /// Highest allowed centre z of a sphere of radius `r`.
    fn top_for(&self, r: Real) -> Real {
        match self.top {
            TopRule::Contained => self.size[2] - r,
            TopRule::CenterInside => self.size[2],
        }
    }

    /// Makes every class drawable again (at the start of a phase).
    fn activate_all(&mut self) {
        for class in &mut self.classes {
            class.active = true;
        }
    }

    /// Draws the class of the next sphere among the active ones, by number
    /// fraction; `None` when no class is active. A single active class is
    /// taken without a draw, so a one-size scene uses the random stream for
    /// the edge slack alone.
    fn draw_class(&mut self) -> Option<usize> {
        let mut active = self.classes.iter().enumerate().filter(|(_, c)| c.active);
        let first = active.next()?.0;
        if active.next().is_none() {
            return Some(first);
        }
        let total: Real = self.classes.iter().filter(|c| c.active).map(|c| c.weight).sum();
        let mut u = self.rng.random::<Real>() * total;
        let mut last = first;
        for (i, c) in self.classes.iter().enumerate().filter(|(_, c)| c.active) {
            if u < c.weight {
                return Some(i);
            }
            u -= c.weight;
            last = i;
        }
        Some(last)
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

    /// The side walls for spheres of radius `r`: all four, or the two
    /// fracture faces x = 0 and x = w when y is periodic.
    fn side_walls(&self, r: Real) -> impl Iterator<Item = Plane> + Clone + '_ {
        Wall::SIDES.into_iter().filter(|wall| !self.periodic.is(wall.axis())).map(move |wall| {
            let axis = wall.axis();
            let value = wall.center_coordinate_in(self.size, r);
            Plane { wall, axis, value, normal: wall.inward_normal() }
        })
    }

    /// Whether a sphere of radius `r` at `c` lies inside the box sideways and
    /// above the floor (within the placement tolerance). Along a periodic y
    /// every coordinate is inside.
    fn inside_sideways(&self, c: Point, r: Real) -> bool {
        let t = PLACEMENT_TOLERANCE;
        let inside_y = self.periodic.is(1) || (c.y >= r - t && c.y <= self.size[1] - r + t);
        c.x >= r - t && c.x <= self.size[0] - r + t && inside_y && c.z >= r - t
    }

    /// `c` with its y brought into `[0, height)` along a periodic y (the
    /// one image a sphere is stored as); unchanged otherwise.
    fn wrap(&self, c: Point) -> Point {
        self.periodic.wrap(c, self.size)
    }

    /// Fills `self.gathered` with every sphere that a new sphere of any
    /// active class could touch together with sphere `s`, as seen from `s`.
    /// These are also all the spheres that could overlap such a new sphere.
    ///
    /// Along a periodic y these are images, and one sphere may come twice
    /// (two images, when the height is under 4 d). The images of `s` itself
    /// are left out: they lie at least two diameters away, so a new sphere
    /// touching `s` can neither touch nor overlap them (except touch both at
    /// a height of exactly 2 d, a case of measure zero).
    fn gather_for(&mut self, s: usize) {
        let (p, rp) = (self.centers[s], self.radii[s]);
        let r = self.classes.iter().filter(|c| c.active).map(|c| c.radius).fold(0.0, Real::max);
        let reach = rp + 2.0 * r + MAX_RADIUS;
        let id = s as u32;
        let mut gathered = std::mem::take(&mut self.gathered);
        gathered.clear();
        let _ = self.grid.visit::<()>(p, reach, |e, q| {
            let limit = rp + e.radius + 2.0 * r;
            let rel = e.center - q;
            let rr = rel.length_squared();
            if e.id != id && rr < limit * limit {
                gathered.push(Near { rel, rr, radius: e.radius, id: e.id, mask: 0 });
            }
            ControlFlow::Continue(())
        });
        self.gathered = gathered;
    }

    /// Sets bit `class` on the gathered neighbours that matter for a new
    /// sphere of that class next to the centre sphere (radius `rs`): close
    /// enough to be touched together with it, and not hidden.
    ///
    /// Hidden neighbours: every candidate made for the centre sphere lies on
    /// the sphere `S` of radius `rho_s` around it. A neighbour `k` forbids the
    /// cap of `S` within `rho_k` of its centre: axis `u_k` (its direction)
    /// and angular radius `theta_k`, `cos theta_k = power_k / (|rel_k| rho_s)`.
    /// A candidate touching neighbour `a` lies on the rim of `a`'s cap; if
    /// that whole cap lies inside the cap of another neighbour `k` (angle
    /// between the axes `phi <= theta_k - theta_a`, i.e.
    /// `u_a . u_k >= cos(theta_k - theta_a)`), every such candidate overlaps
    /// `k`, so `a` generates nothing valid and, since its cap adds nothing to
    /// `k`'s, it is not needed for the overlap test either. This is exact (it
    /// never changes the pack), and in a dense pack it removes the ~40 % of
    /// neighbours buried behind closer ones.
    fn mark_class(&mut self, class: usize, rs: Real) {
        let r = self.classes[class].radius;
        let rho_s = rs + r;
        let bit = 1u16 << class;
        let caps = &mut self.caps;
        caps.clear();
        caps.extend(self.gathered.iter().map(|n| {
            let rho = n.radius + r;
            let limit = rs + rho + r;
            if n.rr >= limit * limit {
                // Out of reach for this class: an empty cap.
                return (Vector::ZERO, 2.0, 0.0);
            }
            let len = n.rr.sqrt();
            let cos = (0.5 * (n.rr + rho_s * rho_s - rho * rho) / (len * rho_s)).clamp(-1.0, 1.0);
            (n.rel / len, cos, (1.0 - cos * cos).sqrt())
        }));
        let containers = &mut self.containers;
        containers.clear();
        containers.extend(caps.iter().copied().filter(|&(_, cos, _)| cos <= MIN_CONTAINER_COS));
        for (n, &(ua, ca, sa)) in self.gathered.iter_mut().zip(caps.iter()) {
            let hidden = ca > 1.0
                || containers
                    .iter()
                    .any(|&(uk, ck, sk)| ck < ca && ua.dot(uk) >= ck * ca + sk * sa + CONTAINMENT_MARGIN);
            if !hidden {
                n.mask |= bit;
            }
        }
    }

    /// [`Engine::mark_class`] for every active class, around sphere `s`.
    fn mark_active_classes(&mut self, s: usize) {
        let rs = self.radii[s];
        for class in 0..self.classes.len() {
            if self.classes[class].active {
                self.mark_class(class, rs);
            }
        }
    }

    /// The loop both phases share (bottom-layer fill, upper layers): draw
    /// the class of the next sphere, take the best valid candidate of that
    /// class (or, if it has none, exhaust the class and draw again), place
    /// it, and queue the candidates it makes, until no class fits or the run
    /// must stop. `initial` queues candidates that touch no sphere;
    /// `candidates_around(engine, s, queues)` queues, for every active class,
    /// the candidates that sphere `s` makes.
    fn fill(
        &mut self,
        initial: fn(&Self, &mut [candidates::Queue]),
        candidates_around: fn(&mut Self, usize, &mut [candidates::Queue]),
    ) {
        self.activate_all();
        let mut queues: Vec<candidates::Queue> = self.classes.iter().map(|_| candidates::Queue::default()).collect();
        initial(self, &mut queues);
        for s in 0..self.len() {
            candidates_around(self, s, &mut queues);
        }
        while self.stop.is_none() {
            let Some(class) = self.draw_class() else { return };
            let r = self.classes[class].radius;
            let Some(c) = self.best_valid(&mut queues[class], r) else {
                self.classes[class].active = false;
                continue;
            };
            self.place(c.center, r, c.rule, c.supports);
            if self.stop.is_none() {
                candidates_around(self, self.len() - 1, &mut queues);
            }
        }
    }

    /// Pops candidates until one is still free of every sphere placed since
    /// it was made; `None` when the queue runs dry.
    fn best_valid(&self, queue: &mut candidates::Queue, r: Real) -> Option<candidates::Candidate> {
        while let Some(c) = queue.pop() {
            if self.clear_since(c.center, r, c.stamp) {
                return Some(c);
            }
        }
        None
    }

    /// Whether a sphere of `class` at `c` (relative to the centre the
    /// neighbours were gathered around) overlaps none of the neighbours
    /// that matter for that class (see [`Engine::mark_class`]).
    fn clear_for(&self, class: usize, c: Point) -> bool {
        let (r, bit) = (self.classes[class].radius, 1u16 << class);
        self.gathered.iter().filter(|e| e.mask & bit != 0).all(|e| {
            let limit = r + e.radius - PLACEMENT_TOLERANCE;
            (e.rel - c).length_squared() >= limit * limit
        })
    }

    /// Whether a sphere `(c, r)` overlaps no sphere placed at or after index `since`.
    fn clear_since(&self, c: Point, r: Real, since: u32) -> bool {
        self.grid
            .visit_since(c, r + MAX_RADIUS, since, |e, q| {
                let limit = r + e.radius - PLACEMENT_TOLERANCE;
                if (e.center - q).length_squared() < limit * limit {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_continue()
    }
}
