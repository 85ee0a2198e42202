//! Why a URDF file could not be loaded, or a joint of a loaded scene not driven; and the
//! wording every message shares. The foundation layer of `urdf`: it depends on nothing
//! else in the module.

use std::fmt;

use thiserror::Error;

use crate::rapier::LinkError;

/// An element of the XML and where it starts (1-based line and column).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct XmlSite {
    /// The element as written, with its naming attribute: `<rodchain:flexible link="rod_left">`.
    pub element: String,
    /// The line of its `<` (1-based).
    pub line: u32,
    /// The column of its `<` (1-based).
    pub column: u32,
}

impl fmt::Display for XmlSite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.element)
    }
}

/// A URDF file that cannot be loaded, or a request a loaded scene cannot meet. Every
/// message names the file, the element (with its line and column) and the attribute, and
/// says what would be valid.
#[derive(Debug, Error)]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read the URDF file `{path}`: {source}")]
    Read {
        /// The file as given.
        path: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not well-formed, namespace-correct XML (roxmltree's reason; an undeclared
    /// prefix such as `rodchain:` without `xmlns:rodchain` on `<robot>` is one).
    #[error("{file}:{line}:{column}: not well-formed XML: {message}")]
    Xml {
        /// Where the text came from.
        file: String,
        /// The line of the error (1-based).
        line: u32,
        /// The column of the error (1-based).
        column: u32,
        /// roxmltree's message.
        message: String,
    },
    /// urdf-rs does not read the file as URDF (a missing `name`, an unknown joint type, …).
    #[error("{file}: not a URDF robot (urdf-rs): {message}")]
    Urdf {
        /// Where the text came from.
        file: String,
        /// urdf-rs's message.
        message: String,
    },
    /// An element or attribute is missing, malformed, out of range or inconsistent with
    /// the rest of the robot.
    #[error("{file}:{site}: {}{message}", attribute_prefix(.attribute))]
    Invalid {
        /// Where the text came from.
        file: String,
        /// The element at fault.
        site: XmlSite,
        /// The attribute at fault, if one is.
        attribute: Option<String>,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// A rod could not be inserted into the world (its initial solve, when `tolerance`
    /// chooses n, failed).
    #[error("{file}: flexible link `{rod}`: {source}")]
    Rod {
        /// Where the text came from.
        file: String,
        /// The flexible link.
        rod: String,
        /// The rod layer's reason.
        source: LinkError,
    },
    /// The world's time step is larger than the coupling settles a body that rods alone
    /// hold at: its slowest mode on its rods, ω = √(Σ 3EI/L³ / m), needs ω·dt ≤ 2, or
    /// dt ≤ 1/60 s (`docs/coupling.md`, "Joint limits, sleep and large steps"). The robot has been
    /// inserted (as after [`UrdfError::Rod`]); load it into a world with `dt ≤ largest`.
    #[error("{file}: the time step dt = {dt:.4} s is too large for link `{link}`, which rods alone hold: its slowest mode on them, ω = √(Σ 3EI/L³ / m) = {omega:.1} rad/s, needs ω·dt ≤ 2 (or dt ≤ 1/60 s) to settle on its statics; the largest dt that would work is {largest:.4} s")]
    TimeStep {
        /// Where the text came from.
        file: String,
        /// The rod-held body's link.
        link: String,
        /// The world's dt \[s\].
        dt: f64,
        /// ω \[rad/s\].
        omega: f64,
        /// The largest dt that would work, max(2/ω, 1/60 s) \[s\].
        largest: f64,
    },
    /// A joint of a loaded scene cannot do what was asked (it does not exist, or has no
    /// motor).
    #[error("joint `{joint}`: {message}")]
    Joint {
        /// The joint's name.
        joint: String,
        /// What is wrong and what would be valid.
        message: String,
    },
}

impl UrdfError {
    /// An [`UrdfError::Invalid`]: in `file`, the element at `site` is wrong (in `attribute`,
    /// if one is at fault), for the reason `message`. Every invalid-input error is made here.
    pub(crate) fn invalid(
        file: &str,
        site: &XmlSite,
        attribute: Option<&str>,
        message: impl Into<String>,
    ) -> Self {
        UrdfError::Invalid {
            file: file.to_string(),
            site: site.clone(),
            attribute: attribute.map(str::to_string),
            message: message.into(),
        }
    }

    /// An [`UrdfError::Joint`]: the loaded scene's joint `joint` cannot do what was asked.
    pub(crate) fn joint(joint: &str, message: impl Into<String>) -> Self {
        UrdfError::Joint {
            joint: joint.to_string(),
            message: message.into(),
        }
    }
}

fn attribute_prefix(attribute: &Option<String>) -> String {
    match attribute {
        Some(a) => format!("attribute `{a}`: "),
        None => String::new(),
    }
}

/// `a`, `b` or `c`, each in backquotes: the alternatives a message offers.
pub(crate) fn list<S: AsRef<str>>(names: &[S]) -> String {
    joined(names, "or")
}

/// `a`, `b` and `c`, each in backquotes: everything a message names.
pub(crate) fn list_all<S: AsRef<str>>(names: &[S]) -> String {
    joined(names, "and")
}

fn joined<S: AsRef<str>>(names: &[S], conjunction: &str) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{}`", n.as_ref())).collect();
    match quoted.split_last() {
        None => "(none)".to_string(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} {conjunction} {last}", rest.join(", ")),
    }
}
