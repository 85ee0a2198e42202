//! `<rodchain:flexible>` with its `<rodchain:section>` and `<rodchain:tip>`: the plain data
//! ([`FlexibleLink`], [`Tip`]) and their readers. Part of the `extension` layer (above
//! `xml`): it reads one element and checks its attributes, not the robot.

use nalgebra::{Isometry3, Vector3};

use crate::math::Wrench;
use crate::rapier::{Coupling, RodResolution};
use crate::rod::{ElementModel, Section, SectionShape};
use crate::solve::{BaseCondition, LoadFrame};
use crate::urdf::error::{UrdfError, XmlSite};
use crate::urdf::xml::{Element, NAMESPACE};

/// The number of elements when a `<rodchain:flexible>` gives neither `segments` nor `tolerance`.
pub const DEFAULT_SEGMENTS: usize = 50;

/// `<rodchain:flexible link=…>`: the link is an elastic rod, not a rigid body.
#[derive(Clone, Debug, PartialEq)]
pub struct FlexibleLink {
    /// Where it is written.
    pub site: XmlSite,
    /// `link`: the URDF link that is the rod.
    pub link: String,
    /// `youngs_modulus`: E (Pa).
    pub youngs_modulus: f64,
    /// `shear_modulus`: G (Pa).
    pub shear_modulus: f64,
    /// `density`: ρ (kg/m³); required when `weight` is true, else 0 when absent.
    pub density: f64,
    /// `length` (m); `None`: the link's `<cylinder length>`.
    pub length: Option<f64>,
    /// `model`; `None` for `auto` (see `docs/urdf-extension.md` for the rule).
    pub model: Option<ElementModel>,
    /// `segments` or `tolerance`; default [`DEFAULT_SEGMENTS`] elements.
    pub resolution: RodResolution,
    /// `weight`: whether the rod carries its own weight (default true).
    pub weight: bool,
    /// `coupling`: `implicit` (default) or `explicit`.
    pub coupling: Coupling,
    /// `damping`: the structural damping's Kelvin–Voigt retardation time τ (s); default 0.
    pub damping: f64,
    /// `<rodchain:section>`; `None`: a solid circle of the link's `<cylinder radius>`.
    pub section: Option<Section>,
    /// The shape `<rodchain:section>` names (`radius`: a circle, with `inner_radius` a
    /// tube; `width` and `height`: a rectangle; `semi_x` and `semi_y`: an ellipse; `area`,
    /// `ixx`, `iyy`, `izz` with `points`: a general section), for stresses; `None` for the
    /// `area`, `ixx`, `iyy`, `izz` form without `points` (and without a `<rodchain:section>`:
    /// the `<cylinder>`'s circle).
    pub section_shape: Option<SectionShape>,
    /// `allowable_stress` (Pa): the rod's utilisation is its largest von Mises stress over it.
    pub allowable_stress: Option<f64>,
    /// `<rodchain:base type=…>`: what holds the base on its link; default a clamp.
    pub base: BaseCondition,
    /// `<rodchain:tip>`; `None`: clamped to the link's child link if it has one, else free
    /// and unloaded.
    pub tip: Option<Tip>,
}

/// How a rod's tip is held (`<rodchain:tip type=…>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TipKind {
    /// `free`: an end carrying a load.
    Free,
    /// `clamp`: the tip frame is fixed to the tip link's frame.
    Clamp,
    /// `pin`: the tip point is held at the frame's origin, free to rotate.
    Pin,
    /// `guide`: the rod slides through the frame along its z axis.
    Guide,
}

