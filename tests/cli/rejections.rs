//! Cases refused before any solve (exit 2, the message naming the field) and a target out
//! of reach (exit 3, with its distance).

use super::{solve_file, Run};

/// Checks that `run` is a rejection before any solve: exit 2, stdout only
/// `{"status": "invalid", "message": …}`, the message naming each of `words`, and the same
/// message on stderr.
fn rejected(run: &Run, words: &[&str]) {
    assert_eq!(run.code, 2, "exit code: {}{}", run.stdout, run.stderr);
    let object = run.output.as_object().expect("an object");
    assert_eq!(object.len(), 2, "only status and message: {}", run.stdout);
    assert_eq!(run.output["status"], "invalid");
    let message = run.output["message"].as_str().expect("a message");
    for word in words {
        assert!(message.contains(word), "`{word}` not in: {message}");
    }
    assert!(
        run.stderr.contains(message),
        "stderr lacks the message: {}",
        run.stderr
    );
}

/// A test that the case file is rejected (see [`rejected`]) naming each of the words.
macro_rules! rejects {
    ($($test:ident: $file:literal names $($word:literal),+;)+) => {
        $(
            #[test]
            fn $test() {
                rejected(&solve_file($file), &[$($word),+]);
            }
        )+
    };
}

rejects! {
    an_unknown_field_is_rejected_with_its_path: "bad-unknown-field.json" names "rod.lenght", "line 3";
    a_negative_radius_is_rejected_naming_the_radius: "bad-negative-radius.json" names "rod.section.circle.radius", "positive";
    a_non_orthonormal_rotation_is_rejected_naming_it: "bad-rotation-not-orthonormal.json" names "base.rotation", "orthonormal";
    a_reflection_is_not_a_rotation: "bad-guide-rotation-reflection.json" names "tip.guide.rotation", "determinant +1";
    a_json_syntax_error_is_rejected_with_file_line_and_column: "bad-json-syntax.json" names "bad-json-syntax.json", "line 8, column 3";
    a_missing_tip_is_rejected: "bad-missing-tip.json" names "missing field `tip`";
    two_tip_conditions_are_rejected: "bad-two-tip-conditions.json" names "`tip` must be exactly one of", "load and pin";
    zero_segments_are_rejected: "bad-segments-zero.json" names "segments", "from 1";
    segments_and_tolerance_together_are_rejected: "bad-segments-and-tolerance.json" names "tolerance", "not both";
    a_planar_model_for_a_spatial_load_is_rejected: "bad-planar-model-spatial-load.json" names "model", "x–z plane";
    a_straight_target_of_an_inextensible_model_is_rejected_for_its_axial_force: "bad-inextensible-straight-target.json" names "tip.pose.position", "axial force";
    a_pose_with_both_a_rotation_and_a_rotation_vector_is_rejected: "bad-pose-rotation-and-rotation-vector.json" names "tip.pose", "exactly one";
    a_nonexistent_file_is_rejected_naming_it: "no-such-case.json" names "no-such-case.json", "cannot read";
}

#[test]
fn a_pin_beyond_reach_is_unreachable_with_its_distance() {
    let run = solve_file("pin-unreachable-1.5-length.json");
    assert_eq!(run.code, 3, "{}{}", run.stdout, run.stderr);
    assert_eq!(run.output["status"], "unreachable");
    let message = run.output["message"].as_str().expect("a message");
    // The pin (0.9, 0, 1.2) is √(0.81 + 1.44) = 1.5 m from the base.
    assert!(message.contains("1.500000 m"), "{message}");
    assert!(run.output.get("tip").is_none(), "no solution fields");
}
