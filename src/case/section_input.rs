//! `rod.section` as written: exactly one of `circle`, `tube`, `rectangle`, `ellipse` or
//! `general` (`docs/case-format.md`). Each names a shape in the section's principal axes
//! (B's x and y), from which both the stiffnesses and the stresses follow; a `general`
//! section gives its properties, and stresses only with its recovery `points`.

use serde::Deserialize;

use super::input::given;

/// `rod.section`: exactly one shape.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "SectionFields")]
pub enum SectionInput {
    /// `{ "circle": { "radius": r } }`: a solid circle.
    Circle(CircleInput),
    /// `{ "tube": { "outer_radius": r_o, "inner_radius": r_i } }`: a circular tube.
    Tube(TubeInput),
    /// `{ "rectangle": { "width": w, "height": h } }`: w along x, h along y.
    Rectangle(RectangleInput),
    /// `{ "ellipse": { "semi_x": a, "semi_y": b } }`.
    Ellipse(EllipseInput),
    /// `{ "general": { "area": A, "ixx": I_xx, "iyy": I_yy, "izz": J, "points": [[x, y], …] } }`.
    General(GeneralInput),
}

/// `rod.section.circle`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleInput {
    /// r \[m\].
    pub radius: f64,
}

/// `rod.section.tube`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubeInput {
    /// r_o \[m\].
    pub outer_radius: f64,
    /// r_i \[m\], 0 ≤ r_i < r_o.
    pub inner_radius: f64,
}

/// `rod.section.rectangle`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectangleInput {
    /// w \[m\], the side along B's x.
    pub width: f64,
    /// h \[m\], the side along B's y.
    pub height: f64,
}

/// `rod.section.ellipse`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipseInput {
    /// a \[m\], the semi-axis along B's x.
    pub semi_x: f64,
    /// b \[m\], the semi-axis along B's y.
    pub semi_y: f64,
}

/// `rod.section.general`: principal properties about B's x and y axes.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralInput {
    /// A \[m²\].
    pub area: f64,
    /// I_xx \[m⁴\], about B's x axis.
    pub ixx: f64,
    /// I_yy \[m⁴\], about B's y axis.
    pub iyy: f64,
    /// J \[m⁴\], the torsion constant about z.
    pub izz: f64,
    /// The recovery points (x, y) \[m\] where stresses are evaluated; without them, none are.
    pub points: Option<Vec<[f64; 2]>>,
}

// serde positions a `try_from` error at the end of the whole case, so it names its field.
const SECTION_ONE_OF: &str =
    "`rod.section` must be exactly one of `circle`, `tube`, `rectangle`, `ellipse` or `general`";

/// The section as the JSON object holds it, before "exactly one" is checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionFields {
    circle: Option<CircleInput>,
    tube: Option<TubeInput>,
    rectangle: Option<RectangleInput>,
    ellipse: Option<EllipseInput>,
    general: Option<GeneralInput>,
}

impl TryFrom<SectionFields> for SectionInput {
    type Error = String;
    fn try_from(f: SectionFields) -> Result<Self, String> {
        let got = given(&[
            ("circle", f.circle.is_some()),
            ("tube", f.tube.is_some()),
            ("rectangle", f.rectangle.is_some()),
            ("ellipse", f.ellipse.is_some()),
            ("general", f.general.is_some()),
        ]);
        Ok(
            match (f.circle, f.tube, f.rectangle, f.ellipse, f.general) {
                (Some(c), None, None, None, None) => SectionInput::Circle(c),
                (None, Some(t), None, None, None) => SectionInput::Tube(t),
                (None, None, Some(r), None, None) => SectionInput::Rectangle(r),
                (None, None, None, Some(e), None) => SectionInput::Ellipse(e),
                (None, None, None, None, Some(g)) => SectionInput::General(g),
                _ => return Err(format!("{SECTION_ONE_OF}, got {got}")),
            },
        )
    }
}
