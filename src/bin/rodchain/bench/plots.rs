//! The report's SVG figures (plotters, SVG backend): one log-log panel per problem, one
//! colour per element model; plain solves solid with circles, Richardson pairs dashed with
//! triangles, tolerance runs as crosses.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::sweep::Series;
use super::ProblemResults;

/// Colours per model (the order of the case format's names).
fn colour(model: &str) -> RGBColor {
    match model {
        "planar" => RGBColor(31, 119, 180),
        "planar-extensible" => RGBColor(255, 127, 14),
        "thin" => RGBColor(44, 160, 44),
        "thin-extensible" => RGBColor(214, 39, 40),
        _ => RGBColor(148, 103, 189),
    }
}

/// One plotted series: (x, y) points and how to draw them.
struct Line {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    style: Style,
    label: Option<String>,
}

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Plain,
    Extrapolated,
    Marks,
}

/// Which figure.
#[derive(Clone, Copy)]
pub(crate) enum Figure {
    /// Headline error against n (a pair at its finer n).
    ErrorVsN,
    /// Cold, warm and dense solve times against n.
    TimeVsN,
    /// Headline error against time: the frontier.
    ErrorVsTime,
}

impl Figure {
    /// The file name.
    pub(crate) fn file(self) -> &'static str {
        match self {
            Figure::ErrorVsN => "error-vs-n.svg",
            Figure::TimeVsN => "time-vs-n.svg",
            Figure::ErrorVsTime => "error-vs-time.svg",
        }
    }

    fn axes(self) -> (&'static str, &'static str) {
        match self {
            Figure::ErrorVsN => ("n (elements)", "error / L"),
            Figure::TimeVsN => ("n (elements)", "time (s)"),
            Figure::ErrorVsTime => ("time (s)", "error / L"),
        }
    }

    fn caption(self) -> &'static str {
        match self {
            Figure::ErrorVsN => "headline error against n — solid: plain; dashed ▲: Richardson (n/2, n) at n",
            Figure::TimeVsN => "time against n — solid: cold solve; dashed: warm step after a small move; ×: dense oracle (cold)",
            Figure::ErrorVsTime => "error against time — solid: plain cold solve; dashed ▲: Richardson pair; ×: tolerance (extrapolation allowed)",
        }
    }

    fn lines(self, problem: &ProblemResults) -> Vec<Line> {
        let mut out = Vec::new();
        for series in &problem.series {
            let c = colour(series.model);
            let mut add = |points: Vec<(f64, f64)>, style: Style, label: bool| {
                out.push(Line {
                    points,
                    colour: c,
                    style,
                    label: label.then(|| series.model.to_string()),
                })
            };
            match self {
                Figure::ErrorVsN => {
                    add(
                        each(series, |r| Some((r.n as f64, r.errors.headline))),
                        Style::Plain,
                        true,
                    );
                    add(
                        each(series, |r| {
                            r.extrapolated
                                .as_ref()
                                .map(|p| (p.segments.1 as f64, p.errors.headline))
                        }),
                        Style::Extrapolated,
                        false,
                    );
                }
                Figure::TimeVsN => {
                    add(
                        each(series, |r| Some((r.n as f64, r.cold_seconds))),
                        Style::Plain,
                        true,
                    );
                    add(
                        each(series, |r| Some((r.n as f64, r.warm_seconds))),
                        Style::Extrapolated,
                        false,
                    );
                    add(
                        each(series, |r| r.dense_seconds.map(|t| (r.n as f64, t))),
                        Style::Marks,
                        false,
                    );
                }
                Figure::ErrorVsTime => {
                    add(
                        each(series, |r| Some((r.cold_seconds, r.errors.headline))),
                        Style::Plain,
                        true,
                    );
                    add(
                        each(series, |r| {
                            r.extrapolated
                                .as_ref()
                                .map(|p| (p.seconds, p.errors.headline))
                        }),
                        Style::Extrapolated,
                        false,
                    );
                }
            }
        }
        if let Figure::ErrorVsTime = self {
            for series in &problem.series {
                let points = problem
                    .tolerance
                    .iter()
                    .filter(|t| t.extrapolation_allowed && t.model == series.model)
                    .map(|t| (t.seconds, t.error))
                    .collect();
                out.push(Line {
                    points,
                    colour: colour(series.model),
                    style: Style::Marks,
                    label: None,
                });
            }
        }
        out
    }
}

