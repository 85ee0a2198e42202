//! The JSON case format of `rodchain solve` (`docs/case-format.md`): one file
//! describes one quasi-static rod problem; one JSON object reports its solution.
//!
//! The life of a case, one module per step:
//! 1. [`input::parse`]: text → [`Case`] (serde; unknown fields are errors, and a parse
//!    error names its line, column and JSON path);
//! 2. [`validate::validate`]: [`Case`] → [`ValidCase`] (a [`crate::solve::Problem`], a
//!    [`Discretisation`] and the obstacles, [`obstacles::environment`]), every range
//!    checked, errors naming the field;
//! 3. [`run::solve_case`]: [`ValidCase`] → [`Outcome`] (timed; non-finite results are
//!    failures);
//! 4. [`output::CaseOutput::of`]: [`Outcome`] → the output object (and, on request,
//!    [`section_picture::draw_case`]: its picture coloured by the stresses).
//!
//! Failures of steps 1–2 are [`CaseError`] (status `invalid`); of step 3,
//! [`crate::solve::SolveError`] with its [`crate::solve::SolveError::status`].

pub mod error;
mod fields;
pub mod input;
mod json_path;
pub mod obstacles;
pub mod output;
pub mod run;
pub mod section_input;
pub mod section_output;
pub mod section_picture;
pub mod validate;

pub use error::CaseError;
pub use input::{parse, Case};
pub use output::CaseOutput;
pub use run::{solve_case, Outcome, Solved};
pub use validate::{validate, Discretisation, ValidCase, DEFAULT_TOLERANCE};
