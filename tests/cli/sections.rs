//! The case format's `sections` and `stress`, and the section shapes and
//! `rod.allowable_stress` of `rod`: statics at the ends, the closed-form stress of a tube at
//! its clamp, and every rejection naming its field.

use serde_json::{json, Value};

use super::{converged, solve_json};

/// A cantilever of the given section under a tip force along x, n = 40.
fn case(section: Value, extra_rod: Value) -> Value {
    let mut case = json!({
        "rod": { "length": 0.5, "section": section,
                 "youngs_modulus": 56e9, "shear_modulus": 21.5e9 },
        "segments": 40,
        "tip": { "load": { "force": [0.01, 0, 0] } }
    });
    for (k, v) in extra_rod.as_object().expect("rod fields") {
        case["rod"][k] = v.clone();
    }
    case
}

fn vec3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().expect("a number"))
}

#[test]
fn sections_run_from_the_base_wrench_to_the_tip_load() {
    let run = solve_json(&case(json!({ "circle": { "radius": 0.001 } }), json!({})));
    let out = converged(&run);
    let sections = out["sections"].as_array().expect("sections");
    assert_eq!(sections.len(), 42, "n + 2 sections");
    // the clamp's section carries minus the support's wrench (base frame = W here)
    let (f0, m0) = (vec3(&sections[0]["force"]), vec3(&sections[0]["moment"]));
    let (bf, bm) = (
        vec3(&out["base_wrench"]["force"]),
        vec3(&out["base_wrench"]["moment"]),
    );
    for i in 0..3 {
        assert!((f0[i] + bf[i]).abs() < 1e-12 && (m0[i] + bm[i]).abs() < 1e-12);
    }
    // the tip's carries the load: |force| = 0.01 N, no moment
    let ft = vec3(&sections[41]["force"]);
    let norm = ft.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!((norm - 0.01).abs() < 1e-12, "tip section force {ft:?}");
    assert_eq!(sections[41]["s"], 0.5);
    // a circle has a shape: every section has its von Mises stress, the peak at the clamp
    assert!(sections.iter().all(|s| s["von_mises"].is_f64()));
    assert_eq!(out["stress"]["arc_length"], 0.0);
    assert!(
        out["stress"].get("utilisation").is_none(),
        "no allowable stress given"
    );
}

#[test]
fn tube_stress_at_the_clamp_is_m_r_over_i_and_utilisation_its_ratio_to_the_allowable() {
    let (ro, ri): (f64, f64) = (1e-3, 0.8e-3);
    let run = solve_json(&case(
        json!({ "tube": { "outer_radius": ro, "inner_radius": ri } }),
        json!({ "allowable_stress": 100e6 }),
    ));
    let out = converged(&run);
    let m0 = vec3(&out["sections"][0]["moment"]);
    let m = m0.iter().map(|c| c * c).sum::<f64>().sqrt();
    let i = std::f64::consts::PI * (ro.powi(4) - ri.powi(4)) / 4.0;
    let exact = m * ro / i;
    let stress = &out["stress"];
    let vm = stress["max_von_mises"].as_f64().expect("a number");
    assert!(
        (vm - exact).abs() < 1e-9 * exact,
        "σ_vM {vm:e}, M r_o/I {exact:e}"
    );
    let u = stress["utilisation"].as_f64().expect("a number");
    assert!((u - vm / 100e6).abs() < 1e-15, "utilisation {u}");
    assert_eq!(stress["allowable_stress"], 100e6);
}

#[test]
fn a_general_section_has_stresses_only_with_its_recovery_points() {
    let general = json!({ "area": 3.14e-6, "ixx": 7.85e-13, "iyy": 7.85e-13, "izz": 1.57e-12 });
    let out = solve_json(&case(json!({ "general": general }), json!({})));
    let out = converged(&out);
    assert!(out.get("stress").is_none() && out["sections"][0].get("von_mises").is_none());
    let mut with_points = general.clone();
    with_points["points"] = json!([[0.001, 0.0], [-0.001, 0.0]]);
    let run = solve_json(&case(json!({ "general": with_points }), json!({})));
    let point = &converged(&run)["stress"]["point"];
    assert_eq!(point[0].as_f64().map(f64::abs), Some(0.001));
}

