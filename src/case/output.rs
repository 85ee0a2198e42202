//! The case format's output: one JSON object per run (`docs/case-format.md`).
//!
//! Every field is in W and SI. Fields beyond the spec's (allowed as new optional fields):
//! `message` (with every non-converged status), `stability` (always with a solution),
//! `estimated_error` (when n was chosen from `tolerance`; with neither `segments` nor
//! `tolerance` the tolerance is [`super::validate::DEFAULT_TOLERANCE`] = 1e-4) and
//! `extrapolated_from` (when that choice was a Richardson-extrapolated pair: the tip,
//! wrenches, shape, effective length and end are then the extrapolated ones), `contacts`
//! (with `obstacles`: each contact's obstacle, arc length, point, normal and force),
//! `sections` (always with a solution) and `stress` (with a section shape). No number
//! is ever NaN or infinite: [`super::run::solve_case`] turns such a result into `diverged`,
//! and a non-finite residual of a failure is left out.

use nalgebra::Isometry3;
use serde::Serialize;

use super::run::{Outcome, Solved};
use super::section_output::{self, SectionOutput, StressOutput};
use crate::math::Wrench;
use crate::rod::StressModel;
use crate::solve::{ContactForce, Solution, SolveError, Stability};

/// A 3×3 rotation, row-major: its columns are the frame's axes in W.
pub type RotationRows = [[f64; 3]; 3];

/// The output object. Absent fields are left out, not printed as null.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct CaseOutput {
    /// `converged`, `invalid`, `unreachable`, `diverged` or `unstable`.
    pub status: &'static str,
    /// What went wrong, for every status but `converged`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// Newton iterations in all, when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// The final scaled residual (∞-norm), when known and finite.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual: Option<f64>,
    /// n, the number of elements solved with.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segments: Option<usize>,
    /// The element model used (`ElementModel::name`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<&'static str>,
    /// The base frame found, for a base that is not clamped (`base.hold` `pin`, `guide`,
    /// `free`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base: Option<PoseOutput>,
    /// The tip frame T in W.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip: Option<PoseOutput>,
    /// The wrench the outside applies to the rod at the tip, moment about the tip point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip_wrench: Option<WrenchOutput>,
    /// The wrench the support applies to the rod at the base, moment about the base point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_wrench: Option<WrenchOutput>,
    /// Guide only: l \[m\], the length from the base to the guide.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effective_length: Option<f64>,
    /// Guide only: the free end beyond the guide (the guide pose moved by L₀ − l along its z).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end: Option<PoseOutput>,
    /// The centreline at the element boundaries in W \[m\], base first (n + 1 points).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Vec<[f64; 3]>>,
    /// When n was chosen from a tolerance: the estimated error of the tip position (the
    /// largest of the centreline's, tip included, and for a guide the free end's) as a
    /// fraction of the length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimated_error: Option<f64>,
    /// When n was chosen from a tolerance: the estimated error of every quantity a user
    /// reads, from the same results as `estimated_error`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimated_errors: Option<EstimatesOutput>,
    /// What `tolerance` bounded, when n was chosen from one (`position`, `rotation`,
    /// `force`, `moment`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance_on: Option<&'static str>,
    /// When the result is Richardson-extrapolated: the two n combined, `[n/2, n]`
    /// (`segments` is n, and `shape` has its n + 1 points).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extrapolated_from: Option<[usize; 2]>,
    /// Stability of the equilibrium.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability: Option<StabilityOutput>,
    /// How far the state found is twisted \[rad\]: `twist` (Σ of the elements' torsion
    /// angles), `writhe` (2π × the centreline's writhe, closed by rays along the end
    /// tangents) and their sum `linking` ([`crate::solve::Twisting`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub twist: Option<TwistOutput>,
    /// The internal wrench at every cross-section, base to tip (s = 0, each element's joint,
    /// s = l), from the solve at `segments` (not extrapolated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sections: Option<Vec<SectionOutput>>,
    /// The largest von Mises stress over the rod, with a section shape.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stress: Option<StressOutput>,
    /// The load fractions λ of the turning points (folds) the load path from the straight
    /// rod passed, in order (pseudo-arclength continuation); absent when none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub turning_points: Vec<f64>,
    /// With `obstacles`: every contact that carries a force, base to tip.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contacts: Option<Vec<ContactOutput>>,
    /// Wall time of the solve alone \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solve_seconds: Option<f64>,
    /// What the user should know about a converged result ([`super::run::warnings`]);
    /// absent when there is nothing.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// The twist, writhe and linking of a state \[rad\] ([`crate::solve::Twisting`]).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TwistOutput {
    /// Σ of the elements' torsion angles.
    pub twist: f64,
    /// 2π × the writhe of the centreline closed by rays along its end tangents.
    pub writhe: f64,
    /// `twist` + `writhe`.
    pub linking: f64,
}

