//! Packs periodic along the fracture height y (issue 15): valid across the
//! wrap, exact (the brute-force oracle with images), deterministic, the
//! bottom layer's rings, bad input, files and analysis (the flow solver's
//! reading of the periodic axis: proppack-flow's tests).

use std::ops::ControlFlow;

use proppack_core::analysis::{self, ContactOptions, porosity};
use proppack_core::{
    BottomLayer, CheckOptions, Error, Fracture, Options, Packing, Periodic, Rule, Scene, Sizes, StopReason, Support,
    Wall, check, inspect, io, simulate, simulate_with,
};
use proppack_core::{Real, point};
use proptest::prelude::*;

use crate::packing::assert_lowest_positions_and_full;

fn periodic(w: Real, h: Real, l: Real, d: Real) -> Scene {
    Scene::new(w, h, l, d).with_periodic(Periodic::Y)
}

fn pack(scene: &Scene, options: &Options) -> Packing {
    let pack = simulate(scene, options).expect("valid scene");
    if let Err(v) = check(&pack) {
        panic!("{scene:?} {options:?}: {v}");
    }
    assert_eq!(pack.periodic, Periodic::Y);
    assert!(pack.centers.iter().all(|c| (0.0..scene.fracture.height).contains(&c.y)), "a centre outside [0, H)");
    pack
}

fn bytes(p: &Packing) -> Vec<u8> {
    let mut out = Vec::new();
    for (c, r) in p.centers.iter().zip(&p.radii) {
        out.extend_from_slice(format!("{:?},{:?},{:?},{:?}\n", c.x, c.y, c.z, r).as_bytes());
    }
    out
}

/// Whether some sphere touches another only across the wrap (their plain
/// distance is far larger than their minimum-image distance).
fn touches_across_the_wrap(p: &Packing) -> bool {
    let size = p.fracture.size();
    (0..p.len()).any(|i| {
        (i + 1..p.len()).any(|j| {
            let delta = p.centers[j] - p.centers[i];
            let image = p.periodic.minimum_image(delta, size);
            let reach = p.radii[i] + p.radii[j] + 1e-9;
            image.length() <= reach && delta.length() > reach
        })
    })
}

proptest! {
    #![proptest_config(crate::proptest_config(150))]

    /// Random periodic scenes, half of them thin fractures (width between d and 3 d).
    #[test]
    fn random_periodic_scenes_pass_the_checker(
        thin in any::<bool>(),
        w in 1.0f64..6.0,
        h in 2.0f64..8.0,
        l in 1.0f64..6.0,
        d in prop::sample::select(vec![1e-3, 0.6, 1.0, 250.0]),
        seed in any::<u64>(),
    ) {
        let w = if thin { 1.0 + (w - 1.0) * 0.4 } else { w };
        let scene = periodic(w * d, h * d, l * d, d);
        let p = simulate(&scene, &Options::with_seed(seed)).unwrap();
        let report = inspect(&p, &CheckOptions::default()).unwrap();
        prop_assert!(report.is_valid(), "{scene:?} seed {seed}: {:?}", report.violations);
        prop_assert!(report.max_support_residual < 1e-12, "residual {}", report.max_support_residual);
        prop_assert_eq!(p.summary.stop, StopReason::Full);
        prop_assert!(p.centers.iter().all(|c| (0.0..h * d).contains(&c.y)));
    }
}

#[test]
fn every_sphere_goes_to_the_lowest_valid_position_with_images() {
    // The brute-force oracle of `packing.rs`, with every generator tried at
    // its images: a normal slice, a thin one (under 2 d wide), one exactly
    // d wide (a single plane of spheres), and one at 2.3 d high, where a
    // neighbour often comes with two images.
    let scenes = [
        (periodic(4.3, 4.1, 4.6, 1.0), 4),
        (periodic(1.5, 5.2, 5.0, 1.0), 2),
        (periodic(1.0, 5.2, 7.0, 1.0), 3),
        (periodic(3.2, 2.3, 5.0, 1.0), 9),
    ];
    for (scene, seed) in scenes {
        let p = pack(&scene, &Options::with_seed(seed));
        assert!(touches_across_the_wrap(&p), "{scene:?}: nothing touches across the wrap");
        assert_lowest_positions_and_full(&p);
    }
}

