//! Motor targets from a file: `--trajectory FILE`, a CSV table of times and targets.
//!
//! The first line names the columns: `time` first, then one joint per column. Each further
//! line is one waypoint: the time \[s\] (increasing from line to line, at or after 0) and the
//! targets (rad or m; rad/s or m/s for a velocity motor). Between waypoints each target moves
//! linearly; before the first it is the first's, after the last the last's. Blank lines and
//! lines starting with `#` are skipped. Errors name the file, the line and the column.

use std::path::Path;

/// A table of waypoints for some motor targets.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Trajectory {
    /// The joints, in the table's column order.
    pub(crate) joints: Vec<String>,
    /// The waypoints: (time \[s\], one target per joint), times increasing.
    waypoints: Vec<(f64, Vec<f64>)>,
}

impl Trajectory {
    /// The target of column `j` at time `t` (linear between waypoints, held outside them).
    pub(crate) fn at(&self, j: usize, t: f64) -> f64 {
        let w = &self.waypoints;
        let after = w.partition_point(|(time, _)| *time <= t);
        match after {
            0 => w[0].1[j],
            n if n == w.len() => w[n - 1].1[j],
            n => {
                let ((t0, a), (t1, b)) = (&w[n - 1], &w[n]);
                a[j] + (b[j] - a[j]) * (t - t0) / (t1 - t0)
            }
        }
    }
}

/// Reads a trajectory file.
pub(crate) fn read_trajectory(path: &Path) -> Result<Trajectory, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read the trajectory `{}`: {e}", path.display()))?;
    parse_trajectory(&text, &path.display().to_string())
}

/// Parses the text of a trajectory file named `name` (for the messages).
pub(crate) fn parse_trajectory(text: &str, name: &str) -> Result<Trajectory, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| format!("{name}: empty trajectory (expected a header `time,joint,…`)"))?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    if columns.first() != Some(&"time") || columns.len() < 2 {
        return Err(format!(
            "{name}:{header_line}: the header must be `time` then one joint per column, got `{header}`"
        ));
    }
    let joints: Vec<String> = columns[1..].iter().map(|c| c.to_string()).collect();
    for (k, joint) in joints.iter().enumerate() {
        if joint.is_empty() {
            return Err(format!(
                "{name}:{header_line}: column {} has no joint name",
                k + 2
            ));
        }
        if joints[..k].contains(joint) {
            return Err(format!(
                "{name}:{header_line}: joint `{joint}` appears twice"
            ));
        }
    }
    let mut waypoints: Vec<(f64, Vec<f64>)> = Vec::new();
    for (number, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != columns.len() {
            return Err(format!(
                "{name}:{number}: {} values, the header has {} columns",
                cells.len(),
                columns.len()
            ));
        }
        let mut values = Vec::with_capacity(cells.len());
        for (cell, column) in cells.iter().zip(&columns) {
            let v = cell
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!("{name}:{number}: `{cell}` in column `{column}` is not a finite number")
                })?;
            values.push(v);
        }
        let time = values.remove(0);
        if time < 0.0 || waypoints.last().is_some_and(|(t, _)| time <= *t) {
            return Err(format!(
                "{name}:{number}: time {time} s must be at or after 0 and after the line before's"
            ));
        }
        waypoints.push((time, values));
    }
    if waypoints.is_empty() {
        return Err(format!(
            "{name}: the trajectory has a header but no waypoint"
        ));
    }
    Ok(Trajectory { joints, waypoints })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_move_linearly_between_waypoints_and_hold_outside_them() {
        let t = parse_trajectory(
            "# a shoulder move and back\ntime, shoulder, elbow\n0.5, 0, 0.1\n1.5, 0.4, 0.1\n\n2.5, 0.0, -0.2\n",
            "arm.csv",
        )
        .expect("a trajectory");
        assert_eq!(t.joints, ["shoulder", "elbow"]);
        assert_eq!(t.at(0, 0.0), 0.0);
        assert!((t.at(0, 1.0) - 0.2).abs() < 1e-15);
        assert_eq!(t.at(0, 1.5), 0.4);
        assert!((t.at(1, 2.0) - -0.05).abs() < 1e-15);
        assert_eq!(t.at(1, 9.0), -0.2);
    }

    #[test]
    fn bad_tables_name_the_file_line_and_column() {
        let err = |text: &str| parse_trajectory(text, "t.csv").expect_err("rejected");
        assert!(err("").contains("t.csv: empty"));
        assert!(err("t,q1\n0,1\n").contains("t.csv:1: the header must be `time`"));
        assert!(err("time,q1,q1\n0,1,1\n").contains("`q1` appears twice"));
        assert!(err("time,q1\n0,1\n1,x\n").contains("t.csv:3: `x` in column `q1`"));
        assert!(err("time,q1\n0,1\n1\n").contains("t.csv:3: 1 values, the header has 2"));
        assert!(err("time,q1\n1,1\n1,2\n").contains("t.csv:3: time 1 s must be"));
        assert!(err("time,q1\n-1,1\n").contains("t.csv:2: time -1 s"));
        assert!(err("time,q1\n").contains("no waypoint"));
        assert!(err("time,q1\n0,NaN\n").contains("not a finite number"));
    }
}
