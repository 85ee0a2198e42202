//! From a parsed [`Case`] to a [`Problem`] and how to discretise it, checking every field
//! before any solve. Each error names the JSON field (`rod.section.circle.radius`,
//! `tip.pose.rotation`) and says what would be valid.
//!
//! | case field | solver |
//! |---|---|
//! | `rod.section.circle.radius` | [`Section::circle`] |
//! | `rod.section.general` {area, ixx, iyy, izz} | [`Section::general`] |
//! | `rod.section` {tube, rectangle, ellipse}, `general.points` | [`SectionShape::section`], [`ValidCase::stress`] |
//! | `rod.allowable_stress` | [`StressModel::allowable_stress`] |
//! | `base` {position, rotation} | [`Problem::world_from_base`] |
//! | `tip.load` {force, moment, frame} | [`TipCondition::Load`] |
//! | `tip.pose`, `tip.pin`, `tip.guide` | [`TipCondition::Pose`], [`TipCondition::Pin`], [`TipCondition::Guide`] |
//! | `tip.pose.rotation_vector` | [`TipCondition::TurnedPose`] |
//! | `model` | [`ElementModel`]; `auto` is [`Problem::auto_model`] |
//! | `segments` / `tolerance` | [`Discretisation`] |
//! | `obstacles`, `friction`, `rod.contact_radius` | [`ValidCase::environment`] (`case::obstacles`) |

use nalgebra::{Isometry3, Translation3, Vector3};

use super::error::CaseError;
use super::fields::{positive, rotation, vector};
use super::input::{
    BaseInput, Case, FrameChoice, ModelChoice, RodInput, Rows3, SectionInput, TipInput, Vec3,
};
use crate::contact::Environment;
use crate::math::Wrench;
use crate::rod::{ElementModel, Material, Rod, Section, SectionShape, StressModel};
use crate::solve::{BaseCondition, LoadFrame, Problem, TipCondition, ToleranceOn};

/// The tolerance used when a case gives neither `segments` nor `tolerance`: the tip
/// position to 1e-4 of the rod length.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;
/// The largest `segments` a case may ask for.
pub const MAX_SEGMENTS: u64 = 100_000;
pub use super::fields::ROTATION_TOLERANCE;
/// The relative tolerance of the planarity check for `model: "planar"` (as `auto` uses).
pub const PLANAR_TOLERANCE: f64 = 1e-12;

/// How the rod is cut into elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Discretisation {
    /// `segments`: exactly this n.
    Segments(usize),
    /// `tolerance` (or the default): n chosen by [`crate::solve::solve_to_tolerance`].
    Tolerance(f64),
}

/// A checked case, ready to solve.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidCase {
    /// The problem; its `segments` is the case's n, or 1 when n is to be chosen.
    pub problem: Problem,
    /// Fixed n or a tolerance.
    pub discretisation: Discretisation,
    /// The obstacles the rod may touch, in W (empty without `obstacles`).
    pub environment: Environment,
    /// Whether the model was chosen by `auto` (then a planar state found unstable out of
    /// its plane is solved again with the spatial model, [`super::solve_case`]).
    pub auto_model: bool,
    /// The section's shape for its stresses, and the allowable stress (`None` for a
    /// `general` section without recovery `points`).
    pub stress: Option<StressModel>,
    /// What the tolerance bounds (`tolerance_on`; the position by default).
    pub tolerance_on: ToleranceOn,
    /// `start.shape` in W: where a free rod among obstacles lies at the start.
    pub start_shape: Option<Vec<Vector3<f64>>>,
}

