//! The output's `sections` (the internal wrench at every cross-section) and `stress` (the
//! largest von Mises stress over the rod), `docs/case-format.md`.

use serde::Serialize;

use crate::rod::StressModel;
use crate::solve::{peak_stress, SectionWrench};

/// One cross-section's internal wrench: what the rod beyond s applies to the rod before it,
/// components in the section's principal frame (x, y the principal axes, z the tangent).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SectionOutput {
    /// s \[m\], the arc length from the base.
    pub s: f64,
    /// \[V_x, V_y, N\] \[N\]: the shear forces and the axial force (tension positive).
    pub force: [f64; 3],
    /// \[M_x, M_y, T\] \[N·m\]: the bending moments and the torque.
    pub moment: [f64; 3],
    /// σ_vM \[Pa\], the section's largest von Mises stress (with a section shape).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub von_mises: Option<f64>,
}

/// The largest von Mises stress over the rod and where it is.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StressOutput {
    /// σ_vM,max \[Pa\].
    pub max_von_mises: f64,
    /// s \[m\] of the section it is in.
    pub arc_length: f64,
    /// (x, y) \[m\]: the recovery point, in the section's principal axes.
    pub point: [f64; 2],
    /// σ \[Pa\] there (tension positive).
    pub normal: f64,
    /// (τ_xz, τ_yz) \[Pa\] there.
    pub shear: [f64; 2],
    /// σ_allow \[Pa\], when the case gives `rod.allowable_stress`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowable_stress: Option<f64>,
    /// σ_vM,max / σ_allow, when the case gives `rod.allowable_stress` (above 1: exceeded;
    /// the exit code stays about the solve).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub utilisation: Option<f64>,
}

/// The `sections` of a solution, with each one's von Mises stress when `model` is given.
pub fn sections(sections: &[SectionWrench], model: Option<&StressModel>) -> Vec<SectionOutput> {
    sections
        .iter()
        .map(|w| SectionOutput {
            s: w.arc_length,
            force: w.force.into(),
            moment: w.moment.into(),
            von_mises: model.map(|m| m.section_peak(&w.force, &w.moment).von_mises),
        })
        .collect()
}

/// The `stress` of a solution (`None` without a section shape, or without sections).
pub fn stress(sections: &[SectionWrench], model: Option<&StressModel>) -> Option<StressOutput> {
    let model = model?;
    let peak = peak_stress(sections, model)?;
    Some(StressOutput {
        max_von_mises: peak.stress.von_mises,
        arc_length: peak.arc_length,
        point: peak.stress.position.into(),
        normal: peak.stress.normal,
        shear: peak.stress.shear.into(),
        allowable_stress: model.allowable_stress,
        utilisation: peak.utilisation,
    })
}
