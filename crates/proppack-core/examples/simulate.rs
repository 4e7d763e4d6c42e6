//! Builds the default scene (a 5 x 20 x 20 mm slice of a 20/40 sand pack,
//! d = 0.6 mm), checks it, and prints its summary.
//!
//! `cargo run --release -p proppack-core --example simulate -- [width height length diameter seed]`

use proppack_core::{Options, Scene, check, simulate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse()).collect::<Result<_, _>>()?;
    let scene = match args[..] {
        [w, h, l, d, ..] => Scene::new(w, h, l, d),
        _ => Scene::default(),
    };
    let seed = args.get(4).map_or(1, |&s| s as u64);
    let pack = simulate(&scene, &Options::with_seed(seed))?;
    let s = &pack.summary;
    println!(
        "{} spheres ({} in the bottom layer), solid fraction {:.4}, {:.3} s ({:.0} spheres/s), stop: {:?}",
        s.count,
        s.bottom_count,
        s.solid_fraction,
        s.elapsed_seconds,
        s.count as f64 / s.elapsed_seconds,
        s.stop
    );
    if !s.seed_dependent {
        println!("note: no edge has slack, so every seed gives this same pack");
    }
    check(&pack)?;
    println!("check: ok");
    Ok(())
}
