//! Time-varying motor targets: `--ramp joint=value@seconds`.

/// A motor target that moves linearly from the joint's starting target to `value`
/// between `start` and `end` seconds of simulated time, and stays there.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ramp {
    /// The joint.
    pub(crate) joint: String,
    /// The target at the end (rad or m; rad/s or m/s for a velocity motor).
    pub(crate) value: f64,
    /// When the ramp starts \[s\].
    pub(crate) start: f64,
    /// When it reaches `value` \[s\].
    pub(crate) end: f64,
}

impl Ramp {
    /// The target at time `t` for a ramp that starts from `from`.
    pub(crate) fn at(&self, from: f64, t: f64) -> f64 {
        if t <= self.start {
            from
        } else if t >= self.end {
            self.value
        } else {
            from + (self.value - from) * (t - self.start) / (self.end - self.start)
        }
    }
}

/// `joint=value@end` (from t = 0) or `joint=value@start..end`, times in seconds.
pub(crate) fn parse_ramp(text: &str) -> Result<Ramp, String> {
    let form = || format!("expected joint=value@seconds or joint=value@start..end, got `{text}`");
    let (joint, rest) = text.split_once('=').ok_or_else(form)?;
    let (value, times) = rest.split_once('@').ok_or_else(form)?;
    let number = |s: &str, what: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{}` is not a finite number ({what} of `{text}`)", s.trim()))
    };
    let value = number(value, "the target")?;
    let (start, end) = match times.split_once("..") {
        Some((a, b)) => (number(a, "the start time")?, number(b, "the end time")?),
        None => (0.0, number(times, "the duration")?),
    };
    if joint.trim().is_empty() {
        return Err(form());
    }
    if !(start >= 0.0 && end > start) {
        return Err(format!(
            "the ramp of `{text}` must end after it starts, at or after t = 0 (got {start} .. {end} s)"
        ));
    }
    Ok(Ramp {
        joint: joint.trim().to_string(),
        value,
        start,
        end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_moves_linearly_between_its_times_and_holds() {
        let r = parse_ramp("q1=0.4@1..3").expect("a ramp");
        assert_eq!((r.start, r.end, r.value), (1.0, 3.0, 0.4));
        assert_eq!(r.at(0.1, 0.5), 0.1);
        assert!((r.at(0.1, 2.0) - 0.25).abs() < 1e-15);
        assert_eq!(r.at(0.1, 5.0), 0.4);
        let from_zero = parse_ramp("feed=-0.01@2").expect("a ramp");
        assert_eq!((from_zero.start, from_zero.end), (0.0, 2.0));
    }

    #[test]
    fn bad_ramps_say_what_is_wrong() {
        assert!(parse_ramp("q1=0.4")
            .unwrap_err()
            .contains("expected joint=value@"));
        assert!(parse_ramp("q1=x@1")
            .unwrap_err()
            .contains("not a finite number"));
        assert!(parse_ramp("q1=1@2..1")
            .unwrap_err()
            .contains("must end after it starts"));
    }
}