#[test]
fn the_checker_sees_an_overlap_across_the_wrap() {
    // Two spheres of d = 1 at y = 0.4 and y = 2.5 in a height of 3: 1.1 apart
    // in the box, 0.9 apart across the wrap.
    let spheres = vec![point(0.5, 0.4, 0.5), point(0.5, 2.5, 0.5)];
    let mut p = Packing::from_arrays(Fracture::new(1.0, 3.0, 1.0), spheres, vec![0.5; 2]).unwrap();
    p.periodic = Periodic::Y;
    let Err(Error::InvalidPack(v)) = check(&p) else { panic!("the wrapped overlap was not seen") };
    assert_eq!(v.0.overlaps, 1);
    assert!((v.0.max_overlap - 0.1).abs() < 1e-12, "{}", v.0.max_overlap);
    // Moved to 1.0 apart across the wrap, they touch: valid.
    p.centers[1].y = 2.4;
    check(&p).unwrap();
}

#[test]
fn same_seed_same_bytes_and_seed_matters() {
    let scene = periodic(3.1, 5.3, 4.0, 0.6);
    let a = pack(&scene, &Options::with_seed(11));
    let b = pack(&scene, &Options::with_seed(11));
    let c = pack(&scene, &Options::with_seed(12));
    assert_eq!(bytes(&a), bytes(&b));
    assert_ne!(bytes(&a), bytes(&c));
    assert!(a.summary.seed_dependent);
    // A height of whole diameters leaves the rings no slack: no randomness.
    let exact = periodic(3.1, 6.0, 3.0, 0.6);
    let (x, y) = (pack(&exact, &Options::with_seed(1)), pack(&exact, &Options::with_seed(2)));
    assert!(!x.summary.seed_dependent);
    assert_eq!(bytes(&x), bytes(&y));
    // The walled scene is a different pack.
    let walled = simulate(&Scene::new(3.1, 5.3, 4.0, 0.6), &Options::with_seed(11)).unwrap();
    assert_ne!(bytes(&a), bytes(&walled));
}

#[test]
fn the_bottom_layer_rings_the_two_fracture_faces() {
    let (d, w, h) = (0.6, 5.0, 7.0);
    let p = pack(&periodic(w, h, 2.0, d), &Options::with_seed(5));
    let bottom = p.summary.bottom_count;
    assert!(p.centers[..bottom].iter().all(|c| (c.z - d / 2.0).abs() < 1e-15));
    assert!(!p.rules.contains(&Rule::Corner), "no corners without y walls");
    // floor(7 / 0.6) = 11 spheres around each face, the first at y = d/2.
    let ring = |wall: Wall| -> Vec<Real> {
        let x = wall.center_coordinate(&p.fracture, d / 2.0);
        let mut ys: Vec<Real> = (0..bottom)
            .filter(|&i| p.rules[i] == Rule::Edge && (p.centers[i].x - x).abs() < 1e-12)
            .map(|i| p.centers[i].y)
            .collect();
        ys.sort_by(Real::total_cmp);
        ys
    };
    for wall in [Wall::XMin, Wall::XMax] {
        let ys = ring(wall);
        assert_eq!(ys.len(), 11, "{wall:?}");
        assert_eq!(ys[0], d / 2.0);
        // Gaps between neighbours, the wrap-around one included: none
        // negative, all of them together the slack, and the wrap-around one
        // not always the largest or zero (it takes its random share).
        let mut gaps: Vec<Real> = ys.windows(2).map(|w| w[1] - w[0] - d).collect();
        gaps.push(h - ys[ys.len() - 1] + ys[0] - d);
        assert!(gaps.iter().all(|&g| g > -1e-12), "{gaps:?}");
        assert!((gaps.iter().sum::<Real>() - (h - 11.0 * d)).abs() < 1e-12);
        assert!(gaps[10] > 1e-6, "the wrap-around gap took no share: {gaps:?}");
    }
    assert_eq!(p.rules[..bottom].iter().filter(|&&r| r == Rule::Edge).count(), 22);
    // The inward fill touches the rings across the wrap too.
    assert!(p.rules[..bottom].contains(&Rule::FloorFill));
    assert!(p.summary.seed_dependent);
    // Every upper sphere records supports placed before it, which the
    // checker confirms touch it (at the minimum image) and hold it.
    for i in bottom..p.len() {
        for s in p.supports[i].iter() {
            if let Support::Sphere(j) = s {
                assert!(j < i);
            }
            assert!(!matches!(s, Support::Wall(Wall::YMin | Wall::YMax)), "sphere {i} leans on a y wall");
        }
        assert_ne!(p.rules[i], Rule::SphereTwoWalls, "sphere {i}: no vertical edges without y walls");
    }
    let report = inspect(&p, &CheckOptions::default()).unwrap();
    assert_eq!((report.bad_supports, report.suspended), (0, 0), "{:?}", report.violations);
}

