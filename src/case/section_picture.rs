//! A case's solution as a picture (`rodchain solve CASE.json --svg FILE`): the centreline
//! in two views, front (x–z) and side (y–z), each element coloured by the von Mises stress
//! at its centre section, with a colour bar and its scale ([`StressScale`]), and the peak
//! marked. The scale is the utilisation u = σ_vM / σ_allow when the case gives
//! `rod.allowable_stress`, else σ_vM in MPa; the same scale colours the scene pictures of
//! the examples.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::output::CaseOutput;

/// The colours of a stress: linear from 0 to `top` in the drawn quantity, blue → cyan →
/// green → yellow → red (hue 240° to 0°); with an allowable stress, red is reached at
/// u = 1 and a utilisation above it darkens towards `top`, so that an exceeded rod stands
/// out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressScale {
    /// σ_allow \[Pa\]: the scale is then u = σ_vM / σ_allow, else σ_vM in MPa.
    pub allowable: Option<f64>,
    /// The top of the scale in the drawn quantity (u, or MPa).
    pub top: f64,
    /// The bar's caption, when not the default (`σ_vM / σ_allow MPa`, or `σ_vM (MPa)`).
    pub caption: Option<&'static str>,
}

impl StressScale {
    /// The scale for stresses up to `peak` \[Pa\]: to max(1, u_peak) with an allowable
    /// stress, else to the peak in MPa (1 MPa for an unstressed rod).
    pub fn new(peak: f64, allowable: Option<f64>) -> Self {
        let peak = if peak.is_finite() { peak.max(0.0) } else { 0.0 };
        let top = match allowable {
            Some(a) => (peak / a).max(1.0),
            None if peak > 0.0 => peak * 1e-6,
            None => 1.0,
        };
        Self {
            allowable,
            top,
            caption: None,
        }
    }

    /// The scale of utilisations u = σ_vM / σ_allow up to `peak` (rods of different
    /// allowable stresses in one picture): [`StressScale::colour_of_value`] takes u.
    pub fn utilisation(peak: f64) -> Self {
        Self {
            caption: Some("σ_vM / σ_allow"),
            ..Self::new(peak, Some(1.0))
        }
    }

    /// The drawn quantity of σ_vM \[Pa\]: u, or MPa.
    pub fn value(&self, von_mises: f64) -> f64 {
        match self.allowable {
            Some(a) => von_mises / a,
            None => von_mises * 1e-6,
        }
    }

    /// The colour of a drawn value v (u, or MPa).
    pub fn colour_of_value(&self, v: f64) -> RGBColor {
        let v = if v.is_finite() { v.max(0.0) } else { self.top };
        let (hue, lightness) = match self.allowable {
            Some(_) if v > 1.0 => {
                let over = ((v - 1.0) / (self.top - 1.0).max(f64::MIN_POSITIVE)).min(1.0);
                (0.0, 0.45 - 0.25 * over)
            }
            Some(_) => (240.0 * (1.0 - v), 0.45),
            None => (240.0 * (1.0 - (v / self.top).min(1.0)), 0.45),
        };
        let (r, g, b) = HSLColor(hue / 360.0, 0.9, lightness).rgb();
        RGBColor(r, g, b)
    }

    /// The colour of σ_vM \[Pa\].
    pub fn colour(&self, von_mises: f64) -> RGBColor {
        self.colour_of_value(self.value(von_mises))
    }

    /// The colour bar in `area`: the scale from 0 to `top`, labelled, with the allowable
    /// (u = 1) marked.
    pub fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let label = |v: f64| match self.top {
            t if t >= 20.0 => format!("{v:.0}"),
            t if t >= 2.0 => format!("{v:.1}"),
            _ => format!("{v:.2}"),
        };
        let caption = match (self.caption, self.allowable) {
            (Some(c), _) => c.to_string(),
            (None, Some(a)) => format!("σ_vM / {:.0} MPa", a * 1e-6),
            (None, None) => "σ_vM (MPa)".to_string(),
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 13))
            .margin(10)
            .margin_top(30)
            .y_label_area_size(45)
            // room above the top label for the caption
            .build_cartesian_2d(0.0..1.0, 0.0..1.04 * self.top)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_x_axis()
            .disable_y_mesh()
            .y_labels(6)
            .y_label_style(("sans-serif", 12))
            .y_label_formatter(&|v| label(*v))
            .draw()?;
        let bins = 120;
        chart.draw_series((0..bins).map(|i| {
            let (a, b) = (
                self.top * f64::from(i) / f64::from(bins),
                self.top * f64::from(i + 1) / f64::from(bins),
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                self.colour_of_value(0.5 * (a + b)).filled(),
            )
        }))?;
        // the top of the scale (the peak), inside the bar's top, unless it is the allowable's
        if self.allowable.is_none() || self.top > 1.15 {
            chart.draw_series([Text::new(
                format!("max {}", label(self.top)),
                (0.05, 0.985 * self.top),
                ("sans-serif", 11).into_font().color(&WHITE),
            )])?;
        }
        if self.allowable.is_some() {
            chart.draw_series([PathElement::new(
                [(0.0, 1.0), (1.0, 1.0)],
                BLACK.stroke_width(2),
            )])?;
            chart.draw_series([Text::new(
                "allowable",
                (0.05, 1.0),
                ("sans-serif", 11).into_font().color(&WHITE),
            )])?;
        }
        Ok(())
    }
}

