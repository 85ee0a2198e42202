//! `rodchain simulate`, run as the built binary.

use std::process::Command;

use serde_json::Value;

use super::*;

/// Runs `rodchain simulate` with `args`; the exit code, stdout and stderr.
fn simulate(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .arg("simulate")
        .args(args)
        .output()
        .expect("the rodchain binary runs");
    (
        out.status.code().expect("an exit code"),
        String::from_utf8(out.stdout).expect("UTF-8"),
        String::from_utf8(out.stderr).expect("UTF-8"),
    )
}

/// One second of the manipulator driven to q1 = 0.3. At q1 = 0.3 the guide is
/// x = r0 sin q1 = 0.022 m off its clamp and z = h0 − r0 (1 − cos q1) = 0.0767 m above it,
/// so l ≈ 0.08 m. At 32 substeps × 8 sweeps (simulate's defaults, given explicitly so the
/// test does not change with them) rapier's impulse joints hold the parallelogram under the
/// rods' ~24 N guide forces; at 8 × 4 they do not (the platform tilts by 0.02 rad and the
/// motor torque is 26 % low; see docs/urdf-extension.md).
#[test]
fn simulate_drives_the_manipulator_to_its_q1_target_with_both_rods_converged() {
    let file = urdf("planar_manipulator.urdf");
    let file = file.to_str().expect("a UTF-8 path");
    let args = [
        "--steps",
        "60",
        "--target",
        "q1=0.3",
        "--substeps",
        "32",
        "--pgs",
        "8",
    ];
    let (code, stdout, stderr) = simulate(&[&[file][..], &args].concat());
    assert_eq!(code, 0, "{stderr}");
    let records: Vec<Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect();
    assert_eq!(records.len(), 60);
    for r in &records {
        for rod in r["rods"].as_array().expect("rods") {
            assert_eq!(rod["status"], "converged", "{rod}");
            let l = rod["effective_length"].as_f64().expect("a length");
            assert!((0.07..0.09).contains(&l), "effective length {l}");
        }
    }
    let last = &records[59];
    let joint = |name: &str, field: &str| {
        last["joints"]
            .as_array()
            .and_then(|j| j.iter().find(|j| j["name"] == name))
            .and_then(|j| j[field].as_f64())
            .unwrap_or_else(|| panic!("{name}.{field} in {last}"))
    };
    let q1 = joint("q1", "position");
    assert!((q1 - 0.3).abs() < 2e-3, "q1 = {q1}");
    // Virtual work: the platform translates with velocity r0 (cos q1, 0, −sin q1) per unit
    // q̇1, the cranks' centres (m_c = 0.05 kg at d = 0.0375 m) with d times that, so
    // τ1 = −r0 Σ f·t − (m_p r0 + 2 m_c d) g·t, f the rods' forces on the platform
    // (−tip_force), t = (cos q1, 0, −sin q1), g = (0, 0, −9.81). Measured: 1.3e-4 relative.
    let t = Vector3::new(q1.cos(), 0.0, -q1.sin());
    let mut want = -(0.1 * 0.075 + 2.0 * 0.05 * 0.0375) * Vector3::new(0.0, 0.0, -9.81).dot(&t);
    for rod in last["rods"].as_array().expect("rods") {
        let f: Vec<f64> = rod["tip_force"]
            .as_array()
            .expect("a force")
            .iter()
            .filter_map(Value::as_f64)
            .collect();
        want -= 0.075 * -Vector3::new(f[0], f[1], f[2]).dot(&t);
    }
    let torque = joint("q1", "torque");
    assert!(
        (torque - want).abs() < 1e-3 * want,
        "motor {torque}, virtual work {want}"
    );
    assert!(
        torque > 1.0,
        "the rods push the platform back towards q1 = 0"
    );
}

