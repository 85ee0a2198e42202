//! `rodchain simulate --contacts` (issue 19, item 6): each record lists a colliding rod's
//! contacts with the world's colliders, named by their URDF link, as the solve found them.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// `rodchain simulate` on the contact finger with `args`: exit code, stdout, stderr.
fn simulate(args: &[&str]) -> (i32, String, String) {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/contact_finger.urdf");
    let out = Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .arg("simulate")
        .arg(urdf)
        .args(args)
        .output()
        .expect("the rodchain binary runs");
    (
        out.status.code().expect("an exit code"),
        String::from_utf8(out.stdout).expect("UTF-8"),
        String::from_utf8(out.stderr).expect("UTF-8"),
    )
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a vector");
    [0, 1, 2].map(|i| a[i].as_f64().expect("a number"))
}

#[test]
fn simulate_contacts_lists_the_table_under_the_pressed_finger() {
    // the knuckle ramped to 0.7 rad in 1 s (the straight finger reaches the table at
    // 0.524 rad), then held: pressed on the table's top (z = 0) for the last steps
    let (code, stdout, stderr) =
        simulate(&["--steps", "90", "--ramp", "knuckle=0.7@1", "--contacts"]);
    assert_eq!(code, 0, "{stderr}");
    let last: Value = serde_json::from_str(stdout.lines().last().expect("records")).expect("JSON");
    let finger = &last["rods"][0];
    assert_eq!(finger["name"], "finger");
    let contacts = finger["contacts"].as_array().expect("contacts");
    assert!(!contacts.is_empty(), "{finger}");
    for c in contacts {
        // the table is the base link's <collision> box; the touching point on its top, the
        // normal up, the force on the rod up, the arc length on the 0.25 m finger
        assert_eq!(c["link"], "base", "{c}");
        let (p, n, f) = (vec3(&c["point"]), vec3(&c["normal"]), vec3(&c["force"]));
        assert!(p[2].abs() < 1e-6, "{c}");
        assert!((n[2] - 1.0).abs() < 1e-9, "{c}");
        assert!(f[2] > 0.0, "{c}");
        let s = c["arc_length"].as_f64().expect("s");
        assert!(s > 0.0 && s <= 0.25 + 1e-12, "{c}");
        assert!(c["collider"].as_u64().is_some(), "{c}");
    }
    // without the flag the records carry none
    let (code, stdout, _) = simulate(&["--steps", "2"]);
    assert_eq!(code, 0);
    assert!(!stdout.contains("\"contacts\""));
    // and CSV cannot hold them
    let (code, _, stderr) = simulate(&["--steps", "2", "--contacts", "--format", "csv"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--contacts"), "{stderr}");
}
