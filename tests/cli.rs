//! The `rodchain solve` command line: the case format's claims, checked on the built binary.
//!
//! Each test runs `rodchain solve` on a file of `tests/data/` named for its claim (or on a
//! case built from another's output, through stdin) and checks the one JSON object on
//! stdout and the exit code: 0 converged, 2 invalid, 3 unreachable, 4 diverged, 5 unstable.
#![cfg(feature = "cli")]

use std::io::Write;
use std::process::{Command, Stdio};

use serde_json::{json, Value};

#[path = "cli/bench.rs"]
mod bench;
#[path = "cli/obstacles.rs"]
mod obstacles;
#[path = "cli/rejections.rs"]
mod rejections;
#[path = "cli/sections.rs"]
mod sections;
#[cfg(feature = "urdf")]
#[path = "cli/urdf_sections.rs"]
mod urdf_sections;

/// One run of the binary.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    output: Value,
}

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Runs `rodchain solve <args>`, feeding `stdin` when given.
fn rodchain(args: &[&str], stdin: Option<&str>) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .arg("solve")
        .args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the rodchain binary starts");
    if let (Some(text), Some(mut pipe)) = (stdin, child.stdin.take()) {
        pipe.write_all(text.as_bytes()).expect("stdin is writable");
    }
    let out = child.wait_with_output().expect("rodchain runs to the end");
    let stdout = String::from_utf8(out.stdout).expect("stdout is UTF-8");
    // serde_json rejects trailing values, so this also checks "exactly one JSON value".
    let output: Value = serde_json::from_str(&stdout)
        .unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}): {stdout}"));
    assert!(output.is_object(), "stdout is not a JSON object: {stdout}");
    Run {
        code: out.status.code().expect("rodchain exits with a code"),
        stdout,
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
        output,
    }
}

fn solve_file(name: &str) -> Run {
    rodchain(&[&data(name)], None)
}

fn solve_json(case: &Value) -> Run {
    rodchain(&["-"], Some(&case.to_string()))
}

fn read_case(name: &str) -> Value {
    let text = std::fs::read_to_string(data(name)).expect("the test case exists");
    serde_json::from_str(&text).expect("the test case is JSON")
}

fn converged(run: &Run) -> &Value {
    assert_eq!(run.code, 0, "not converged: {}{}", run.stdout, run.stderr);
    assert_eq!(run.output["status"], "converged");
    &run.output
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a vector is an array");
    assert_eq!(a.len(), 3, "a vector has 3 components: {v}");
    [0, 1, 2].map(|i| a[i].as_f64().expect("a component is a number"))
}

fn rows3(v: &Value) -> [[f64; 3]; 3] {
    let a = v.as_array().expect("a rotation is an array of rows");
    assert_eq!(a.len(), 3, "a rotation has 3 rows: {v}");
    [0, 1, 2].map(|i| vec3(&a[i]))
}

type V3 = [f64; 3];
fn sub(a: V3, b: V3) -> V3 {
    [0, 1, 2].map(|i| a[i] - b[i])
}
fn add(a: V3, b: V3) -> V3 {
    [0, 1, 2].map(|i| a[i] + b[i])
}
fn scale(s: f64, a: V3) -> V3 {
    a.map(|x| s * x)
}
fn cross(a: V3, b: V3) -> V3 {
    [0, 1, 2].map(|i| a[(i + 1) % 3] * b[(i + 2) % 3] - a[(i + 2) % 3] * b[(i + 1) % 3])
}
fn norm(a: V3) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The case `name` with its tip replaced by `tip` and its model by `auto`.
fn with_tip(name: &str, tip: Value) -> Value {
    let mut case = read_case(name);
    case["tip"] = tip;
    case["model"] = json!("auto");
    case
}

