//! Why a case was rejected before any solve (the case format's status `"invalid"`).

use thiserror::Error;

/// An unreadable, unparsable or out-of-range case. Every message names the file or the
/// JSON field and says what would be valid.
#[derive(Debug, Error)]
pub enum CaseError {
    /// The case file could not be read.
    #[error("cannot read the case file `{path}`: {source}")]
    Read {
        /// The file as given on the command line.
        path: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not JSON, or not a case: a syntax error, an unknown or missing field, a
    /// wrong type.
    #[error(
        "`{source_name}`, line {line}, column {column}: {}{message}",
        at_path(path)
    )]
    Parse {
        /// Where the text came from (a file name or `<stdin>`).
        source_name: String,
        /// serde_json's line (1-based).
        line: usize,
        /// serde_json's column (1-based; 0 at the end of a line).
        column: usize,
        /// The JSON path of the value being read (`rod.lenght`); empty at top level.
        path: String,
        /// serde_json's message, without its position.
        message: String,
    },
    /// A field is out of range or inconsistent with another.
    #[error("{field}: {message}")]
    Invalid {
        /// The JSON path of the field (`rod.section.circle.radius`, `tip.pose.rotation`).
        field: String,
        /// What is wrong and what would be valid.
        message: String,
    },
}

fn at_path(path: &str) -> String {
    if path.is_empty() {
        String::new()
    } else {
        format!("at `{path}`: ")
    }
}

impl CaseError {
    /// An [`CaseError::Invalid`] for `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        CaseError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}
