//! The results of a converged solve, expressed in W.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3, Vector6};

use super::problem::{Problem, TipCondition};
use super::report::{Report, Solution, State};
use super::system::{Eval, Kind, System};
use crate::math::Wrench;

/// The results of an evaluation at an equilibrium, in W: the tip frame, the wrenches at both
/// ends, the weight, the end beyond a guide.
struct Results {
    tip: Isometry3<f64>,
    tip_wrench: Wrench,
    base_wrench: Wrench,
    weight: Wrench,
    end: Option<Isometry3<f64>>,
    /// The tip force in B (for the stiffness at the tip point).
    force_b: Vector3<f64>,
}

fn results(problem: &Problem, system: &System, x: &State, ev: &Eval) -> Results {
    let wb = problem.world_from_base;
    let tip_b = ev.kin.tip;
    let p = tip_b.position;
    // the tip wrench in B: force and moment about the tip point
    let (force_b, moment_b) = match system.kind {
        Kind::Load => {
            let l = &system.loads;
            let f = l.tip_force + tip_b.rotation * l.follower.force;
            let m = l.tip_couple + tip_b.rotation * l.follower.moment;
            (f, m)
        }
        Kind::Pin(_) => (x.reaction.fixed_rows::<3>(3).into(), Vector3::zeros()),
        Kind::Pose(_) | Kind::Guide { .. } => {
            let w = Wrench::from_vector(&x.reaction);
            (w.force, w.moment_about(&p))
        }
    };
    let tip_spatial = Wrench::at_point(force_b, moment_b, &p).as_vector();
    let weight_b: Vector6<f64> = ev.load_state.total_weight(&ev.kin, &system.loads.gravity);
    let base_b = -(tip_spatial + weight_b);
    let rot = |v: Vector3<f64>| wb.rotation * v;
    let to_world = |w: &Vector6<f64>| {
        let w = Wrench::from_vector(w);
        Wrench::new(rot(w.moment), rot(w.force))
    };
    let end = match problem.tip {
        TipCondition::Guide {
            world_from_guide,
            total_length,
        } => Some(world_from_guide * Translation3::new(0.0, 0.0, total_length - x.length)),
        _ => None,
    };
    let tip_iso = Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
            tip_b.rotation,
        )),
    );
    Results {
        tip: wb * tip_iso,
        tip_wrench: Wrench::new(rot(moment_b), rot(force_b)),
        base_wrench: to_world(&base_b),
        weight: to_world(&weight_b),
        end,
        force_b,
    }
}

/// The results in W.
pub(crate) fn express(
    problem: &Problem,
    system: &System,
    x: &State,
    report: Report,
    stiffness: Option<nalgebra::Matrix6<f64>>,
) -> Solution {
    let wb = problem.world_from_base;
    let ev = system.eval(x, 1.0);
    let r = results(problem, system, x, &ev);
    let p = ev.kin.tip.position;
    Solution {
        state: x.clone(),
        chain: ev.chain,
        base: wb,
        tip: r.tip,
        tip_wrench: r.tip_wrench,
        base_wrench: r.base_wrench,
        weight: r.weight,
        shape: ev.kin.shape.iter().map(|s| wb * Point3::from(*s)).collect(),
        end: r.end,
        tip_stiffness: stiffness.map(|k| stiffness_at_tip(&k, &p, &r.force_b, &wb)),
        report,
    }
}

/// The results of `ev` (an evaluation at `solution.state`, the equilibrium) written into
/// `solution` in place: no allocation when its shape already has n + 1 points. The report
/// and the state are the caller's.
pub(crate) fn express_into(
    problem: &Problem,
    system: &System,
    ev: &Eval,
    stiffness: Option<nalgebra::Matrix6<f64>>,
    solution: &mut Solution,
) {
    let wb = problem.world_from_base;
    let r = results(problem, system, &solution.state, ev);
    let p = ev.kin.tip.position;
    solution.chain = ev.chain;
    solution.base = wb;
    solution.tip = r.tip;
    solution.tip_wrench = r.tip_wrench;
    solution.base_wrench = r.base_wrench;
    solution.weight = r.weight;
    solution.end = r.end;
    solution.shape.clear();
    solution
        .shape
        .extend(ev.kin.shape.iter().map(|s| wb * Point3::from(*s)));
    solution.tip_stiffness = stiffness.map(|k| stiffness_at_tip(&k, &p, &r.force_b, &wb));
}

impl Solution {
    /// Whether every number of the solution is finite.
    pub fn is_finite(&self) -> bool {
        let v = |x: &Vector3<f64>| x.iter().all(|c| c.is_finite());
        let pose = |p: &Isometry3<f64>| {
            v(&p.translation.vector) && p.rotation.coords.iter().all(|c| c.is_finite())
        };
        pose(&self.base)
            && self.state.q.iter().all(|c| c.is_finite())
            && self.state.length.is_finite()
            && self.state.reaction.iter().all(|c| c.is_finite())
            && pose(&self.tip)
            && self.end.as_ref().is_none_or(pose)
            && v(&self.tip_wrench.force)
            && v(&self.tip_wrench.moment)
            && v(&self.base_wrench.force)
            && v(&self.base_wrench.moment)
            && self.shape.iter().all(|p| v(&p.coords))
            && self
                .tip_stiffness
                .is_none_or(|k| k.iter().all(|c| c.is_finite()))
            && self.report.residual.is_finite()
    }
}

/// K_s (spatial, about B's origin, B axes) → K at the tip point p in W axes:
/// ξ_s = A ξ_p, A = [[I, 0], [p̂, I]] (v_s = δp − δθ × p); F_s = B F_p, B = [[I, p̂], [0, I]]; K_p = B⁻¹ K_s A
/// plus the moving reference point's δm = −δp × f = f̂ δp; then rotated by
/// blockdiag(R_WB, R_WB).
fn stiffness_at_tip(
    k: &nalgebra::Matrix6<f64>,
    p: &Vector3<f64>,
    force: &Vector3<f64>,
    wb: &Isometry3<f64>,
) -> nalgebra::Matrix6<f64> {
    use crate::math::so3::hat;
    let mut a = nalgebra::Matrix6::identity();
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&hat(p));
    let mut b_inv = nalgebra::Matrix6::identity();
    b_inv.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hat(p)));
    let mut geometric = nalgebra::Matrix6::zeros();
    geometric
        .fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&hat(force));
    let r = wb.rotation.to_rotation_matrix().into_inner();
    let mut rot = nalgebra::Matrix6::zeros();
    rot.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    rot.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    rot * (b_inv * k * a + geometric) * rot.transpose()
}
