//! A sliding guide at the tip pose of the α = 3 and α = 5 cantilevers (issue 10: exit 4 for
//! every model), against a planar shooting of the guided elastica.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveParams, TipCondition};

use super::common::paper_rod;
use super::reference::elastica::cantilever_tip_force;
use super::reference::guide_shooting::guided_length;

/// The guide (total length 1.2 m) placed where the α = PL²/EI = 3 and 5 cantilevers put
/// their tips: the cantilever's force is not perpendicular to the guide, so the rod slides
/// to an effective length a little over 1 m (the shooting gives 1.003517 and 1.009807 m).
/// Every model finds it from cold, to the discretisation error, which falls as 1/n²
/// (n = 60: 3e-5 and 5e-5 of l; n = 120 four times less, within 25 %), in at most 12
/// iterations.
#[test]
fn guides_at_cantilever_tip_poses_find_their_effective_length() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    for alpha in [3.0, 5.0] {
        let tip = cantilever_tip_force(1.0, ei, alpha * ei, 0.0).expect("elastica");
        // the shooting starts from the cantilever itself
        let guess = Vector3::new(
            alpha * ei * tip.angle.cos(),
            alpha * ei * tip.position.z,
            1.0,
        );
        let (exact, _) = guided_length(ei, tip.position.x, tip.position.z, tip.angle, guess)
            .expect("guide shooting");
        let guide = TipCondition::Guide {
            world_from_guide: Isometry3::from_parts(
                Translation3::from(tip.position),
                UnitQuaternion::from_scaled_axis(Vector3::new(0.0, tip.angle, 0.0)),
            ),
            total_length: 1.2,
        };
        for model in [
            ElementModel::Planar,
            ElementModel::PlanarExtensible,
            ElementModel::Thin,
            ElementModel::ThinExtensible,
            ElementModel::Full,
        ] {
            let mut errors = Vec::new();
            for n in [60, 120] {
                let s = solve(
                    &Problem::new(rod, model, n, guide),
                    &SolveParams::default(),
                    None,
                )
                .unwrap_or_else(|e| panic!("α = {alpha}, {model}, n = {n}: {e}"));
                assert!(
                    s.report.iterations <= 12,
                    "α = {alpha}, {model}: {} iterations",
                    s.report.iterations
                );
                errors.push((s.state.length - exact).abs() / exact);
            }
            let ratio = errors[0] / errors[1];
            assert!(
                errors[0] < 1e-4 && (3.0..5.0).contains(&ratio),
                "α = {alpha}, {model}: length errors {errors:?} (n = 60, 120) against {exact}"
            );
        }
    }
}
