//! What energy descent minimises (`docs/solver.md` §4.4): the potential energy of a free
//! tip's problem, or, for a held tip, the energy of the rod tied to its target by the
//! continuation spring, here a true potential
//!
//! P = ½ e_pᵀ W_p e_p + ½ e_rᵀ W_r e_r,  e_p = p − p_t (in B),  e_r = log(R_tᵀR) (tip frame),
//!
//! with W = C_s⁻¹, the spring of [`System::spring`] at compliance scale c. P acts on the rod
//! as the tip wrench f = −W_p e_p at the tip point and the couple m = −R J_r⁻ᵀ(e_r) W_r e_r
//! (so τ stays the gradient of the whole energy); its Hessian in body coordinates is
//! A_pᵀW_pA_p (rank 3: A_p = ∂p/∂ψ), the force f as a dead tip force on every body, and the
//! last body's −e_r-spring term J_r⁻ᵀ(W_r − D)J_r⁻¹ of `energy::joint`.

use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3, Vector6};

use super::super::energy::{
    add_rotation_block, assemble_hessian, joint, potential_energy, tip_jacobian,
};
use super::super::loads::Loads;
use super::super::report::State;
use super::super::system::{Eval, Kind, System, Target};
use super::curvature::Curvature;
use crate::math::so3;

/// The continuation spring on a held tip.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Spring {
    target: Target,
    /// W_p \[N/m\] per axis of B.
    position: Vector3<f64>,
    /// W_r \[N·m/rad\] per axis of the tip frame; zero for a pin.
    rotation: Vector3<f64>,
}

/// The energy to minimise.
pub(crate) struct Objective {
    /// The system evaluated (a held tip's system turned into a free one under its weight).
    pub(crate) free: System,
    /// The continuation spring of a held tip.
    spring: Option<Spring>,
    /// The load factor the free system is evaluated at.
    lambda: f64,
}

/// The objective at one state.
pub(crate) struct Point {
    pub(crate) ev: Eval,
    pub(crate) energy: f64,
    rotation_error: Vector3<f64>,
}

impl Objective {
    /// A free tip's problem at load factor λ.
    pub(crate) fn free(system: &System, lambda: f64) -> Self {
        Self {
            free: system.clone(),
            spring: None,
            lambda,
        }
    }

    /// A held tip (pose or pin; a guide as a clamp at the length of the state) tied to its
    /// target by the continuation spring of compliance scale c ([`System::spring`] at λ = 1/(1 + c)), under its full weight.
    pub(crate) fn penalised(system: &System, c: f64) -> Option<Self> {
        let lambda = 1.0 / (1.0 + c);
        let compliance = system.spring(lambda);
        let inverse = |v: f64| if v > 0.0 { 1.0 / v } else { 0.0 };
        let (target, rotation) = match system.kind {
            // a guide is held like a clamp at the length of the state while the spring pulls
            Kind::Pose(t) | Kind::Guide(t, _) => (
                t,
                Vector3::new(
                    inverse(compliance[0]),
                    inverse(compliance[1]),
                    inverse(compliance[2]),
                ),
            ),
            Kind::Pin(p) => (
                Target {
                    rotation: Matrix3::identity(),
                    position: p,
                },
                Vector3::zeros(),
            ),
            _ => return None,
        };
        let position = Vector3::new(
            inverse(compliance[3]),
            inverse(compliance[4]),
            inverse(compliance[5]),
        );
        let free = System {
            kind: Kind::Load,
            loads: Loads {
                gravity: system.loads.gravity,
                mass_per_length: system.loads.mass_per_length,
                ..Loads::default()
            },
            ..system.clone()
        };
        Some(Self {
            free,
            spring: Some(Spring {
                target,
                position,
                rotation,
            }),
            lambda: 1.0,
        })
    }

    /// The spring's wrench on the tip (spatial, about B's origin) at the state of `point`,
    /// the reaction a held tip's Newton iteration starts from; `None` for a free tip.
    pub(crate) fn reaction(&self, point: &Point) -> Option<Vector6<f64>> {
        self.spring.map(|_| point.ev.loads.spatial_wrench)
    }

    /// Evaluates the energy and residual at x.
    pub(crate) fn evaluate(&self, x: &State) -> Point {
        let mut ev = self.free.eval(x, self.lambda);
        let mut energy = potential_energy(&ev.chain, &ev.kin, &ev.stiffness, &x.q, &ev.loads);
        let mut rotation_error = Vector3::zeros();
        if let Some(spring) = &self.spring {
            let tip = ev.kin.tip;
            let e_p = tip.position - spring.target.position;
            let force = -spring.position.component_mul(&e_p);
            let relative = spring.target.rotation.transpose() * tip.rotation;
            let e_r = UnitQuaternion::from_matrix(&relative).scaled_axis();
            let restoring = spring.rotation.component_mul(&e_r);
            let couple_tip = -(so3::left_jacobian_inv(&-e_r).transpose() * restoring);
            let couple = tip.rotation * couple_tip;
            let wrench = crate::math::se3::stack(&(couple + tip.position.cross(&force)), &force);
            ev.add_tip_wrench(&wrench, &x.q, self.free.segments);
            energy += 0.5 * (e_p.dot(&spring.position.component_mul(&e_p)) + e_r.dot(&restoring));
            rotation_error = e_r;
        }
        Point {
            ev,
            energy,
            rotation_error,
        }
    }

    /// The Hessian of the energy at `point` into `h` (block tridiagonal plus the spring's
    /// rank-3 term).
    pub(crate) fn hessian<const D: usize>(
        &self,
        point: &Point,
        q: &DVector<f64>,
        h: &mut Curvature<D>,
        jacobian: &mut Vec<nalgebra::SMatrix<f64, 6, D>>,
    ) {
        let ev = &point.ev;
        assemble_hessian::<D>(
            &ev.chain,
            &ev.kin,
            &ev.stiffness,
            &ev.load_state,
            q,
            &mut h.tri,
        );
        let Some(spring) = &self.spring else {
            h.set_low_rank(0, q.len(), [0.0; 3]);
            return;
        };
        let model = self.free.model;
        let last = self.free.segments - 1;
        let terms = joint::spherical(&point.rotation_error, &spring.rotation);
        add_rotation_block::<D>(model, &mut h.tri.diagonal[last], &terms.bb);
        tip_jacobian::<D>(&ev.chain, &ev.kin, q, jacobian);
        let axes: &[usize] = if model.is_planar() {
            &[0, 2]
        } else {
            &[0, 1, 2]
        };
        let mut weights = [0.0; 3];
        for (r, &axis) in axes.iter().enumerate() {
            weights[r] = spring.position[axis];
        }
        h.set_low_rank(axes.len(), q.len(), weights);
        for (r, &axis) in axes.iter().enumerate() {
            let row = &mut h.rows[r];
            for (e, block) in jacobian.iter().enumerate() {
                for c in 0..D {
                    row[e * D + c] = block[(3 + axis, c)];
                }
            }
        }
    }
}