#[test]
fn regular_and_custom_bottom_layers_wrap_too() {
    // A square layer in a height of whole diameters closes exactly across the wrap.
    let p = pack(&periodic(4.0, 4.0, 4.0, 1.0), &Options { bottom: BottomLayer::Square, ..Options::default() });
    assert_eq!(p.summary.bottom_count, 16);
    pack(&periodic(4.0, 5.5, 3.0, 1.0), &Options { bottom: BottomLayer::Hexagonal, ..Options::default() });
    // One custom sphere in the middle of a wide floor: the fill still
    // starts at the faces, and reaches every part of the floor.
    let custom = BottomLayer::Custom(vec![[3.0, 2.0]]);
    let p = pack(&periodic(6.0, 4.0, 2.0, 1.0), &Options { bottom: custom, ..Options::default() });
    assert!(p.summary.bottom_count >= 16, "{} floor spheres", p.summary.bottom_count);
    // Centres across the wrap are checked with their images.
    let overlapping = BottomLayer::Custom(vec![[1.0, 0.2], [1.0, 3.5]]);
    let e = simulate(&periodic(6.0, 4.0, 2.0, 1.0), &Options { bottom: overlapping, ..Options::default() });
    assert!(matches!(&e, Err(Error::InvalidSphere { index: 1, .. })), "{e:?}");
    let outside = BottomLayer::Custom(vec![[1.0, 4.0]]);
    let e = simulate(&periodic(6.0, 4.0, 2.0, 1.0), &Options { bottom: outside, ..Options::default() }).unwrap_err();
    assert!(e.to_string().contains("outside [0, height) = [0, 4)"), "{e}");
}

#[test]
fn several_sizes_max_particles_and_interruption_work_the_same() {
    let grade = Sizes::Grade("20/40".into());
    for seed in 0..3 {
        for width in [1.7, 5.0] {
            let scene = Scene::with_sizes(width, 6.0, 4.0, grade.clone()).with_periodic(Periodic::Y);
            let p = pack(&scene, &Options::with_seed(seed));
            assert_eq!(p.summary.stop, StopReason::Full);
            assert!(p.summary.classes.iter().all(|c| c.count > 0));
        }
    }
    let scene = periodic(3.0, 3.0, 10.0, 0.6);
    for max in [1, 7, 40, 300] {
        let p = pack(&scene, &Options { max_particles: Some(max), ..Options::default() });
        assert_eq!((p.len(), p.summary.stop), (max, StopReason::MaxParticles));
    }
    let mut seen = 0;
    let p = simulate_with(&periodic(5.0, 10.0, 20.0, 0.6), &Options::default(), |progress| {
        seen += 1;
        if progress.placed >= 2048 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    })
    .unwrap();
    assert_eq!((p.len(), p.summary.stop), (2048, StopReason::Interrupted));
    assert!(seen >= 2);
    check(&p).unwrap();
}

#[test]
fn bad_periodic_input_is_refused_with_the_limit() {
    // Shorter than two largest diameters.
    let e = simulate(&periodic(3.0, 1.1, 3.0, 0.6), &Options::default()).unwrap_err();
    assert_eq!(e, Error::PeriodTooShort { name: "height", value: 1.1, minimum: 1.2 });
    assert_eq!(
        e.to_string(),
        "height 1.1 is too short to be periodic: the shortest periodic height is 1.2, two largest particle diameters"
    );
    // Exactly two diameters is allowed.
    pack(&periodic(3.0, 1.2, 3.0, 0.6), &Options::default());
    // Any other axis.
    for axes in
        [Periodic([true, false, false]), Periodic([false, false, true]), Periodic([true, true, false]), Periodic::ALL]
    {
        let e = simulate(&Scene::new(3.0, 3.0, 3.0, 0.6).with_periodic(axes), &Options::default()).unwrap_err();
        assert_eq!(
            e,
            Error::InvalidName { name: "periodic", value: axes.name(), expected: "none, y".into() },
            "{axes:?}"
        );
    }
    for name in ["x", "xy", "yy", "w", "Y"] {
        let e = Scene::parse_periodic(name).unwrap_err();
        assert_eq!(e.to_string(), format!("periodic {name:?} is invalid: must be one of none, y"));
    }
    assert_eq!(Scene::parse_periodic("y"), Ok(Periodic::Y));
    assert_eq!(Scene::parse_periodic(""), Ok(Periodic::NONE));
}

