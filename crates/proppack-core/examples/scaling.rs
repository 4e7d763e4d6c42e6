//! Time and peak memory per sphere of the packer at 1e3 .. 1e6 spheres.
//!
//! `cargo run --release -p proppack-core --example scaling [runs]`
//!
//! Each size runs in a fresh child process (so its peak resident memory,
//! VmHWM, belongs to that size alone), `runs` times (default 3); the table
//! reports the median time, spheres per second, bytes per sphere (the growth
//! of the peak resident memory during `simulate`, over the sphere count),
//! and the accuracy of the pack (checker). The boxes are slices of a
//! 5 mm wide fracture (d = 0.6 mm) whose length sets the size; a CSV copy
//! of the table follows the markdown.

use std::process::Command;
use std::time::Instant;

use proppack_core::{CheckOptions, Options, Scene, inspect, simulate};

/// Box (width, height, length in mm; d = 0.6 mm) for each target size.
const SIZES: [(usize, [f64; 3]); 4] = [
    (1_000, [5.0, 10.0, 4.0]),
    (10_000, [5.0, 100.0, 4.0]),
    (100_000, [5.0, 100.0, 39.0]),
    (1_000_000, [5.0, 100.0, 390.0]),
];

fn peak_resident_bytes() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb * 1024.0)
}

fn child(size: [f64; 3]) {
    let scene = Scene::new(size[0], size[1], size[2], 0.6);
    let before = peak_resident_bytes();
    let start = Instant::now();
    let pack = simulate(&scene, &Options::with_seed(1)).expect("valid scene");
    let seconds = start.elapsed().as_secs_f64();
    let peak = peak_resident_bytes();
    let report = inspect(&pack, &CheckOptions::default()).unwrap();
    println!(
        "{} {} {} {} {} {} {}",
        pack.len(),
        seconds,
        peak,
        before,
        report.max_overlap,
        report.suspended,
        pack.summary.solid_fraction
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() == 3 && args[1] == "--child" {
        let size: Vec<f64> = args[2].split(',').map(|v| v.parse().expect("box size")).collect();
        child([size[0], size[1], size[2]]);
        return;
    }
    let runs: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(3);
    let exe = std::env::current_exe().expect("own path");
    let mut rows = Vec::new();
    for (target, size) in SIZES {
        let size_arg = format!("{},{},{}", size[0], size[1], size[2]);
        let mut samples: Vec<Vec<f64>> = (0..runs)
            .map(|_| {
                let out = Command::new(&exe).args(["--child", &size_arg]).output().expect("child runs");
                String::from_utf8_lossy(&out.stdout).split_whitespace().map(|v| v.parse().unwrap_or(f64::NAN)).collect()
            })
            .collect();
        samples.sort_by(|a, b| a[1].total_cmp(&b[1]));
        let median = samples[samples.len() / 2].clone();
        // Memory of the simulation itself: the growth of the high-water mark
        // of resident memory during `simulate` (the process baseline apart).
        let peak = samples.iter().map(|s| s[2] - s[3]).fold(0.0, f64::max);
        rows.push((target, median, peak));
    }
    println!(
        "| target | spheres | median time (s) | spheres/s | us/sphere | peak RSS growth (MB) | bytes/sphere | max overlap (d) | suspended | solid fraction |"
    );
    println!("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for (target, m, peak) in &rows {
        let n = m[0];
        println!(
            "| {target} | {n} | {:.4} | {:.0} | {:.2} | {:.1} | {:.0} | {:.1e} | {} | {:.4} |",
            m[1],
            n / m[1],
            1e6 * m[1] / n,
            peak / 1e6,
            peak / n,
            m[4],
            m[5],
            m[6]
        );
    }
    // Least-squares slope of log(time) against log(spheres): time ~ N^slope.
    let pts: Vec<(f64, f64)> = rows.iter().map(|(_, m, _)| (m[0].ln(), m[1].ln())).collect();
    let k = pts.len() as f64;
    let (sx, sy) = (pts.iter().map(|p| p.0).sum::<f64>(), pts.iter().map(|p| p.1).sum::<f64>());
    let sxx = pts.iter().map(|p| p.0 * p.0).sum::<f64>();
    let sxy = pts.iter().map(|p| p.0 * p.1).sum::<f64>();
    let slope = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    println!("\nfitted exponent: time ~ N^{slope:.3}");
    println!("\ncsv\nspheres,seconds,peak_bytes_growth");
    for (_, m, peak) in &rows {
        println!("{},{},{}", m[0], m[1], peak);
    }
}
