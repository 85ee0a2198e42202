//! The rodchain elements of a URDF file, read with roxmltree into plain data.
//!
//! urdf-rs drops every element it does not know, so the same text is read a second time,
//! namespace-aware, for the elements of [`NAMESPACE`]. They sit directly under `<robot>`;
//! the syntax is in `docs/urdf-extension.md`.

use nalgebra::{Isometry3, Vector3};
use roxmltree::{Document, Node};

use super::attributes::{site_of, Element};
use super::elements::{flexible, loop_joint, motor};
use super::error::{list, UrdfError, XmlSite};
use crate::math::Wrench;
use crate::rapier::{Coupling, RodResolution};
use crate::rod::{ElementModel, Section};
use crate::solve::LoadFrame;

/// The extension's XML namespace, declared on `<robot>` as `xmlns:rodchain="…"`.
pub const NAMESPACE: &str = "https://rodchain.dev/urdf/1";

/// The number of elements when a `<rodchain:flexible>` gives neither `segments` nor `tolerance`.
pub const DEFAULT_SEGMENTS: usize = 50;

/// All rodchain elements of one file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Extension {
    /// `<rodchain:flexible>`: links that are rods.
    pub flexible: Vec<FlexibleLink>,
    /// `<rodchain:loop_joint>`: joints that close kinematic loops.
    pub loop_joints: Vec<LoopJoint>,
    /// `<rodchain:motor>`: actuated joints.
    pub motors: Vec<Motor>,
}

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
    /// `<rodchain:section>`; `None`: a solid circle of the link's `<cylinder radius>`.
    pub section: Option<Section>,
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

/// The joint types a `<rodchain:loop_joint>` may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopJointKind {
    /// One rotation about the axis, without limits.
    Revolute,
    /// The same as `Revolute` (URDF's name for an unlimited revolute joint).
    Continuous,
    /// One translation along the axis.
    Prismatic,
    /// No relative motion.
    Fixed,
    /// Three rotations about the origin (a ball joint).
    Spherical,
}

/// `<rodchain:loop_joint>`: a joint URDF's tree cannot hold, added after loading.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopJoint {
    /// Where it is written.
    pub site: XmlSite,
    /// `name`.
    pub name: String,
    /// `type`.
    pub kind: LoopJointKind,
    /// `parent` link.
    pub parent: String,
    /// `child` link.
    pub child: String,
    /// `<origin xyz rpy>`: the joint frame in the parent link's frame.
    pub parent_from_joint: Isometry3<f64>,
    /// `<axis xyz>` (unit, joint frame; default x).
    pub axis: Vector3<f64>,
}

/// What a motor drives its joint to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotorKind {
    /// `position`: a spring-damper to a target position.
    Position,
    /// `velocity`: a damper to a target velocity.
    Velocity,
}

/// `<rodchain:motor>`: a ForceBased motor on a joint's coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    /// Where it is written.
    pub site: XmlSite,
    /// `joint`: a URDF joint or a loop joint (revolute, continuous or prismatic).
    pub joint: String,
    /// `type`: `position` (default) or `velocity`.
    pub kind: MotorKind,
    /// `stiffness` (N·m/rad or N/m), position motors only.
    pub stiffness: f64,
    /// `damping` (N·m·s/rad or N·s/m).
    pub damping: f64,
    /// `target`: position (rad or m) or velocity (rad/s or m/s); default 0.
    pub target: f64,
    /// `max_force` (N·m or N); `None`: unbounded.
    pub max_force: Option<f64>,
}

/// Reads every rodchain element of `doc`. Elements of the namespace must sit directly under
/// `<robot>`, and an element written with the `rodchain` prefix but bound to another
/// namespace is an error (it would otherwise be ignored).
pub(crate) fn parse_extension(doc: &Document<'_>, file: &str) -> Result<Extension, UrdfError> {
    let root = doc.root_element();
    for node in root.descendants().filter(Node::is_element) {
        let element = Element { node, file };
        let tag = node.tag_name();
        if let Some(ns) = tag.namespace() {
            if ns != NAMESPACE && node.lookup_prefix(ns) == Some("rodchain") {
                return Err(element.error(
                    None,
                    format!("the prefix `rodchain` is bound to `{ns}`; rodchain's namespace is `{NAMESPACE}`"),
                ));
            }
        }
        let nested = node
            .parent_element()
            .is_some_and(|p| p != root && p.tag_name().namespace() != Some(NAMESPACE));
        if tag.namespace() == Some(NAMESPACE) && nested {
            return Err(element.error(None, "rodchain elements go directly under <robot>"));
        }
    }
    let mut ext = Extension::default();
    for node in root.children().filter(Node::is_element) {
        if node.tag_name().namespace() != Some(NAMESPACE) {
            continue;
        }
        let element = Element { node, file };
        match node.tag_name().name() {
            "flexible" => ext.flexible.push(flexible(&element)?),
            "loop_joint" => ext.loop_joints.push(loop_joint(&element)?),
            "motor" => ext.motors.push(motor(&element)?),
            other => {
                return Err(element.error(
                    None,
                    format!(
                        "unknown rodchain element `{other}`; expected {}",
                        list(&["flexible", "loop_joint", "motor"])
                    ),
                ))
            }
        }
    }
    for (i, f) in ext.flexible.iter().enumerate() {
        if let Some(first) = ext.flexible[..i].iter().find(|g| g.link == f.link) {
            return Err(duplicate(file, &f.site, "link", &first.site));
        }
    }
    for (i, m) in ext.motors.iter().enumerate() {
        if let Some(first) = ext.motors[..i].iter().find(|n| n.joint == m.joint) {
            return Err(duplicate(file, &m.site, "joint", &first.site));
        }
    }
    Ok(ext)
}

/// The element at `site` gives `attribute` the value the element at `first` gave it.
fn duplicate(file: &str, site: &XmlSite, attribute: &str, first: &XmlSite) -> UrdfError {
    UrdfError::invalid(
        file,
        site,
        Some(attribute),
        format!(
            "already given by {} at line {}; give one",
            first.element, first.line
        ),
    )
}

/// The site of the first `<tag name="…">` directly under `<robot>` (for messages about
/// URDF links and joints), or of `<robot>` itself.
pub(crate) fn urdf_site(doc: &Document<'_>, tag: &str, name: &str) -> XmlSite {
    let root = doc.root_element();
    let node = root
        .children()
        .find(|n| {
            n.tag_name().namespace().is_none()
                && n.tag_name().name() == tag
                && n.attribute("name") == Some(name)
        })
        .unwrap_or(root);
    site_of(node)
}
