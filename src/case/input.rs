//! The case file as written: plain serde structs, one per JSON object of the case format
//! (`docs/case-format.md`), each with `deny_unknown_fields` so that a typo is
//! an error. Nothing here checks ranges; `validate` (the next layer) does, naming the field.
//!
//! Conventions (from the spec): SI units; a vector is `[x, y, z]` with components in the
//! world frame W; a rotation is row-major `[[r11, r12, r13], [r21, …], [r31, …]]` whose
//! columns are the rotated frame's axes in W.

use serde::Deserialize;
use serde_json::error::Category;

use super::error::CaseError;
pub use super::section_input::{
    CircleInput, EllipseInput, GeneralInput, RectangleInput, SectionInput, TubeInput,
};

/// A 3-vector `[x, y, z]`, components in W.
pub type Vec3 = [f64; 3];
/// A 3×3 rotation, row-major; its columns are the rotated frame's axes in W.
pub type Rows3 = [[f64; 3]; 3];

/// One rod problem: the whole case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// A label, echoed nowhere; optional.
    pub name: Option<String>,
    /// The rod.
    pub rod: RodInput,
    /// n, the number of elements (1 to 100000). Absent: chosen for `tolerance`.
    pub segments: Option<u64>,
    /// The wanted tip-position accuracy as a fraction of `rod.length`, in (0, 1). Used only
    /// without `segments`; with neither, 1e-4.
    pub tolerance: Option<f64>,
    /// What `tolerance` bounds: `position` (default), `rotation` (the tip frame's, rad),
    /// `force` or `moment` (the end wrenches', relative). Only where n is chosen for it.
    pub tolerance_on: Option<String>,
    /// The element model. Default `auto`.
    #[serde(default)]
    pub model: ModelChoice,
    /// Gravitational acceleration in W \[m/s²\]. Default: none.
    pub gravity: Option<Vec3>,
    /// The base frame B in W. Default: identity.
    pub base: Option<BaseInput>,
    /// What holds or loads the tip: exactly one of `load`, `pose`, `pin`, `guide`.
    pub tip: TipInput,
    /// Rigid obstacles the rod may touch (`docs/case-format.md`, Contact). Default: none.
    #[serde(default)]
    pub obstacles: Vec<ObstacleInput>,
    /// μ ≥ 0, Coulomb's friction coefficient between the rod and every obstacle. Default:
    /// frictionless.
    pub friction: Option<f64>,
    /// Whether the rod also touches itself (`docs/case-format.md`, Self-contact): tubes of
    /// `rod.contact_radius` (default: the section's outer radius) about non-adjacent
    /// stretches of the centreline kept apart, frictionless. Default: false.
    #[serde(default)]
    pub self_contact: bool,
    /// Where the rod lies at the start (only for a `free` base among `obstacles`): default
    /// the straight rod at `base`.
    pub start: Option<StartInput>,
}

/// `start`: the rod laid along a centreline at the start of the solve.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartInput {
    /// The centreline's points in W \[m\], base first (a polyline; at least two). The
    /// planar chain is laid along it (`solve::start`); the base frame starts at its first
    /// point, along it.
    pub shape: Vec<Vec3>,
}

/// `rod`: length, section and material.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RodInput {
    /// L \[m\] (for a guide: the starting guess for the effective length l).
    pub length: f64,
    /// The cross-section.
    pub section: SectionInput,
    /// E \[Pa\].
    pub youngs_modulus: f64,
    /// G \[Pa\].
    pub shear_modulus: f64,
    /// ρ \[kg/m³\]; default 0. Only used with `gravity`.
    #[serde(default)]
    pub density: f64,
    /// r \[m\], the radius of the tube the obstacles see about the centreline; default the
    /// circle's radius (required with obstacles for a `general` section).
    pub contact_radius: Option<f64>,
    /// σ_allow \[Pa\], the allowable stress: the output's `stress.utilisation` is the largest
    /// von Mises stress over it. Optional.
    pub allowable_stress: Option<f64>,
}

/// `model`: which joints each element has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelChoice {
    /// The least model the case needs (default).
    #[default]
    Auto,
    /// One revolute joint per element (base x–z plane).
    Planar,
    /// Planar plus extension (accepted because the solver's messages suggest it).
    PlanarExtensible,
    /// Bending ×2 plus torsion.
    Thin,
    /// Thin plus extension.
    ThinExtensible,
    /// Bending ×2, torsion, shear ×2, extension.
    Full,
}

