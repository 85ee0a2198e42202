//! One rod as the plan holds it: plain data, links by name, frames in the links' frames
//! ([`RodPlan`], [`TipPlan`]), and how the rod and its tip are made from a
//! `<rodchain:flexible>` (its attributes, or the link's `<cylinder>` and child). The bottom
//! of the `plan` layer: `flexible` checks it against the robot, `insert::rods` turns it
//! into a rod link.

use nalgebra::{Isometry3, Translation3};
use rapier3d_urdf::urdf_rs::{Geometry, Link};

use crate::math::Wrench;
use crate::rapier::{Coupling, RodResolution};
use crate::rod::{ElementModel, Material, Rod, Section, SectionShape, StressModel};
use crate::solve::LoadFrame;
use crate::urdf::error::{UrdfError, XmlSite};
use crate::urdf::extension::{FlexibleLink, TipKind};
use crate::urdf::robot::Tree;

/// The tip of a planned rod (links by name; frames in the tip link's frame).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum TipPlan {
    Free {
        load: Wrench,
        frame: LoadFrame,
    },
    Clamp {
        link: String,
        link_from_frame: Isometry3<f64>,
    },
    Pin {
        link: String,
        link_from_frame: Isometry3<f64>,
    },
    Guide {
        link: String,
        link_from_frame: Isometry3<f64>,
        total_length: f64,
        carried: Option<String>,
    },
}

impl TipPlan {
    /// The tip link and the tip (or guide) frame on it.
    pub(crate) fn held(&self) -> Option<(&str, &Isometry3<f64>)> {
        match self {
            TipPlan::Free { .. } => None,
            TipPlan::Clamp {
                link,
                link_from_frame,
            }
            | TipPlan::Pin {
                link,
                link_from_frame,
            }
            | TipPlan::Guide {
                link,
                link_from_frame,
                ..
            } => Some((link, link_from_frame)),
        }
    }

    /// The link carried at a guided rod's free end, if any.
    pub(crate) fn carried(&self) -> Option<&str> {
        match self {
            TipPlan::Guide { carried, .. } => carried.as_deref(),
            _ => None,
        }
    }
}

/// One rod, checked.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RodPlan {
    pub(crate) name: String,
    pub(crate) site: XmlSite,
    pub(crate) rod: Rod,
    pub(crate) model: Option<ElementModel>,
    pub(crate) resolution: RodResolution,
    pub(crate) weight: bool,
    pub(crate) coupling: Coupling,
    /// The structural damping's retardation time τ \[s\].
    pub(crate) damping: f64,
    pub(crate) base_link: String,
    /// The rod's base frame in the base link (the flexible link's parent joint origin).
    pub(crate) link_from_base: Isometry3<f64>,
    /// What holds the base (`<rodchain:base>`).
    pub(crate) base_hold: crate::solve::BaseCondition,
    pub(crate) tip: TipPlan,
    /// The radius of the tube the world's colliders see, when the flexible link has a
    /// `<collision>` (its cylinder's radius, else the section's): the rod then collides.
    pub(crate) contact_radius: Option<f64>,
    /// The section's shape for stresses, and `allowable_stress`.
    pub(crate) stress: Option<StressModel>,
}

impl RodPlan {
    /// The links the rod's ends are on: its base link, then the tip's holder if it has one.
    pub(crate) fn end_links(&self) -> impl Iterator<Item = &str> {
        std::iter::once(self.base_link.as_str()).chain(self.tip.held().map(|(l, _)| l))
    }
}

/// The rod of `f`: `length` or the `<cylinder length>`, `<rodchain:section>` or a circle of
/// the `<cylinder radius>` (the first cylinder of the link's `<collision>`, then `<visual>`).
pub(crate) fn rod_of(
    f: &FlexibleLink,
    link: &Link,
    line: u32,
    err: &dyn Fn(Option<&str>, String) -> UrdfError,
) -> Result<Rod, UrdfError> {
    let cylinder = link
        .collision
        .iter()
        .map(|c| &c.geometry)
        .chain(link.visual.iter().map(|v| &v.geometry))
        .find_map(|g| match g {
            Geometry::Cylinder { radius, length } => Some((*radius, *length)),
            _ => None,
        });
    let length = match (f.length, cylinder) {
        (Some(l), _) => l,
        (None, Some((_, l))) if l > 0.0 && l.is_finite() => l,
        (None, Some((_, l))) => return Err(err(Some("length"), format!("the <cylinder> of link `{}` has length {l}; give a positive `length`", f.link))),
        (None, None) => return Err(err(Some("length"), format!("link `{}` (line {line}) has no <cylinder> in its <collision> or <visual> to take the length from; give `length` (m)", f.link))),
    };
    let section = match (f.section, cylinder) {
        (Some(s), _) => s,
        (None, Some((r, _))) if r > 0.0 && r.is_finite() => Section::circle(r),
        _ => return Err(err(None, format!("link `{}` (line {line}) has no <cylinder> with a positive radius in its <collision> or <visual>; give <rodchain:section radius=\"…\"/> (or area, ixx, iyy, izz)", f.link))),
    };
    Ok(Rod {
        length,
        section,
        material: Material {
            youngs_modulus: f.youngs_modulus,
            shear_modulus: f.shear_modulus,
            density: f.density,
        },
    })
}

