//! A run from start to end: the lattice box, its plan (refused before
//! anything of its size is allocated), the mesh, the time loop with its
//! looks at the mean flow (convergence, stability, the observer), and the
//! result.

use std::ops::ControlFlow;
use std::time::Instant;

use proppack_core::analysis::union_porosity_in;
use proppack_core::{Error, Packing, Real};

use crate::buffers;
use crate::collision::Collision;
use crate::d3q19::CS2;
use crate::domain::{self, Domain, Setup};
use crate::kernel::{self, Populations};
use crate::mesh;
use crate::options::{FlowOptions, MIN_RESOLUTION, auto_tau};
use crate::plan;
use crate::result::{ErrorBasis, ErrorEstimate, Extrapolated, FlowProgress, FlowResult, FlowStatus, VelocityField};
use crate::trend::Trend;

/// Steps between two looks at the mean flow (convergence, progress, Ctrl-C).
const CHECK_INTERVAL: usize = 50;
/// Node updates between two calls of the observer (about 10 ms of work).
const OBSERVE_NODE_UPDATES: usize = 200_000;
/// Consecutive checks below the tolerance that make a run converged.
const CALM_CHECKS: usize = 3;
/// Superficial velocity the body force aims at (lattice units): deep in the
/// Stokes regime, far above round-off.
const TARGET_VELOCITY: Real = 1e-5;
/// Largest Mach number before a run is declared unstable.
const MAX_MACH: Real = 0.3;

/// [`permeability`] at `options.resolution` and at 2/3 of it, extrapolated.
///
/// # Errors
/// As [`permeability`], and [`Error::InvalidParameter`] for a resolution
/// below 6 (the coarse run needs at least 4).
pub fn permeability_extrapolated(pack: &Packing, options: &FlowOptions) -> Result<Extrapolated, Error> {
    permeability_extrapolated_with(pack, options, |_, _| ControlFlow::Continue(()))
}

/// [`permeability_extrapolated`] with an observer of both runs, called as
/// [`permeability_with`]'s with the run first: 0 for the run at
/// `options.resolution`, then 1 for the one at 2/3 of it. Breaking stops
/// the run in progress, and a later run stops at its first look (the
/// observer is asked again): they are then [`FlowStatus::Interrupted`](crate::FlowStatus::Interrupted),
/// with no extrapolation.
///
/// # Errors
/// As [`permeability_extrapolated`].
pub fn permeability_extrapolated_with(
    pack: &Packing,
    options: &FlowOptions,
    mut observer: impl FnMut(usize, FlowProgress) -> ControlFlow<()>,
) -> Result<Extrapolated, Error> {
    if options.resolution < 1.5 * MIN_RESOLUTION {
        return Err(Error::InvalidParameter {
            name: "resolution",
            value: options.resolution.into(),
            rule: "must be at least 6 nodes per diameter for an error estimate (the second run uses 2/3 of it)",
        });
    }
    let mut fine = permeability_with(pack, options, |p| observer(0, p))?;
    let coarse_options = FlowOptions { resolution: options.resolution / 1.5, ..options.clone() };
    let coarse = permeability_with(pack, &coarse_options, |p| observer(1, p))?;
    let k = match (fine.k, coarse.k) {
        (Some(f), Some(c)) if f > 0.0 => {
            let ratio = fine.resolution / coarse.resolution;
            Some(f + (f - c) / (ratio * ratio - 1.0))
        }
        (Some(f), Some(_)) => Some(f),
        _ => None,
    };
    let relative_error = match (fine.k, k) {
        (Some(f), Some(k)) if k > 0.0 => Some((f - k).abs() / k),
        (Some(_), Some(_)) => Some(0.0),
        _ => None,
    };
    fine.error = relative_error.map(|relative| ErrorEstimate { relative, basis: ErrorBasis::CoarserRun });
    Ok(Extrapolated { fine, coarse, k, relative_error })
}