/// The centreline's points and, for each element, the von Mises stress at its centre
/// section; the peak section's point and stress. `None` without a shape; the stresses are
/// `None` without a section shape (a `general` section without `points`).
#[allow(
    clippy::type_complexity,
    reason = "a private helper's plain tuple, read once"
)]
fn drawn(output: &CaseOutput) -> Option<(Vec<[f64; 3]>, Option<(Vec<f64>, [f64; 3], f64)>)> {
    let shape = output.shape.clone().filter(|s| s.len() >= 2)?;
    let stresses = output.sections.as_ref().and_then(|sections| {
        // sections: s = 0, the n element centres, s = l; the shape: the n + 1 boundaries
        if sections.len() != shape.len() + 1 {
            return None;
        }
        let vm: Vec<f64> = sections
            .iter()
            .map(|s| s.von_mises)
            .collect::<Option<_>>()?;
        let (peak, &max) = vm.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
        let point = match peak {
            0 => shape[0],
            k if k == vm.len() - 1 => shape[shape.len() - 1],
            k => [0, 1, 2].map(|i| 0.5 * (shape[k - 1][i] + shape[k][i])),
        };
        Some((vm[1..vm.len() - 1].to_vec(), point, max))
    });
    Some((shape, stresses))
}

/// Draws `output`'s centreline in two views coloured by its stresses, with the colour bar,
/// into the SVG file `file` (title `title`); an error names why it could not (no solution,
/// or the file not writable). Without a section shape the rod is drawn in black and the
/// caption says so.
pub fn draw_case(output: &CaseOutput, title: &str, file: &Path) -> Result<(), String> {
    let (shape, stresses) =
        drawn(output).ok_or_else(|| format!("no solution to draw (status `{}`)", output.status))?;
    let allowable = output.stress.as_ref().and_then(|s| s.allowable_stress);
    let scale = stresses
        .as_ref()
        .map(|(_, _, peak)| StressScale::new(*peak, allowable));
    let subtitle = match (&stresses, &output.stress) {
        (Some(_), Some(st)) => match st.utilisation {
            Some(u) => format!(
                "peak σ_vM {:.4} MPa at s = {:.4} m, utilisation {u:.3}",
                st.max_von_mises * 1e-6,
                st.arc_length
            ),
            None => format!(
                "peak σ_vM {:.4} MPa at s = {:.4} m",
                st.max_von_mises * 1e-6,
                st.arc_length
            ),
        },
        _ => "no section shape: no stresses (give rod.section a shape)".to_string(),
    };
    let io = |e: DrawingAreaErrorKind<std::io::Error>| format!("{}: {e}", file.display());
    let root = SVGBackend::new(file, (1000, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(io)?;
    let root = root
        .titled(&format!("{title}: {subtitle}"), ("sans-serif", 16))
        .map_err(io)?;
    let (views, bar) = root.split_horizontally(860);
    let (front, side) = views.split_horizontally(430);
    // one cube around the rod for both views, so that they keep proportions
    let (lo, hi) = shape
        .iter()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(l, h), p| {
            (
                [0, 1, 2].map(|i| l[i].min(p[i])),
                [0, 1, 2].map(|i| h[i].max(p[i])),
            )
        });
    let half = 0.55 * (0..3).map(|i| hi[i] - lo[i]).fold(1e-9, f64::max);
    let range = |i: usize| {
        let mid = 0.5 * (lo[i] + hi[i]);
        (mid - half)..(mid + half)
    };
    for (area, horizontal, name) in [(&front, 0, "front (x–z)"), (&side, 1, "side (y–z)")] {
        let axis = ["x (m)", "y (m)"][horizontal];
        let mut chart = ChartBuilder::on(area)
            .caption(name, ("sans-serif", 14))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(range(horizontal), range(2))
            .map_err(io)?;
        chart
            .configure_mesh()
            .x_desc(axis)
            .y_desc("z (m)")
            .light_line_style(BLACK.mix(0.06))
            .draw()
            .map_err(io)?;
        let at = |p: &[f64; 3]| (p[horizontal], p[2]);
        for (e, pair) in shape.windows(2).enumerate() {
            let colour = match (&stresses, &scale) {
                (Some((vm, _, _)), Some(scale)) => scale.colour(vm[e]),
                _ => BLACK,
            };
            chart
                .draw_series(LineSeries::new(pair.iter().map(at), colour.stroke_width(4)))
                .map_err(io)?;
        }
        if let Some((_, point, _)) = &stresses {
            chart
                .draw_series([Circle::new(at(point), 6, BLACK.stroke_width(2))])
                .map_err(io)?;
        }
    }
    if let Some(scale) = scale {
        scale.draw_bar(&bar).map_err(io)?;
    }
    root.present().map_err(io)
}
