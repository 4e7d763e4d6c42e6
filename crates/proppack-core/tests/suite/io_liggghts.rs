//! Integration test: io with LIGGGHTS. A data file written by proppack
//! starts a LIGGGHTS run (where `liggghts` is on PATH) and the pack stays at
//! rest, which checks the units, diameters and box as another code reads them.

use std::fmt::Write as _;
use std::process::Command;

use proppack_core::Fracture;
use proppack_core::io;

use crate::io::small_pack;

/// Steps of the LIGGGHTS run, its time step (s) and the thermo interval.
const LIGGGHTS_STEPS: u32 = 5000;
const LIGGGHTS_DT: f64 = 1e-6;
const LIGGGHTS_THERMO: u32 = 250;
/// Young's modulus of the grains (Pa): softer than quartz (~7e10) so that a
/// time step of 1e-6 s is about 8 % of the Rayleigh time of a 0.6 mm grain.
const LIGGGHTS_YOUNG: f64 = 5e7;

/// The LIGGGHTS input: the pack from `pack.data` (SI units, atom_style
/// sphere), Hertz contacts, gravity along -z, wall planes at the six box
/// faces, thermo output of the atom count and the translational and
/// rotational kinetic energies. `thermo_modify lost ignore` keeps the run
/// going when atoms leave the box, so the count shows it.
fn liggghts_input(fracture: &Fracture) -> String {
    // The box in metres, as the data file writes it (the pack is in mm).
    let m = |mm: f64| format!("{mm}e-3");
    let mut walls = String::new();
    for (axis, side) in ["x", "y", "z"].into_iter().zip(fracture.size()) {
        for (end, at) in [("lo", "0".to_owned()), ("hi", m(side))] {
            writeln!(
                walls,
                "fix wall_{axis}{end} all wall/gran model hertz tangential history primitive type 1 {axis}plane {at}"
            )
            .unwrap();
        }
    }
    format!(
        "# proppack io test: a valid pack read with read_data must sit still under gravity.
atom_style sphere
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
processors 1 1 1
read_data pack.data
neighbor 1e-4 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {LIGGGHTS_YOUNG:e}
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep {LIGGGHTS_DT:e}
fix gravity all gravity 9.81 vector 0.0 0.0 -1.0
{walls}fix integrate all nve/sphere
compute rke all erotate/sphere
thermo_style custom step atoms ke c_rke
thermo_modify lost ignore norm no
thermo {LIGGGHTS_THERMO}
run {LIGGGHTS_STEPS}
"
    )
}

/// Rows `step atoms ke rke` of the thermo table in LIGGGHTS's output.
fn thermo_rows(log: &str) -> Vec<[f64; 4]> {
    let mut rows = Vec::new();
    let mut in_table = false;
    for line in log.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            in_table = true;
            continue;
        }
        if in_table {
            let values: Vec<f64> = words.iter().filter_map(|w| w.parse().ok()).collect();
            if values.len() == 4 && words.len() == 4 {
                rows.push([values[0], values[1], values[2], values[3]]);
            } else {
                in_table = false;
            }
        }
    }
    rows
}

/// A pack written by proppack starts a LIGGGHTS run at rest: `read_data`
/// takes the file as written (atom_style sphere, SI units), no particle is
/// lost, and the kinetic energy stays tiny.
///
/// The energy scale is `N m g d`, the energy of every grain dropping by one
/// diameter. Touching spheres carry no force at zero overlap, so a soft-
/// contact code lets the pack settle a little until its Hertz contacts
/// carry the weight (overlaps δ ~ (m g / (E √R))^(2/3), a few 1e-4 d here);
/// that releases about 4e-4 N m g d of kinetic energy at E = 5e7 Pa, which
/// damping then removes. The thresholds: the largest kinetic energy stays
/// below 1e-2 N m g d (a single overlap of 1 % of d stores about 0.07 N m g
/// d at this stiffness; a unit or radius/diameter mistake gives far more),
/// and at the end (5 ms) the pack is at rest: below 1e-4 N m g d, less
/// than one grain in free fall over the run (1.3e-3 N m g d for 156 grains).
/// Measured with LIGGGHTS 3.8.0 (Debian): max 4.6e-4, final 3e-7 N m g d;
/// the same file with diameters 0.5 % larger gives max 1.2 and final 0.04,
/// 2 % smaller max 0.07 and final 0.06, halved max and final 0.03.
#[test]
fn liggghts_reads_a_pack_that_stays_at_rest() {
    let required = std::env::var("PROPPACK_REQUIRE_LIGGGHTS").is_ok_and(|v| v == "1");
    // Looked up on PATH rather than probed: a bare `liggghts` run would leave a log.liggghts behind.
    let on_path = std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join("liggghts").is_file()));
    if !on_path {
        assert!(!required, "PROPPACK_REQUIRE_LIGGGHTS=1 but `liggghts` is not on PATH (apt-get install -y liggghts)");
        eprintln!(
            "SKIPPED liggghts_reads_a_pack_that_stays_at_rest: `liggghts` is not on PATH (apt-get install -y liggghts)"
        );
        return;
    }
    let pack = small_pack();
    let dir = tempfile::tempdir().unwrap();
    io::write(&dir.path().join("pack.data"), &pack).unwrap();
    std::fs::write(dir.path().join("in.settle"), liggghts_input(&pack.fracture)).unwrap();
    let output = Command::new("liggghts")
        .args(["-in", "in.settle", "-log", "log.settle"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "liggghts failed ({}):\n{log}", output.status);
    let rows = thermo_rows(&log);
    assert_eq!(rows.len(), (LIGGGHTS_STEPS / LIGGGHTS_THERMO + 1) as usize, "thermo table not found:\n{log}");

    // N m g d, with the data file's density (kg/m^3) and lengths in metres.
    let scale: f64 = pack
        .radii
        .iter()
        .map(|&r_mm| {
            let r = r_mm * 1e-3;
            io::DEFAULT_DENSITY * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 9.81 * 2.0 * r
        })
        .sum();
    let kinetic = |row: &[f64; 4]| row[2] + row[3];
    let max_ke = rows.iter().map(kinetic).fold(0.0, f64::max);
    let final_ke = kinetic(rows.last().unwrap());
    eprintln!(
        "LIGGGHTS: {} spheres, {LIGGGHTS_STEPS} steps of {LIGGGHTS_DT:e} s, N m g d = {scale:.3e} J; \
         kinetic energy: max {max_ke:.3e} J ({:.2e} N m g d), final {final_ke:.3e} J ({:.2e} N m g d)",
        pack.len(),
        max_ke / scale,
        final_ke / scale
    );
    for row in &rows {
        assert_eq!(row[1], pack.len() as f64, "step {}: particles lost:\n{log}", row[0]);
    }
    assert!(
        max_ke < 1e-2 * scale,
        "kinetic energy reached {max_ke:e} J, not tiny next to N m g d = {scale:e} J:\n{log}"
    );
    assert!(final_ke < 1e-4 * scale, "final kinetic energy {final_ke:e} J: the pack is not at rest:\n{log}");
}