/// The permeability of `pack` along `options.axis`.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad options or a window that does not fit
/// the pack, [`Error::TooManyNodes`] above [`FlowOptions::node_limit`],
/// [`Error::FlowOutOfMemory`] for a lattice that needs more memory than is
/// available (planned before anything of its size is allocated, and when an
/// allocation fails), [`Error::LatticeIndexLimit`] above [`MAX_FLUID_NODES`](crate::MAX_FLUID_NODES)
/// fluid nodes or [`MAX_BOX_NODES`](crate::MAX_BOX_NODES) nodes in the box,
/// [`Error::FlowUnstable`] when the run blows up.
pub fn permeability(pack: &Packing, options: &FlowOptions) -> Result<FlowResult, Error> {
    permeability_with(pack, options, |_| ControlFlow::Continue(()))
}

/// [`permeability`] with an observer called every few milliseconds of work; it may stop the
/// run by returning `ControlFlow::Break(())` (the result is then
/// [`FlowStatus::Interrupted`], with no permeability).
///
/// # Errors
/// As [`permeability`].
pub fn permeability_with(
    pack: &Packing,
    options: &FlowOptions,
    observer: impl FnMut(FlowProgress) -> ControlFlow<()>,
) -> Result<FlowResult, Error> {
    options.validate()?;
    // A pool of its own for every run, never rayon's global one: a process
    // forked after a run (multiprocessing, process pools) would inherit a
    // global pool without its threads and hang in its next run. The loop and
    // the observer stay on the calling thread (Python handles Ctrl-C only
    // there); only the kernel's sweeps run in the pool.
    let threads = options.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|_| Error::InvalidParameter {
        name: "threads",
        value: threads.into(),
        rule: "could not start that many threads",
    })?;
    run(pack, options, &pool, observer)
}