fn twist(t: &crate::solve::Twisting) -> TwistOutput {
    TwistOutput {
        twist: t.twist,
        writhe: t.writhe,
        linking: t.linking,
    }
}

/// The estimated errors of one result ([`crate::solve::Estimates`]).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct EstimatesOutput {
    /// The position's over the length (equal to `estimated_error`).
    pub position: f64,
    /// The tip frame's rotation's \[rad\].
    pub tip_rotation: f64,
    /// The tip force's, relative to that end's wrench.
    pub tip_force: f64,
    /// The tip moment's, relative.
    pub tip_moment: f64,
    /// The base force's, relative.
    pub base_force: f64,
    /// The base moment's, relative.
    pub base_moment: f64,
}

/// A pose in W.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseOutput {
    /// The frame's origin in W \[m\].
    pub position: [f64; 3],
    /// The frame's axes in W as columns, row-major.
    pub rotation: RotationRows,
}

/// A wrench: components in W, moment about the end point it acts at.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WrenchOutput {
    /// f \[N\].
    pub force: [f64; 3],
    /// m \[N·m\].
    pub moment: [f64; 3],
}

/// One contact: what obstacle `obstacle` (its index in the case's `obstacles`) applies to
/// the rod, in W; or, with `self_contact`, what the stretch `touches` applies to it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ContactOutput {
    /// The obstacle's index in `obstacles`; null for a contact of the rod with itself.
    pub obstacle: Option<usize>,
    /// For a contact of the rod with itself: the element touched and its arc length (the
    /// same contact is listed again from that side, with the opposite force). Absent
    /// otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub touches: Option<TouchOutput>,
    /// s \[m\], the contact's arc length from the base.
    pub arc_length: f64,
    /// The touching point on the obstacle's surface \[m\] (the normal force's line passes
    /// through it and `rod_point`).
    pub position: [f64; 3],
    /// The centreline point the force acts at \[m\] (`position` + r·`normal`): with
    /// friction, moments of the contact forces are about it.
    pub rod_point: [f64; 3],
    /// The obstacle's unit normal there, out of it towards the rod.
    pub normal: [f64; 3],
    /// f \[N\], the force the obstacle applies to the rod: normal, plus the friction force
    /// when `friction` > 0.
    pub force: [f64; 3],
}

/// The other side of a contact of the rod with itself.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct TouchOutput {
    /// The element (0-based) touched.
    pub element: usize,
    /// s \[m\], the arc length of the point touched.
    pub arc_length: f64,
}

/// Whether the equilibrium is stable (the smallest eigenvalue of the reduced energy Hessian).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StabilityOutput {
    /// Whether stability was assessed (it is not for non-conservative loads, sliding guides
    /// or a singular Hessian).
    pub assessed: bool,
    /// `stable`, `neutral` (the smallest eigenvalue is zero within the Hessian's rounding:
    /// a neutral direction), `unstable` or `not assessed`.
    pub verdict: &'static str,
    /// Whether the equilibrium is stable; null when not assessed or neutral.
    pub stable: Option<bool>,
    /// The smallest eigenvalue; null when not assessed.
    pub min_eigenvalue: Option<f64>,
    /// Why stability was not assessed; absent when it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<&'static str>,
}

impl CaseOutput {
    /// `{"status": "invalid", "message": …}`: the case was rejected before any solve.
    pub fn invalid(message: String) -> Self {
        Self {
            status: "invalid",
            message: Some(message),
            ..Self::default()
        }
    }

    /// The output of a solve: the solution when converged; otherwise the status, message,
    /// and what the error knows (iterations, residual; the whole unstable solution).
    pub fn of(outcome: &Outcome) -> Self {
        let found = match &outcome.result {
            Ok(solved) => Some(&solved.solution),
            Err(SolveError::Unstable { solution, .. }) => Some(solution.as_ref()),
            Err(_) => None,
        };
        Self {
            base: found.filter(|_| outcome.base_found).map(|s| pose(&s.base)),
            ..Self::of_solve(outcome)
        }
    }

