//! The case format's `base.hold`: a pinned base read, solved and reported (the base frame
//! found, zero base moment), and unknown values refused naming the field.

use rodchain::case::{parse, solve_case, validate, CaseOutput};
use rodchain::solve::SolveParams;
use serde_json::{json, Value};

fn case(base: Value) -> Value {
    json!({
        "rod": {
            "length": 1.0,
            "section": { "circle": { "radius": 0.001 } },
            "youngs_modulus": 56.0e9,
            "shear_modulus": 21.5e9,
            "density": 1900.0
        },
        "segments": 30,
        "model": "thin",
        "gravity": [0.0, 0.0, -9.81],
        "base": base,
        "tip": { "load": {} }
    })
}

fn run(case: &Value) -> Result<Value, (String, String)> {
    let parsed = parse(&case.to_string(), "test").map_err(|e| (String::new(), e.to_string()))?;
    let valid = validate(&parsed).map_err(|e| match e {
        rodchain::case::CaseError::Invalid { field, message } => (field, message),
        other => (String::new(), other.to_string()),
    })?;
    let outcome = solve_case(&valid, &SolveParams::default());
    Ok(serde_json::to_value(CaseOutput::of(&outcome)).expect("serialises"))
}

/// A heavy rod on a pin with a free tip, started level: the output's `base` is the frame
/// found (the rod's axis along −z: hanging), the base moment is zero and the tip is L
/// below the pin.
#[test]
fn a_pinned_base_reports_the_base_frame_found_and_no_base_moment() {
    let out = run(&case(json!({ "position": [0, 0, 0], "rotation": [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], "hold": "pin" })))
        .expect("valid");
    assert_eq!(out["status"], "converged", "{out}");
    let axis_z = out["base"]["rotation"][2][2]
        .as_f64()
        .expect("base rotation");
    assert!((axis_z + 1.0).abs() < 1e-9, "{}", out["base"]);
    let tip_z = out["tip"]["position"][2].as_f64().unwrap();
    assert!((tip_z + 1.0).abs() < 1e-9);
    for m in out["base_wrench"]["moment"].as_array().unwrap() {
        assert!(m.as_f64().unwrap().abs() < 1e-9);
    }
    // n chosen for a tolerance: the same base found (each resolution's solve finds it)
    let mut tolerance = case(
        json!({ "position": [0, 0, 0], "rotation": [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], "hold": "pin" }),
    );
    tolerance.as_object_mut().unwrap().remove("segments");
    tolerance["tolerance"] = json!(1e-4);
    let out = run(&tolerance).expect("valid");
    assert_eq!(out["status"], "converged", "{out}");
    assert!((out["base"]["rotation"][2][2].as_f64().unwrap() + 1.0).abs() < 1e-9);
    // a clamped base reports no `base` (its frame is the input's)
    let clamped = run(&case(json!({ "position": [0, 0, 0] }))).expect("valid");
    assert!(clamped.get("base").is_none());
}

/// `base.hold` values other than clamp, pin, guide, free, a guide without its carriage
/// and a carriage without `hold: "guide"` are refused, each naming its field.
#[test]
fn unknown_base_holds_and_misplaced_guides_are_refused_by_field() {
    let refusals = [
        (
            json!({ "hold": "ball" }),
            "base.hold",
            "unknown base condition",
        ),
        (
            json!({ "hold": "guide" }),
            "base.guide",
            "needs `base.guide`",
        ),
        (
            json!({ "hold": "pin", "guide": { "axis": [1, 0, 0] } }),
            "base.guide",
            "is for",
        ),
        (
            json!({ "hold": "guide", "guide": { "axis": [0, 0, 0] } }),
            "base.guide.axis",
            "zero",
        ),
        (
            json!({ "hold": "guide", "guide": { "axis": [1, 0, 0], "stiffness": -1.0 } }),
            "base.guide.stiffness",
            "non-negative",
        ),
    ];
    for (base, field, words) in refusals {
        match run(&case(base.clone())) {
            Err((f, message)) => {
                assert_eq!(f, field, "{base}: {message}");
                assert!(message.contains(words), "{base}: {message}");
            }
            Ok(out) => panic!("{base} accepted: {out}"),
        }
    }
    // a free base with a loaded tip is refused by the solver, naming `base.hold`
    let out = run(&case(json!({ "hold": "free" }))).expect("parses");
    assert_eq!(out["status"], "invalid", "{out}");
    assert!(
        out["message"].as_str().unwrap().contains("base.hold"),
        "{out}"
    );
}
