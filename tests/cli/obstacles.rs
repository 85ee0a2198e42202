//! The case format's `obstacles`, `friction` and `rod.contact_radius`: what is accepted, and
//! that every rejection names its field (checked on the library's parse and validate, the
//! steps `rodchain solve` runs before any solve).

use rodchain::case::{parse, validate, CaseError};
use rodchain::contact::Obstacle;
use serde_json::{json, Value};

/// A planar cantilever case with the given extra fields.
fn case_with(extra: Value) -> Value {
    let mut case = json!({
        "rod": { "length": 1.0, "section": { "circle": { "radius": 0.01 } },
                 "youngs_modulus": 70e9, "shear_modulus": 26e9 },
        "segments": 20,
        "tip": { "load": { "force": [1.0, 0, 0] } }
    });
    for (k, v) in extra.as_object().expect("an object of fields") {
        if k == "rod" {
            for (rk, rv) in v.as_object().expect("rod fields") {
                case["rod"][rk] = rv.clone();
            }
        } else {
            case[k] = v.clone();
        }
    }
    case
}

fn check(case: &Value) -> Result<rodchain::case::ValidCase, CaseError> {
    let c = parse(&case.to_string(), "<test>")?;
    validate(&c)
}

/// Asserts that `case` is rejected and that the message names `field` and has `words`.
fn rejected(case: Value, field: &str, words: &[&str]) {
    let err = check(&case).expect_err("the case is invalid");
    let text = err.to_string();
    assert!(text.contains(field), "`{text}` does not name `{field}`");
    for w in words {
        assert!(text.contains(w), "`{text}` does not say `{w}`");
    }
}

