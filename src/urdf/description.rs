//! The first phase of loading, as rapier3d-urdf's: [`parse`] reads and checks a file into
//! plain data, a [`UrdfDescription`]. The `description` layer of `urdf`: above `plan` (it
//! runs the XML, extension and plan layers in order), below `insert`.

use rapier3d_urdf::urdf_rs::{self, Robot};

use super::error::UrdfError;
use super::extension::{read_extension, Extension};
use super::plan::{plan, Plan};

/// A URDF file read and checked, nothing inserted yet. Read-only: [`insert`](super::insert())
/// uses the plan checked at [`parse`].
#[derive(Clone, Debug)]
pub struct UrdfDescription {
    pub(crate) file: String,
    robot: Robot,
    extension: Extension,
    pub(crate) plan: Plan,
}

impl UrdfDescription {
    /// Where the text came from, as used in messages.
    pub fn file(&self) -> &str {
        &self.file
    }
    /// The robot as urdf-rs reads it (flexible links included, rodchain elements dropped).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// The rodchain elements.
    pub fn extension(&self) -> &Extension {
        &self.extension
    }
}

/// Reads `text` (named `file` in messages): XML and namespaces with roxmltree (errors
/// carry line:column), the robot with urdf-rs, the rodchain elements, and checks them
/// against each other.
pub fn parse(text: &str, file: &str) -> Result<UrdfDescription, UrdfError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| UrdfError::Xml {
        file: file.to_string(),
        line: e.pos().row,
        column: e.pos().col,
        message: e.to_string(),
    })?;
    let extension = read_extension(&doc, file)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Urdf {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let plan = plan(&robot, &extension, &doc, file)?;
    Ok(UrdfDescription {
        file: file.to_string(),
        robot,
        extension,
        plan,
    })
}
