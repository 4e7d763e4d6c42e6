//! The flow solver's validation and speed tables for BENCHMARKS.md.
//!
//! ```text
//! cargo run --release -p proppack-flow --example flow_validation -- [TABLE...]
//! ```
//!
//! Tables: `slit` (plane Poiseuille flow between plates off the nodes),
//! `cells` (simple and body-centred cubic arrays against Zick &
//! Homsy 1982 and Sangani & Acrivos 1982, every resolution, both wall
//! treatments), `tau`, `tau-steps` (steps to the tolerance against tau, and
//! the automatic choice), `random` (bulk of random packs against van der Hoef,
//! Beetstra & Kuipers 2005 and Kozeny-Carman; k_y and k_z), `fractures
//! [RES...]` (k(w/d) for narrow fractures, periodic along the height), `speed` (MLUPS on one and two threads,
//! bytes per fluid node), `samples` (mirrored window against free-fluid
//! buffers on random packs), `anisotropy` (k_y against k_z of one random
//! pack at 8 and 12 nodes per d), `lattices` (k/d^2 of the regular forms
//! the cubic lattice can take, for docs/lattices.md), `default [RES...]`
//! (the default scene, one thread; `threads=N` for N; `tau=X`, `tolerance=X` for both
//! default-scene tables), `default-slab [RES...]` (the same scene
//! in a 5 d window at 6-24 nodes per d: the resolution study), `convergence` (the error of stopping at
//! each tolerance, against runs converged to 1e-8; `convergence fracture`: its random-fracture rows
//! only). No argument: all but
//! `default`, `samples`, `anisotropy`, `convergence`, `tau-steps` and `storage` (the long ones; `storage`:
//! fp32 against fp64 populations, speed and the converged k).

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::time::Instant;

use proppack_core::analysis::{Axis, kozeny_carman};
use proppack_core::{CellOptions, Form, unit_cell};
use proppack_core::{Options, Packing, Periodic, Scene, simulate};
use proppack_flow::{FlowOptions, FlowResult, Sample, Storage, WallTreatment, permeability, permeability_with};

const TREATMENTS: [WallTreatment; 2] = [WallTreatment::Halfway, WallTreatment::Interpolated];

fn run(pack: &Packing, options: &FlowOptions) -> FlowResult {
    let result = permeability(pack, options).expect("flow run");
    assert!(result.converged(), "not converged: {:?}", result.status);
    result
}

fn cell(form: Form, c: f64, cells: usize) -> Packing {
    let solid_fraction = (c < form.close_packing()).then_some(c);
    unit_cell(form, &CellOptions { diameter: 1.0, solid_fraction, cells: [cells; 3] }).expect("cell")
}

/// k / d^2 = 1 / (18 c K) for a drag coefficient K.
fn from_drag(c: f64, drag: f64) -> f64 {
    1.0 / (18.0 * c * drag)
}

fn cells() {
    println!("\n### Periodic arrays: k/d^2 against the literature\n");
    println!("Error vs the published value and vs the finest run (resolution 24) of the same treatment.\n");
    println!(
        "| array | c | nodes per d | walls | k/d^2 | vs published | vs finest | steps | seconds | MLUPS | bytes/fluid node |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let cases = [
        (Form::Cubic, 0.125, 4.292),
        (Form::Cubic, 0.216, 7.442),
        (Form::Cubic, Form::Cubic.close_packing(), 42.1),
        (Form::Bcc, 0.125, 4.446),
    ];
    for (form, c, drag) in cases {
        let pack = cell(form, c, 1);
        let d = 2.0 * pack.radii[0];
        let reference = from_drag(c, drag);
        for walls in TREATMENTS {
            let rows: Vec<(f64, FlowResult)> = [4.0, 6.0, 8.0, 12.0, 16.0, 24.0]
                .into_iter()
                .map(|res| (res, run(&pack, &FlowOptions { resolution: res, walls, ..FlowOptions::default() })))
                .collect();
            let finest = rows.last().map(|(_, r)| r.k.unwrap() / (d * d)).unwrap();
            for (_, r) in &rows {
                let k = r.k.unwrap() / (d * d);
                println!(
                    "| {} | {c:.4} | {:.2} | {} | {k:.5e} | {:+.2} % | {:+.2} % | {} | {:.2} | {:.1} | {:.0} |",
                    form.name(),
                    r.resolution,
                    walls.name(),
                    100.0 * (k / reference - 1.0),
                    100.0 * (k / finest - 1.0),
                    r.steps,
                    r.seconds,
                    r.mlups,
                    r.bytes as f64 / r.fluid_nodes as f64,
                );
            }
        }
    }
}

