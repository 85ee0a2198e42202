//! What energy descent minimises (`docs/solver.md` §4.4): the potential energy of a free
//! tip's problem, or, for a held tip, the energy of the rod tied to its target by the
//! continuation spring, here a true potential
//!
//! P = ½ e_pᵀ W_p e_p + ½ e_rᵀ W_r e_r,  e_p = p − p_t (in B),  e_r = log(R_tᵀR) (tip frame),
//!
//! (for a chain kept in its plane whose target has its turns, e_r = (Σθ − φ_y) e_y: its tip
//! angle is the sum of its joint angles, so the spring pulls it round whole turns too),
//!
//! with W = C_s⁻¹, the spring of [`System::spring`] at compliance scale c. P acts on the rod
//! as the tip wrench f = −W_p e_p at the tip point and the couple m = −R J_r⁻ᵀ(e_r) W_r e_r
//! (so τ stays the gradient of the whole energy); its Hessian in body coordinates is
//! A_pᵀW_pA_p (rank 3: A_p = ∂p/∂ψ), the force f as a dead tip force on every body, and the
//! last body's −e_r-spring term J_r⁻ᵀ(W_r − D)J_r⁻¹ of `energy::joint`.

use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3, Vector6};

use super::super::energy::{
    add_rotation_block, body_coordinates, joint, potential_energy, tip_jacobian,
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
    /// W_p \[N/m\], symmetric positive definite, in B's axes (isotropic, but stiffer along
    /// the chord for a stretched rod: [`Objective::stiffened_along`]).
    position: Matrix3<f64>,
    /// W_r \[N·m/rad\] per axis of the tip frame; zero for a pin.
    rotation: Vector3<f64>,
    /// f₀ \[N\] (B axes): the force the spring carries at e = 0 (augmented Lagrangian).
    force: Vector3<f64>,
    /// μ₀ \[N·m\] (tip frame): the couple the spring carries at e = 0.
    couple: Vector3<f64>,
}

/// The energy to minimise.
pub(crate) struct Objective {
    /// The system evaluated (a held tip's system turned into a free one under its weight).
    pub(crate) free: System,
    /// The continuation spring of a held tip.
    spring: Option<Spring>,
    /// The load factor the free system is evaluated at.
    lambda: f64,
    /// Whether steps stay in B's x–z plane (the out-of-plane coordinates ψ_x, ψ_z, ε_y
    /// frozen): a spatial chain under an in-plane problem seeks its in-plane equilibrium
    /// first, whose stability is then judged in 3-D.
    in_plane: bool,
}

