//! The URDF extension's section shapes against the case format's: a rod declared in
//! `<rodchain:section>` as an ellipse, or by its properties with recovery `points`, carries
//! in `rodchain simulate --sections` the stresses that `rodchain solve` gives the same rod,
//! section and load as a JSON case.

use std::process::Command;

use serde_json::{json, Value};

use super::{converged, solve_json};

const LENGTH: f64 = 0.3;
const FORCE: [f64; 3] = [0.02, 0.01, 0.0];
const MOMENT: [f64; 3] = [0.0, 0.0, 1e-3];

/// A fixed base and a rod clamped to it along +z, free tip loaded by FORCE and MOMENT (W),
/// weightless, n = 40, full model, with `section` as the `<rodchain:section>` attributes.
fn urdf(section: &str) -> String {
    let v = |a: [f64; 3]| format!("{} {} {}", a[0], a[1], a[2]);
    format!(
        r#"<?xml version="1.0"?>
<robot name="section_rod" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <link name="rod"/>
  <joint name="rod_clamp" type="fixed"><parent link="base"/><child link="rod"/></joint>
  <rodchain:flexible link="rod" youngs_modulus="56e9" shear_modulus="21.5e9" weight="false"
      length="{LENGTH}" model="full" segments="40" allowable_stress="300e6">
    <rodchain:section {section}/>
    <rodchain:tip type="free" force="{}" moment="{}" frame="world"/>
  </rodchain:flexible>
</robot>
"#,
        v(FORCE),
        v(MOMENT)
    )
}

/// The same rod as a case.
fn case(section: Value) -> Value {
    json!({
        "rod": { "length": LENGTH, "section": section, "youngs_modulus": 56e9,
                 "shear_modulus": 21.5e9, "allowable_stress": 300e6 },
        "model": "full",
        "segments": 40,
        "tip": { "load": { "force": FORCE, "moment": MOMENT } }
    })
}

/// The rod's record after one step of `rodchain simulate --sections` without gravity.
fn simulated(name: &str, text: &str) -> Value {
    let dir = std::env::temp_dir().join(format!("rodchain-urdf-sections-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let file = dir.join(format!("{name}.urdf"));
    std::fs::write(&file, text).expect("written");
    let out = Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .args(["simulate", file.to_str().expect("UTF-8")])
        .args(["--steps", "1", "--gravity", "0,0,0", "--sections"])
        .output()
        .expect("runs");
    std::fs::remove_file(&file).ok();
    let stderr = String::from_utf8(out.stderr).expect("UTF-8");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let stdout = String::from_utf8(out.stdout).expect("UTF-8");
    let record: Value =
        serde_json::from_str(stdout.lines().last().expect("a record")).expect("JSON");
    record["rods"][0].clone()
}

/// Both runs' von Mises stress at every section and their peaks agree to `1e-6` relative:
/// the two solves stop at their own Newton tolerances (residual ~1e-10 of the load), far
/// below that, and share the stress recovery, so a wrong shape (another section, other
/// recovery points) or a dropped allowable shows as an O(1) difference.
fn same_stresses(rod: &Value, out: &Value) {
    let (a, b) = (
        rod["sections"].as_array().expect("sections"),
        out["sections"].as_array().expect("sections"),
    );
    assert_eq!(a.len(), b.len());
    let peak = out["stress"]["max_von_mises"].as_f64().expect("a peak");
    assert!(peak > 1e6, "a loaded rod: {peak}");
    for (x, y) in a.iter().zip(b) {
        let (x, y) = (
            x["von_mises"].as_f64().expect("σ_vM"),
            y["von_mises"].as_f64().expect("σ_vM"),
        );
        assert!(
            (x - y).abs() < 1e-6 * peak,
            "σ_vM {x:e} (URDF) vs {y:e} (case)"
        );
    }
    let (p, q) = (&rod["stress"], &out["stress"]);
    for key in [
        "max_von_mises",
        "arc_length",
        "utilisation",
        "allowable_stress",
    ] {
        let (x, y) = (p[key].as_f64().expect(key), q[key].as_f64().expect(key));
        assert!(
            (x - y).abs() <= 1e-6 * y.abs().max(1e-3),
            "{key}: {x} vs {y}"
        );
    }
    for i in 0..2 {
        let (x, y) = (p["point"][i].as_f64(), q["point"][i].as_f64());
        let (x, y) = (x.expect("a point"), y.expect("a point"));
        assert!((x - y).abs() < 1e-9, "point {i}: {x} vs {y}");
    }
}

#[test]
fn a_urdf_ellipse_has_the_stresses_of_the_same_case() {
    let rod = simulated("ellipse", &urdf(r#"semi_x="1.2e-3" semi_y="0.8e-3""#));
    let run = solve_json(&case(
        json!({ "ellipse": { "semi_x": 1.2e-3, "semi_y": 0.8e-3 } }),
    ));
    same_stresses(&rod, converged(&run));
}

#[test]
fn a_urdf_general_section_with_points_has_the_stresses_of_the_same_case() {
    let points = [
        [1e-3, 0.0],
        [0.0, 8e-4],
        [-1e-3, 0.0],
        [0.0, -8e-4],
        [7e-4, 5e-4],
    ];
    let text: Vec<String> = points
        .iter()
        .map(|p| format!("{} {}", p[0], p[1]))
        .collect();
    let rod = simulated(
        "general",
        &urdf(&format!(
            r#"area="2.5e-6" ixx="4e-13" iyy="6e-13" izz="5e-13" points="{}""#,
            text.join(" ")
        )),
    );
    let run = solve_json(&case(json!({ "general": {
        "area": 2.5e-6, "ixx": 4e-13, "iyy": 6e-13, "izz": 5e-13, "points": points } })));
    same_stresses(&rod, converged(&run));
}

#[test]
fn urdf_section_points_are_checked_naming_the_attribute() {
    let dir = std::env::temp_dir().join(format!("rodchain-urdf-points-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let bad = [
        r#"area="2.5e-6" ixx="4e-13" iyy="6e-13" izz="5e-13" points="1e-3 0 2e-3""#,
        r#"area="2.5e-6" ixx="4e-13" iyy="6e-13" izz="5e-13" points="1e-3 zero""#,
        r#"semi_x="1e-3" semi_y="1e-3" points="1e-3 0""#,
        r#"semi_x="1e-3""#,
    ];
    for (i, section) in bad.iter().enumerate() {
        let file = dir.join(format!("bad{i}.urdf"));
        std::fs::write(&file, urdf(section)).expect("written");
        let out = Command::new(env!("CARGO_BIN_EXE_rodchain"))
            .args(["simulate", file.to_str().expect("UTF-8"), "--steps", "1"])
            .output()
            .expect("runs");
        let stderr = String::from_utf8(out.stderr).expect("UTF-8");
        assert_eq!(out.status.code(), Some(2), "{section}: {stderr}");
        let named = if i == 3 { "semi_x" } else { "points" };
        assert!(stderr.contains(named), "{section}: {stderr}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
