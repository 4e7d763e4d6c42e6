//! How k of a walled random pack converges with the resolution, for
//! BENCHMARKS.md ("Random packs: convergence in a fixed window").
//!
//! ```text
//! cargo run --release -p proppack-flow --example random_convergence -- [RES...] [halfway]
//! ```
//!
//! A 3 x 3 x 7 d pack (d = 1, seed 1, walls on every face), flow along z
//! through the window z = 2-5 d at every resolution (mirrored), tolerance
//! 1e-6, two threads; each row against the finest run, and the error
//! estimate each run reports. Resolutions 12, 16, 24, 32 by default; add
//! `halfway` for halfway walls.

use std::time::Instant;

use proppack_core::{Options, Scene, simulate};
use proppack_flow::{FlowOptions, WallTreatment, permeability};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut resolutions: Vec<f64> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if resolutions.is_empty() {
        resolutions = vec![12.0, 16.0, 24.0, 32.0];
    }
    let walls = if args.iter().any(|a| a == "halfway") { WallTreatment::Halfway } else { WallTreatment::Interpolated };
    let pack = simulate(&Scene::new(3.0, 3.0, 7.0, 1.0), &Options::with_seed(1)).expect("pack");
    println!("| nodes per d | fluid nodes | k/d^2 | vs the finest | error estimate | steps | seconds |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    let mut rows = Vec::new();
    for &resolution in &resolutions {
        let options = FlowOptions {
            resolution,
            walls,
            window: Some([2.0, 5.0]),
            tolerance: 1e-6,
            threads: Some(2),
            ..FlowOptions::default()
        };
        let start = Instant::now();
        let r = permeability(&pack, &options).expect("flow run");
        assert!(r.converged(), "{resolution}: {:?}", r.status);
        rows.push((
            r.resolution,
            r.fluid_nodes,
            r.k.unwrap_or(0.0),
            r.error.map_or(0.0, |e| e.relative),
            r.steps,
            start.elapsed().as_secs_f64(),
        ));
    }
    let finest = rows.iter().fold((0.0, 0.0), |best, row| if row.0 > best.0 { (row.0, row.2) } else { best }).1;
    for (resolution, fluid, k, estimate, steps, seconds) in rows {
        println!(
            "| {resolution:.0} | {fluid} | {k:.5e} | {:+.2} % | {:.1} % | {steps} | {seconds:.0} |",
            100.0 * (k / finest - 1.0),
            100.0 * estimate
        );
    }
}