/// `<rodchain:tip>`: the rod's tip condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Tip {
    /// Where it is written.
    pub site: XmlSite,
    /// `type`.
    pub kind: TipKind,
    /// `link`: the body that holds the tip (not for `free`).
    pub link: Option<String>,
    /// `xyz`, `rpy`: the tip (or guide) frame in the tip link's frame (URDF conventions).
    pub link_from_frame: Isometry3<f64>,
    /// `total_length` (m) of a guided rod; `None`: the rod's length.
    pub total_length: Option<f64>,
    /// `carried`: a link carried at a guided rod's free end (made kinematic).
    pub carried: Option<String>,
    /// `force` (N) and `moment` (N·m, about the tip point) on a free tip.
    pub load: Wrench,
    /// `frame`: whose axes the load is fixed in, `world` (default) or `tip`.
    pub load_frame: LoadFrame,
}

/// Reads a `<rodchain:flexible>` and its children.
pub(crate) fn read(e: &Element<'_, '_>) -> Result<FlexibleLink, UrdfError> {
    e.check_attributes(&[
        "link",
        "youngs_modulus",
        "shear_modulus",
        "density",
        "length",
        "model",
        "segments",
        "tolerance",
        "weight",
        "coupling",
        "damping",
        "allowable_stress",
    ])?;
    let link = e.required("link")?.to_string();
    let youngs_modulus = required_positive(e, "youngs_modulus")?;
    let shear_modulus = required_positive(e, "shear_modulus")?;
    let weight = e.boolean("weight")?.unwrap_or(true);
    let density = match e.non_negative("density")? {
        Some(d) => d,
        None if weight => return Err(e.error(
            Some("density"),
            "is required (kg/m³) when the rod carries its weight (`weight`, default true); give it, or set weight=\"false\"",
        )),
        None => 0.0,
    };
    let mut models = vec![("auto", None)];
    for m in [
        ElementModel::Planar,
        ElementModel::PlanarExtensible,
        ElementModel::Thin,
        ElementModel::ThinExtensible,
        ElementModel::Full,
    ] {
        models.push((m.name(), Some(m)));
    }
    let model = e.choice("model", &models)?.flatten();
    let resolution = match (e.count("segments")?, e.positive("tolerance")?) {
        (Some(_), Some(_)) => {
            return Err(e.error(
                Some("tolerance"),
                "give either `segments` or `tolerance`, not both",
            ))
        }
        (Some(n), None) => RodResolution::Segments(n),
        (None, Some(t)) if t < 1.0 => RodResolution::Tolerance(t),
        (None, Some(t)) => {
            return Err(e.error(
                Some("tolerance"),
                format!("expected a fraction of the rod length between 0 and 1, got `{t}`"),
            ))
        }
        (None, None) => RodResolution::Segments(DEFAULT_SEGMENTS),
    };
    let coupling = e
        .choice(
            "coupling",
            &[
                ("implicit", Coupling::Implicit),
                ("explicit", Coupling::Explicit),
            ],
        )?
        .unwrap_or_default();
    let children = e.children(&["section", "tip", "base"], Some(NAMESPACE))?;
    let base = Element::find(&children, "base")
        .map(base)
        .transpose()?
        .unwrap_or_default();
    let (section, section_shape) = match Element::find(&children, "section").map(section) {
        Some(read) => {
            let (s, shape) = read?;
            (Some(s), shape)
        }
        None => (None, None),
    };
    let tip = Element::find(&children, "tip").map(tip).transpose()?;
    Ok(FlexibleLink {
        site: e.site(),
        link,
        youngs_modulus,
        shear_modulus,
        density,
        length: e.positive("length")?,
        model,
        resolution,
        weight,
        coupling,
        damping: e.non_negative("damping")?.unwrap_or(0.0),
        section,
        section_shape,
        allowable_stress: e.positive("allowable_stress")?,
        base,
        tip,
    })
}

