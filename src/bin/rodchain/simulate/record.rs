//! One record of `rodchain simulate`: a printed step, as a JSON line or a CSV row.

use nalgebra::Vector3;
use rapier3d::prelude::PhysicsWorld;
use rodchain::case::section_output::{self, SectionOutput, StressOutput};
use std::collections::HashMap;

use rapier3d::prelude::RigidBodyHandle;
use rodchain::rapier::{RodLink, Rods, StepReport, WorldContact};
use rodchain::urdf::UrdfScene;
use serde::Serialize;

/// One rod in one record.
#[derive(Serialize)]
pub(crate) struct RodRecord<'a> {
    pub(crate) name: &'a str,
    pub(crate) status: &'static str,
    pub(crate) message: Option<String>,
    pub(crate) model: &'static str,
    pub(crate) segments: usize,
    pub(crate) effective_length: Option<f64>,
    pub(crate) tip_position: Option<[f64; 3]>,
    pub(crate) tip_force: Option<[f64; 3]>,
    pub(crate) tip_moment: Option<[f64; 3]>,
    pub(crate) base_force: Option<[f64; 3]>,
    pub(crate) base_moment: Option<[f64; 3]>,
    pub(crate) end_position: Option<[f64; 3]>,
    pub(crate) iterations: Option<usize>,
    pub(crate) solve_seconds: f64,
    /// With `--shape`: the deformed rod.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) shape: Option<ShapeRecord>,
    /// With `--sections`: the internal wrench at every cross-section.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) sections: Option<Vec<SectionOutput>>,
    /// With `--sections` and a section shape: the largest von Mises stress.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) stress: Option<StressOutput>,
    /// With `--contacts`: the rod's contacts with the world's colliders.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) contacts: Option<Vec<ContactRecord<'a>>>,
}

/// One contact of a rod with a collider (W): `link` the URDF link whose collider it is
/// (null for one without a body, or not of the URDF), `collider` its index in the world's
/// collider set, `arc_length` s \[m\], `point` where the rod touches (on the collider's
/// surface) \[m\], `normal` out of the collider, `force` the force on the rod \[N\]
/// (normal plus friction; the collider's body gets −`force` at `point`).
#[derive(Serialize)]
pub(crate) struct ContactRecord<'a> {
    pub(crate) link: Option<&'a str>,
    pub(crate) collider: u32,
    pub(crate) arc_length: f64,
    pub(crate) point: [f64; 3],
    pub(crate) normal: [f64; 3],
    pub(crate) force: [f64; 3],
}

impl<'a> ContactRecord<'a> {
    fn of(c: &WorldContact, names: &HashMap<RigidBodyHandle, &'a str>) -> Self {
        Self {
            link: c.body.and_then(|b| names.get(&b).copied()),
            collider: c.collider.into_raw_parts().0,
            arc_length: c.contact.arc_length,
            point: array(&c.contact.position),
            normal: array(&c.contact.normal),
            force: array(&c.contact.force),
        }
    }
}

/// A rod's shape: the centreline points and the material frames at the element
/// boundaries (W; a rotation is row-major, its columns the section's x, y and the tangent).
#[derive(Serialize)]
pub(crate) struct ShapeRecord {
    pub(crate) points: Vec<[f64; 3]>,
    pub(crate) rotations: Vec<[[f64; 3]; 3]>,
}

impl ShapeRecord {
    fn of(shape: &rodchain::rapier::RodShape) -> Self {
        Self {
            points: shape.points.iter().map(|p| [p.x, p.y, p.z]).collect(),
            rotations: shape
                .frames
                .iter()
                .map(|f| {
                    let m = f.rotation.to_rotation_matrix().into_inner();
                    [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])
                })
                .collect(),
        }
    }
}

/// What a motor applied: a torque (revolute) or a force (prismatic).
#[derive(Serialize)]
#[serde(untagged)]
pub(crate) enum Effort {
    Torque { torque: Option<f64> },
    Force { force: Option<f64> },
}

/// One motorised joint in one record.
#[derive(Serialize)]
pub(crate) struct JointRecord<'a> {
    pub(crate) name: &'a str,
    pub(crate) position: Option<f64>,
    #[serde(flatten)]
    pub(crate) effort: Effort,
}

/// One printed step.
#[derive(Serialize)]
pub(crate) struct Record<'a> {
    pub(crate) step: usize,
    pub(crate) time: f64,
    pub(crate) substeps: usize,
    pub(crate) rapier_seconds: f64,
    pub(crate) rods: Vec<RodRecord<'a>>,
    pub(crate) joints: Vec<JointRecord<'a>>,
}

fn array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn rod_record<'a>(
    name: &'a str,
    link: &RodLink,
    sources: &Sources<'a>,
    names: &HashMap<RigidBodyHandle, &'a str>,
) -> RodRecord<'a> {
    let (with_shape, with_sections) = (sources.shape, sources.sections);
    let mut record = RodRecord {
        name,
        status: "converged",
        message: None,
        model: link.model.name(),
        segments: link.segments,
        effective_length: None,
        tip_position: None,
        tip_force: None,
        tip_moment: None,
        base_force: None,
        base_moment: None,
        end_position: None,
        iterations: None,
        solve_seconds: link.solve_seconds,
        shape: None,
        sections: None,
        stress: None,
        contacts: None,
    };
    match (link.solution(), &link.last_error) {
        (_, Some(error)) => {
            record.status = error.status();
            record.message = Some(error.to_string());
        }
        (_, None) if link.failures > 0 => {
            record.status = "not solved";
            record.message = Some("a body the rod is attached to is no longer in the world".into());
        }
        (None, None) => {
            record.status = "not solved";
            record.message = Some("the rod has not been solved yet".into());
        }
        (Some(s), None) => {
            record.effective_length = Some(s.state.length);
            record.tip_position = Some(array(&s.tip.translation.vector));
            record.tip_force = Some(array(&s.tip_wrench.force));
            record.tip_moment = Some(array(&s.tip_wrench.moment));
            record.base_force = Some(array(&s.base_wrench.force));
            record.base_moment = Some(array(&s.base_wrench.moment));
            record.end_position = s.end.map(|e| array(&e.translation.vector));
            record.iterations = Some(s.report.iterations);
            if with_shape {
                record.shape = link.shape().as_ref().map(ShapeRecord::of);
            }
            if with_sections {
                let model = link.desc.stress.as_ref();
                let sections = link.sections().unwrap_or_default();
                record.sections = Some(section_output::sections(&sections, model));
                record.stress = section_output::stress(&sections, model);
            }
            if sources.contacts {
                record.contacts = Some(
                    link.contacts
                        .iter()
                        .map(|c| ContactRecord::of(c, names))
                        .collect(),
                );
            }
        }
    }
    record
}