/// Plane Poiseuille flow between plates off the nodes: a gap of `n + f`
/// spacings, the nodes centred in it (interpolated walls) or a gap of whole
/// nodes (halfway).
fn slit() {
    println!("\n### Slit between plates off the nodes (gap 1, flow along z, tolerance 1e-13)\n");
    println!(
        "| gap in spacings | walls | tau | nodes | wall q | k | vs node mean of the parabola | vs w^2/12 | profile error | steps |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for gap in [8.0, 8.1, 8.3, 8.5, 8.7, 8.9, 8.99, 16.3, 16.9] {
        let dx = 1.0 / gap;
        let mut pack =
            Packing::from_arrays(proppack_core::Fracture::new(1.0, 2.0 * dx, 2.0 * dx), vec![], vec![]).expect("slit");
        pack.periodic = Periodic([false, true, true]);
        for (walls, taus) in
            [(WallTreatment::Interpolated, &[0.55, 1.0, 2.0][..]), (WallTreatment::Halfway, &[1.0][..])]
        {
            for &tau in taus {
                let options = FlowOptions {
                    resolution: gap,
                    walls,
                    tau: Some(tau),
                    tolerance: 1e-13,
                    max_steps: 400_000,
                    keep_velocity: true,
                    ..FlowOptions::default()
                };
                let r = run(&pack, &options);
                let field = r.velocity.as_ref().expect("field");
                let x: Vec<f64> =
                    (0..field.dims[0]).map(|i| field.origin[0] + (i as f64 + 0.5) * field.spacing).collect();
                let parabola: Vec<f64> = x.iter().map(|x| x * (1.0 - x) / 2.0).collect();
                let u: Vec<f64> = (0..x.len()).map(|i| field.velocity[i][2]).collect();
                // The field is in units of the superficial velocity: scale it to k.
                let k = r.k.expect("k");
                let profile = u.iter().zip(&parabola).map(|(u, p)| (u * k - p).abs()).fold(0.0, f64::max) / 0.125;
                let node_mean = field.spacing * parabola.iter().sum::<f64>();
                println!(
                    "| {gap} | {} | {tau} | {} | {:.3} | {k:.9e} | {:+.1e} | {:+.2e} | {profile:.1e} | {} |",
                    walls.name(),
                    x.len(),
                    x[0] / field.spacing,
                    k / node_mean - 1.0,
                    12.0 * k - 1.0,
                    r.steps
                );
            }
        }
    }
}

fn tau() {
    println!("\n### Dependence on tau (simple cubic, c = 0.216, 12 nodes per d)\n");
    println!("| walls | tau | k/d^2 | vs Zick & Homsy | vs tau = 1 | steps |");
    println!("| --- | --- | --- | --- | --- | --- |");
    let c = 0.216;
    let pack = cell(Form::Cubic, c, 1);
    let d = 2.0 * pack.radii[0];
    for walls in TREATMENTS {
        let k_of = |tau| run(&pack, &FlowOptions { resolution: 12.0, walls, tau: Some(tau), ..FlowOptions::default() });
        let base = k_of(1.0).k.unwrap();
        for tau in [0.6, 0.8, 1.0, 1.2, 1.5] {
            let r = k_of(tau);
            let k = r.k.unwrap();
            println!(
                "| {} | {tau} | {:.5e} | {:+.2} % | {:+.4} % | {} |",
                walls.name(),
                k / (d * d),
                100.0 * (k / (d * d) / from_drag(c, 7.442) - 1.0),
                100.0 * (k / base - 1.0),
                r.steps
            );
        }
    }
}