fn section(e: &Element<'_, '_>) -> Result<(Section, Option<SectionShape>), UrdfError> {
    let shapes = [
        "radius",
        "inner_radius",
        "width",
        "height",
        "semi_x",
        "semi_y",
    ];
    let general = ["area", "ixx", "iyy", "izz"];
    let mut allowed = shapes.to_vec();
    allowed.extend(general);
    allowed.push("points");
    e.check_attributes(&allowed)?;
    let given = |names: &[&'static str]| names.iter().copied().find(|g| e.text(g).is_some());
    let (radius, inner) = (e.positive("radius")?, e.non_negative("inner_radius")?);
    let (width, height) = (e.positive("width")?, e.positive("height")?);
    let (semi_x, semi_y) = (e.positive("semi_x")?, e.positive("semi_y")?);
    let shape = match (radius, inner, width, height, semi_x, semi_y) {
        (Some(r), None, None, None, None, None) => Some(SectionShape::Circle { radius: r }),
        (Some(r), Some(i), None, None, None, None) if i < r => Some(SectionShape::Tube {
            outer_radius: r,
            inner_radius: i,
        }),
        (Some(r), Some(i), None, None, None, None) => {
            return Err(e.error(
                Some("inner_radius"),
                format!("must be below `radius` = {r} m (a tube), got {i}"),
            ))
        }
        (None, None, Some(w), Some(h), None, None) => Some(SectionShape::Rectangle {
            width: w,
            height: h,
        }),
        (None, None, None, None, Some(a), Some(b)) => Some(SectionShape::Ellipse {
            semi_x: a,
            semi_y: b,
        }),
        (None, None, None, None, None, None) => None,
        _ => {
            return Err(e.error(
                given(&shapes),
                "give `radius` (a circle), `radius` and `inner_radius` (a tube), `width` and `height` (a rectangle), `semi_x` and `semi_y` (an ellipse), or `area`, `ixx`, `iyy` and `izz` (with `points` for stresses)",
            ))
        }
    };
    if let Some(shape) = shape {
        if let Some(g) = given(&general).or(given(&["points"])) {
            return Err(e.error(
                Some(g),
                "give either a shape (`radius`, `inner_radius`, `width`, `height`, `semi_x`, `semi_y`) or `area`, `ixx`, `iyy` and `izz` (and `points`), not both",
            ));
        }
        return Ok((shape.section(), Some(shape)));
    }
    let mut v = [0.0; 4];
    for (value, name) in v.iter_mut().zip(general) {
        *value = e.positive(name)?.ok_or_else(|| {
            e.error(
                Some(name),
                "is required (give a shape such as `radius`, or all of `area` (m²), `ixx`, `iyy` and `izz` (m⁴))",
            )
        })?;
    }
    let section = Section::general(v[0], v[1], v[2], v[3]);
    Ok(match points(e)? {
        Some(points) => (section, Some(SectionShape::General { section, points })),
        None => (section, None),
    })
}

/// `points="x₁ y₁ x₂ y₂ …"`: a general section's recovery points (m), in its principal axes.
fn points(e: &Element<'_, '_>) -> Result<Option<Vec<[f64; 2]>>, UrdfError> {
    let Some(text) = e.text("points") else {
        return Ok(None);
    };
    let values = text
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    e.error(
                        Some("points"),
                        format!("`{s}` is not a finite number (expected `x₁ y₁ x₂ y₂ …` in m)"),
                    )
                })
        })
        .collect::<Result<Vec<f64>, _>>()?;
    if values.is_empty() || values.len() % 2 != 0 {
        return Err(e.error(
            Some("points"),
            format!(
                "expected pairs `x₁ y₁ x₂ y₂ …` (m), got {} numbers",
                values.len()
            ),
        ));
    }
    Ok(Some(values.chunks(2).map(|p| [p[0], p[1]]).collect()))
}