/// Solves the load case `name`, clamps (or pins) its tip where it went, and checks that
/// the held tip's reaction is the load: force and moment within 1e-6 of the load's size.
///
/// Both solves use the same extensible model (the load case names it, `auto` picks it for
/// a held tip), so the second problem is exactly the inverse of the first; its error is
/// the Newton tolerance (1e-10 scaled residual) times the conditioning, far below 1e-6.
fn held_tip_returns_the_load(name: &str, pin: bool) {
    let load_run = solve_file(name);
    let load = converged(&load_run);
    let tip = &load["tip"];
    let held = if pin {
        json!({ "pin": { "position": tip["position"] } })
    } else {
        json!({ "pose": { "position": tip["position"], "rotation": tip["rotation"] } })
    };
    let held_run = solve_json(&with_tip(name, held));
    let held = converged(&held_run);
    assert_eq!(
        held["model"], load["model"],
        "auto picks the load case's model"
    );
    let (f, m) = (
        vec3(&load["tip_wrench"]["force"]),
        vec3(&load["tip_wrench"]["moment"]),
    );
    let (f_held, m_held) = (
        vec3(&held["tip_wrench"]["force"]),
        vec3(&held["tip_wrench"]["moment"]),
    );
    let points = load_run.output["shape"].as_array().map_or(0, Vec::len);
    assert!(points > 1, "the shape has n + 1 points");
    let size = norm(f) + norm(m);
    assert!(
        norm(sub(f_held, f)) <= 1e-6 * size,
        "force {f_held:?} != load {f:?}"
    );
    if pin {
        assert_eq!(m_held, [0.0; 3], "a pin carries no moment");
        assert_eq!(m, [0.0; 3], "the load case for a pin has no couple");
    } else {
        assert!(
            norm(sub(m_held, m)) <= 1e-6 * size,
            "moment {m_held:?} != load {m:?}"
        );
    }
}

#[test]
fn planar_load_tip_pose_fed_back_as_a_pose_returns_the_load() {
    held_tip_returns_the_load("load-planar-alpha-10.json", false);
}

#[test]
fn spatial_load_tip_pose_fed_back_as_a_pose_returns_the_load() {
    held_tip_returns_the_load("load-spatial-force-and-moment.json", false);
}

#[test]
fn load_tip_position_fed_back_as_a_pin_returns_the_force_with_zero_moment() {
    held_tip_returns_the_load("load-planar-force-only.json", true);
}

/// An inextensible planar rod clamped at the α = 3 elastica's tip pose carries the
/// elastica's force P = 3EI/L² along +x (n = 60: the discretisation error is 34/n² ≈ 1 % of
/// P, see tests/hard_cases/held.rs), and no moment.
#[test]
fn an_inextensible_rod_clamped_at_the_elastica_tip_pose_carries_its_load() {
    let run = solve_file("pose-inextensible-elastica-alpha-3.json");
    let out = converged(&run);
    assert_eq!(out["model"], "planar");
    let p = 0.131_946_891_450_771_32;
    let f = vec3(&out["tip_wrench"]["force"]);
    let m = vec3(&out["tip_wrench"]["moment"]);
    assert!(norm(sub(f, [p, 0.0, 0.0])) < 1.5e-2 * p, "force {f:?}");
    assert!(norm(m) < 1e-3 * p, "moment {m:?}");
    assert_eq!(out["stability"]["stable"], true);
}

/// A pose given by its rotation vector counts whole turns: the tip back at the base turned
/// 2π about y is the one-loop circle, held by the pure moment EI·2π/L about y (the
/// discretisation's O((2π/n)²) ≈ 1e-2 relative at n = 60) and no force.
#[test]
fn a_rotation_vector_of_one_turn_asks_for_the_one_loop_circle() {
    let run = solve_file("pose-one-loop-by-rotation-vector.json");
    let out = converged(&run);
    let ei = 56e9 * std::f64::consts::PI * 1e-12 / 4.0;
    let moment = vec3(&out["tip_wrench"]["moment"]);
    let force = vec3(&out["tip_wrench"]["force"]);
    let exact = 2.0 * std::f64::consts::PI * ei;
    assert!(
        (moment[1] - exact).abs() < 1e-2 * exact,
        "moment {moment:?} vs {exact}"
    );
    assert!(norm(force) < 1e-3 * exact, "force {force:?}");
}

#[test]
fn guide_reports_effective_length_and_an_end_moved_along_the_guide_axis() {
    let run = solve_file("guide-fixed-guided.json");
    let out = converged(&run);
    let guide = &read_case("guide-fixed-guided.json")["tip"]["guide"];
    let (p_g, r_g) = (vec3(&guide["position"]), rows3(&guide["rotation"]));
    let total_length = guide["total_length"].as_f64().expect("total_length");
    let l = out["effective_length"]
        .as_f64()
        .expect("a guide reports effective_length");
    assert!(0.0 < l && l <= total_length, "0 < l = {l} ≤ L₀");
    // The guide's z axis is the third column of its rotation.
    let z_g = [r_g[0][2], r_g[1][2], r_g[2][2]];
    let end_expected = add(p_g, scale(total_length - l, z_g));
    let end = &out["end"];
    assert!(
        norm(sub(vec3(&end["position"]), end_expected)) <= 1e-12,
        "end {} != guide + (L₀ − l) z_g = {end_expected:?}",
        end["position"]
    );
    for (row, expected) in rows3(&end["rotation"]).iter().zip(&r_g) {
        assert!(
            norm(sub(*row, *expected)) <= 1e-12,
            "the end keeps the guide's axes"
        );
    }
    // At the guide the tip frame is the guide pose (residual 1e-10 of the length).
    assert!(norm(sub(vec3(&out["tip"]["position"]), p_g)) <= 1e-9);
    // No force along the guide axis: the residual scale is EI/l², EI = E·πr⁴/4.
    let ei = 56.0e9 * std::f64::consts::PI * 1e-12 / 4.0;
    let f = vec3(&out["tip_wrench"]["force"]);
    let along: f64 = (0..3).map(|i| f[i] * z_g[i]).sum();
    assert!(
        along.abs() <= 1e-8 * ei / (l * l),
        "guide force along z: {along}"
    );
}