/// `base`: the base frame B in W (world_from_base).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseInput {
    /// B's origin in W \[m\]; default the origin.
    #[serde(default)]
    pub position: Vec3,
    /// B's axes in W (columns), row-major; default identity.
    pub rotation: Option<Rows3>,
    /// What holds the base: `clamp` (default), `pin` (ball joint: the point held, free to
    /// turn), `guide` (a carriage sliding along `guide.axis`) or `free`. For all but a
    /// clamp, `position` and `rotation` are the start (a guide's carriage keeps the
    /// rotation; its spring's rest is `position`).
    pub hold: Option<String>,
    /// With `hold: "guide"`: the carriage.
    pub guide: Option<BaseGuideInput>,
}

/// `base.guide`: a carriage sliding without friction along an axis of the base frame.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseGuideInput {
    /// The sliding axis in B (any nonzero vector).
    pub axis: Vec3,
    /// P \[N\], a dead load on the carriage along `axis`; default 0.
    #[serde(default)]
    pub force: f64,
    /// k \[N/m\] ≥ 0, a spring holding the carriage at `base.position`; default 0.
    #[serde(default)]
    pub stiffness: f64,
}

/// `tip`: exactly one tip condition.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "TipFields")]
pub enum TipInput {
    /// `load`: a load at the tip point; the tip is otherwise free.
    Load(LoadInput),
    /// `pose`: the tip frame clamped at a pose.
    Pose(PoseInput),
    /// `pin`: the tip point held, free to rotate.
    Pin(PinInput),
    /// `guide`: a frictionless sliding guide.
    Guide(GuideInput),
}

/// `tip.load`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadInput {
    /// f \[N\], components in `frame`; default zero.
    #[serde(default)]
    pub force: Vec3,
    /// m \[N·m\] about the tip point, components in `frame`; default zero.
    #[serde(default)]
    pub moment: Vec3,
    /// Whose axes the components are fixed in; default `world` (a dead load).
    #[serde(default)]
    pub frame: FrameChoice,
}

/// `tip.load.frame`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrameChoice {
    /// Components fixed in W: a dead load (default).
    #[default]
    World,
    /// Components fixed in the tip frame T: a follower load.
    Tip,
}

/// `tip.pose`: world_from_tip, its rotation given by exactly one of `rotation` and
/// `rotation_vector`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseInput {
    /// The tip point in W \[m\].
    pub position: Vec3,
    /// The tip axes in W (columns), row-major.
    pub rotation: Option<Rows3>,
    /// φ \[rad\], components in W: the tip axes are the base axes turned by φ (axis ×
    /// angle, any angle; R_tip = exp(φ̂)·R_base), and the solve turns the tip about φ from
    /// the straight rod, so whole turns count (2π about y with the tip at the base: one
    /// loop).
    pub rotation_vector: Option<Vec3>,
}

/// `tip.pin`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinInput {
    /// The tip point in W \[m\].
    pub position: Vec3,
}

/// `tip.guide`: world_from_guide and the rod's total length.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuideInput {
    /// The guide point in W \[m\].
    pub position: Vec3,
    /// The guide axes in W (columns), row-major; the rod slides along the third column.
    pub rotation: Rows3,
    /// L₀ \[m\], the rod's total length.
    pub total_length: f64,
}

/// The tip as the JSON object holds it, before "exactly one" is checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TipFields {
    load: Option<LoadInput>,
    pose: Option<PoseInput>,
    pin: Option<PinInput>,
    guide: Option<GuideInput>,
}

impl TryFrom<TipFields> for TipInput {
    type Error = String;
    fn try_from(f: TipFields) -> Result<Self, String> {
        let got = given(&[
            ("load", f.load.is_some()),
            ("pose", f.pose.is_some()),
            ("pin", f.pin.is_some()),
            ("guide", f.guide.is_some()),
        ]);
        let tip = match (f.load, f.pose, f.pin, f.guide) {
            (Some(l), None, None, None) => TipInput::Load(l),
            (None, Some(p), None, None) => TipInput::Pose(p),
            (None, None, Some(p), None) => TipInput::Pin(p),
            (None, None, None, Some(g)) => TipInput::Guide(g),
            _ => {
                // serde positions this error at the end of the case, so it names its field.
                return Err(format!(
                    "`tip` must be exactly one of `load`, `pose`, `pin` or `guide`, got {got}"
                ));
            }
        };
        Ok(tip)
    }
}