#[test]
fn bad_shapes_and_allowable_stresses_are_rejected_naming_their_field() {
    let bad = [
        (
            case(
                json!({ "tube": { "outer_radius": 1e-3, "inner_radius": 1e-3 } }),
                json!({}),
            ),
            "rod.section.tube.inner_radius",
        ),
        (
            case(
                json!({ "rectangle": { "width": 0.0, "height": 1e-3 } }),
                json!({}),
            ),
            "rod.section.rectangle.width",
        ),
        (
            case(
                json!({ "ellipse": { "semi_x": 1e-3, "semi_y": -1.0 } }),
                json!({}),
            ),
            "rod.section.ellipse.semi_y",
        ),
        (
            case(
                json!({ "circle": { "radius": 1e-3 } }),
                json!({ "allowable_stress": -5 }),
            ),
            "rod.allowable_stress",
        ),
        (
            case(
                json!({ "general": { "area": 1e-6, "ixx": 1e-13, "iyy": 1e-13, "izz": 2e-13 } }),
                json!({ "allowable_stress": 1e8 }),
            ),
            "rod.allowable_stress",
        ),
        (
            case(
                json!({ "circle": { "radius": 1e-3 }, "tube": { "outer_radius": 1.0, "inner_radius": 0.5 } }),
                json!({}),
            ),
            "rod.section",
        ),
    ];
    for (case, field) in bad {
        let run = solve_json(&case);
        assert_eq!(run.code, 2, "{case}: {}", run.stdout);
        let message = run.output["message"].as_str().expect("a message");
        assert!(
            message.contains(field),
            "`{message}` does not name `{field}`"
        );
    }
}

/// The 4-px polylines of an SVG (the rod's elements), their stroke colours in order.
fn element_strokes(svg: &str) -> Vec<String> {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.contains(r#"stroke-width="4""#))
        .map(|p| {
            let at = p.find(r#"stroke=""#).expect("a stroke") + 8;
            p[at..at + 7].to_string()
        })
        .collect()
}

#[test]
fn svg_draws_each_element_in_the_colour_of_its_stress_and_leaves_the_json_alone() {
    use rodchain::case::section_picture::StressScale;
    let dir = std::env::temp_dir().join(format!("rodchain-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let file = dir.join("case.svg");
    let path = file.to_str().expect("UTF-8");
    // an allowable below the clamp's stress: the clamp's elements exceed it
    let c = case(
        json!({ "ellipse": { "semi_x": 1.2e-3, "semi_y": 0.8e-3 } }),
        json!({ "allowable_stress": 4e6 }),
    );
    let plain = super::rodchain(&["-"], Some(&c.to_string()));
    let drawn = super::rodchain(&["-", "--svg", path], Some(&c.to_string()));
    let (mut a, mut b) = (converged(&plain).clone(), converged(&drawn).clone());
    a["solve_seconds"] = Value::Null;
    b["solve_seconds"] = Value::Null;
    assert_eq!(a, b, "--svg changes nothing on stdout");
    let svg = std::fs::read_to_string(&file).expect("the picture is written");
    // each view draws the 40 elements, each in the scale's colour of its centre section's
    // von Mises stress (sections 1..=n) as the JSON reports it
    let stress = &b["stress"];
    let peak = stress["max_von_mises"].as_f64().expect("a peak");
    let scale = StressScale::new(peak, Some(4e6));
    let expected: Vec<String> = b["sections"].as_array().expect("sections")[1..41]
        .iter()
        .map(|s| {
            let c = scale.colour(s["von_mises"].as_f64().expect("σ_vM"));
            format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
        })
        .collect();
    let strokes = element_strokes(&svg);
    assert_eq!(strokes.len(), 80, "two views of 40 elements");
    assert_eq!(strokes[..40], expected[..]);
    assert_eq!(strokes[40..], expected[..]);
    // past the allowable the clamp's element is a dark red, the unloaded tip's blue
    let rgb = |h: &str| [1, 3, 5].map(|i| u16::from_str_radix(&h[i..i + 2], 16).expect("hex"));
    let (clamp, tip) = (rgb(&strokes[0]), rgb(&strokes[39]));
    assert!(clamp[0] > 2 * clamp[1].max(clamp[2]), "clamp {clamp:?}");
    assert!(tip[2] > 2 * tip[0].max(tip[1]), "tip {tip:?}");
    let u = stress["utilisation"].as_f64().expect("a utilisation");
    assert!(
        u > 1.0 && svg.contains(&format!("utilisation {u:.3}")),
        "{u}"
    );
    assert!(svg.contains(&format!("{:.4} MPa", peak * 1e-6)));
    // no solution: no picture, and the exit code stays the solve's; an unwritable file: 1
    std::fs::remove_file(&file).ok();
    let bad = case(json!({ "circle": { "radius": -1.0 } }), json!({}));
    let run = super::rodchain(&["-", "--svg", path], Some(&bad.to_string()));
    assert_eq!(run.code, 2);
    assert!(!file.exists(), "no picture of an invalid case");
    let nowhere = dir.join("missing-dir").join("case.svg");
    let run = super::rodchain(
        &["-", "--svg", nowhere.to_str().expect("UTF-8")],
        Some(&c.to_string()),
    );
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("missing-dir"), "{}", run.stderr);
    std::fs::remove_dir_all(&dir).ok();
}