/// Statics of the whole rod: base + tip (moved to the base point) + weight = 0.
///
/// The weight is computed from the output shape with the solver's own lumping: each
/// element's weight m_e g = ρAδ g (δ = L/n) acts at its centre c_e, half an element past
/// the element's first boundary point along the rod axis before the element's joint,
/// c_e = s_e + R_e e_z δ/2, and the element ends half an element past c_e along the axis
/// after it, s_{e+1} = c_e + R_{e+1} e_z δ/2 (the planar model chosen here cannot stretch).
/// So c_0 = s_0 + z_B δ/2 and c_e = 2 s_e − c_{e−1}: exact, with rounding growing only as
/// n·ε. (The chord midpoints (s_e + s_{e+1})/2 differ from c_e by (R_e − R_{e+1}) e_z δ/4,
/// whose sum telescopes to a moment error (z_B − z_T) δ/4 × W: first order in δ, 1e-3 of
/// the weight's moment here, too coarse for the identity.) Everything else is rounding,
/// so the sums vanish to 1e-9 of the loads' size.
#[test]
fn base_tip_and_weight_wrenches_balance_for_a_gravity_case() {
    let name = "gravity-horizontal-cantilever.json";
    let run = solve_file(name);
    let out = converged(&run);
    assert_eq!(
        out["model"], "planar",
        "auto picks the inextensible planar model"
    );
    let case = read_case(name);
    let rod = &case["rod"];
    let number = |v: &Value| v.as_f64().expect("a number");
    let radius = number(&rod["section"]["circle"]["radius"]);
    let length = number(&rod["length"]);
    let mass_per_length = number(&rod["density"]) * std::f64::consts::PI * (radius * radius);
    let gravity = vec3(&case["gravity"]);
    let base_rotation = rows3(&case["base"]["rotation"]);
    let z_base = [0, 1, 2].map(|i| base_rotation[i][2]);

    let shape: Vec<[f64; 3]> = out["shape"]
        .as_array()
        .expect("shape is an array")
        .iter()
        .map(vec3)
        .collect();
    let n = shape.len() - 1;
    assert_eq!(
        Some(n as u64),
        out["segments"].as_u64(),
        "n + 1 shape points"
    );
    let delta = length / n as f64;
    let weight_e = scale(mass_per_length * delta, gravity);
    let p_base = shape[0];
    let (mut weight_force, mut weight_moment) = ([0.0; 3], [0.0; 3]);
    let mut centre = add(shape[0], scale(0.5 * delta, z_base));
    for (e, boundary) in shape[..n].iter().enumerate() {
        if e > 0 {
            centre = sub(scale(2.0, *boundary), centre);
        }
        weight_force = add(weight_force, weight_e);
        weight_moment = add(weight_moment, cross(sub(centre, p_base), weight_e));
    }
    let total_weight = scale(mass_per_length * length, gravity);
    assert!(norm(sub(weight_force, total_weight)) <= 1e-12 * norm(total_weight));

    let (f_tip, m_tip) = (
        vec3(&out["tip_wrench"]["force"]),
        vec3(&out["tip_wrench"]["moment"]),
    );
    let (f_base, m_base) = (
        vec3(&out["base_wrench"]["force"]),
        vec3(&out["base_wrench"]["moment"]),
    );
    let p_tip = vec3(&out["tip"]["position"]);
    assert!(
        norm(sub(p_tip, shape[n])) <= 1e-15,
        "the tip is the last shape point"
    );
    let m_tip_at_base = add(m_tip, cross(sub(p_tip, p_base), f_tip));
    let force_scale = norm(f_tip) + norm(total_weight);
    let force_sum = add(add(f_base, f_tip), weight_force);
    let moment_sum = add(add(m_base, m_tip_at_base), weight_moment);
    eprintln!(
        "statics: |Σf| = {:.1e} of the forces, |Σm| = {:.1e} of the moments",
        norm(force_sum) / force_scale,
        norm(moment_sum) / (force_scale * length + norm(m_tip))
    );
    assert!(
        norm(force_sum) <= 1e-9 * force_scale,
        "forces do not balance: {force_sum:?}"
    );
    assert!(
        norm(moment_sum) <= 1e-9 * (force_scale * length + norm(m_tip)),
        "moments about the base do not balance: {moment_sum:?}"
    );
}