/// Everything one record is made of.
pub(crate) struct Sources<'a> {
    pub(crate) rod_names: &'a [String],
    pub(crate) motor_names: &'a [&'a str],
    pub(crate) rods: &'a Rods,
    pub(crate) scene: &'a UrdfScene,
    pub(crate) world: &'a PhysicsWorld,
    /// Whether the records carry the rods' shapes.
    pub(crate) shape: bool,
    /// Whether the records carry the rods' sections and stresses.
    pub(crate) sections: bool,
    /// Whether the records carry the rods' contacts.
    pub(crate) contacts: bool,
}

/// The record of step `step` (1-based) ending at `time`.
pub(crate) fn record<'a>(
    step: usize,
    time: f64,
    report: &StepReport,
    sources: &Sources<'a>,
) -> Record<'a> {
    let names: HashMap<RigidBodyHandle, &'a str> = sources
        .scene
        .links
        .iter()
        .map(|(n, b)| (*b, n.as_str()))
        .collect();
    Record {
        step,
        time,
        substeps: report.substeps,
        rapier_seconds: report.world_seconds,
        rods: sources
            .rod_names
            .iter()
            .filter_map(|n| {
                sources
                    .rods
                    .by_name(n)
                    .map(|link| rod_record(n, link, sources, &names))
            })
            .collect(),
        joints: sources
            .motor_names
            .iter()
            .map(|&n| {
                let effort = sources
                    .scene
                    .joint_motor_effort(sources.world, n, report.substep_dt);
                JointRecord {
                    name: n,
                    position: sources.scene.joint_position(sources.world, n),
                    effort: if sources.scene.is_prismatic(n) {
                        Effort::Force { force: effort }
                    } else {
                        Effort::Torque { torque: effort }
                    },
                }
            })
            .collect(),
    }
}

/// The rod columns of one record, in the order of [`csv_header`].
const ROD_VECTORS: [&str; 6] = [
    "tip_position",
    "tip_force",
    "tip_moment",
    "base_force",
    "base_moment",
    "end_position",
];

/// The CSV header of the records' columns: the JSON fields, vectors as `_x`, `_y`, `_z`.
pub(crate) fn csv_header(rod_names: &[String], motor_names: &[&str], scene: &UrdfScene) -> String {
    let mut columns = vec![
        "step".to_string(),
        "time".to_string(),
        "substeps".to_string(),
        "rapier_seconds".to_string(),
    ];
    for n in rod_names {
        for field in ["status", "message", "model", "segments", "effective_length"] {
            columns.push(format!("{n}.{field}"));
        }
        for group in ROD_VECTORS {
            for axis in ["x", "y", "z"] {
                columns.push(format!("{n}.{group}_{axis}"));
            }
        }
        columns.push(format!("{n}.iterations"));
        columns.push(format!("{n}.solve_seconds"));
    }
    for n in motor_names {
        columns.push(format!("{n}.position"));
        let effort = if scene.is_prismatic(n) {
            "force"
        } else {
            "torque"
        };
        columns.push(format!("{n}.{effort}"));
    }
    columns.join(",")
}

/// A number for a CSV cell: plain decimals for moderate magnitudes, else scientific
/// notation (Rust's `{}` never uses an exponent, so 1e-30 would print 30 zeros).
fn csv_number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e9).contains(&a) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// A record as one CSV row (empty cells for missing values; the message quoted).
pub(crate) fn csv_row(r: &Record<'_>) -> String {
    let number = |v: Option<f64>| v.map(csv_number).unwrap_or_default();
    let mut cells = vec![
        r.step.to_string(),
        csv_number(r.time),
        r.substeps.to_string(),
        csv_number(r.rapier_seconds),
    ];
    for rod in &r.rods {
        cells.push(rod.status.to_string());
        cells.push(
            rod.message
                .as_ref()
                .map(|m| format!("\"{}\"", m.replace('"', "\"\"")))
                .unwrap_or_default(),
        );
        cells.push(rod.model.to_string());
        cells.push(rod.segments.to_string());
        cells.push(number(rod.effective_length));
        for v in [
            rod.tip_position,
            rod.tip_force,
            rod.tip_moment,
            rod.base_force,
            rod.base_moment,
            rod.end_position,
        ] {
            for i in 0..3 {
                cells.push(number(v.map(|a| a[i])));
            }
        }
        cells.push(rod.iterations.map(|n| n.to_string()).unwrap_or_default());
        cells.push(csv_number(rod.solve_seconds));
    }
    for j in &r.joints {
        cells.push(number(j.position));
        cells.push(number(match j.effort {
            Effort::Torque { torque } => torque,
            Effort::Force { force } => force,
        }));
    }
    cells.join(",")
}
