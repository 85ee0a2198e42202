//! All rodchain elements of one file ([`Extension`]), read element by element, each
//! `link` and motor `joint` given once. The top of the `extension` layer: it dispatches to
//! the readers of `flexible`, `loop_joint` and `motor`.

use roxmltree::Document;

use super::flexible::{self, FlexibleLink};
use super::loop_joint::{self, LoopJoint};
use super::motor::{self, Motor};
use crate::urdf::error::{list, UrdfError, XmlSite};
use crate::urdf::xml::rodchain_elements;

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

/// Reads every rodchain element of `doc` (see [`rodchain_elements`] for where they may
/// stand).
pub(crate) fn read_extension(doc: &Document<'_>, file: &str) -> Result<Extension, UrdfError> {
    let mut ext = Extension::default();
    for element in rodchain_elements(doc, file)? {
        match element.node.tag_name().name() {
            "flexible" => ext.flexible.push(flexible::read(&element)?),
            "loop_joint" => ext.loop_joints.push(loop_joint::read(&element)?),
            "motor" => ext.motors.push(motor::read(&element)?),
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