#[test]
fn the_four_obstacle_kinds_are_read_in_world_coordinates() {
    let case = case_with(json!({
        "obstacles": [
            { "plane": { "point": [0.3, 0, 0], "normal": [-2.0, 0, 0] } },
            { "sphere": { "center": [0.5, 0, 0.5], "radius": 0.1 } },
            { "capsule": { "a": [0.4, -1, 0.5], "b": [0.4, 1, 0.5], "radius": 0.05 } },
            { "cuboid": { "center": [0.5, 0, 0.8], "half_extents": [0.1, 0.2, 0.3],
                          "rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]] } }
        ],
        "friction": 0.3
    }));
    let valid = check(&case).expect("valid");
    let env = &valid.environment;
    assert_eq!(env.obstacles.len(), 4);
    assert_eq!(env.friction, 0.3);
    assert_eq!(
        env.radius, 0.01,
        "the contact radius defaults to the circle's"
    );
    match env.obstacles[0] {
        Obstacle::Plane { normal, .. } => assert!((normal.x + 1.0).abs() < 1e-15, "unit normal"),
        ref other => panic!("expected a plane, got {other:?}"),
    }
    // the rotated box: its x half extent 0.1 lies along W's y, its y half extent 0.2 along
    // W's −x
    let along_y = env.obstacles[3].proximity(&nalgebra::Vector3::new(0.5, 0.15, 0.8));
    assert!((along_y.distance - 0.05).abs() < 1e-12, "{along_y:?}");
    let along_x = env.obstacles[3].proximity(&nalgebra::Vector3::new(0.75, 0.0, 0.8));
    assert!((along_x.distance - 0.05).abs() < 1e-12, "{along_x:?}");
}

#[test]
fn without_obstacles_the_environment_is_empty_and_contact_radius_may_be_given() {
    let valid = check(&case_with(json!({ "rod": { "contact_radius": 0.02 } }))).expect("valid");
    assert!(valid.environment.is_empty());
}

#[test]
fn obstacle_errors_name_their_field() {
    let one = |o: Value| case_with(json!({ "obstacles": [o] }));
    rejected(
        one(json!({ "sphere": { "center": [1, 0, 0], "radius": -1.0 } })),
        "obstacles[0].sphere.radius",
        &["positive"],
    );
    rejected(
        one(json!({ "plane": { "point": [1, 0, 0], "normal": [0, 0, 0] } })),
        "obstacles[0].plane.normal",
        &["non-zero", "out of the obstacle"],
    );
    rejected(
        one(json!({ "cuboid": { "center": [1, 0, 0], "half_extents": [0.1, 0, 0.1] } })),
        "obstacles[0].cuboid.half_extents",
        &["positive"],
    );
    rejected(
        one(
            json!({ "cuboid": { "center": [1, 0, 0], "half_extents": [0.1, 0.1, 0.1],
                                "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]] } }),
        ),
        "obstacles[0].cuboid.rotation",
        &["rotation"],
    );
    rejected(
        one(json!({ "capsule": { "a": [1, 0, 0], "b": [1, 1, 0], "radius": 0.0 } })),
        "obstacles[0].capsule.radius",
        &["positive"],
    );
    rejected(
        one(json!({})),
        "obstacles",
        &["exactly one of `plane`", "got none"],
    );
    rejected(
        one(json!({ "sphere": { "center": [1, 0, 0], "radius": 1.0 },
                    "plane": { "point": [0, 0, 0], "normal": [1, 0, 0] } })),
        "obstacles",
        &["got plane and sphere"],
    );
    rejected(
        one(json!({ "sphere": { "centre": [1, 0, 0], "radius": 1.0 } })),
        "centre",
        &["unknown field"],
    );
}

#[test]
fn a_base_inside_an_obstacle_is_rejected_with_its_depth() {
    let case = case_with(json!({
        "obstacles": [
            { "plane": { "point": [0, 0, -1], "normal": [0, 0, 1] } },
            { "sphere": { "center": [0.05, 0, 0], "radius": 0.1 } }
        ]
    }));
    rejected(
        case,
        "obstacles[1]",
        &["base point", "inside", "6.000e-2 m deep"],
    );
}

#[test]
fn friction_and_contact_radius_are_checked() {
    let sphere = json!([{ "sphere": { "center": [1, 0, 0.5], "radius": 0.1 } }]);
    rejected(
        case_with(json!({ "obstacles": sphere, "friction": -0.1 })),
        "friction",
        &["non-negative"],
    );
    rejected(
        case_with(json!({ "friction": 0.2 })),
        "friction",
        &["no `obstacles`"],
    );
    rejected(
        case_with(json!({ "obstacles": sphere, "rod": { "contact_radius": -1.0 } })),
        "rod.contact_radius",
        &["non-negative"],
    );
    let general = json!({ "general": { "area": 1e-4, "ixx": 1e-9, "iyy": 1e-9, "izz": 2e-9 } });
    rejected(
        case_with(json!({ "obstacles": sphere, "rod": { "section": general } })),
        "rod.contact_radius",
        &["general", "outer radius"],
    );
    let ok = check(&case_with(json!({
        "obstacles": sphere, "rod": { "section": general, "contact_radius": 0.0 }
    })))
    .expect("a centreline contact is valid");
    assert_eq!(ok.environment.radius, 0.0);
}

#[test]
fn obstacles_need_a_fixed_number_of_elements() {
    let mut case = case_with(json!({
        "obstacles": [{ "sphere": { "center": [1, 0, 0.5], "radius": 0.1 } }]
    }));
    case.as_object_mut().expect("object").remove("segments");
    rejected(case, "segments", &["fixed number of elements"]);
}

/// Runs the built binary on a data file.
fn solve_data(name: &str) -> Value {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .args(["solve", &path])
        .output()
        .expect("rodchain runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn v3(v: &Value) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::from_iterator((0..3).map(|i| v[i].as_f64().expect("a number")))
}

#[test]
fn solve_reports_contacts_and_the_statics_balance_with_them() {
    // base + tip + weight + Σ contacts = 0, forces and moments about the base point: the
    // printed contacts are the forces the equilibrium holds (base_wrench is the clamp's,
    // from the same statics, so this checks the output's consistency; the contact forces
    // themselves are checked against the references in tests/contact.rs)
    for (file, weight) in [
        ("contact-tip-on-wall.json", 0.0),
        (
            "contact-heavy-rod-on-floor.json",
            1.0 * std::f64::consts::PI * 25e-6 * 2700.0 * 9330.0,
        ),
    ] {
        let out = solve_data(file);
        assert_eq!(out["status"], "converged", "{file}");
        let contacts = out["contacts"].as_array().expect("contacts");
        assert!(!contacts.is_empty(), "{file}");
        let base = &out["base_wrench"];
        let tip = &out["tip_wrench"];
        let tip_point = v3(&out["tip"]["position"]);
        let mut force = v3(&base["force"]) + v3(&tip["force"]);
        let mut moment =
            v3(&base["moment"]) + v3(&tip["moment"]) + tip_point.cross(&v3(&tip["force"]));
        for c in contacts {
            let (p, f) = (v3(&c["position"]), v3(&c["force"]));
            force += f;
            moment += p.cross(&f);
            assert!(
                (v3(&c["normal"]).dot(&f) - f.norm()).abs() < 1e-9 * f.norm(),
                "{c}"
            );
            assert!(c["arc_length"]
                .as_f64()
                .is_some_and(|s| (0.0..=1.0).contains(&s)));
        }
        // the weight, ρ A L g along −z, acts at the centre of the lumped element masses
        let shape: Vec<nalgebra::Vector3<f64>> = out["shape"]
            .as_array()
            .expect("shape")
            .iter()
            .map(v3)
            .collect();
        let n = shape.len() - 1;
        let w = weight / n as f64;
        for e in 0..n {
            // each element's mass at its centre: on the chain's polyline, nearly the chord's
            // midpoint (the kink moves it by δφ/4, under 1e-5 m here)
            let c = (shape[e] + shape[e + 1]) * 0.5;
            let f = nalgebra::Vector3::new(0.0, 0.0, -w);
            force += f;
            moment += c.cross(&f);
        }
        let scale = 1.0 + contacts.iter().map(|c| v3(&c["force"]).norm()).sum::<f64>();
        assert!(
            force.norm() < 1e-8 * scale,
            "{file}: force balance {force:?}"
        );
        assert!(
            moment.norm() < 2e-5 * scale,
            "{file}: moment balance {moment:?}"
        );
    }
}

#[test]
fn a_case_with_friction_is_solved_within_the_cone_and_balances() {
    // the tip pressed on the wall with μ = 0.3, cold: the continuation path from the
    // straight rod, the tip anchored where it first touched (at λ*P) and held there by
    // friction as the load grows. Pinned there, the rod's total tip force stays λ*P, so the
    // wall's force is −(1 − λ*)P, along the normal: sticking needs no tangential force on
    // this path (an anchor at the straight rod counted the approach as slip and leaned it)
    let mut case: Value = serde_json::from_str(
        &std::fs::read_to_string(format!(
            "{}/tests/data/contact-tip-on-wall.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .expect("file"),
    )
    .expect("json");
    case["friction"] = json!(0.3);
    let valid = check(&case).expect("friction is a valid field");
    let params = rodchain::solve::SolveParams::default();
    let outcome = rodchain::case::solve_case(&valid, &params);
    let solved = outcome.result.expect("solved with friction");
    let contacts = solved.contacts.expect("contacts");
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    let c = contacts[0];
    let normal = c.normal.dot(&c.force);
    let tangential = (c.force - c.normal * normal).norm();
    assert!(
        normal > 0.0 && tangential <= 0.3 * normal * (1.0 + 1e-9),
        "{c:?}"
    );
    // the compliance lets the tip creep by ελ (1e-6 of the force's own deflection): the
    // tangential part left is of that order (measured 2.2e-4 of the normal force)
    assert!(
        tangential < 1e-3 * normal,
        "no tangential force on the proportional path: {c:?}"
    );
    // statics with the contact force at its centreline point
    let s = &solved.solution;
    let tip = s.tip.translation.vector;
    let tip_f = s.tip_wrench.force;
    let f = s.base_wrench.force + tip_f + c.force;
    let base = s.shape[0].coords;
    let m = s.base_wrench.moment
        + s.tip_wrench.moment
        + (tip - base).cross(&tip_f)
        + (c.rod_point - base).cross(&c.force);
    let scale = c.force.norm();
    assert!(f.norm() < 1e-9 * scale, "forces {f}");
    assert!(m.norm() < 1e-8 * scale, "moments {m}");
}

#[test]
fn a_base_exactly_on_a_surface_is_accepted() {
    // the tube at the base touches the wall x = r, 6e-18 m deep by rounding (within the
    // 1 % of r accepted, `contact::allowed_depth`)
    let case = case_with(json!({
        "obstacles": [{ "plane": { "point": [0.01 - 6e-18, 0, 0], "normal": [-1, 0, 0] } }]
    }));
    assert!(check(&case).is_ok(), "{:?}", check(&case).err());
}

#[test]
fn a_straight_rod_through_a_box_is_refused_with_exit_2_naming_the_obstacle() {
    // the solve starts from the straight rod, here through the box about mid-span
    let case = case_with(json!({
        "obstacles": [
            { "plane": { "point": [-1, 0, 0], "normal": [1, 0, 0] } },
            { "cuboid": { "center": [0.0, 0, 0.5], "half_extents": [0.05, 0.05, 0.05] } }
        ]
    }));
    let run = super::solve_json(&case);
    assert_eq!(run.code, 2, "{} {}", run.stdout, run.stderr);
    let text = format!("{}{}", run.stdout, run.stderr);
    assert!(
        text.contains("obstacle 1 (cuboid)") && text.contains("straight rod"),
        "{text}"
    );
}
