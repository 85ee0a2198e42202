//! One `<rodchain:flexible>` checked against the robot and planned: its link and parent
//! joint (the rod's base frame on the rigid link it is clamped to), its child, the links
//! its tip names, and what the rod can hold at load. Part of the `plan` layer, above `rod`.

use std::collections::HashSet;

use rapier3d_urdf::urdf_rs::{JointType, Robot};
use roxmltree::Document;

use super::rod::{contact_radius_of, rod_of, stress_of, tip_plan, RodPlan, TipPlan};
use crate::rod::Rod;
use crate::solve::SolveParams;
use crate::urdf::error::{UrdfError, XmlSite};
use crate::urdf::extension::FlexibleLink;
use crate::urdf::joint_type::type_name;
use crate::urdf::robot::Tree;
use crate::urdf::xml::urdf_site;

/// What a rod is checked against.
pub(crate) struct RodContext<'a, 'input> {
    pub(crate) robot: &'a Robot,
    pub(crate) tree: &'a Tree,
    pub(crate) flexible: &'a HashSet<&'a str>,
    pub(crate) doc: &'a Document<'input>,
    pub(crate) file: &'a str,
}

/// A checked rod, and the links it turns into an orphan (its child) or a carried body.
pub(crate) struct PlannedRod {
    pub(crate) rod: RodPlan,
    pub(crate) orphan: Option<String>,
    pub(crate) carried: Option<String>,
}

/// Checks `f`: its link exists; its parent joint is `fixed` from a rigid link (whose origin
/// is the rod's base frame); its length and section (attributes or `<cylinder>`); at most
/// one child joint; its tip's links. `carried` lists links other rods already carry.
pub(crate) fn rod_plan(
    f: &FlexibleLink,
    cx: &RodContext<'_, '_>,
    carried: &[String],
) -> Result<PlannedRod, UrdfError> {
    let err = |attribute: Option<&str>, message: String| {
        UrdfError::invalid(cx.file, &f.site, attribute, message)
    };
    let line_of = |tag: &str, name: &str| urdf_site(cx.doc, tag, name).line;
    let Some(link) = cx.robot.links.iter().find(|l| l.name == f.link) else {
        return Err(err(
            Some("link"),
            format!("no <link name=\"{}\"> in the robot", f.link),
        ));
    };
    let Some(&pj) = cx.tree.parent_joint.get(&f.link) else {
        return Err(err(None, format!("link `{}` has no parent joint; give it a `fixed` joint from the rigid link its base is clamped to (the joint origin is the rod's base frame)", f.link)));
    };
    let parent = &cx.robot.joints[pj];
    if parent.joint_type != JointType::Fixed {
        return Err(err(None, format!(
            "the parent joint of link `{}`, <joint name=\"{}\"> at line {}, is `{}`; a flexible link's parent joint must be `fixed` (its origin is the rod's base frame)",
            f.link, parent.name, line_of("joint", &parent.name), type_name(&parent.joint_type)
        )));
    }
    let base_link = parent.parent.link.as_str();
    if cx.flexible.contains(base_link) {
        return Err(err(None, format!("link `{}` is clamped to `{base_link}`, which is flexible too; a rod's base must be a rigid link", f.link)));
    }
    let rod = rod_of(f, link, line_of("link", &f.link), &err)?;
    let children: Vec<&str> = cx
        .robot
        .joints
        .iter()
        .filter(|j| j.parent.link == f.link)
        .map(|j| j.child.link.as_str())
        .collect();
    if children.len() > 1 {
        return Err(err(None, format!("link `{}` has {} child joints; a flexible link may have at most one (its child is held by the rod's tip)", f.link, children.len())));
    }
    let orphan = children.first().copied();
    if let Some(child) = orphan {
        if cx.flexible.contains(child) {
            return Err(err(None, format!("the child of link `{}`, `{child}`, is flexible too; a rod's tip must hold a rigid link", f.link)));
        }
    }
    let tip = tip_plan(f, &rod, orphan, cx.tree, &err)?;
    let carried_link = check_tip(f, &tip, base_link, cx, carried)?;
    check_holds(f, &rod, &tip, orphan, cx)?;
    Ok(PlannedRod {
        rod: RodPlan {
            name: f.link.clone(),
            site: f.site.clone(),
            rod,
            model: f.model,
            resolution: f.resolution,
            weight: f.weight,
            coupling: f.coupling,
            damping: f.damping,
            base_link: base_link.to_string(),
            link_from_base: cx.tree.link_from_link(base_link, &f.link),
            base_hold: f.base,
            tip,
            contact_radius: contact_radius_of(link, &rod),
            stress: stress_of(f, &rod, &err)?,
        },
        orphan: orphan.map(str::to_string),
        carried: carried_link,
    })
}

