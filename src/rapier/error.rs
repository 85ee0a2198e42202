//! Why a rod link could not be inserted, and why a step's solve of a link failed.

use thiserror::Error;

use crate::solve::SolveError;

/// Why a link could not be inserted.
#[derive(Clone, Debug, Error)]
pub enum LinkError {
    /// A body handle does not exist in the world.
    #[error("rod link `{link}`: the {end} body does not exist in the world")]
    MissingBody {
        /// The link's name.
        link: String,
        /// "base" or "tip" (or "carried").
        end: &'static str,
    },
    /// The name is already taken.
    #[error("rod link `{0}`: a link of this name already exists")]
    DuplicateName(String),
    /// Explicit coupling would be unstable or inaccurate: the rod's stiffest direction on the
    /// bodies it alone holds has k·dt²/m ≥ 1 at the world's time step.
    #[error("rod link `{link}`: explicit coupling is not stable here: k·dt²/m = {ratio:.3e} ≥ 1 for the rod's stiffest direction on the bodies it moves; use implicit coupling (the default), a heavier body or a smaller time step")]
    UnstableCoupling {
        /// The link's name.
        link: String,
        /// The largest k·dt²/m.
        ratio: f64,
    },
    /// The section shape for stresses ([`RodLinkDesc::stress`](super::RodLinkDesc::stress))
    /// has a dimension that is not valid, or the allowable stress is not a positive number.
    #[error("rod link `{link}`: section `{parameter}` {message}")]
    Section {
        /// The link's name.
        link: String,
        /// The shape's parameter (`radius`, `semi_y`, `points`, …) or `allowable_stress`.
        parameter: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The initial solve failed (choosing n from a tolerance solves the rod once).
    #[error("rod link `{link}`: {source}")]
    Solve {
        /// The link's name.
        link: String,
        /// The solver's error.
        source: SolveError,
    },
}

/// Why a link's solve in a step failed. The link keeps its last good state.
#[derive(Clone, Debug, Error)]
pub enum StepError {
    /// The solver found no equilibrium (see its message).
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A body the rod is attached to was removed from the world: the rod cannot be solved
    /// until it is removed ([`Rods::remove`](super::Rods::remove)) or its body put back.
    #[error("the {end} body of the rod was removed from the world; remove the rod (Rods::remove) or give it a body")]
    BodyRemoved {
        /// "base", "tip" or "carried".
        end: &'static str,
    },
}

impl StepError {
    /// The status word of `rodchain simulate`'s records: the solver's
    /// ([`SolveError::status`]) or `body removed`.
    pub fn status(&self) -> &'static str {
        match self {
            StepError::Solve(e) => e.status(),
            StepError::BodyRemoved { .. } => "body removed",
        }
    }
}
