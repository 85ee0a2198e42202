//! Pictures of spatial scenes: polylines in world coordinates drawn in a 3-D projection
//! (plotters' `Cartesian3d`, world z up) into an SVG file.
#![allow(dead_code, reason = "shared by the examples; each uses part")]

use std::ops::Range;

use nalgebra::Point3;
use plotters::prelude::*;
use rodchain::case::section_picture::StressScale;

/// A polyline in world coordinates \[m\].
pub struct Line {
    /// Its points, in order.
    pub points: Vec<Point3<f64>>,
    /// Its colour.
    pub color: RGBColor,
    /// Its width in pixels.
    pub width: u32,
    /// A legend entry, if any.
    pub label: Option<String>,
    /// One colour per segment (points i to i + 1), replacing `color` along the line (a rod
    /// coloured by its stresses); the legend keeps `color`.
    pub segment_colors: Option<Vec<RGBColor>>,
}

impl Line {
    /// A line without a legend entry.
    pub fn new(points: Vec<Point3<f64>>, color: RGBColor, width: u32) -> Self {
        Self {
            points,
            color,
            width,
            label: None,
            segment_colors: None,
        }
    }
    /// The same line with a legend entry.
    pub fn labelled(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
    /// The same line with one colour per segment.
    pub fn segments_coloured(mut self, colors: Vec<RGBColor>) -> Self {
        self.segment_colors = Some(colors);
        self
    }
}

/// The world box a figure shows: x, y and z ranges \[m\]; every line also casts a grey
/// shadow straight down onto the box's floor (z = `z.start`), which tells depth in the
/// projection.
pub struct View {
    /// World x.
    pub x: Range<f64>,
    /// World y.
    pub y: Range<f64>,
    /// World z (drawn vertical).
    pub z: Range<f64>,
    /// The projection's yaw (about the vertical) and pitch \[rad\].
    pub yaw: f64,
    /// See `yaw`.
    pub pitch: f64,
}

/// The colour of the i-th of several snapshots (plotters' Palette99).
pub fn snapshot_color(i: usize) -> RGBColor {
    let c = Palette99::pick(i).to_rgba();
    RGBColor(c.0, c.1, c.2)
}

/// Draws `lines` in the 3-D box `view` (world z up) into the SVG file `file`.
pub fn figure(
    file: &str,
    title: &str,
    view: &View,
    lines: &[Line],
) -> Result<(), Box<dyn std::error::Error>> {
    figure_with_bar(file, title, view, lines, None)
}

/// [`figure`] with the colour bar of `bar` at its right (the scale of the lines'
/// segment colours).
pub fn figure_with_bar(
    file: &str,
    title: &str,
    view: &View,
    lines: &[Line],
    bar: Option<&StressScale>,
) -> Result<(), Box<dyn std::error::Error>> {
    let width = if bar.is_some() { 900 } else { 760 };
    let whole = SVGBackend::new(file, (width, 640)).into_drawing_area();
    whole.fill(&WHITE)?;
    let (root, bar_area) = whole.split_horizontally(760);
    if let Some(scale) = bar {
        scale.draw_bar(&bar_area)?;
    }
    // plotters' 3-D charts draw their second axis vertical: pass (x, z, y)
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .build_cartesian_3d(view.x.clone(), view.z.clone(), view.y.clone())?;
    chart.with_projection(|mut p| {
        p.yaw = view.yaw;
        p.pitch = view.pitch;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .light_grid_style(BLACK.mix(0.08))
        .max_light_lines(4)
        .x_formatter(&|v| format!("x {v:.1}"))
        .y_formatter(&|v| format!("z {v:.1}"))
        .z_formatter(&|v| format!("y {v:.1}"))
        .draw()?;
    let floor = view.z.start;
    for line in lines {
        chart.draw_series(LineSeries::new(
            line.points.iter().map(|p| (p.x, floor, p.y)),
            BLACK.mix(0.18).stroke_width(line.width.min(2)),
        ))?;
    }
    for line in lines {
        let c = line.color;
        let legend = |series: &mut plotters::chart::SeriesAnno<'_, SVGBackend<'_>>| {
            if let Some(label) = &line.label {
                series.label(label.as_str()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], c.stroke_width(2))
                });
            }
        };
        match &line.segment_colors {
            Some(colors) => {
                for (i, (pair, s)) in line.points.windows(2).zip(colors).enumerate() {
                    let series = chart.draw_series(LineSeries::new(
                        pair.iter().map(|p| (p.x, p.z, p.y)),
                        s.stroke_width(line.width),
                    ))?;
                    if i == 0 {
                        legend(series);
                    }
                }
            }
            None => {
                let series = chart.draw_series(LineSeries::new(
                    line.points.iter().map(|p| (p.x, p.z, p.y)),
                    line.color.stroke_width(line.width),
                ))?;
                legend(series);
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    whole.present()?;
    Ok(())
}

/// An arrow from `from` along `vector` (world, both \[m\]): its shaft and a head of two
/// strokes a fifth of its length, ±25° off the shaft in the plane of the shaft and the
/// world axis least along it.
pub fn arrow(
    from: Point3<f64>,
    vector: nalgebra::Vector3<f64>,
    color: RGBColor,
    width: u32,
) -> Vec<Line> {
    let length = vector.norm();
    if !(length > 0.0 && length.is_finite()) {
        return Vec::new();
    }
    let along = vector / length;
    let axis = along.iamin();
    let mut e = nalgebra::Vector3::zeros();
    e[axis] = 1.0;
    let side = (e - along * along.dot(&e)).normalize();
    let tip = from + vector;
    let (c, s) = (25f64.to_radians().cos(), 25f64.to_radians().sin());
    let head = 0.2 * length;
    let stroke = |sign: f64| {
        Line::new(
            vec![tip, tip - (along * c + side * (sign * s)) * head],
            color,
            width,
        )
    };
    vec![
        Line::new(vec![from, tip], color, width),
        stroke(1.0),
        stroke(-1.0),
    ]
}

/// The contact forces of a rod's shape as arrows at the touching points, the force on the
/// rod drawn `metres_per_newton` long per newton (a scene's contacts, kept apart from the
/// rod's own drawing).
pub fn contact_arrows(
    shape: &rodchain::rapier::RodShape,
    metres_per_newton: f64,
    color: RGBColor,
) -> Vec<Line> {
    shape
        .contacts
        .iter()
        .flat_map(|c| {
            arrow(
                Point3::from(c.contact.position),
                c.contact.force * metres_per_newton,
                color,
                2,
            )
        })
        .collect()
}