/// Checks the tip's links: the holder exists, is rigid and is not the base link; a carried
/// link exists, is not flexible nor carried twice, and hangs from a floating or fixed joint.
/// The carried link, if any.
fn check_tip(
    f: &FlexibleLink,
    tip: &TipPlan,
    base_link: &str,
    cx: &RodContext<'_, '_>,
    carried: &[String],
) -> Result<Option<String>, UrdfError> {
    let Some((tip_link, _)) = tip.held() else {
        return Ok(None);
    };
    let exists = |name: &str| cx.robot.links.iter().any(|l| l.name == name);
    let tip_err = |attribute: &str, message: String| {
        UrdfError::invalid(cx.file, tip_site(f), Some(attribute), message)
    };
    if !exists(tip_link) {
        return Err(tip_err(
            "link",
            format!("no <link name=\"{tip_link}\"> in the robot"),
        ));
    }
    if cx.flexible.contains(tip_link) {
        return Err(tip_err(
            "link",
            format!("link `{tip_link}` is flexible; a rod's tip must be held by a rigid link"),
        ));
    }
    if tip_link == base_link {
        return Err(tip_err("link", format!("link `{tip_link}` is the rod's base link; a rod cannot hold its tip on the body its base is clamped to")));
    }
    let Some(c) = tip.carried() else {
        return Ok(None);
    };
    let reason = if !exists(c) {
        Some(format!("no <link name=\"{c}\"> in the robot"))
    } else if cx.flexible.contains(c) || carried.iter().any(|k| k == c) {
        Some(format!(
            "link `{c}` is flexible or already carried by another rod"
        ))
    } else {
        cx.tree
            .parent_joint
            .get(c)
            .map(|&j| &cx.robot.joints[j])
            .filter(|j| !matches!(j.joint_type, JointType::Floating | JointType::Fixed))
            .map(|j| {
                format!("the parent joint of link `{c}`, `{}`, is `{}`; a carried link must hang from a `floating` (or `fixed`) joint, which the loader removes", j.name, type_name(&j.joint_type))
            })
    };
    match reason {
        Some(reason) => Err(tip_err("carried", reason)),
        None => Ok(Some(c.to_string())),
    }
}

/// What a rod can hold, checked before anything is built: a child of the flexible link is
/// held by the tip (else it would hang from nothing); an inextensible model does not hold a
/// tip position between two bodies (its stiffness along the rod is infinite, which no spring
/// carries); a held tip (clamp, pin) lies within the rod's reach at load (its length, plus
/// the axial strain the solver allows by default, [`SolveParams::max_axial_strain`]), and a
/// guide within its total length.
fn check_holds(
    f: &FlexibleLink,
    rod: &Rod,
    tip: &TipPlan,
    child: Option<&str>,
    cx: &RodContext<'_, '_>,
) -> Result<(), UrdfError> {
    let err = |site: &XmlSite, attribute: &str, message: String| {
        UrdfError::invalid(cx.file, site, Some(attribute), message)
    };
    if let Some(child) = child {
        let held = tip.held().map(|(l, _)| l);
        if held != Some(child) {
            let what = match held {
                Some(l) => format!("holds `{l}` instead"),
                None => "is free".to_string(),
            };
            let attribute = if held.is_some() { "link" } else { "type" };
            return Err(err(tip_site(f), attribute, format!("link `{}` has a child, `{child}`, but its tip {what}: the child would hang from nothing. Hold it (type=\"clamp\" link=\"{child}\", the default without a <rodchain:tip>) or remove its joint", f.link)));
        }
    }
    let model_inextensible = f.model.is_some_and(|m| !m.is_extensible());
    if model_inextensible && matches!(tip, TipPlan::Clamp { .. } | TipPlan::Pin { .. }) {
        let model = f.model.map_or("", |m| m.name());
        return Err(err(&f.site, "model", format!("the `{model}` model cannot stretch: with its tip position held by another body its stiffness along the rod is infinite, which the engine's springs cannot carry; use an extensible model (`thin-extensible`, `planar-extensible`, `full`) or `auto`")));
    }
    let Some((link, link_from_frame)) = tip.held() else {
        return Ok(());
    };
    let root_from_base = cx.tree.root_from_link[&f.link];
    let Some(root_from_link) = cx.tree.root_from_link.get(link) else {
        return Ok(());
    };
    let distance = ((root_from_base.inverse() * root_from_link * link_from_frame)
        .translation
        .vector)
        .norm();
    let strain = SolveParams::default().max_axial_strain;
    let (reach, attribute, what) = match tip {
        TipPlan::Guide { total_length, .. } => (
            *total_length,
            "total_length",
            "the rod's total length".to_string(),
        ),
        _ => (
            rod.length * (1.0 + strain),
            "xyz",
            format!("the rod's length (+{} %)", 100.0 * strain),
        ),
    };
    if distance > reach {
        return Err(err(tip_site(f), attribute, format!("the tip frame on `{link}` is {distance:.6} m from the rod's base at load, beyond {what}, {reach:.6} m: the rod cannot reach it")));
    }
    Ok(())
}

/// Where a message about the tip points: the `<rodchain:tip>`, or the `<rodchain:flexible>`
/// when it has none.
fn tip_site(f: &FlexibleLink) -> &XmlSite {
    f.tip.as_ref().map_or(&f.site, |t| &t.site)
}