/// The fields of an "exactly one of" object that were given, for its error: `a and b`, or
/// `none`.
pub(super) fn given(fields: &[(&str, bool)]) -> String {
    let names: Vec<&str> = fields
        .iter()
        .filter_map(|(name, present)| present.then_some(*name))
        .collect();
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(" and ")
    }
}

/// One entry of `obstacles`: exactly one of `plane`, `sphere`, `capsule`, `cuboid`.
#[derive(Clone, Debug, Deserialize)]
#[serde(try_from = "ObstacleFields")]
pub enum ObstacleInput {
    /// `{ "plane": { "point": p, "normal": n } }`: the half-space behind the plane.
    Plane(PlaneInput),
    /// `{ "sphere": { "center": c, "radius": R } }`.
    Sphere(SphereInput),
    /// `{ "capsule": { "a": a, "b": b, "radius": R } }`: the points within R of the segment ab.
    Capsule(CapsuleInput),
    /// `{ "cuboid": { "center": c, "rotation": R, "half_extents": h } }`.
    Cuboid(CuboidInput),
}

/// `obstacles[i].plane`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneInput {
    /// A point of the plane in W \[m\].
    pub point: Vec3,
    /// The normal in W, pointing out of the obstacle (towards the rod); scaled to unit length.
    pub normal: Vec3,
}

/// `obstacles[i].sphere`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereInput {
    /// The centre in W \[m\].
    pub center: Vec3,
    /// R \[m\].
    pub radius: f64,
}

/// `obstacles[i].capsule`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleInput {
    /// One end of the axis in W \[m\].
    pub a: Vec3,
    /// The other end of the axis in W \[m\].
    pub b: Vec3,
    /// R \[m\].
    pub radius: f64,
}

/// `obstacles[i].cuboid`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CuboidInput {
    /// The centre in W \[m\].
    pub center: Vec3,
    /// The box's axes in W (columns), row-major; default identity.
    pub rotation: Option<Rows3>,
    /// Half the side along each of the box's axes \[m\].
    pub half_extents: Vec3,
}

/// An obstacle as the JSON object holds it, before "exactly one" is checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleFields {
    plane: Option<PlaneInput>,
    sphere: Option<SphereInput>,
    capsule: Option<CapsuleInput>,
    cuboid: Option<CuboidInput>,
}

impl TryFrom<ObstacleFields> for ObstacleInput {
    type Error = String;
    fn try_from(f: ObstacleFields) -> Result<Self, String> {
        let got = given(&[
            ("plane", f.plane.is_some()),
            ("sphere", f.sphere.is_some()),
            ("capsule", f.capsule.is_some()),
            ("cuboid", f.cuboid.is_some()),
        ]);
        Ok(match (f.plane, f.sphere, f.capsule, f.cuboid) {
            (Some(p), None, None, None) => ObstacleInput::Plane(p),
            (None, Some(s), None, None) => ObstacleInput::Sphere(s),
            (None, None, Some(c), None) => ObstacleInput::Capsule(c),
            (None, None, None, Some(c)) => ObstacleInput::Cuboid(c),
            _ => {
                return Err(format!(
                    "each of `obstacles` must be exactly one of `plane`, `sphere`, `capsule` or `cuboid`, got {got}"
                ));
            }
        })
    }
}

/// Parses a case from JSON text; `source` names where the text came from (a file name, or
/// `<stdin>`) for the error message, which also gives serde_json's line and column and the
/// JSON path of the offending value (`rod.lenght`).
pub fn parse(text: &str, source: &str) -> Result<Case, CaseError> {
    serde_json::from_str(text).map_err(|error| {
        let suffix = format!(" at line {} column {}", error.line(), error.column());
        let full = error.to_string();
        let message = full.strip_suffix(&suffix).unwrap_or(&full);
        let offset = byte_offset(text, error.line(), error.column());
        let (mut path, mut message) = super::json_path::path_at(&text[..offset], message);
        if message.starts_with(&format!("`{path}` ")) {
            path.clear(); // the message names its field already
        }
        if error.classify() == Category::Syntax {
            message +=
                " (a case is strict JSON: no comments, no trailing commas, no NaN or Infinity)";
        }
        CaseError::Parse {
            source_name: source.to_string(),
            line: error.line(),
            column: error.column(),
            path,
            message,
        }
    })
}

/// The byte offset of serde_json's (1-based line, column) in `text`, clamped to the text
/// and moved back to a character boundary.
fn byte_offset(text: &str, line: usize, column: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let mut offset = (line_start + column).min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}