fn each(series: &Series, f: impl Fn(&super::sweep::Row) -> Option<(f64, f64)>) -> Vec<(f64, f64)> {
    series
        .rows
        .iter()
        .filter_map(f)
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite())
        .collect()
}

/// The log range covering `values`, padded by a factor 1.5 and floored at 1e-16.
fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi > 0.0) {
        return 1e-3..1.0;
    }
    let lo = (lo / 1.5).max(1e-16);
    lo..(hi * 1.5).max(lo * 10.0)
}

/// Draws `figure` for `problems` as an SVG document.
pub(crate) fn render(figure: Figure, problems: &[ProblemResults]) -> Result<String, String> {
    let columns = problems.len().clamp(1, 3);
    let rows = problems.len().div_ceil(columns).max(1);
    let (width, height) = (460 * columns as u32, 40 + 360 * rows as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(figure.caption(), ("sans-serif", 16))
            .map_err(|e| e.to_string())?;
        let panels = root.split_evenly((rows, columns));
        for (panel, problem) in panels.iter().zip(problems) {
            draw_panel(panel, figure, problem).map_err(|e| format!("{}: {e}", problem.name))?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn draw_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    figure: Figure,
    problem: &ProblemResults,
) -> Result<(), String> {
    let lines = figure.lines(problem);
    let xs = range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)));
    let ys = range(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)));
    // room for the legend above the data (errors and times fall to the right)
    let ys = ys.start..ys.end * 30.0;
    let mut chart = ChartBuilder::on(area)
        .caption(&problem.name, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(58)
        .build_cartesian_2d(xs.log_scale(), ys.log_scale())
        .map_err(text)?;
    let (x_desc, y_desc) = figure.axes();
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(6)
        .y_labels(8)
        .x_label_formatter(&|v| match figure {
            Figure::ErrorVsTime => format!("{v:.0e}"),
            Figure::ErrorVsN | Figure::TimeVsN => format!("{v:.0}"),
        })
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(text)?;
    for line in &lines {
        let style = line.colour.stroke_width(2);
        let c = line.colour;
        match line.style {
            Style::Plain => {
                let drawn = chart
                    .draw_series(LineSeries::new(line.points.clone(), style))
                    .map_err(text)?;
                if let Some(label) = &line.label {
                    drawn.label(label.clone()).legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 16, y)], c.stroke_width(2))
                    });
                }
                chart
                    .draw_series(line.points.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(text)?;
            }
            Style::Extrapolated => {
                chart
                    .draw_series(DashedLineSeries::new(line.points.clone(), 6, 4, style))
                    .map_err(text)?;
                chart
                    .draw_series(
                        line.points
                            .iter()
                            .map(|&p| TriangleMarker::new(p, 4, c.filled())),
                    )
                    .map_err(text)?;
            }
            Style::Marks => {
                chart
                    .draw_series(
                        line.points
                            .iter()
                            .map(|&p| Cross::new(p, 5, c.stroke_width(2))),
                    )
                    .map_err(text)?;
            }
        }
    }
    chart
        .configure_series_labels()
        .position(match figure {
            // times grow to the right, errors fall: the empty corner
            Figure::TimeVsN => SeriesLabelPosition::UpperLeft,
            Figure::ErrorVsN | Figure::ErrorVsTime => SeriesLabelPosition::UpperRight,
        })
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(text)?;
    Ok(())
}

/// A plotters error as text.
fn text(error: impl std::fmt::Display) -> String {
    error.to_string()
}