#[test]
fn simulate_writes_csv_rows_of_the_header_width() {
    let file = urdf("cantilever_arm.urdf");
    let (code, stdout, stderr) = simulate(&[
        file.to_str().expect("UTF-8"),
        "--steps",
        "10",
        "--every",
        "4",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    // the header, then steps 4, 8 and the last (10)
    assert_eq!(lines.len(), 4, "{stdout}");
    let width = lines[0].split(',').count();
    for l in &lines[1..] {
        assert_eq!(l.split(',').count(), width, "{l}");
    }
    assert!(lines[3].starts_with("10,"), "{}", lines[3]);
}

#[test]
fn simulate_exits_2_naming_the_file_for_a_bad_urdf_or_target() {
    let dir = std::env::temp_dir().join(format!("rodchain-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let bad = dir.join("negative.urdf");
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="-5" shear_modulus="80e9" weight="false"/>"#;
    std::fs::write(&bad, arm_urdf(flexible, "fixed", CYLINDER)).expect("writable");
    let (code, stdout, stderr) = simulate(&[bad.to_str().expect("UTF-8")]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("negative.urdf:11:") && stderr.contains("youngs_modulus"),
        "{stderr}"
    );
    let file = urdf("cantilever_arm.urdf");
    let (code, _, stderr) = simulate(&[file.to_str().expect("UTF-8"), "--target", "elbow=1"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("joint `elbow`") && stderr.contains("`shoulder`"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A ramped run of the flexible arm: the summary on stderr names the rod, its model and n
/// and says it converged at every step; the records carry the model, n and substeps, and
/// the shoulder follows its ramp (half-way at t = 1 s of a 2 s ramp, reached after).
#[test]
fn simulate_ramps_a_target_and_summarises_the_run() {
    let file = urdf("flexible_arm.urdf");
    let (code, stdout, stderr) = simulate(&[
        file.to_str().expect("UTF-8"),
        "--steps",
        "240",
        "--ramp",
        "shoulder=-0.4@2",
        "--progress",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("240 steps") && stderr.contains("forearm: thin-extensible n = 40"),
        "{stderr}"
    );
    assert!(stderr.contains("converged at every step"), "{stderr}");
    // stderr is not a terminal here: --progress prints a line every tenth of the run
    assert!(stderr.contains("step 120/240 (50 %)"), "{stderr}");
    let records: Vec<Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    let rod = &records[0]["rods"][0];
    assert_eq!(
        (rod["model"].as_str(), rod["segments"].as_u64()),
        (Some("thin-extensible"), Some(40))
    );
    assert!(records[0]["substeps"].as_u64().is_some_and(|m| m >= 1));
    let shoulder = |r: &Value, field: &str| {
        r["joints"]
            .as_array()
            .and_then(|j| j.iter().find(|j| j["name"] == "shoulder"))
            .and_then(|j| j[field].as_f64())
            .expect("shoulder")
    };
    // half-way (t = 1 s): the motor (k = 800, c = 40) lags the ramp by about c/k = 0.05 s
    // (0.01 rad) and the arm's weight (~6.5 N·m) sags it by ~0.008 rad
    let half = shoulder(&records[59], "position");
    assert!((half + 0.2).abs() < 0.035, "{half}");
    // settled (t = 4 s): within the sag of the target. The motor law q = target − τ/k holds
    // only to ~5e-3 rad here: at 32 × 8 rapier's joint rows in the chain have not converged
    // to it, which is why the torque is read from the motor's impulse (the settled torque
    // matches statics to ~1e-5 when they have, tests/engine/moving_bodies.rs)
    let (q, tau) = (
        shoulder(&records[239], "position"),
        shoulder(&records[239], "torque"),
    );
    assert!((q + 0.4).abs() < 0.015, "q = {q}");
    assert!(
        (q - (-0.4 - tau / 800.0)).abs() < 1e-2,
        "q = {q}, τ = {tau}"
    );
}

/// A hand pulled along the rod's axis, 0.3 m beyond its reach, by a stiff slide: the rod
/// fails (unreachable) at every step from the first; the run exits 4, and with --fail-fast it
/// stops at that step.
#[test]
fn simulate_exits_4_when_a_rod_ends_failed_and_fail_fast_stops_at_the_first() {
    let text = r#"<?xml version="1.0"?>
<robot name="pull" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="stand"><inertial><mass value="5"/><inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial></link>
  <link name="rod"><visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.002" length="0.4"/></geometry></visual></link>
  <joint name="clamp" type="fixed"><parent link="stand"/><child link="rod"/></joint>
  <link name="hand"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="stand"/><child link="hand"/><origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1e6" velocity="1"/></joint>
  <rodchain:motor joint="slide" type="position" stiffness="1e9" damping="1e6" target="0"/>
  <rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false">
    <rodchain:tip type="clamp" link="hand"/>
  </rodchain:flexible>
</robot>"#;
    let dir = std::env::temp_dir().join(format!("rodchain-pull-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join("pull.urdf");
    std::fs::write(&path, text).expect("writable");
    let file = path.to_str().expect("UTF-8");
    let (code, stdout, stderr) = simulate(&[file, "--steps", "30", "--target", "slide=0.3"]);
    assert_eq!(code, 4, "{stderr}");
    assert!(
        stderr.contains("failed in") && stderr.contains("unreachable"),
        "{stderr}"
    );
    assert_eq!(stdout.lines().count(), 30);
    let (code, stdout, stderr) = simulate(&[
        file,
        "--steps",
        "30",
        "--target",
        "slide=0.3",
        "--fail-fast",
    ]);
    assert_eq!(code, 4, "{stderr}");
    assert!(stderr.contains("--fail-fast"), "{stderr}");
    assert!(stdout.lines().count() < 30, "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A prismatic joint's motor applies a force, not a torque: its records name it `force`
/// (N), in JSON and in the CSV header, beside a revolute joint's `torque`.
#[test]
fn a_prismatic_motor_reports_a_force_and_a_revolute_one_a_torque() {
    let text = r#"<?xml version="1.0"?>
<robot name="slide" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="stand"><inertial><mass value="5"/><inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial></link>
  <link name="rod"><visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.002" length="0.4"/></geometry></visual></link>
  <joint name="clamp" type="fixed"><parent link="stand"/><child link="rod"/></joint>
  <link name="carriage"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="stand"/><child link="carriage"/><origin xyz="0 0 0.4"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1e6" velocity="1"/></joint>
  <rodchain:motor joint="slide" type="position" stiffness="1e5" damping="1e3" target="0"/>
  <link name="hand"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="roll" type="revolute"><parent link="carriage"/><child link="hand"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1e3" velocity="1"/></joint>
  <rodchain:motor joint="roll" type="position" stiffness="1e3" damping="10" target="0"/>
  <rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false">
    <rodchain:tip type="clamp" link="hand"/>
  </rodchain:flexible>
</robot>"#;
    let dir = std::env::temp_dir().join(format!("rodchain-slide-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join("slide.urdf");
    std::fs::write(&path, text).expect("writable");
    let file = path.to_str().expect("UTF-8");
    let (code, stdout, stderr) = simulate(&[file, "--steps", "2"]);
    assert_eq!(code, 0, "{stderr}");
    let record: Value =
        serde_json::from_str(stdout.lines().last().expect("a record")).expect("a JSON record");
    let joints = record["joints"].as_array().expect("joints");
    let joint = |name: &str| {
        joints
            .iter()
            .find(|j| j["name"] == name)
            .unwrap_or_else(|| panic!("no `{name}` in {record}"))
    };
    let (slide, roll) = (joint("slide"), joint("roll"));
    assert!(
        slide.get("force").is_some() && slide.get("torque").is_none(),
        "{slide}"
    );
    assert!(
        roll.get("torque").is_some() && roll.get("force").is_none(),
        "{roll}"
    );
    let (code, stdout, stderr) = simulate(&[file, "--steps", "1", "--format", "csv"]);
    assert_eq!(code, 0, "{stderr}");
    let header: Vec<&str> = stdout
        .lines()
        .next()
        .expect("a header")
        .split(',')
        .collect();
    for column in [
        "slide.position",
        "slide.force",
        "roll.position",
        "roll.torque",
    ] {
        assert!(header.contains(&column), "no `{column}` in {header:?}");
    }
    assert!(!header.contains(&"slide.torque"), "{header:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `--shape`: each rod's record carries its n + 1 centreline points and material frames;
/// the wrist's roll twists the rod, so the frames' x axes turn along it, from the base's to
/// the hand's (the tip frame's x axis is turned about z by the roll joint's angle).
#[test]
fn simulate_shape_gives_the_rods_points_and_frames_showing_the_twist() {
    let file = urdf("wrist_twist.urdf");
    let (code, stdout, stderr) = simulate(&[
        file.to_str().expect("UTF-8"),
        "--steps",
        "120",
        "--every",
        "120",
        "--target",
        "wrist_roll=1",
        "--shape",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let record: Value =
        serde_json::from_str(stdout.lines().last().expect("a record")).expect("JSON");
    let shape = &record["rods"][0]["shape"];
    let points = shape["points"].as_array().expect("points");
    let rotations = shape["rotations"].as_array().expect("rotations");
    assert_eq!((points.len(), rotations.len()), (41, 41));
    // the x axis of a frame: the first column of its row-major rotation
    let x_angle = |r: &Value| {
        let m = |i: usize, j: usize| r[i][j].as_f64().expect("a number");
        m(1, 0).atan2(m(0, 0))
    };
    let roll = record["joints"]
        .as_array()
        .and_then(|j| j.iter().find(|j| j["name"] == "wrist_roll"))
        .and_then(|j| j["position"].as_f64())
        .expect("the roll");
    assert!(
        x_angle(&rotations[0]).abs() < 1e-9,
        "the base frame is the stand's"
    );
    assert!(
        (x_angle(&rotations[40]) - roll).abs() < 1e-4,
        "tip twist {} against the roll {roll}",
        x_angle(&rotations[40])
    );
    // and the twist grows along the rod (uniform torsion: half-way, half the roll)
    assert!(
        (x_angle(&rotations[20]) - roll / 2.0).abs() < 2e-2,
        "{}",
        x_angle(&rotations[20])
    );
}

/// A trajectory table drives the flexible arm's shoulder out and back (waypoints at 0, 1 and
/// 2 s; the motor lags by ~c/k = 0.05 s and the weight sags it by ~0.01 rad): at 1 s near the
/// middle waypoint, settled at the last; a table with a bad line exits 2 naming file and line
/// before any record, and so do two ramps of one joint.
#[test]
fn simulate_follows_a_trajectory_table_and_rejects_a_bad_one() {
    let dir = std::env::temp_dir().join(format!("rodchain-trajectory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let table = dir.join("shoulder.csv");
    std::fs::write(
        &table,
        "# out and back\ntime,shoulder\n0,0\n1,-0.4\n2,-0.2\n",
    )
    .expect("written");
    let file = urdf("flexible_arm.urdf");
    let file = file.to_str().expect("UTF-8");
    let (code, stdout, stderr) = simulate(&[
        file,
        "--steps",
        "240",
        "--trajectory",
        table.to_str().expect("UTF-8"),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let records: Vec<Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    let shoulder = |r: &Value| {
        r["joints"]
            .as_array()
            .and_then(|j| j.iter().find(|j| j["name"] == "shoulder"))
            .and_then(|j| j["position"].as_f64())
            .expect("shoulder")
    };
    let at_one = shoulder(&records[59]);
    assert!((at_one + 0.4).abs() < 0.05, "t = 1 s: {at_one}");
    let settled = shoulder(&records[239]);
    assert!((settled + 0.2).abs() < 0.015, "t = 4 s: {settled}");
    std::fs::write(&table, "time,shoulder\n0,0\n1,oops\n").expect("written");
    let (code, stdout, stderr) = simulate(&[file, "--trajectory", table.to_str().expect("UTF-8")]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("shoulder.csv:3: `oops` in column `shoulder`"),
        "{stderr}"
    );
    let (code, _, stderr) = simulate(&[file, "--ramp", "shoulder=1@1", "--ramp", "shoulder=2@2"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("`shoulder` has two --ramp options"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