fn tip(e: &Element<'_, '_>) -> Result<Tip, UrdfError> {
    e.check_attributes(&[
        "type",
        "link",
        "xyz",
        "rpy",
        "total_length",
        "carried",
        "force",
        "moment",
        "frame",
    ])?;
    let kinds = [
        ("free", TipKind::Free),
        ("clamp", TipKind::Clamp),
        ("pin", TipKind::Pin),
        ("guide", TipKind::Guide),
    ];
    let kind = e.choice("type", &kinds)?.ok_or_else(|| {
        e.error(
            Some("type"),
            "is required: `free`, `clamp`, `pin` or `guide`",
        )
    })?;
    let only = |names: &[&str], applies: &str| -> Result<(), UrdfError> {
        match names.iter().find(|n| e.text(n).is_some()) {
            Some(n) => Err(e.error(Some(n), format!("applies only to a {applies} tip"))),
            None => Ok(()),
        }
    };
    if kind != TipKind::Free {
        only(&["force", "moment", "frame"], "`free`")?;
    }
    if kind != TipKind::Guide {
        only(&["total_length", "carried"], "`guide`")?;
    }
    let link = match (kind, e.text("link")) {
        (TipKind::Free, Some(_)) => return Err(e.error(
            Some("link"),
            "a free tip is held by no link; use type=\"clamp\", \"pin\" or \"guide\" to hold it",
        )),
        (TipKind::Free, None) => None,
        (_, Some(l)) => Some(l.to_string()),
        (_, None) => return Err(e.error(Some("link"), "is required: the link that holds the tip")),
    };
    let load = Wrench::new(
        e.vec3("moment")?.unwrap_or_else(Vector3::zeros),
        e.vec3("force")?.unwrap_or_else(Vector3::zeros),
    );
    let load_frame = e
        .choice(
            "frame",
            &[("world", LoadFrame::World), ("tip", LoadFrame::Tip)],
        )?
        .unwrap_or(LoadFrame::World);
    Ok(Tip {
        site: e.site(),
        kind,
        link,
        link_from_frame: e.xyz_rpy()?,
        total_length: e.positive("total_length")?,
        carried: e.text("carried").map(str::to_string),
        load,
        load_frame,
    })
}

/// `<rodchain:base type="clamp|pin|guide|free">`, a guide's `axis` (base frame), `force`
/// (N, a dead load along it) and `stiffness` (N/m, a spring to its place at load).
fn base(e: &Element<'_, '_>) -> Result<BaseCondition, UrdfError> {
    e.check_attributes(&["type", "axis", "force", "stiffness"])?;
    let kinds = [("clamp", 0), ("pin", 1), ("guide", 2), ("free", 3)];
    let kind = e.choice("type", &kinds)?.ok_or_else(|| {
        e.error(
            Some("type"),
            "is required: `clamp`, `pin`, `guide` or `free`",
        )
    })?;
    if kind != 2 {
        if let Some(n) = ["axis", "force", "stiffness"]
            .iter()
            .find(|n| e.text(n).is_some())
        {
            return Err(e.error(Some(n), "applies only to a `guide` base"));
        }
    }
    Ok(match kind {
        0 => BaseCondition::Clamp,
        1 => BaseCondition::Pin,
        3 => BaseCondition::Free,
        _ => {
            let axis = e.vec3("axis")?.ok_or_else(|| {
                e.error(
                    Some("axis"),
                    "is required for a guide: \"x y z\" in the base frame",
                )
            })?;
            if axis.norm() == 0.0 {
                return Err(e.error(Some("axis"), "must not be zero"));
            }
            let force = match e.text("force") {
                None => 0.0,
                Some(t) => t
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|f| f.is_finite())
                    .ok_or_else(|| {
                        e.error(
                            Some("force"),
                            format!("expected a finite number (N), got `{t}`"),
                        )
                    })?,
            };
            BaseCondition::Guide {
                axis,
                force,
                stiffness: e.non_negative("stiffness")?.unwrap_or(0.0),
            }
        }
    })
}

/// A finite number > 0 that must be given.
fn required_positive(e: &Element<'_, '_>, name: &str) -> Result<f64, UrdfError> {
    e.positive(name)?
        .ok_or_else(|| e.error(Some(name), "is required (a positive number)"))
}
