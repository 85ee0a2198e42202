//! Fuzzing the two readers of user files with generated documents (proptest, in the normal
//! suite): the JSON case parser and validator (and the solve of what they accept), and the
//! URDF extension reader, `rodchain::urdf::parse`. Whatever the document, they return a
//! value or an error with a message, and never panic; an accepted case solves to a finite
//! result or a typed error.
//!
//! Each test runs `CASES` documents (1000 in all per `cargo test`); a longer run:
//! `PROPTEST_CASES=20000 cargo test --release --test fuzz`.

use proptest::prelude::*;
use rodchain::case::{parse, solve_case, validate, CaseOutput};
use rodchain::solve::SolveParams;
use serde_json::{json, Value};

const CASES: u32 = 500;

/// `CASES`, or `PROPTEST_CASES` when set (proptest reads it only for its default config).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CASES)
}

/// A valid case to mutate (every tip kind appears through the mutations below).
fn base_case(tip: usize) -> Value {
    let tips = [
        json!({ "load": { "force": [0.1, 0.0, 0.0], "moment": [0.0, 0.01, 0.0], "frame": "world" } }),
        json!({ "pose": { "position": [0.3, 0.0, 0.9], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]] } }),
        json!({ "pose": { "position": [0.0, 0.0, 0.0], "rotation_vector": [0.0, std::f64::consts::TAU, 0.0] } }),
        json!({ "pin": { "position": [0.2, 0.1, 0.9] } }),
        json!({ "guide": { "position": [0.1, 0.0, 0.9], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "total_length": 1.2 } }),
    ];
    json!({
        "name": "fuzz",
        "rod": {
            "length": 1.0,
            "section": { "circle": { "radius": 0.001 } },
            "youngs_modulus": 56.0e9,
            "shear_modulus": 21.5e9,
            "density": 1900.0
        },
        "segments": 6,
        "model": "auto",
        "gravity": [0.0, 0.0, -9.81],
        "base": { "position": [0, 0, 0], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]] },
        "tip": tips[tip % tips.len()]
    })
}

/// A replacement value: numbers of every scale and sign, strings, arrays of odd lengths,
/// objects, null, booleans.
fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop_oneof![
            Just(0.0),
            Just(-1.0),
            Just(1e-300),
            Just(1e300),
            Just(-1e300),
            Just(f64::MIN_POSITIVE),
            -1e3..1e3f64,
        ]
        .prop_map(|x| json!(x)),
        any::<i64>().prop_map(|x| json!(x)),
        "[a-z_ ]{0,12}".prop_map(Value::String),
        prop::collection::vec(-10.0..10.0f64, 0..5).prop_map(|v| json!(v)),
        Just(json!({})),
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        Just(json!([[1, 0], [0, 1]])),
        Just(json!("planar")),
        Just(json!("thin-extensible")),
    ]
}

/// Every path to a leaf or object of a JSON value.
fn paths(v: &Value, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    if let Value::Object(map) = v {
        for (k, child) in map {
            prefix.push(k.clone());
            out.push(prefix.clone());
            paths(child, prefix, out);
            prefix.pop();
        }
    }
}

/// Applies one mutation at the path: replace (Some) or remove (None) the field.
fn mutate(v: &mut Value, path: &[String], with: Option<Value>) {
    let Some((last, parents)) = path.split_last() else {
        return;
    };
    let mut node = v;
    for key in parents {
        match node.get_mut(key) {
            Some(child) => node = child,
            None => return,
        }
    }
    if let Value::Object(map) = node {
        match with {
            Some(x) => {
                map.insert(last.clone(), x);
            }
            None => {
                map.remove(last);
            }
        }
    }
}

/// Parses, validates and (if accepted) solves; checks that every outcome says something.
fn run_case(text: &str) {
    match parse(text, "fuzz.json") {
        Err(e) => assert!(!e.to_string().is_empty()),
        Ok(case) => match validate(&case) {
            Err(e) => assert!(!e.to_string().is_empty()),
            Ok(valid) => {
                if valid.problem.segments > 40 {
                    return; // a tolerance or a large n: the solve is not what is fuzzed
                }
                let params = SolveParams {
                    max_total_iterations: 60,
                    ..SolveParams::default()
                };
                let outcome = solve_case(&valid, &params);
                let output = CaseOutput::of(&outcome);
                let text = serde_json::to_string(&output).expect("serialisable");
                assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
            }
        },
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Up to four field mutations (replace by any JSON value, or remove) of a valid case,
    /// then up to three character-level edits of its text.
    #[test]
    fn the_case_reader_never_panics_on_generated_documents(
        tip in 0usize..5,
        mutations in prop::collection::vec((any::<prop::sample::Index>(), prop::option::of(value())), 0..4),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<char>(), any::<bool>()), 0..3),
    ) {
        let mut case = base_case(tip);
        for (index, with) in mutations {
            let mut all = Vec::new();
            paths(&case, &mut Vec::new(), &mut all);
            if all.is_empty() {
                break;
            }
            let path = all[index.index(all.len())].clone();
            mutate(&mut case, &path, with);
        }
        let mut text: Vec<char> = serde_json::to_string_pretty(&case).expect("json").chars().collect();
        for (index, c, insert) in edits {
            let at = index.index(text.len().max(1)).min(text.len());
            if insert || at == text.len() {
                text.insert(at, c);
            } else {
                text.remove(at);
            }
        }
        let text: String = text.into_iter().collect();
        run_case(&text);
    }
}

/// The shipped URDF scenes to mutate.
fn scenes() -> [String; 2] {
    let read = |f: &str| {
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(f))
            .expect("scene")
    };
    [
        read("urdf/cantilever_arm.urdf"),
        read("urdf/planar_manipulator.urdf"),
    ]
}

/// A replacement attribute value: numbers of every scale, bad numbers, vectors of the wrong
/// length, names, the empty string.
fn attribute() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e6..1e6f64).prop_map(|x| x.to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("1e400".to_string()),
        Just(String::new()),
        Just("1 2".to_string()),
        Just("1 2 3 4".to_string()),
        "[a-z_]{1,10}",
        Just("clamp".to_string()),
        Just("guide".to_string()),
        Just("free".to_string()),
        Just("thin".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Up to four attribute values of the shipped scenes replaced (any `name="value"` pair,
    /// the rodchain extension's and URDF's alike), then up to three character-level edits.
    #[test]
    fn the_urdf_extension_reader_never_panics_on_generated_documents(
        scene in 0usize..2,
        replacements in prop::collection::vec((any::<prop::sample::Index>(), attribute()), 0..4),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<char>(), any::<bool>()), 0..3),
    ) {
        let mut text = scenes()[scene].clone();
        for (index, with) in replacements {
            // the spans of every attribute value: between `="` and the next `"`
            let starts: Vec<usize> = text.match_indices("=\"").map(|(i, _)| i + 2).collect();
            if starts.is_empty() {
                break;
            }
            let start = starts[index.index(starts.len())];
            let Some(len) = text[start..].find('"') else { continue };
            text.replace_range(start..start + len, &with);
        }
        let mut chars: Vec<char> = text.chars().collect();
        for (index, c, insert) in edits {
            let at = index.index(chars.len().max(1)).min(chars.len());
            if insert || at == chars.len() {
                chars.insert(at, c);
            } else {
                chars.remove(at);
            }
        }
        let text: String = chars.into_iter().collect();
        match rodchain::urdf::parse(&text, "fuzz.urdf") {
            Ok(_) => {}
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