#[test]
fn files_keep_the_periodic_axis() {
    let p = pack(&periodic(3.0, 4.1, 3.0, 0.6), &Options::with_seed(3));
    let dir = tempfile::tempdir().unwrap();
    for ext in ["csv", "vtp", "data", "xyz"] {
        let path = dir.path().join(format!("pack.{ext}"));
        io::write(&path, &p).unwrap();
        // Every format keeps the box, so the period is the simulated one.
        let loaded = io::read(&path, &io::ReadOptions::default()).unwrap();
        assert!(!loaded.box_inferred, "{ext}");
        let back = loaded.pack;
        assert_eq!(back.fracture, p.fracture, "{ext}");
        assert_eq!(back.centers, p.centers, "{ext}");
        assert_eq!(back.periodic, Periodic::Y, "{ext}");
        assert_eq!(back.len(), p.len());
        check(&back).unwrap_or_else(|v| panic!("{ext}: {v}"));
    }
}

#[test]
fn analysis_counts_images_across_the_wrap() {
    let p = pack(&periodic(4.0, 5.3, 4.0, 1.0), &Options::with_seed(2));
    // Spheres cut by y = 0 continue across y = H: the box's exact porosity
    // is one minus the spheres' volume over the box volume.
    let volume: Real = p.radii.iter().map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r).sum();
    let exact = 1.0 - volume / p.fracture.volume();
    assert!((porosity(&p) - exact).abs() < 1e-12, "{} vs {exact}", porosity(&p));
    assert!((p.summary.solid_fraction - (1.0 - exact)).abs() < 1e-12);
    // The voxel image draws the images too: its solid fraction is the exact
    // one (the parts of spheres cut off at y = 0 or H, about 0.05, would be missing).
    let image = analysis::voxelize(&p, &analysis::VoxelOptions::per_diameter(10.0)).unwrap();
    let voxel_solid = image.solid_count() as Real / image.data.len() as Real;
    assert!((voxel_solid - (1.0 - exact)).abs() < 0.01, "voxels {voxel_solid} vs exact {}", 1.0 - exact);
    // Every recorded sphere support is a contact, across the wrap too.
    let contacts = analysis::contacts(&p, &ContactOptions::default()).unwrap();
    let pairs: std::collections::HashSet<(usize, usize)> = contacts.spheres.iter().map(|c| (c.i, c.j)).collect();
    for (i, supports) in p.supports.iter().enumerate() {
        for s in supports.iter() {
            if let Support::Sphere(j) = s {
                assert!(pairs.contains(&(i.min(j), i.max(j))), "support {j} of {i} is not a contact");
            }
        }
    }
}

#[test]
fn small_grains_gather_at_the_faces_but_not_along_y() {
    // The walled counterpart is `sizes::side_walls_gather_small_grains`: the
    // smallest 20/40 class is enriched within one d_max of every side wall
    // (about 0.54 against 0.46 requested). Periodic in y, the enrichment
    // stays at the fracture faces and is gone at y = 0 / y = H, where the
    // fraction is the interior's. Measured on these seeds (fixed, so the
    // test cannot fail by chance): a regression guard with a tolerance.
    let sizes = Sizes::Grade("20/40".into());
    let classes = sizes.classes(proppack_core::LengthUnit::Millimetre).unwrap();
    let (d, requested, small) = (classes.max_diameter(), classes.number_fractions[3], 0.5 * classes.diameters[3]);
    // (small, all) at the faces, at the y ends, inside.
    let mut counts = [[0usize; 2]; 3];
    for seed in 0..2 {
        let p = pack(
            &Scene::with_sizes(6.0, 12.0, 12.0, sizes.clone()).with_periodic(Periodic::Y),
            &Options::with_seed(seed),
        );
        let [w, h, l] = p.fracture.size();
        for (c, &r) in p.centers.iter().zip(&p.radii) {
            let (face, end) = (c.x.min(w - c.x), c.y.min(h - c.y));
            if c.z < 2.0 * d || c.z > l - 3.0 * d {
                continue;
            }
            let place = if face < d {
                0
            } else if face > 2.0 * d && end < d {
                1
            } else if face > 2.0 * d && end > 2.0 * d {
                2
            } else {
                continue;
            };
            counts[place][0] += usize::from((r - small).abs() < 1e-12);
            counts[place][1] += 1;
        }
    }
    let [faces, ends, inside] = counts.map(|[s, all]| s as Real / all as Real);
    eprintln!(
        "smallest class: {faces:.4} at the faces, {ends:.4} at the y ends, {inside:.4} inside, {requested:.4} requested"
    );
    assert!(faces > 1.1 * requested, "faces {faces}, requested {requested}");
    assert!(ends < requested && inside < requested, "ends {ends}, inside {inside}, requested {requested}");
    assert!((ends - inside).abs() < 0.04, "ends {ends} against inside {inside}");
}