/// The stress model of `f`'s rod: its `<rodchain:section>`'s shape, or the circle of the
/// `<cylinder>` the section came from, with `allowable_stress`; `None` for a section given
/// by its properties without `points` (then `allowable_stress` is an error).
pub(crate) fn stress_of(
    f: &FlexibleLink,
    rod: &Rod,
    err: &dyn Fn(Option<&str>, String) -> UrdfError,
) -> Result<Option<StressModel>, UrdfError> {
    let shape = match (&f.section, &f.section_shape) {
        (_, Some(shape)) => Some(shape.clone()),
        (None, None) => Some(SectionShape::Circle {
            // the cylinder's circle: I/A = r²/4
            radius: 2.0 * (rod.section.ixx / rod.section.area).sqrt(),
        }),
        (Some(_), None) => None,
    };
    match (shape, f.allowable_stress) {
        (None, Some(_)) => Err(err(
            Some("allowable_stress"),
            "needs the section's stresses: give <rodchain:section> a shape (`radius`, `inner_radius`, `width`, `height`, `semi_x`, `semi_y`), or `points` with its `area`, `ixx`, `iyy`, `izz`".into(),
        )),
        (shape, allowable) => Ok(shape.map(|s| StressModel::new(s, allowable))),
    }
}

/// The contact radius of a flexible link with a `<collision>`: its first `<cylinder>`'s
/// radius, else the section's outer radius (`RodContact::for_section`); `None` without one.
pub(crate) fn contact_radius_of(link: &Link, rod: &Rod) -> Option<f64> {
    if link.collision.is_empty() {
        return None;
    }
    let cylinder = link.collision.iter().find_map(|c| match c.geometry {
        Geometry::Cylinder { radius, .. } if radius > 0.0 && radius.is_finite() => Some(radius),
        _ => None,
    });
    Some(cylinder.unwrap_or_else(|| crate::rapier::RodContact::for_section(&rod.section).radius))
}

/// The tip of `f`: its `<rodchain:tip>`, or by default a clamp to the link's child (at the
/// rod's straight tip, so that the rod is unstressed at load), or a free, unloaded end.
pub(crate) fn tip_plan(
    f: &FlexibleLink,
    rod: &Rod,
    child: Option<&str>,
    tree: &Tree,
    err: &dyn Fn(Option<&str>, String) -> UrdfError,
) -> Result<TipPlan, UrdfError> {
    let Some(tip) = &f.tip else {
        return Ok(match child {
            Some(c) => {
                // child_from_tip = child_from_rod · rod_from_tip, rod_from_tip = translation L along z
                let rod_from_child = tree.link_from_link(&f.link, c);
                TipPlan::Clamp {
                    link: c.to_string(),
                    link_from_frame: rod_from_child.inverse()
                        * Translation3::new(0.0, 0.0, rod.length),
                }
            }
            None => TipPlan::Free {
                load: Wrench::default(),
                frame: LoadFrame::World,
            },
        });
    };
    let link = || {
        tip.link
            .clone()
            .ok_or_else(|| err(Some("link"), "the tip needs a link".into()))
    };
    Ok(match tip.kind {
        TipKind::Free => TipPlan::Free {
            load: tip.load,
            frame: tip.load_frame,
        },
        TipKind::Clamp => TipPlan::Clamp {
            link: link()?,
            link_from_frame: tip.link_from_frame,
        },
        TipKind::Pin => TipPlan::Pin {
            link: link()?,
            link_from_frame: tip.link_from_frame,
        },
        TipKind::Guide => TipPlan::Guide {
            link: link()?,
            link_from_frame: tip.link_from_frame,
            total_length: tip.total_length.unwrap_or(rod.length),
            carried: tip.carried.clone(),
        },
    })
}