#[allow(clippy::too_many_lines, reason = "the stages of one run (plan, mesh, kernel, result) in the order they happen")]
fn run(
    pack: &Packing,
    options: &FlowOptions,
    pool: &rayon::ThreadPool,
    mut observer: impl FnMut(FlowProgress) -> ControlFlow<()>,
) -> Result<FlowResult, Error> {
    let start = Instant::now();
    let setup = domain::setup(pack, options)?;
    let domain = &setup.domain;
    // The union of the spheres: a compacted pack's overlaps count once.
    let porosity = union_porosity_in(pack, &setup.region)?;
    let plan = plan::plan(&setup, options, porosity);
    plan.check(options.node_limit, plan::available_memory())?;
    let total = plan.nodes;
    let axis = options.axis.index();
    let mesh = mesh::mesh(domain, options.walls, axis).map_err(|refusal| plan.refused(refusal))?;
    if mesh.wall_links == 0 && mesh.fluid > 0 {
        return Err(Error::InvalidParameter {
            name: "sphere count",
            value: pack.len().into(),
            rule: "leaves no solid surface and no wall in the sample: nothing resists the flow, \
                   so the permeability is unbounded",
        });
    }
    let dx = domain.dx;
    let lattice_volume: Real = domain.extent.iter().map(|e| e / dx).product();
    let node_porosity = (mesh.fluid + mesh.closed) as Real / total as Real;
    let window = [0, 1, 2].map(|a| [setup.region.lo[a], setup.region.hi[a]]);
    let width = (!pack.periodic.is(0)).then_some(pack.fracture.width);
    // Aim the force at a small superficial velocity: from Kozeny-Carman on the
    // node porosity, or the slit formula when there are no spheres.
    let k_guess = guess_permeability(domain, &setup, node_porosity);
    let longest = domain.n.iter().copied().max().unwrap_or(1) as Real;
    let tau = options.tau.unwrap_or_else(|| auto_tau(k_guess, node_porosity, longest));
    let nu = (tau - 0.5) * CS2;
    let mut result = FlowResult {
        axis: options.axis,
        status: FlowStatus::NoPath,
        k: Some(0.0),
        k_last: 0.0,
        unit: pack.unit,
        width,
        porosity,
        node_porosity,
        resolution: setup.scale / dx,
        spacing: dx,
        nodes: domain.n,
        fluid_nodes: mesh.fluid,
        closed_nodes: mesh.closed,
        walls: options.walls,
        storage: options.storage,
        sample: (!pack.periodic.is(axis)).then_some(options.sample),
        window,
        tau,
        steps: 0,
        seconds: 0.0,
        mlups: 0.0,
        reynolds: 0.0,
        mach: 0.0,
        bytes: mesh.bytes(),
        error: None,
        velocity: None,
    };
    if mesh.fluid == 0 {
        result.seconds = start.elapsed().as_secs_f64();
        return Ok(result);
    }
    let mut force = [0.0; 3];
    force[axis] = TARGET_VELOCITY * nu / k_guess;
    let collision = Collision::trt(tau, force);
    let out_of_memory = |_| plan.refused(plan::Refusal::Memory);
    let mut state = Populations::new(&mesh, options.storage).map_err(out_of_memory)?;
    let k_of = |sum: Real| nu * sum / lattice_volume / force[axis] * dx * dx;
    let loop_start = Instant::now();
    let mut previous = 0.0;
    let mut calm = 0;
    let mut status = FlowStatus::StepLimit;
    let mut steps = 0;
    let mut max_speed2 = 0.0;
    let mut k_last = 0.0;
    let mut residual = 1.0;
    let mut trend = Trend::default();
    let mut expected_steps = None;
    let mut interrupted = None;
    // The observer (Ctrl-C, progress bars) is called about every 10 ms of work.
    let observe_every = (OBSERVE_NODE_UPDATES / mesh.fluid.max(1)).clamp(1, CHECK_INTERVAL);
    // The flow is measured as the mean of two consecutive steps: nodes whose
    // every link with a component along the flow ends in a wall swing
    // between two states forever (bounce-back reverses their momentum, the
    // force adds to it), and one step alone would count one phase of it
    // (9 % of k on a coarse random pack). `last` holds the sums of the
    // latest step measured.
    let mut last: Option<(Real, Real)> = None;
    while steps < options.max_steps {
        let batch = CHECK_INTERVAL.min(options.max_steps - steps);
        let mut before = if batch == 1 { last } else { None };
        for done in 1..=batch {
            pool.install(|| state.step(&mesh, &collision));
            if done + 1 == batch {
                before = Some(pool.install(|| kernel::flow_sums(&mesh, &collision, &state, axis)));
            }
            if done % observe_every == 0 && done < batch {
                let progress = FlowProgress {
                    step: steps + done,
                    max_steps: options.max_steps,
                    residual,
                    tolerance: options.tolerance,
                    expected_steps,
                };
                if observer(progress).is_break() {
                    interrupted = Some(done);
                    break;
                }
            }
        }
        if let Some(done) = interrupted {
            steps += done;
            status = FlowStatus::Interrupted;
            break;
        }
        steps += batch;
        let now = pool.install(|| kernel::flow_sums(&mesh, &collision, &state, axis));
        last = Some(now);
        let (sum, speed2) = match before {
            Some((sum, speed2)) => (0.5 * (sum + now.0), speed2.max(now.1)),
            None => now,
        };
        max_speed2 = speed2;
        if !(sum.is_finite() && speed2.is_finite()) || speed2.sqrt() / CS2.sqrt() > MAX_MACH {
            return Err(Error::FlowUnstable {
                step: steps,
                mach: speed2.sqrt() / CS2.sqrt(),
                advice: "raise the resolution, bring tau towards 1, or use halfway walls (boundary halfway)",
            });
        }
        k_last = k_of(sum);
        residual = if sum == 0.0 { 1.0 } else { ((sum - previous) / sum).abs() };
        previous = sum;
        calm = if residual < options.tolerance { calm + 1 } else { 0 };
        trend.push(steps, residual);
        // Below the tolerance, the checks it must still stay there; above,
        // the trend to it and all of them but the first.
        expected_steps = if calm > 0 {
            Some(steps + CALM_CHECKS.saturating_sub(calm) * CHECK_INTERVAL)
        } else {
            trend.expected_steps(options.tolerance, (CALM_CHECKS - 1) * CHECK_INTERVAL)
        }
        .map(|s| s.clamp(steps, options.max_steps));
        let progress = FlowProgress {
            step: steps,
            max_steps: options.max_steps,
            residual,
            tolerance: options.tolerance,
            expected_steps,
        };
        if observer(progress).is_break() {
            status = FlowStatus::Interrupted;
            break;
        }
        if calm >= CALM_CHECKS {
            status = FlowStatus::Converged;
            break;
        }
    }
    let loop_seconds = loop_start.elapsed().as_secs_f64();
    // The buffered window's k and the velocity field, like the mean flow, are
    // the means over two consecutive steps: the last one and one more.
    let wants_fields = setup.window_layers.is_some() || options.keep_velocity;
    let mut fields = Vec::new();
    if wants_fields && status != FlowStatus::Interrupted {
        for extra in 0..2 {
            if extra == 1 {
                pool.install(|| state.step(&mesh, &collision));
            }
            let window_k = setup
                .window_layers
                .as_ref()
                .map(|layers| {
                    buffers::window_permeability(&mesh, domain, &collision, &state, axis, layers, nu)
                        .map(|k| k * dx * dx)
                })
                .transpose()
                .map_err(out_of_memory)?;
            let u = options
                .keep_velocity
                .then(|| kernel::velocities(&mesh, &collision, &state))
                .transpose()
                .map_err(out_of_memory)?;
            fields.push((window_k, u));
        }
    }
    if let [(Some(k0), _), (Some(k1), _)] = fields.as_slice() {
        k_last = 0.5 * (k0 + k1);
    }
    let superficial = previous / lattice_volume;
    result.status = status;
    result.k = (status == FlowStatus::Converged).then_some(k_last);
    result.error = (result.k.is_some() && setup.diameter > 0.0)
        .then(|| ErrorEstimate::from_resolution(result.resolution, options.walls));
    result.k_last = k_last;
    result.steps = steps;
    result.mlups = mesh.fluid as Real * steps as Real / loop_seconds.max(1e-9) / 1e6;
    result.reynolds = superficial * setup.diameter / dx / nu;
    result.mach = max_speed2.sqrt() / CS2.sqrt();
    result.bytes = mesh.bytes() + state.bytes();
    if options.keep_velocity {
        let u: Vec<[Real; 3]> = match fields.as_slice() {
            [(_, Some(u0)), (_, Some(u1))] => {
                let mut mean = plan::with_capacity(u0.len()).map_err(out_of_memory)?;
                mean.extend(u0.iter().zip(u1).map(|(a, b)| [0, 1, 2].map(|c| 0.5 * (a[c] + b[c]))));
                mean
            }
            _ => kernel::velocities(&mesh, &collision, &state).map_err(out_of_memory)?,
        };
        let mut velocity = plan::filled(total, [0.0; 3]).map_err(out_of_memory)?;
        // In units of the field's own superficial velocity (its two steps
        // are one later than those of the mean flow behind k).
        let own = u.iter().map(|v| v[axis]).sum::<Real>() / lattice_volume;
        let scale = if own == 0.0 { 1.0 } else { own };
        for (&cell, v) in mesh.cell.iter().zip(u) {
            velocity[cell as usize] = v.map(|c| c / scale);
        }
        result.velocity = Some(VelocityField { dims: domain.n, origin: setup.origin, spacing: dx, velocity });
    }
    result.seconds = start.elapsed().as_secs_f64();
    Ok(result)
}

/// A first guess of `k` in lattice units, to size the body force.
fn guess_permeability(domain: &Domain, setup: &Setup, porosity: Real) -> Real {
    if setup.diameter > 0.0 && porosity < 1.0 {
        let d = setup.diameter / domain.dx;
        return (d * d * porosity.powi(3) / (180.0 * (1.0 - porosity).powi(2))).max(1e-3);
    }
    // No spheres: plates (the narrowest walled side), or an open box.
    let narrowest =
        (0..3).filter(|&a| !domain.periodic[a]).map(|a| domain.extent[a] / domain.dx).fold(Real::INFINITY, Real::min);
    if narrowest.is_finite() { narrowest * narrowest / 12.0 } else { 1.0 }
}
