//! Criterion benchmark of the flow solver's time loop.
//!
//! `cargo bench -p proppack-flow --bench flow`. A memory-bound lattice: a
//! periodic simple cubic array, c = 0.216, 7 x 7 x 7 cells at 12 nodes per
//! diameter (1.1 million fluid nodes, about 280 MB), 100 steps per
//! iteration, on one thread and on all. Throughput is in fluid-node updates
//! (criterion's elements/s = lattice updates per second). Before timing it
//! prints the accuracy of the same lattice on one cell: the error of k
//! against Zick & Homsy (1982).
//!
//! `flow/triad` is the memory bound to read those numbers against: a
//! STREAM-like triad `a = b + s c` over three arrays of 64 MB on one thread
//! (McCalpin's STREAM counts 24 bytes per element; criterion's bytes/s).
//! A node update moves at least 304 bytes (19 fp64 populations read and
//! written, in place), 340 on average with the streaming table of the odd
//! steps, so triad bandwidth / 340 B bounds the MLUPS of one thread.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use proppack_core::{CellOptions, Form, unit_cell};
use proppack_flow::{FlowOptions, WallTreatment, permeability};

fn flow(c: &mut Criterion) {
    let cell = |cells| {
        unit_cell(Form::Cubic, &CellOptions { diameter: 1.0, solid_fraction: Some(0.216), cells: [cells; 3] })
            .expect("cell")
    };
    let one = cell(1);
    let d = 2.0 * one.radii[0];
    let k = permeability(&one, &FlowOptions { resolution: 12.0, ..FlowOptions::default() }).expect("run").k.unwrap();
    eprintln!("accuracy: k/k_ZickHomsy - 1 = {:+.2e} at 12 nodes per d", k / (d * d / (18.0 * 0.216 * 7.442)) - 1.0);
    let mut group = c.benchmark_group("flow");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(20));
    let n = 1 << 23;
    let (mut a, b, s) = (vec![0.0f64; n], vec![1.0f64; n], vec![2.0f64; n]);
    group.throughput(Throughput::Bytes((24 * n) as u64));
    group.bench_function("triad", |bench| {
        bench.iter(|| {
            for ((a, b), s) in a.iter_mut().zip(&b).zip(&s) {
                *a = b + 3.0 * s;
            }
            std::hint::black_box(&a);
        });
    });
    let big = cell(7);
    let steps = 100;
    for walls in [WallTreatment::Halfway, WallTreatment::Interpolated] {
        for threads in [1, 2] {
            let options = FlowOptions {
                resolution: 12.0,
                walls,
                max_steps: steps,
                threads: Some(threads),
                ..FlowOptions::default()
            };
            let fluid = permeability(&big, &FlowOptions { max_steps: 1, ..options.clone() }).expect("run").fluid_nodes;
            group.throughput(Throughput::Elements((fluid * steps) as u64));
            let id = BenchmarkId::new(walls.name(), format!("{threads} threads"));
            group.bench_with_input(id, &options, |b, options| b.iter(|| permeability(&big, options).expect("run")));
        }
    }
    group.finish();
}

criterion_group!(benches, flow);
criterion_main!(benches);