#[test]
fn tolerance_without_segments_chooses_n_meeting_it() {
    let run = solve_file("tolerance-chooses-segments.json");
    let out = converged(&run);
    let error = out["estimated_error"]
        .as_f64()
        .expect("estimated_error is reported");
    assert!(error <= 1e-3, "estimated error {error} > tolerance 1e-3");
    let n = out["segments"].as_u64().expect("segments");
    assert_eq!(
        out["shape"].as_array().map(Vec::len),
        Some(n as usize + 1),
        "n + 1 shape points"
    );
}

#[test]
fn tolerance_1e_6_reports_an_extrapolated_pair_within_its_estimate_of_the_elastica() {
    let run = solve_file("tolerance-alpha-10-extrapolated.json");
    let out = converged(&run);
    let n = out["segments"].as_u64().expect("segments") as usize;
    assert_eq!(
        out["extrapolated_from"],
        json!([n / 2, n]),
        "{}",
        run.stdout
    );
    assert_eq!(out["shape"].as_array().map(Vec::len), Some(n + 1));
    let estimate = out["estimated_error"].as_f64().expect("estimated_error");
    // The elliptic-integral elastica at α = 10 (rodchain-reference; EI = E·πr⁴/4).
    let ei = 56.0e9 * std::f64::consts::PI * 1e-12 / 4.0;
    let exact = rodchain_reference::elastica::cantilever_tip_force(1.0, ei, 10.0 * ei, 0.0)
        .expect("elastica");
    let tip = vec3(&out["tip"]["position"]);
    let error = norm(sub(tip, exact.position.into()));
    // the estimate is within a factor 3 of the truth (tests/accuracy/tolerance.rs)
    assert!(
        estimate <= 1e-6 && error <= 3.0 * estimate,
        "estimate {estimate:e}, error {error:e}"
    );
}

#[test]
fn stdin_and_pretty_output_give_the_same_result_as_the_file() {
    let name = "load-planar-force-only.json";
    let file = solve_file(name);
    let text = std::fs::read_to_string(data(name)).expect("the test case exists");
    let pretty = rodchain(&["--pretty", "-"], Some(&text));
    assert!(
        pretty.stdout.contains("\n  \"status\""),
        "indented: {}",
        pretty.stdout
    );
    let (mut a, mut b) = (pretty.output, file.output);
    for v in [&mut a, &mut b] {
        v["solve_seconds"] = Value::Null; // wall time differs
    }
    assert_eq!(a, b);
}

#[cfg(target_os = "linux")]
#[test]
fn a_result_that_cannot_be_written_exits_1() {
    let full = std::fs::File::create("/dev/full").expect("/dev/full opens");
    let out = Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .args(["solve", &data("load-planar-force-only.json")])
        .stdout(full)
        .output()
        .expect("rodchain runs");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("cannot write"), "{stderr}");
}

#[test]
fn auto_leaves_the_plane_when_the_planar_equilibrium_is_unstable_out_of_it() {
    // a round rod shortened to 0.7·L between clamps offset 1 cm in the x–z plane: `auto`
    // picks planar-extensible, whose arch (bulging along x) is a saddle in 3-D; the stable
    // arch turns across the offset (along y), which the spatial model solves
    let run = rodchain(&[&data("hard/pose-round-rod-offset-arch-auto.json")], None);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let out = &run.output;
    assert_eq!(out["model"], "thin-extensible");
    assert_eq!(out["stability"]["stable"], true);
    let reach = |axis: usize| {
        out["shape"]
            .as_array()
            .expect("shape")
            .iter()
            .map(|p| p[axis].as_f64().expect("coordinate").abs())
            .fold(0.0, f64::max)
    };
    assert!(reach(1) > 0.3, "the arch across the offset: {}", reach(1));
    assert!(reach(0) < 0.03, "along the offset: {}", reach(0));
}