    fn of_solve(outcome: &Outcome) -> Self {
        let seconds = Some(outcome.solve_seconds);
        match &outcome.result {
            Ok(Solved {
                solution,
                resolution,
                contacts,
            }) => {
                let plain = Self {
                    contacts: contacts.as_ref().map(|cs| {
                        cs.iter()
                            .map(|c| ContactOutput {
                                obstacle: c.partner.is_none().then_some(c.obstacle),
                                touches: c.partner.map(|p| TouchOutput {
                                    element: p.element,
                                    arc_length: p.arc_length,
                                }),
                                arc_length: c.arc_length,
                                position: c.position.into(),
                                rod_point: c.rod_point.into(),
                                normal: c.normal.into(),
                                force: c.force.into(),
                            })
                            .collect()
                    }),
                    ..Self::solution(
                        solution,
                        outcome.stress.as_ref(),
                        contacts.as_deref().unwrap_or(&[]),
                    )
                };
                let solved = match resolution.as_ref().and_then(|r| r.extrapolated.as_ref()) {
                    Some(e) => Self {
                        extrapolated_from: Some([e.segments.0, e.segments.1]),
                        tip: Some(pose(&e.tip)),
                        tip_wrench: Some(wrench(&e.tip_wrench)),
                        base_wrench: Some(wrench(&e.base_wrench)),
                        effective_length: plain.effective_length.map(|_| e.length),
                        end: e.end.as_ref().map(pose),
                        shape: Some(e.shape.iter().map(|p| p.coords.into()).collect()),
                        ..plain
                    },
                    None => plain,
                };
                Self {
                    status: "converged",
                    estimated_error: resolution.as_ref().map(|r| r.estimated_error),
                    estimated_errors: resolution.as_ref().map(|r| EstimatesOutput {
                        position: r.estimates.position,
                        tip_rotation: r.estimates.rotation,
                        tip_force: r.estimates.tip_force,
                        tip_moment: r.estimates.tip_moment,
                        base_force: r.estimates.base_force,
                        base_moment: r.estimates.base_moment,
                    }),
                    tolerance_on: resolution.as_ref().map(|r| r.tolerance_on.name()),
                    solve_seconds: seconds,
                    warnings: outcome.warnings.clone(),
                    ..solved
                }
            }
            Err(error) => {
                let base = match error {
                    SolveError::Unstable { solution, .. } => {
                        Self::solution(solution, outcome.stress.as_ref(), &[])
                    }
                    SolveError::Diverged {
                        iterations,
                        residual,
                        ..
                    } => Self {
                        iterations: Some(*iterations),
                        residual: Some(*residual).filter(|r| r.is_finite()),
                        ..Self::default()
                    },
                    SolveError::NoEquilibrium { iterations, .. } => Self {
                        iterations: Some(*iterations),
                        ..Self::default()
                    },
                    SolveError::Invalid { .. } | SolveError::Unreachable { .. } => Self::default(),
                };
                Self {
                    status: error.status(),
                    message: Some(error.to_string()),
                    // An invalid problem was rejected before any solve.
                    solve_seconds: seconds.filter(|_| !matches!(error, SolveError::Invalid { .. })),
                    ..base
                }
            }
        }
    }

    /// The fields of a solution (status left empty).
    fn solution(
        solution: &Solution,
        stress: Option<&StressModel>,
        contacts: &[ContactForce],
    ) -> Self {
        let sections = solution.sections_with_contacts(contacts);
        let report = &solution.report;
        let guide = solution.end.is_some();
        Self {
            iterations: Some(report.iterations),
            residual: Some(report.residual),
            segments: Some(solution.chain.segments),
            model: Some(solution.chain.model.name()),
            tip: Some(pose(&solution.tip)),
            tip_wrench: Some(wrench(&solution.tip_wrench)),
            base_wrench: Some(wrench(&solution.base_wrench)),
            effective_length: guide.then_some(solution.state.length),
            end: solution.end.as_ref().map(pose),
            shape: Some(solution.shape.iter().map(|p| p.coords.into()).collect()),
            stability: Some(stability(&report.stability)),
            twist: Some(twist(&solution.twisting())),
            sections: Some(section_output::sections(&sections, stress)),
            stress: section_output::stress(&sections, stress),
            turning_points: report.turning_points.clone(),
            ..Self::default()
        }
    }
}

fn pose(pose: &Isometry3<f64>) -> PoseOutput {
    let r = pose.rotation.to_rotation_matrix().into_inner();
    PoseOutput {
        position: pose.translation.vector.into(),
        rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
    }
}

fn wrench(w: &Wrench) -> WrenchOutput {
    WrenchOutput {
        force: w.force.into(),
        moment: w.moment.into(),
    }
}

fn stability(s: &Stability) -> StabilityOutput {
    match s {
        Stability::Stable { min_eigenvalue } => StabilityOutput {
            assessed: true,
            verdict: "stable",
            stable: Some(true),
            min_eigenvalue: Some(*min_eigenvalue),
            reason: None,
        },
        Stability::Neutral { min_eigenvalue } => StabilityOutput {
            assessed: true,
            verdict: "neutral",
            stable: None,
            min_eigenvalue: Some(*min_eigenvalue),
            reason: None,
        },
        Stability::Unstable { min_eigenvalue, .. } => StabilityOutput {
            assessed: true,
            verdict: "unstable",
            stable: Some(false),
            min_eigenvalue: Some(*min_eigenvalue),
            reason: None,
        },
        Stability::NotAssessed(reason) => StabilityOutput {
            assessed: false,
            verdict: "not assessed",
            stable: None,
            min_eigenvalue: None,
            reason: Some(reason),
        },
    }
}
