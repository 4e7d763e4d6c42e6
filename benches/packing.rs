//! Criterion benchmarks of the packer on the scenes of BENCHMARKS.md.
//!
//! `cargo bench -p proppack-core --bench packing` (add `-- 1M` for one scene).
//! Before timing a scene it prints the accuracy of one run beside the
//! numbers criterion reports: spheres, solid fraction, the checker's
//! deepest overlap and largest support-tangency residual (in d), and the
//! number of suspended spheres, and the bulk solid fraction (2 d from the
//! walls and the top of the pack).

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use proppack_core::analysis::bulk_porosity;
use proppack_core::{CheckOptions, Options, Scene, Sizes, inspect, simulate};

/// The single-size scenes (mm): the 5 x 20 x 20 default slice (~10,000
/// spheres), and two longer slices of a 100 mm tall fracture.
pub const SCENES: [(&str, Scene); 3] = [
    ("10k", Scene::new(5.0, 20.0, 20.0, 0.6)),
    ("200k", Scene::new(5.0, 100.0, 80.0, 0.6)),
    ("1M", Scene::new(5.0, 100.0, 390.0, 0.6)),
];

/// The size-distribution scenes, in the box of the 10k scene: a 20/40 grade
/// (4 classes, equal mass per ASTM sieve interval) and a 6-class log-normal.
fn graded_scenes() -> [(&'static str, Scene); 3] {
    [
        ("single-0.6", Scene::new(5.0, 20.0, 20.0, 0.6)),
        ("grade-20/40", Scene::with_sizes(5.0, 20.0, 20.0, Sizes::Grade("20/40".into()))),
        ("lognormal-6", Scene::with_sizes(5.0, 20.0, 20.0, Sizes::LogNormal { d50: 0.6, sigma: 1.25, classes: 6 })),
    ]
}

/// Prints the accuracy of one run of `scene` and returns its sphere count.
fn accuracy(name: &str, scene: &Scene, options: &Options) -> u64 {
    let pack = simulate(scene, options).expect("valid scene");
    let report = inspect(&pack, &CheckOptions::default()).unwrap();
    let bulk = bulk_porosity(&pack, 2.0).map_or(f64::NAN, |eps| 1.0 - eps);
    eprintln!(
        "{name}: {} spheres, solid fraction {:.4} (bulk {bulk:.4}), max overlap {:.2e} d, \
         max support residual {:.2e} d, suspended {}, valid {}",
        pack.len(),
        pack.summary.solid_fraction,
        report.max_overlap,
        report.max_support_residual,
        report.suspended,
        report.is_valid()
    );
    pack.len() as u64
}

fn packing(c: &mut Criterion) {
    let options = Options::with_seed(1);
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(20));
    for (name, scene) in &SCENES {
        group.throughput(Throughput::Elements(accuracy(name, scene, &options)));
        group.bench_with_input(BenchmarkId::from_parameter(name), scene, |b, scene| {
            b.iter(|| simulate(scene, &options).expect("valid scene"));
        });
    }
    group.finish();
    let mut group = c.benchmark_group("sizes");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(10));
    for (name, scene) in &graded_scenes() {
        group.throughput(Throughput::Elements(accuracy(name, scene, &options)));
        group.bench_with_input(BenchmarkId::from_parameter(name), scene, |b, scene| {
            b.iter(|| simulate(scene, &options).expect("valid scene"));
        });
    }
    group.finish();
}

criterion_group!(benches, packing);
criterion_main!(benches);