/// Steps to the default tolerance against tau, and what the automatic
/// choice picks: periodic cells (one cell, 8 and 12 nodes per d) and the
/// default scene's slab at 6 nodes per d.
fn tau_steps() {
    println!("\n### Steps to the default tolerance against tau\n");
    println!("| case | nodes per d | tau 0.6 | 0.8 | 1 | 1.5 | automatic (tau) | k, automatic vs tau = 1 |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let row = |name: &str, pack: &Packing, options: FlowOptions| {
        let steps = [0.6, 0.8, 1.0, 1.5].map(|tau| run(pack, &FlowOptions { tau: Some(tau), ..options.clone() }));
        let auto = run(pack, &options);
        let k1 = steps[2].k.unwrap();
        println!(
            "| {name} | {:.2} | {} | {} | {} | {} | {} ({}) | {:+.1e} |",
            auto.resolution,
            steps[0].steps,
            steps[1].steps,
            steps[2].steps,
            steps[3].steps,
            auto.steps,
            auto.tau,
            auto.k.unwrap() / k1 - 1.0
        );
    };
    for (form, c, name) in [
        (Form::Cubic, 0.125, "SC c = 0.125"),
        (Form::Cubic, 0.216, "SC c = 0.216"),
        (Form::Cubic, std::f64::consts::PI / 6.0, "SC touching"),
        (Form::Bcc, 0.125, "BCC c = 0.125"),
    ] {
        for res in [8.0, 12.0] {
            row(name, &cell(form, c, 1), FlowOptions { resolution: res, ..FlowOptions::default() });
        }
    }
    let pack = simulate(&Scene::default(), &Options::with_seed(1)).expect("pack");
    let slab = FlowOptions { resolution: 6.0, window: Some(DEFAULT_SLAB), ..FlowOptions::default() };
    row("default scene, 5 d slab", &pack, slab);
}

/// van der Hoef, Beetstra & Kuipers (2005): F = 10c/(1-c)^2 + (1-c)^2 (1 + 1.5 sqrt c),
/// k = (1 - c) d^2 / (18 c F).
fn van_der_hoef(porosity: f64) -> f64 {
    let c = 1.0 - porosity;
    let f = 10.0 * c / (porosity * porosity) + porosity * porosity * (1.0 + 1.5 * c.sqrt());
    porosity / (18.0 * c * f)
}

fn random() {
    println!(
        "\n### Random packs, bulk (d = 1, box 8 x 8 x 14 d, walls at x and y, window 2 d from floor and top, mirrored)\n"
    );
    println!(
        "| seed | axis | nodes per d | walls | window porosity | k/d^2 | / van der Hoef | / Kozeny-Carman | steps | seconds |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for seed in [1] {
        let pack = simulate(&Scene::new(8.0, 8.0, 14.0, 1.0), &Options::with_seed(seed)).expect("pack");
        for axis in [Axis::Z, Axis::Y] {
            for res in [6.0, 8.0] {
                let walls = WallTreatment::Interpolated;
                let r = run(&pack, &FlowOptions { axis, resolution: res, walls, ..FlowOptions::default() });
                let k = r.k.unwrap();
                println!(
                    "| {seed} | {} | {res} | {} | {:.4} | {k:.4e} | {:.3} | {:.3} | {} | {:.1} |",
                    axis.name(),
                    walls.name(),
                    r.porosity,
                    k / van_der_hoef(r.porosity),
                    k / kozeny_carman(1.0, r.porosity).unwrap(),
                    r.steps,
                    r.seconds
                );
            }
        }
    }
}

/// The periodic height of the fracture slices: not a whole number of
/// diameters, since a period of exactly 6 d lets one-size spheres order into
/// rows (window porosity 0.35 at w = 6 d, 0.38 at 3 d, against 0.40-0.45).
const HEIGHT: f64 = 6.5;

