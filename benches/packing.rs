//! Criterion benchmarks of the packer on the scenes of BENCHMARKS.md.
//!
//! `cargo bench -p proppack-core --bench packing` (add `-- 1M` for one scene).
//! Before timing a scene it prints the accuracy of one run beside the
//! numbers criterion reports: spheres, solid fraction, the checker's
//! deepest overlap and largest support-tangency residual (in d), and the
//! number of suspended spheres.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use proppack_core::{CheckOptions, Options, Scene, inspect, simulate};

/// The benchmark scenes (mm): the 5 x 20 x 20 default slice (~10,000
/// spheres), and two longer slices of a 100 mm tall fracture.
pub const SCENES: [(&str, Scene); 3] = [
    ("10k", Scene::new(5.0, 20.0, 20.0, 0.6)),
    ("200k", Scene::new(5.0, 100.0, 80.0, 0.6)),
    ("1M", Scene::new(5.0, 100.0, 390.0, 0.6)),
];

fn packing(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(20));
    let options = Options::with_seed(1);
    for (name, scene) in &SCENES {
        let pack = simulate(scene, &options).expect("valid scene");
        let report = inspect(&pack, &CheckOptions::default());
        eprintln!(
            "{name}: {} spheres, solid fraction {:.4}, max overlap {:.2e} d, max support residual {:.2e} d, \
             suspended {}, valid {}",
            pack.len(),
            pack.summary.solid_fraction,
            report.max_overlap,
            report.max_support_residual,
            report.suspended,
            report.is_valid()
        );
        group.throughput(Throughput::Elements(pack.len() as u64));
        group.bench_with_input(BenchmarkId::from_parameter(name), scene, |b, scene| {
            b.iter(|| simulate(scene, &options).expect("valid scene"));
        });
    }
    group.finish();
}

criterion_group!(benches, packing);
criterion_main!(benches);
