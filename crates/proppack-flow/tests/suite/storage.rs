//! fp32 storage of the populations ([`Storage::F32`]) against fp64: the
//! same steady k to 1e-4 (relative), in 30 % fewer bytes.

use proppack_flow::{FlowOptions, Storage, WallTreatment, permeability};

use super::{cubic_cell, pack_with_nodes_walled_along_z, slit};

/// k at both storages, and the two results' bytes.
fn both(pack: &proppack_core::Packing, options: &FlowOptions) -> ([f64; 2], [usize; 2]) {
    let run = |storage| {
        let result = permeability(pack, &FlowOptions { storage, ..options.clone() }).unwrap();
        assert!(result.converged(), "{storage:?}: {:?} after {} steps", result.status, result.steps);
        assert_eq!(result.storage, storage);
        (result.k.unwrap(), result.bytes)
    };
    let ((k32, b32), (k64, b64)) = (run(Storage::F32), run(Storage::F64));
    ([k32, k64], [b32, b64])
}

#[test]
fn fp32_populations_give_the_fp64_k_within_1e_4() {
    let slit_options = FlowOptions { resolution: 8.0, tau: Some(0.55), tolerance: 1e-7, ..FlowOptions::default() };
    let cell_options = FlowOptions { resolution: 8.0, tolerance: 1e-7, ..FlowOptions::default() };
    let pack_options = FlowOptions { resolution: 6.0, ..FlowOptions::default() };
    for walls in [WallTreatment::Halfway, WallTreatment::Interpolated] {
        for (name, pack, options) in [
            ("slit", slit(1.0, 0.25), &slit_options),
            ("SC cell", cubic_cell("sc", 0.216), &cell_options),
            ("random pack", pack_with_nodes_walled_along_z(), &pack_options),
        ] {
            let ([k32, k64], [b32, b64]) = both(&pack, &FlowOptions { walls, ..options.clone() });
            assert!((k32 / k64 - 1.0).abs() < 1e-4, "{name}, {walls:?}: fp32 {k32}, fp64 {k64}");
            assert!(b32 < b64, "{name}: fp32 holds {b32} bytes, fp64 {b64}");
        }
    }
}

#[test]
fn storage_names_round_trip_and_fp64_is_the_default() {
    assert_eq!(FlowOptions::default().storage, Storage::F64);
    for storage in Storage::ALL {
        assert_eq!(Storage::from_name(storage.name()), Some(storage));
        assert_eq!(Storage::parse("storage", storage.name()).unwrap(), storage);
    }
    let error = Storage::parse("storage", "f16").unwrap_err().to_string();
    assert!(error.contains("f16") && error.contains("f32, f64"), "{error}");
}