fn fractures(resolutions: &[f64]) {
    println!(
        "\n### Narrow fractures: k_z(w) (d = 1, height 6.5 d periodic, length 14 d, seed 1, interpolated, bulk window mirrored)\n"
    );
    println!(
        "| w/d | nodes per d | window porosity | k/d^2 | k / k(12 d) | conductivity k w (d^3) | steps | seconds |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut csv = String::from("w,resolution,porosity,k,steps,seconds\n");
    for &res in resolutions {
        let mut wide = None;
        for w in [12.0, 8.0, 6.0, 4.0, 3.0, 2.0] {
            // Periodic along the height: the fracture goes on above and below
            // the slice, so only the faces x = 0 and x = w are walls.
            let scene = Scene::new(w, HEIGHT, 14.0, 1.0).with_periodic(Periodic::Y);
            let pack = simulate(&scene, &Options::with_seed(1)).expect("pack");
            match permeability(&pack, &FlowOptions { resolution: res, ..FlowOptions::default() }) {
                Ok(r) if r.converged() => {
                    let k = r.k.unwrap_or(f64::NAN);
                    let ratio = k / *wide.get_or_insert(k);
                    println!(
                        "| {w} | {res} | {:.4} | {k:.4e} | {ratio:.3} | {:.4e} | {} | {:.1} |",
                        r.porosity,
                        k * w,
                        r.steps,
                        r.seconds
                    );
                    writeln!(csv, "{w},{res},{},{k},{},{}", r.porosity, r.steps, r.seconds).expect("a String takes it");
                }
                Ok(r) => println!(
                    "| {w} | {res} | {:.4} | not converged ({}) | | | {} | {:.1} |",
                    r.porosity,
                    r.status.name(),
                    r.steps,
                    r.seconds
                ),
                Err(e) => println!("| {w} | {res} | | {e} | | | | |"),
            }
        }
    }
    println!("\ncsv\n{csv}");
}

/// The random bulk of `random` at 8 nodes per d: the window mirrored
/// against the window between buffers of 2 d, for each seed and axis.
fn samples(seeds: &[u64], axes: &[Axis]) {
    println!("\n### Mirror or buffers (d = 1, box 8 x 8 x 14 d, bulk windows, 8 nodes per d, interpolated)\n");
    println!(
        "| seed | axis | sample | lattice | window porosity | k/d^2 | vs mirror | / van der Hoef | steps | seconds |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (&seed, &axis) in seeds.iter().flat_map(|s| axes.iter().map(move |a| (s, a))) {
        let pack = simulate(&Scene::new(8.0, 8.0, 14.0, 1.0), &Options::with_seed(seed)).expect("pack");
        let mut mirror = None;
        for sample in Sample::ALL {
            let r = run(&pack, &FlowOptions { axis, resolution: 8.0, sample, ..FlowOptions::default() });
            let k = r.k.unwrap();
            let reference = *mirror.get_or_insert(k);
            println!(
                "| {seed} | {} | {} | {} x {} x {} | {:.4} | {k:.4e} | {:+.2} % | {:.3} | {} | {:.0} |",
                axis.name(),
                sample.name(),
                r.nodes[0],
                r.nodes[1],
                r.nodes[2],
                r.porosity,
                100.0 * (k / reference - 1.0),
                k / van_der_hoef(r.porosity),
                r.steps,
                r.seconds
            );
        }
    }
}

/// One random pack (seed 1), k along `axis` at `res` nodes per d for each
/// `AXIS:RES` pair, with each axis's default bulk window (k_z at 8 is also
/// the mirror row of seed 1 in `samples`).
fn anisotropy(runs: &[(Axis, f64)]) {
    println!("\n### k_y against k_z (d = 1, box 8 x 8 x 14 d, seed 1, interpolated, mirrored bulk windows)\n");
    println!(
        "| nodes per d | axis | window (y) | window (z) | window porosity | k/d^2 | / van der Hoef | steps | seconds |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let pack = simulate(&Scene::new(8.0, 8.0, 14.0, 1.0), &Options::with_seed(1)).expect("pack");
    for &(axis, res) in runs {
        let r = run(&pack, &FlowOptions { axis, resolution: res, ..FlowOptions::default() });
        let k = r.k.unwrap();
        println!(
            "| {res} | {} | {:.2}-{:.2} | {:.2}-{:.2} | {:.4} | {k:.4e} | {:.3} | {} | {:.0} |",
            axis.name(),
            r.window[1][0],
            r.window[1][1],
            r.window[2][0],
            r.window[2][1],
            r.porosity,
            k / van_der_hoef(r.porosity),
            r.steps,
            r.seconds
        );
    }
}

/// k/d^2 of the regular forms whose unit cells fit a cubic lattice, at close
/// packing, at 12 and 16 nodes per d; the others are refused by the solver
/// (their cells have sides in ratios sqrt 2 or sqrt 3). Tolerance 1e-5 (until
/// 2026-12-20 the touching BCC cell never met 1e-6: the mass its walls
/// leaked; it converges at any tolerance now).
fn lattices() {
    println!("\n### Regular forms at close packing: k/d^2 (interpolated walls, flow along z)\n");
    println!("| form | solid fraction | nodes per d | k/d^2 | steps |");
    println!("| --- | --- | --- | --- | --- |");
    for form in Form::ALL {
        let pack = cell(form, form.close_packing(), 1);
        let d = 2.0 * pack.radii[0];
        for res in [12.0, 16.0] {
            let options = FlowOptions { resolution: res, max_steps: 20_000, ..FlowOptions::default() };
            match permeability(&pack, &options) {
                Ok(r) if r.converged() => println!(
                    "| {} | {:.4} | {:.2} | {:.4e} | {} |",
                    form.name(),
                    form.close_packing(),
                    r.resolution,
                    r.k.unwrap() / (d * d),
                    r.steps
                ),
                Ok(r) => println!("| {} | | {res} | not converged ({}) | |", form.name(), r.status.name()),
                Err(e) => println!("| {} | | {res} | {e} | |", form.name()),
            }
        }
    }
}

fn speed() {
    println!("\n### Speed (simple cubic c = 0.216, 7 x 7 x 7 cells, 12 nodes per d, 300 steps)\n");
    println!("| threads | walls | fluid nodes | MLUPS | bytes/fluid node |");
    println!("| --- | --- | --- | --- | --- |");
    let pack = cell(Form::Cubic, 0.216, 7);
    for walls in TREATMENTS {
        for threads in [1, 2] {
            let options = FlowOptions {
                resolution: 12.0,
                walls,
                max_steps: 300,
                threads: Some(threads),
                ..FlowOptions::default()
            };
            let start = Instant::now();
            let r = permeability(&pack, &options).expect("run");
            let _ = start;
            println!(
                "| {threads} | {} | {} | {:.1} | {:.0} |",
                walls.name(),
                r.fluid_nodes,
                r.mlups,
                r.bytes as f64 / r.fluid_nodes as f64
            );
        }
    }
    // A random pack's pore space at the coarse end: many cut links per node.
    println!("\n### Speed on the default scene (6 nodes per d, one thread, 100 steps)\n");
    println!("| walls | fluid nodes | MLUPS |");
    println!("| --- | --- | --- |");
    let scene = simulate(&Scene::default(), &Options::with_seed(1)).expect("pack");
    for walls in TREATMENTS {
        let options =
            FlowOptions { resolution: 6.0, walls, max_steps: 100, threads: Some(1), ..FlowOptions::default() };
        let r = permeability(&scene, &options).expect("run");
        println!("| {} | {} | {:.1} |", walls.name(), r.fluid_nodes, r.mlups);
    }
}

/// fp32 against fp64 populations: the speed of the `speed` cases, and the
/// converged k of a periodic cell and of a walled random pack, each against
/// fp64's.
fn storage() {
    println!("\n### Storage: fp32 against fp64 populations\n");
    println!("| case | storage | threads | fluid nodes | steps | MLUPS | bytes/fluid node | k | vs f64 |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let sc = cell(Form::Cubic, 0.216, 7);
    let scene = simulate(&Scene::default(), &Options::with_seed(1)).expect("pack");
    let one = cell(Form::Cubic, 0.216, 1);
    let random = simulate(&Scene::new(3.0, 3.0, 7.0, 1.0), &Options::with_seed(1)).expect("pack");
    let timed = |name: &str, pack: &Packing, base: &FlowOptions| {
        let mut reference = None;
        for threads in [1, 2] {
            for storage in [Storage::F64, Storage::F32] {
                let options = FlowOptions { storage, threads: Some(threads), ..base.clone() };
                let r = permeability(pack, &options).expect("run");
                let k = r.k.unwrap_or(r.k_last);
                let vs = reference.map_or(String::new(), |k64: f64| format!("{:+.2e}", k / k64 - 1.0));
                if storage == Storage::F64 {
                    reference = Some(k);
                }
                println!(
                    "| {name} | {} | {threads} | {} | {} | {:.1} | {:.0} | {k:.6e} | {vs} |",
                    storage.name(),
                    r.fluid_nodes,
                    r.steps,
                    r.mlups,
                    r.bytes as f64 / r.fluid_nodes as f64
                );
            }
        }
    };
    let steps = |n| FlowOptions { resolution: 12.0, max_steps: n, ..FlowOptions::default() };
    timed("SC c = 0.216, 7^3 cells, 12 per d, 300 steps", &sc, &steps(300));
    timed("default scene, 6 per d, 100 steps", &scene, &FlowOptions { resolution: 6.0, ..steps(100) });
    timed("SC c = 0.216 cell, 12 per d, converged", &one, &FlowOptions { resolution: 12.0, ..FlowOptions::default() });
    let mut slit = Packing::from_arrays(proppack_core::Fracture::new(1.0, 0.25, 0.25), vec![], vec![]).expect("slit");
    slit.periodic = Periodic([false, true, true]);
    let slow = FlowOptions { resolution: 8.0, tau: Some(0.55), tolerance: 1e-7, ..FlowOptions::default() };
    timed("slit, 8 nodes across, tau 0.55, tolerance 1e-7", &slit, &slow);
    for tolerance in [1e-5, 1e-7] {
        let options = FlowOptions { resolution: 12.0, tolerance, ..FlowOptions::default() };
        timed(&format!("3 x 3 x 7 d random pack, 12 per d, tolerance {tolerance:e}"), &random, &options);
    }
}

/// The default scene's sample window for the resolution study: 5 d of the
/// bulk around mid-length (z in [8.5, 11.5] mm), mirrored, with the full
/// cross-section (fracture faces and side walls): a tenth of the bulk
/// window's nodes, so that 16-24 nodes per d fit this machine.
const DEFAULT_SLAB: [f64; 2] = [8.5, 11.5];

/// The default scene at each resolution with the settings of `base` (the
/// bulk window or `base.window` along z; threads, tau and tolerance), with
/// its error against the finest run and the order observed on successive
/// triples.
fn default_scene(resolutions: &[f64], base: &FlowOptions) {
    let sample = base.window.map_or_else(|| "bulk".to_owned(), |[lo, hi]| format!("window z in [{lo}, {hi}] mm"));
    let on = base.threads.map_or_else(|| "one thread per core".to_owned(), |t| format!("{t} thread(s)"));
    let tolerance = base.tolerance;
    println!(
        "\n### The default scene (5 x 20 x 20 mm, d = 0.6 mm, seed 1), {sample}, k_z, {on}, tolerance {tolerance:e}\n"
    );
    println!(
        "| nodes per d | walls | tau | fluid nodes | k (mm^2) | darcy | conductivity (mD.ft) | steps | seconds | MLUPS |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let pack = simulate(&Scene::default(), &Options::with_seed(1)).expect("pack");
    let mut ks = Vec::new();
    for &res in resolutions {
        // Progress on stderr every 250 steps, so that a run stopped early
        // still tells how far it got.
        let start = Instant::now();
        // The full scene at 16 nodes per d has 66 million nodes (28 million
        // fluid, about 7 GB): above the default limit, within this machine.
        let node_limit = 100_000_000;
        let options = FlowOptions { resolution: res, node_limit, ..base.clone() };
        let r = permeability_with(&pack, &options, |p| {
            if p.step % 250 == 0 {
                eprintln!(
                    "{res} nodes per d: step {} residual {:.2e} at {:.0} s",
                    p.step,
                    p.residual,
                    start.elapsed().as_secs_f64()
                );
            }
            ControlFlow::Continue(())
        })
        .expect("flow run");
        assert!(r.converged(), "not converged: {:?}", r.status);
        ks.push((r.resolution, r.k.unwrap()));
        println!(
            "| {:.2} | {} | {} | {} | {:.6e} | {:.2} | {:.0} | {} | {:.0} | {:.2} |",
            r.resolution,
            r.walls.name(),
            r.tau,
            r.fluid_nodes,
            r.k.unwrap(),
            r.darcy().unwrap(),
            r.conductivity_md_ft().unwrap(),
            r.steps,
            r.seconds,
            r.mlups
        );
    }
    if let Some(&(finest, k_finest)) = ks.iter().max_by(|a, b| a.0.total_cmp(&b.0)) {
        for (res, k) in &ks {
            println!("- {res:.2} nodes per d: {:+.2} % vs {finest:.2} nodes per d", 100.0 * (k / k_finest - 1.0));
        }
    }
    // The order p observed on three successive resolutions n1 < n2 < n3
    // (k = k_inf + C n^-p, solved by bisection) and the extrapolated k_inf.
    for three in ks.windows(3) {
        let [(n1, k1), (n2, k2), (n3, k3)] = [three[0], three[1], three[2]];
        let ratio = (k1 - k2) / (k2 - k3);
        let gap = |p: f64| (n1.powf(-p) - n2.powf(-p)) / (n2.powf(-p) - n3.powf(-p)) - ratio;
        let (mut lo, mut hi) = (0.05_f64, 8.0_f64);
        if gap(lo) * gap(hi) > 0.0 {
            println!("- {n1:.2}, {n2:.2}, {n3:.2}: differences {:.3e}, {:.3e}: no power law fits", k1 - k2, k2 - k3);
            continue;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if gap(lo) * gap(mid) <= 0.0 { hi = mid } else { lo = mid }
        }
        let p = 0.5 * (lo + hi);
        let k_inf = k3 - (k2 - k3) / ((n3 / n2).powf(p) - 1.0);
        println!(
            "- {n1:.2}, {n2:.2}, {n3:.2}: observed order {p:.2}, extrapolated k {k_inf:.5e}; {n3:.2} nodes per d is {:+.2} % from it",
            100.0 * (k3 / k_inf - 1.0)
        );
    }
}

/// The error of stopping at each tolerance against the same run converged
/// to 1e-8 (k of the last check if 1e-8 is not met within 40,000 steps), one
/// thread: what the default tolerance is chosen from.
fn convergence(cells: bool) {
    const TOLERANCES: [f64; 5] = [1e-4, 3e-5, 1e-5, 3e-6, 1e-6];
    println!("\n### Convergence in time: steps and k/k(1e-8) - 1 when stopped at each tolerance\n");
    println!("| case | nodes per d | walls | steps to 1e-8 | 1e-4 | 3e-5 | 1e-5 | 3e-6 | 1e-6 |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let row = |name: &str, pack: &Packing, resolution: f64, walls: WallTreatment| {
        let base = FlowOptions { resolution, walls, max_steps: 40_000, threads: Some(1), ..FlowOptions::default() };
        let reference = permeability(pack, &FlowOptions { tolerance: 1e-8, ..base.clone() }).expect("run");
        let mut line = format!(
            "| {name} | {resolution} | {} | {}{} ",
            walls.name(),
            reference.steps,
            if reference.converged() { "" } else { " (not met)" }
        );
        for tolerance in TOLERANCES {
            let r = permeability(pack, &FlowOptions { tolerance, ..base.clone() }).expect("run");
            write!(line, "| {} steps, {:+.1e} ", r.steps, r.k_last / reference.k_last - 1.0)
                .expect("a String takes it");
        }
        println!("{line}|");
    };
    let resolutions: &[f64] = if cells { &[8.0, 16.0, 24.0] } else { &[] };
    for &resolution in resolutions {
        for walls in TREATMENTS {
            row("SC c = 0.216", &cell(Form::Cubic, 0.216, 1), resolution, walls);
            row("SC c = 0.125", &cell(Form::Cubic, 0.125, 1), resolution, walls);
            row("BCC c = 0.125", &cell(Form::Bcc, 0.125, 1), resolution, walls);
        }
    }
    let fracture =
        simulate(&Scene::new(8.0, HEIGHT, 14.0, 1.0).with_periodic(Periodic::Y), &Options::with_seed(1)).expect("pack");
    for resolution in [6.0, 8.0] {
        row("fracture 8 d, seed 1", &fracture, resolution, WallTreatment::Interpolated);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let all = args.is_empty();
    let wants = |name: &str| all || args.iter().any(|a| a == name);
    if wants("speed") {
        speed();
    }
    if wants("cells") {
        cells();
    }
    if wants("slit") {
        slit();
    }
    if wants("tau") {
        tau();
    }
    if args.iter().any(|a| a == "tau-steps") {
        tau_steps();
    }
    if wants("random") {
        random();
    }
    if wants("lattices") {
        lattices();
    }
    // The words that follow a table's name, up to the next table.
    let after = |name: &str| -> Vec<String> {
        let start = args.iter().position(|a| a == name).map_or(args.len(), |at| at + 1);
        args[start..]
            .iter()
            .take_while(|a| a.starts_with(|c: char| c.is_ascii_digit() || "xyz".contains(c)))
            .cloned()
            .collect()
    };
    if all || args.iter().any(|a| a == "fractures") {
        // `fractures [RES...]` (6 nodes per d when none).
        let resolutions: Vec<f64> = after("fractures").iter().filter_map(|a| a.parse().ok()).collect();
        fractures(if resolutions.is_empty() { &[6.0] } else { &resolutions });
    }
    if args.iter().any(|a| a == "samples") {
        // `samples [AXIS...] [SEED...]` (z; seeds 1 and 2 when none).
        let words = after("samples");
        let seeds: Vec<u64> = words.iter().filter_map(|a| a.parse().ok()).collect();
        let axes: Vec<Axis> =
            [Axis::X, Axis::Y, Axis::Z].into_iter().filter(|x| words.iter().any(|w| w == x.name())).collect();
        samples(if seeds.is_empty() { &[1, 2] } else { &seeds }, if axes.is_empty() { &[Axis::Z] } else { &axes });
    }
    if args.iter().any(|a| a == "anisotropy") {
        // `anisotropy [AXIS RES ...]`, e.g. `y8 z12` (z and y at 8 and 12 when none).
        let runs: Vec<(Axis, f64)> = after("anisotropy")
            .iter()
            .filter_map(|a| {
                let axis = [Axis::X, Axis::Y, Axis::Z].into_iter().find(|x| a.starts_with(x.name()))?;
                Some((axis, a[1..].parse().ok()?))
            })
            .collect();
        let all = [(Axis::Z, 8.0), (Axis::Y, 8.0), (Axis::Z, 12.0), (Axis::Y, 12.0)];
        anisotropy(if runs.is_empty() { &all } else { &runs });
    }
    if args.iter().any(|a| a == "storage") {
        storage();
    }
    if args.iter().any(|a| a == "convergence") {
        convergence(!args.iter().any(|a| a == "fracture"));
    }
    // `tau=X` and `tolerance=X` anywhere: the settings of the default-scene
    // runs (the solver's defaults otherwise).
    let setting = |name: &str| args.iter().find_map(|a| a.strip_prefix(name)?.parse::<f64>().ok());
    let defaults = FlowOptions::default();
    let tuned = FlowOptions {
        tau: setting("tau=").or(defaults.tau),
        tolerance: setting("tolerance=").unwrap_or(defaults.tolerance),
        ..defaults
    };
    if let Some(at) = args.iter().position(|a| a == "default-slab") {
        // `default-slab [RESOLUTION...]`: the default scene's 5 d slab (6 to 24 when none).
        let resolutions: Vec<f64> = args[at + 1..].iter().map_while(|a| a.parse().ok()).collect();
        let all = [6.0, 8.0, 12.0, 16.0, 20.0, 24.0];
        let slab = FlowOptions { window: Some(DEFAULT_SLAB), ..tuned.clone() };
        default_scene(if resolutions.is_empty() { &all } else { &resolutions }, &slab);
    }
    if let Some(at) = args.iter().position(|a| a == "default") {
        // `default [RESOLUTION...]`: the resolutions that follow (6 and 8 when none).
        let resolutions: Vec<f64> = args[at + 1..].iter().map_while(|a| a.parse().ok()).collect();
        // `threads=N` anywhere: N threads instead of one (k does not depend on it).
        let threads = args.iter().find_map(|a| a.strip_prefix("threads=")?.parse().ok()).unwrap_or(1);
        let bulk = FlowOptions { threads: Some(threads), ..tuned };
        default_scene(if resolutions.is_empty() { &[6.0, 8.0] } else { &resolutions }, &bulk);
    }
}
