//! Medians of this run's criterion measurements, read back from the files criterion writes,
//! so that a bench can print its own table after measuring (the README's tables are this
//! output, not a transcription).
//!
//! Criterion writes, for every benchmark, `<dir>/<directory_name>/new/benchmark.json` (its
//! `full_id`) and `new/estimates.json` (the bootstrap `median.point_estimate`, ns). Only
//! files written since [`Run::start`] are read, so a filtered run (`cargo bench -- NAME`)
//! never prints an earlier run's figure.

#![allow(dead_code)] // each bench uses part of this module

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use criterion::Criterion;

/// One bench run: where criterion writes, and when the run began.
pub struct Run {
    dir: PathBuf,
    started: SystemTime,
}

impl Run {
    /// Starts a run writing to `target/criterion` of this package.
    pub fn start() -> Self {
        Run {
            dir: Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("target")
                .join("criterion"),
            started: SystemTime::now(),
        }
    }

    /// A criterion configured from the command line, writing where this run reads.
    pub fn criterion(&self) -> Criterion {
        Criterion::default()
            .output_directory(&self.dir)
            .configure_from_args()
    }

    /// Median time \[s\] of every benchmark measured in this run, by criterion's full id
    /// (`group/function` or `group/function/parameter`).
    pub fn medians(&self) -> BTreeMap<String, f64> {
        let mut out = BTreeMap::new();
        let mut stack = vec![self.dir.clone()];
        while let Some(dir) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for entry in entries.flatten() {
                let path = entry.path();
                if path.file_name().is_some_and(|n| n == "new") {
                    if let Some((id, median)) = self.read(&path) {
                        out.insert(id, median);
                    }
                } else if path.is_dir() {
                    stack.push(path);
                }
            }
        }
        out
    }

    fn read(&self, new: &Path) -> Option<(String, f64)> {
        let estimates = new.join("estimates.json");
        let written = std::fs::metadata(&estimates).ok()?.modified().ok()?;
        if written < self.started {
            return None;
        }
        let json = |p: &Path| -> Option<serde_json::Value> {
            serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
        };
        let id = json(&new.join("benchmark.json"))?
            .get("full_id")?
            .as_str()?
            .to_owned();
        let ns = json(&estimates)?
            .get("median")?
            .get("point_estimate")?
            .as_f64()?;
        Some((id, ns * 1e-9))
    }
}

/// A time in the unit that keeps three significant figures readable: "41.8 µs", "1.37 ms".
pub fn format_seconds(t: f64) -> String {
    let (value, unit) = if t < 1e-6 {
        (t * 1e9, "ns")
    } else if t < 1e-3 {
        (t * 1e6, "µs")
    } else if t < 1.0 {
        (t * 1e3, "ms")
    } else {
        (t, "s")
    };
    format!("{} {unit}", three_figures(value))
}

/// `v` to three significant figures, without an exponent (v in [1, 1000)).
pub fn three_figures(v: f64) -> String {
    if v >= 100.0 {
        format!("{v:.0}")
    } else if v >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}
