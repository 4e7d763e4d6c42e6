//! The `proppack` command line.

fn main() {
    let pack = proppack_core::simulate(&proppack_core::Scene::default(), &proppack_core::Options::default());
    match pack {
        Ok(pack) => println!("{} spheres, solid fraction {:.4}", pack.len(), pack.summary.solid_fraction),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