/// Checks `case` and builds its problem. The model is resolved here (`auto` →
/// [`Problem::auto_model`]); a held tip with an inextensible model is left for the solver
/// to reject (its [`crate::solve::SolveError::Invalid`] names `model`).
pub fn validate(case: &Case) -> Result<ValidCase, CaseError> {
    let (rod, shape) = rod(&case.rod)?;
    let allowable_stress = allowable(&case.rod)?;
    if let (None, Some(_)) = (&shape, allowable_stress) {
        return Err(CaseError::invalid(
            "rod.allowable_stress",
            "needs the section's stresses: give a `circle`, `tube`, `rectangle` or `ellipse` section, or the `general` section's recovery `points`",
        ));
    }
    let discretisation = discretisation(case)?;
    let world_from_base = match &case.base {
        None => Isometry3::identity(),
        Some(base) => base_pose(base)?,
    };
    let gravity = match &case.gravity {
        None => Vector3::zeros(),
        Some(g) => vector("gravity", g)?,
    };
    let tip = tip(&case.tip, &rod)?;
    let environment = super::obstacles::environment(case, &world_from_base)?;
    if !environment.is_empty() && matches!(discretisation, Discretisation::Tolerance(_)) {
        return Err(CaseError::invalid(
            "segments",
            "a case with `obstacles` takes a fixed number of elements: give `segments` (n is not chosen for a tolerance with contact: its error estimates assume a smooth solution)",
        ));
    }
    let segments = match discretisation {
        Discretisation::Segments(n) => n,
        Discretisation::Tolerance(_) => 1,
    };
    let mut problem = Problem {
        rod,
        model: ElementModel::Thin,
        segments,
        world_from_base,
        gravity,
        tip,
        base: match &case.base {
            None => BaseCondition::Clamp,
            Some(base) => base_condition(base)?,
        },
    };
    if !matches!(problem.base, BaseCondition::Clamp | BaseCondition::Free)
        && !environment.is_empty()
    {
        return Err(CaseError::invalid(
            "base.hold",
            "a pinned or guided base is not solved with `obstacles` yet: clamp the base, leave it free (held by its contacts alone), or leave out the obstacles",
        ));
    }
    let start_shape = match &case.start {
        None => None,
        Some(_) if problem.base != BaseCondition::Free || environment.is_empty() => {
            return Err(CaseError::invalid(
                "start",
                "is for a rod held by its contacts alone: a `free` base (`base.hold`) among `obstacles`",
            ))
        }
        Some(start) => Some(
            start
                .shape
                .iter()
                .enumerate()
                .map(|(i, p)| vector(&format!("start.shape[{i}]"), p))
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    problem.model = model(case.model, &problem)?;
    Ok(ValidCase {
        problem,
        discretisation,
        environment,
        auto_model: matches!(case.model, ModelChoice::Auto),
        stress: shape.map(|shape| StressModel::new(shape, allowable_stress)),
        tolerance_on: tolerance_on(case, discretisation)?,
        start_shape,
    })
}

/// The section's properties, the field its errors name and its shape for stresses (none for
/// a `general` section without `points`).
fn section(
    input: &SectionInput,
) -> Result<(&'static str, Section, Option<SectionShape>), CaseError> {
    let shape = match input {
        SectionInput::Circle(c) => SectionShape::Circle { radius: c.radius },
        SectionInput::Tube(t) => SectionShape::Tube {
            outer_radius: t.outer_radius,
            inner_radius: t.inner_radius,
        },
        SectionInput::Rectangle(r) => SectionShape::Rectangle {
            width: r.width,
            height: r.height,
        },
        SectionInput::Ellipse(e) => SectionShape::Ellipse {
            semi_x: e.semi_x,
            semi_y: e.semi_y,
        },
        SectionInput::General(g) => {
            let section = Section::general(
                positive("rod.section.general.area", g.area, "m²")?,
                positive("rod.section.general.ixx", g.ixx, "m⁴")?,
                positive("rod.section.general.iyy", g.iyy, "m⁴")?,
                positive("rod.section.general.izz", g.izz, "m⁴")?,
            );
            let Some(points) = &g.points else {
                return Ok(("rod.section.general", section, None));
            };
            SectionShape::General {
                section,
                points: points.clone(),
            }
        }
    };
    let name = match input {
        SectionInput::Circle(_) => "circle",
        SectionInput::Tube(_) => "tube",
        SectionInput::Rectangle(_) => "rectangle",
        SectionInput::Ellipse(_) => "ellipse",
        SectionInput::General(_) => "general",
    };
    if let Err((parameter, message)) = shape.check() {
        return Err(CaseError::invalid(
            format!("rod.section.{name}.{parameter}"),
            message,
        ));
    }
    let field = match input {
        SectionInput::Circle(_) => "rod.section.circle.radius",
        SectionInput::Tube(_) => "rod.section.tube",
        SectionInput::Rectangle(_) => "rod.section.rectangle",
        SectionInput::Ellipse(_) => "rod.section.ellipse",
        SectionInput::General(_) => "rod.section.general",
    };
    Ok((field, shape.section(), Some(shape)))
}

/// `rod.allowable_stress`, when given: positive and finite.
fn allowable(input: &RodInput) -> Result<Option<f64>, CaseError> {
    input
        .allowable_stress
        .map(|a| positive("rod.allowable_stress", a, "Pa"))
        .transpose()
}

fn rod(input: &RodInput) -> Result<(Rod, Option<SectionShape>), CaseError> {
    let length = positive("rod.length", input.length, "m")?;
    let youngs_modulus = positive("rod.youngs_modulus", input.youngs_modulus, "Pa")?;
    let shear_modulus = positive("rod.shear_modulus", input.shear_modulus, "Pa")?;
    if !(input.density.is_finite() && input.density >= 0.0) {
        return Err(CaseError::invalid(
            "rod.density",
            format!(
                "must be a non-negative finite number [kg/m³] (0 for a weightless rod), got {}",
                input.density
            ),
        ));
    }
    let (field, section, shape) = section(&input.section)?;
    // A radius like 1e100 passes `positive` but its r⁴ overflows (or 1e-90 underflows).
    let derived = [section.area, section.ixx, section.iyy, section.izz];
    if !derived.iter().all(|v| v.is_finite() && *v > 0.0) {
        return Err(CaseError::invalid(
            field,
            format!(
                "gives section properties that are not positive finite numbers (A = {:e}, I_xx = {:e}, I_yy = {:e}, J = {:e}); give values of a physical size",
                section.area, section.ixx, section.iyy, section.izz
            ),
        ));
    }
    let rod = Rod {
        length,
        section,
        material: Material {
            youngs_modulus,
            shear_modulus,
            density: input.density,
        },
    };
    Ok((rod, shape))
}

/// `tolerance_on`: one of [`ToleranceOn::ALL`]'s names, and only where n is chosen for a
/// tolerance.
fn tolerance_on(case: &Case, discretisation: Discretisation) -> Result<ToleranceOn, CaseError> {
    let Some(name) = &case.tolerance_on else {
        return Ok(ToleranceOn::Position);
    };
    let names: Vec<_> = ToleranceOn::ALL.iter().map(|(n, _)| *n).collect();
    let on = ToleranceOn::from_name(name).ok_or_else(|| {
        CaseError::invalid(
            "tolerance_on",
            format!(
                "must be one of {} (what `tolerance` bounds), got \"{name}\"",
                names.join(", ")
            ),
        )
    })?;
    if matches!(discretisation, Discretisation::Segments(_)) {
        return Err(CaseError::invalid(
            "tolerance_on",
            "names what `tolerance` bounds, so it goes with `tolerance`, not with `segments` (a fixed n has no tolerance)",
        ));
    }
    Ok(on)
}

fn discretisation(case: &Case) -> Result<Discretisation, CaseError> {
    match (case.segments, case.tolerance) {
        (Some(_), Some(_)) => Err(CaseError::invalid(
            "tolerance",
            "give one of `segments` (a fixed number of elements) or `tolerance` (n chosen for it), not both",
        )),
        (Some(n), None) => {
            if !(1..=MAX_SEGMENTS).contains(&n) {
                return Err(CaseError::invalid(
                    "segments",
                    format!("must be an integer from 1 to {MAX_SEGMENTS}, got {n}"),
                ));
            }
            // n ≤ 100000 fits any usize.
            Ok(Discretisation::Segments(n as usize))
        }
        (None, Some(tol)) => {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return Err(CaseError::invalid(
                    "tolerance",
                    format!(
                        "must be a fraction of the rod length strictly between 0 and 1 (for example 1e-4), got {tol}"
                    ),
                ));
            }
            Ok(Discretisation::Tolerance(tol))
        }
        (None, None) => Ok(Discretisation::Tolerance(DEFAULT_TOLERANCE)),
    }
}

fn tip(input: &TipInput, rod: &Rod) -> Result<TipCondition, CaseError> {
    Ok(match input {
        TipInput::Load(load) => TipCondition::Load {
            wrench: Wrench::new(
                vector("tip.load.moment", &load.moment)?,
                vector("tip.load.force", &load.force)?,
            ),
            frame: match load.frame {
                FrameChoice::World => LoadFrame::World,
                FrameChoice::Tip => LoadFrame::Tip,
            },
        },
        TipInput::Pose(pose) => match (&pose.rotation, &pose.rotation_vector) {
            (Some(rotation), None) => {
                TipCondition::Pose(isometry("tip.pose", &pose.position, rotation)?)
            }
            (None, Some(phi)) => TipCondition::TurnedPose {
                position: vector("tip.pose.position", &pose.position)?,
                rotation_vector: vector("tip.pose.rotation_vector", phi)?,
            },
            (given, _) => {
                return Err(CaseError::invalid(
                    "tip.pose",
                    format!(
                        "give exactly one of `rotation` (a rotation matrix) or `rotation_vector` (axis × angle [rad], any angle, whole turns included), got {}",
                        if given.is_some() { "both" } else { "neither" }
                    ),
                ))
            }
        },
        TipInput::Pin(pin) => TipCondition::Pin(vector("tip.pin.position", &pin.position)?),
        TipInput::Guide(guide) => {
            let total_length = positive("tip.guide.total_length", guide.total_length, "m")?;
            if rod.length > total_length {
                return Err(CaseError::invalid(
                    "rod.length",
                    format!(
                        "for a guide, rod.length is the starting guess for the effective length l (base to guide) and must not exceed tip.guide.total_length = {total_length} m, got {} m",
                        rod.length
                    ),
                ));
            }
            TipCondition::Guide {
                world_from_guide: isometry("tip.guide", &guide.position, &guide.rotation)?,
                total_length,
            }
        }
    })
}

fn model(choice: ModelChoice, problem: &Problem) -> Result<ElementModel, CaseError> {
    let model = match choice {
        ModelChoice::Auto => return Ok(problem.auto_model()),
        ModelChoice::Planar => ElementModel::Planar,
        ModelChoice::PlanarExtensible => ElementModel::PlanarExtensible,
        ModelChoice::Thin => ElementModel::Thin,
        ModelChoice::ThinExtensible => ElementModel::ThinExtensible,
        ModelChoice::Full => ElementModel::Full,
    };
    if model.is_planar() && !problem.is_planar(PLANAR_TOLERANCE) {
        return Err(CaseError::invalid(
            "model",
            format!(
                "`{model}` keeps the rod in the base frame's x–z plane (deflection along x, rotation about y), but this case's load, target or gravity leaves that plane; use `thin`, `full` or `auto`"
            ),
        ));
    }
    Ok(model)
}

/// `base.hold` and `base.guide` as a [`BaseCondition`]; unknown values refused by name.
fn base_condition(base: &BaseInput) -> Result<BaseCondition, CaseError> {
    let hold = base.hold.as_deref().unwrap_or("clamp");
    if hold != "guide" && base.guide.is_some() {
        return Err(CaseError::invalid(
            "base.guide",
            format!("is for `hold: \"guide\"`, but `base.hold` is `{hold}`"),
        ));
    }
    match hold {
        "clamp" => Ok(BaseCondition::Clamp),
        "pin" => Ok(BaseCondition::Pin),
        "free" => Ok(BaseCondition::Free),
        "guide" => {
            let guide = base.guide.as_ref().ok_or_else(|| {
                CaseError::invalid(
                    "base.guide",
                    "`hold: \"guide\"` needs `base.guide`: { \"axis\": [x, y, z], \"force\": P, \"stiffness\": k }",
                )
            })?;
            let axis = vector("base.guide.axis", &guide.axis)?;
            if axis.norm() == 0.0 {
                return Err(CaseError::invalid("base.guide.axis", "must not be zero"));
            }
            if !guide.force.is_finite() {
                return Err(CaseError::invalid(
                    "base.guide.force",
                    "must be a finite number",
                ));
            }
            if !(guide.stiffness.is_finite() && guide.stiffness >= 0.0) {
                return Err(CaseError::invalid(
                    "base.guide.stiffness",
                    "must be a non-negative finite number",
                ));
            }
            Ok(BaseCondition::Guide {
                axis,
                force: guide.force,
                stiffness: guide.stiffness,
            })
        }
        other => Err(CaseError::invalid(
            "base.hold",
            format!("unknown base condition `{other}`; expected `clamp`, `pin`, `guide` or `free`"),
        )),
    }
}

fn base_pose(base: &BaseInput) -> Result<Isometry3<f64>, CaseError> {
    const IDENTITY: Rows3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    isometry(
        "base",
        &base.position,
        base.rotation.as_ref().unwrap_or(&IDENTITY),
    )
}

/// The pose `{field}.position`, `{field}.rotation` as an isometry (world_from_frame).
fn isometry(field: &str, position: &Vec3, rows: &Rows3) -> Result<Isometry3<f64>, CaseError> {
    let p = vector(&format!("{field}.position"), position)?;
    let r = rotation(&format!("{field}.rotation"), rows)?;
    Ok(Isometry3::from_parts(Translation3::from(p), r))
}