/// The objective at one state.
#[derive(Default)]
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
            in_plane: false,
        }
    }

    /// A held tip (pose or pin; a guide as a clamp at the length of the state) tied to its
    /// target by the continuation spring of compliance scale c ([`System::spring`] at λ = 1/(1 + c)), under its full weight.
    /// With `shift`, a reaction wrench (spatial, about B's origin), the spring is shifted to
    /// carry it at the target (an augmented Lagrangian, P = −f₀·e_p − μ₀·e_r + ½eᵀWe), so
    /// that the constrained equilibrium with that reaction is an equilibrium of P too, with
    /// its stability (a plain spring's equilibrium lies off the target by C F and may differ).
    pub(crate) fn penalised(system: &System, c: f64, shift: Option<&Vector6<f64>>) -> Option<Self> {
        let lambda = 1.0 / (1.0 + c);
        let compliance = system.spring(lambda);
        let inverse = |v: f64| if v > 0.0 { 1.0 / v } else { 0.0 };
        let (target, rotation) = match system.kind {
            // a guide is held like a clamp at the length of the state while the spring pulls
            Kind::Pose(t) | Kind::Guide { target: t, .. } => (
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
                    rotation_vector: None,
                },
                Vector3::zeros(),
            ),
            _ => return None,
        };
        let position = Matrix3::from_diagonal(&Vector3::new(
            inverse(compliance[3]),
            inverse(compliance[4]),
            inverse(compliance[5]),
        ));
        let (force, couple) = match shift {
            Some(w) => {
                let f: Vector3<f64> = w.fixed_rows::<3>(3).into();
                let m: Vector3<f64> = w.fixed_rows::<3>(0).into();
                let about_tip = m - target.position.cross(&f);
                let couple = if rotation == Vector3::zeros() {
                    Vector3::zeros()
                } else {
                    target.rotation.transpose() * about_tip
                };
                (f, couple)
            }
            None => (Vector3::zeros(), Vector3::zeros()),
        };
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
                force,
                couple,
            }),
            lambda: 1.0,
            in_plane: false,
        })
    }

    /// The same objective with the spring's position stiffness along the unit vector `u` (in
    /// B) set to `weight` \[N/m\], the other directions kept:
    /// W_p ← W_p + (w − uᵀW_pu) uuᵀ. A rod stretched between its held ends (a tensioned
    /// beam) is as stiff along its chord as EA/L, ~(EA L²/3EI) times its lateral stiffness,
    /// which the isotropic spring of the bending scale cannot reach (`solve::stretch`).
    pub(crate) fn stiffened_along(mut self, u: &Vector3<f64>, weight: f64) -> Self {
        if let Some(spring) = &mut self.spring {
            let along = u.dot(&(spring.position * u));
            spring.position += u * u.transpose() * (weight - along);
        }
        self
    }

    /// The same objective with its steps kept in B's x–z plane.
    pub(crate) fn in_plane(self) -> Self {
        Self {
            in_plane: true,
            ..self
        }
    }

    /// Zeroes the out-of-plane entries of a body-coordinate vector (when in-plane).
    pub(crate) fn restrict(&self, v: &mut DVector<f64>) {
        if !self.in_plane {
            return;
        }
        let coords = body_coordinates(self.free.model);
        let d = coords.len();
        for e in 0..self.free.segments {
            for (i, c) in coords.iter().enumerate() {
                if matches!(c, 0 | 2 | 4) {
                    v[e * d + i] = 0.0;
                }
            }
        }
    }

    /// The spring's wrench on the tip (spatial, about B's origin) at the state of `point`,
    /// the reaction a held tip's Newton iteration starts from; `None` for a free tip.
    pub(crate) fn reaction(&self, point: &Point) -> Option<Vector6<f64>> {
        self.spring.map(|_| point.ev.loads.spatial_wrench)
    }

    /// Evaluates the energy and residual at x.
    pub(crate) fn evaluate(&self, x: &State) -> Point {
        let mut point = Point::default();
        self.evaluate_into(x, &mut point);
        point
    }

    /// [`Objective::evaluate`] into `point`, reusing its storage.
    pub(crate) fn evaluate_into(&self, x: &State, point: &mut Point) {
        self.free.eval_into(x, self.lambda, &mut point.ev);
        let ev = &mut point.ev;
        let mut energy = potential_energy(&ev.chain, &ev.kin, &ev.stiffness, &x.q, &ev.loads);
        let mut rotation_error = Vector3::zeros();
        if let Some(spring) = &self.spring {
            let tip = ev.kin.tip;
            let e_p = tip.position - spring.target.position;
            let force = spring.force - spring.position * e_p;
            let planar = self.free.model.is_planar() || self.in_plane;
            let e_r = match (spring.target.rotation_vector, planar) {
                // a chain in its plane has the tip angle Σθ (the joints' angles about y),
                // turns and all
                (Some(phi), true) => {
                    let d = self.free.model.dofs();
                    let y = if self.free.model.is_planar() { 0 } else { 1 };
                    let angle: f64 = (0..self.free.segments).map(|e| x.q[e * d + y]).sum();
                    Vector3::new(0.0, angle - phi.y, 0.0)
                }
                _ => {
                    let relative = spring.target.rotation.transpose() * tip.rotation;
                    UnitQuaternion::from_matrix(&relative).scaled_axis()
                }
            };
            let restoring = spring.rotation.component_mul(&e_r) - spring.couple;
            let couple_tip = -(so3::left_jacobian_inv(&-e_r).transpose() * restoring);
            let couple = tip.rotation * couple_tip;
            let wrench = crate::math::se3::stack(&(couple + tip.position.cross(&force)), &force);
            ev.add_tip_wrench(&wrench, &x.q, self.free.segments);
            energy += 0.5 * e_p.dot(&(spring.position * e_p)) - spring.force.dot(&e_p)
                + 0.5 * e_r.dot(&spring.rotation.component_mul(&e_r))
                - spring.couple.dot(&e_r);
            rotation_error = e_r;
        }
        point.energy = energy;
        point.rotation_error = rotation_error;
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
        ev.assemble_hessian::<D>(q, &mut h.tri);
        let Some(spring) = &self.spring else {
            h.set_low_rank(0, q.len(), [0.0; 3]);
            self.restrict_hessian::<D>(h, &ev.stiffness);
            return;
        };
        let model = self.free.model;
        let last = self.free.segments - 1;
        let e_r = &point.rotation_error;
        let u = spring.rotation.component_mul(e_r) - spring.couple;
        let terms = joint::rotation_terms(e_r, &u, &Matrix3::from_diagonal(&spring.rotation));
        add_rotation_block::<D>(model, &mut h.tri.diagonal[last], &terms.bb);
        tip_jacobian::<D>(&ev.chain, &ev.kin, q, jacobian);
        // A_pᵀW_pA_p = Σ_r w_r (v_rᵀA_p)ᵀ(v_rᵀA_p), W_p = Σ_r w_r v_r v_rᵀ its eigenvectors
        // (a planar chain's tip moves in x–z: the 2 × 2 part)
        let (weights, directions) = spring_axes(&spring.position, model.is_planar());
        let rank = if model.is_planar() { 2 } else { 3 };
        h.set_low_rank(rank, q.len(), weights);
        for (r, v) in directions.iter().take(rank).enumerate() {
            let row = &mut h.rows[r];
            for (e, block) in jacobian.iter().enumerate() {
                for c in 0..D {
                    row[e * D + c] =
                        v.x * block[(3, c)] + v.y * block[(4, c)] + v.z * block[(5, c)];
                }
            }
        }
        for r in 0..h.rows.len() {
            let mut row = std::mem::replace(&mut h.rows[r], DVector::zeros(0));
            self.restrict(&mut row);
            h.rows[r] = row;
        }
        self.restrict_hessian::<D>(h, &ev.stiffness);
    }

    /// Decouples the out-of-plane coordinates (when in-plane): their rows and columns zero
    /// but the diagonal, set to their joint stiffness, so that steps leave them at zero.
    fn restrict_hessian<const D: usize>(&self, h: &mut Curvature<D>, stiffness: &DVector<f64>) {
        if !self.in_plane {
            return;
        }
        let coords = body_coordinates(self.free.model);
        for e in 0..self.free.segments {
            for (i, c) in coords.iter().enumerate() {
                if !matches!(c, 0 | 2 | 4) {
                    continue;
                }
                for j in 0..D {
                    h.tri.diagonal[e][(i, j)] = 0.0;
                    h.tri.diagonal[e][(j, i)] = 0.0;
                    h.tri.lower[e][(i, j)] = 0.0;
                    if e + 1 < self.free.segments {
                        h.tri.lower[e + 1][(j, i)] = 0.0;
                    }
                }
                h.tri.diagonal[e][(i, i)] = stiffness[e * D + i];
            }
        }
    }
}

