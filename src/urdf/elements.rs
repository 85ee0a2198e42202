//! Reading each rodchain element into its plain-data type (see [`super::extension`]).
//! Every attribute not listed for an element is an error, so a typo is never ignored.

use nalgebra::{Isometry3, Vector3};

use super::attributes::Element;
use super::error::UrdfError;
use super::extension::{
    FlexibleLink, LoopJoint, LoopJointKind, Motor, MotorKind, Tip, TipKind, DEFAULT_SEGMENTS,
    NAMESPACE,
};
use crate::math::Wrench;
use crate::rapier::{Coupling, RodResolution};
use crate::rod::{ElementModel, Section};
use crate::solve::LoadFrame;

fn required_positive(e: &Element<'_, '_>, name: &str) -> Result<f64, UrdfError> {
    e.positive(name)?
        .ok_or_else(|| e.error(Some(name), "is required (a positive number)"))
}

pub(crate) fn flexible(e: &Element<'_, '_>) -> Result<FlexibleLink, UrdfError> {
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
    let children = e.children(&["section", "tip"], Some(NAMESPACE))?;
    let section = Element::find(&children, "section")
        .map(section)
        .transpose()?;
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
        section,
        tip,
    })
}

fn section(e: &Element<'_, '_>) -> Result<Section, UrdfError> {
    e.check_attributes(&["radius", "area", "ixx", "iyy", "izz"])?;
    let general = ["area", "ixx", "iyy", "izz"];
    if let Some(r) = e.positive("radius")? {
        if let Some(g) = general.iter().find(|g| e.text(g).is_some()) {
            return Err(e.error(
                Some(g),
                "give either `radius` or `area`, `ixx`, `iyy` and `izz`, not both",
            ));
        }
        return Ok(Section::circle(r));
    }
    let mut v = [0.0; 4];
    for (value, name) in v.iter_mut().zip(general) {
        *value = e.positive(name)?.ok_or_else(|| {
            e.error(
                Some(name),
                "is required (give `radius`, or all of `area` (m²), `ixx`, `iyy` and `izz` (m⁴))",
            )
        })?;
    }
    Ok(Section::general(v[0], v[1], v[2], v[3]))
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

pub(crate) fn loop_joint(e: &Element<'_, '_>) -> Result<LoopJoint, UrdfError> {
    e.check_attributes(&["name", "type", "parent", "child"])?;
    let kinds = [
        ("revolute", LoopJointKind::Revolute),
        ("continuous", LoopJointKind::Continuous),
        ("prismatic", LoopJointKind::Prismatic),
        ("fixed", LoopJointKind::Fixed),
        ("spherical", LoopJointKind::Spherical),
    ];
    let kind = e.choice("type", &kinds)?.ok_or_else(|| {
        e.error(
            Some("type"),
            "is required: `revolute`, `continuous`, `prismatic`, `fixed` or `spherical`",
        )
    })?;
    let children = e.children(&["origin", "axis"], None)?;
    let parent_from_joint = match Element::find(&children, "origin") {
        Some(o) => {
            o.check_attributes(&["xyz", "rpy"])?;
            o.xyz_rpy()?
        }
        None => Isometry3::identity(),
    };
    let axis = match Element::find(&children, "axis") {
        Some(a) => {
            a.check_attributes(&["xyz"])?;
            let v = a
                .vec3("xyz")?
                .ok_or_else(|| a.error(Some("xyz"), "is required: the axis, e.g. \"0 1 0\""))?;
            let n = v.norm();
            if n < 1e-12 {
                return Err(a.error(Some("xyz"), "the axis must not be zero"));
            }
            v / n
        }
        None => Vector3::x(),
    };
    Ok(LoopJoint {
        site: e.site(),
        name: e.required("name")?.to_string(),
        kind,
        parent: e.required("parent")?.to_string(),
        child: e.required("child")?.to_string(),
        parent_from_joint,
        axis,
    })
}

pub(crate) fn motor(e: &Element<'_, '_>) -> Result<Motor, UrdfError> {
    e.check_attributes(&[
        "joint",
        "type",
        "stiffness",
        "damping",
        "target",
        "max_force",
    ])?;
    let kind = e
        .choice(
            "type",
            &[
                ("position", MotorKind::Position),
                ("velocity", MotorKind::Velocity),
            ],
        )?
        .unwrap_or(MotorKind::Position);
    let (stiffness, damping) = match kind {
        MotorKind::Position => {
            let k = e.positive("stiffness")?.ok_or_else(|| {
                e.error(
                    Some("stiffness"),
                    "is required for a position motor (N·m/rad or N/m, positive: rapier turns a zero-stiffness, zero-damping motor into a rigid lock)",
                )
            })?;
            (k, e.non_negative("damping")?.unwrap_or(0.0))
        }
        MotorKind::Velocity => {
            if e.text("stiffness").is_some() {
                return Err(e.error(Some("stiffness"), "applies only to a position motor"));
            }
            let c = e.positive("damping")?.ok_or_else(|| {
                e.error(
                    Some("damping"),
                    "is required for a velocity motor (N·m·s/rad or N·s/m, positive)",
                )
            })?;
            (0.0, c)
        }
    };
    Ok(Motor {
        site: e.site(),
        joint: e.required("joint")?.to_string(),
        kind,
        stiffness,
        damping,
        target: e.number("target")?.unwrap_or(0.0),
        max_force: e.positive("max_force")?,
    })
}