/// The eigenvalues and unit eigenvectors of a spring's position stiffness W_p (symmetric,
/// B axes); for a planar chain those of its x–z part, the first two.
fn spring_axes(w: &Matrix3<f64>, planar: bool) -> ([f64; 3], [Vector3<f64>; 3]) {
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    if (0..3).all(|i| (0..3).all(|j| i == j || w[(i, j)] == 0.0)) {
        // B's axes themselves (the isotropic spring of every stage but a tension stage)
        return if planar {
            ([w[(0, 0)], w[(2, 2)], 0.0], [axes[0], axes[2], axes[1]])
        } else {
            ([w[(0, 0)], w[(1, 1)], w[(2, 2)]], axes)
        };
    }
    if planar {
        let eigen =
            nalgebra::Matrix2::new(w[(0, 0)], w[(0, 2)], w[(2, 0)], w[(2, 2)]).symmetric_eigen();
        let axis = |i: usize| {
            let v = eigen.eigenvectors.column(i);
            Vector3::new(v[0], 0.0, v[1])
        };
        return (
            [eigen.eigenvalues[0], eigen.eigenvalues[1], 0.0],
            [axis(0), axis(1), Vector3::y()],
        );
    }
    let eigen = w.symmetric_eigen();
    let axis = |i: usize| Vector3::from(eigen.eigenvectors.column(i));
    (
        [
            eigen.eigenvalues[0],
            eigen.eigenvalues[1],
            eigen.eigenvalues[2],
        ],
        [axis(0), axis(1), axis(2)],
    )
}
