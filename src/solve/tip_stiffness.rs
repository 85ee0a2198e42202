//! The tangent stiffness of a held tip at an equilibrium [design §6, §9]: what the engine
//! coupling carries implicitly.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::loads::point_velocity_map;
use super::params::LinearSolver;
use super::report::State;
use super::system::{active_components, Eval, Kind, System};
use super::tangent::Tangent;
use crate::math::se3::stack;

impl System {
    /// The tangent stiffness of a held tip at an equilibrium x: the change of the spatial
    /// wrench on the rod (about B's origin, B axes) per spatial twist of the target,
    /// δF = K_s δξ [design §6, §9]. Clamp: K_s = S⁻¹, S = J K⁻¹ Jᵀ the tip compliance; pin:
    /// the force block S_p⁻¹ (J_p = Λ(p) J), mapped to spatial coordinates; guide: the
    /// wrench block of the inverse of the bordered 7×7 matrix (zero along the guide axis).
    /// Inactive components (planar chains) are zero. `None` for a free tip.
    pub(crate) fn tip_stiffness(&self, x: &State) -> Option<nalgebra::Matrix6<f64>> {
        self.tip_stiffness_at(x, &self.eval(x, 1.0))
    }

    /// [`System::tip_stiffness`] from an evaluation `ev` at x already made (the one that
    /// confirmed the equilibrium): no second forward-kinematics pass.
    pub(crate) fn tip_stiffness_at(&self, x: &State, ev: &Eval) -> Option<nalgebra::Matrix6<f64>> {
        let n = x.q.len();
        let tangent = Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state);
        let factored = match self.solver {
            LinearSolver::Structured | LinearSolver::Dense => tangent.factor().ok()?,
        };
        let mut k = nalgebra::Matrix6::zeros();
        match self.kind {
            Kind::Load => return None,
            Kind::Pose(_) => {
                let active = active_components(self.model);
                let jt = DMatrix::from_fn(n, active.len(), |i, j| ev.kin.columns[i][active[j]]);
                let s = jt.transpose() * factored.solve(&jt).ok()?;
                let inv = s.try_inverse()?;
                for (a, &i) in active.iter().enumerate() {
                    for (b, &j) in active.iter().enumerate() {
                        k[(i, j)] = inv[(a, b)];
                    }
                }
            }
            Kind::Pin(_) => {
                let p = ev.kin.tip.position;
                let lam = point_velocity_map(&p);
                let active: &[usize] = if self.model.is_planar() {
                    &[0, 2]
                } else {
                    &[0, 1, 2]
                };
                let jpt =
                    DMatrix::from_fn(n, active.len(), |i, j| (lam * ev.kin.columns[i])[active[j]]);
                let s = jpt.transpose() * factored.solve(&jpt).ok()?;
                let inv = s.try_inverse()?;
                // δf = S_p⁻¹ δp with δp = Λ(p) δξ; δF = [p̂; I] δf
                let mut kp = Matrix3::zeros();
                for (a, &i) in active.iter().enumerate() {
                    for (b, &j) in active.iter().enumerate() {
                        kp[(i, j)] = inv[(a, b)];
                    }
                }
                // F_s = [p × f; f] moves with p too: δm_s = p × δf + δp × f
                let f: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
                let mut lift = nalgebra::Matrix6x3::zeros();
                lift.fixed_view_mut::<3, 3>(0, 0)
                    .copy_from(&crate::math::so3::hat(&p));
                lift.fixed_view_mut::<3, 3>(3, 0)
                    .copy_from(&Matrix3::identity());
                let mut moved = nalgebra::Matrix6x3::zeros();
                moved
                    .fixed_view_mut::<3, 3>(0, 0)
                    .copy_from(&(-crate::math::so3::hat(&f)));
                k = (lift * kp + moved) * lam;
            }
            Kind::Guide(t, _) => {
                let l = x.length;
                let active = active_components(self.model);
                let a = active.len();
                let jt = DMatrix::from_fn(n, a, |i, j| ev.kin.columns[i][active[j]]);
                let mut rhs = DMatrix::zeros(n, a + 1);
                rhs.columns_mut(0, a).copy_from(&jt);
                rhs.set_column(a, &self.length_derivative(x, ev));
                let y = factored.solve(&rhs).ok()?;
                let jy = jt.transpose() * &y;
                let jl = stack(&Vector3::zeros(), &(ev.kin.tip.position / l));
                let z = t.rotation.column(2);
                let mut mat = DMatrix::zeros(a + 1, a + 1);
                for i in 0..a {
                    for j in 0..a {
                        mat[(i, j)] = jy[(i, j)];
                    }
                    mat[(i, a)] = jl[active[i]] - jy[(i, a)];
                    if active[i] >= 3 {
                        mat[(a, i)] = z[active[i] - 3];
                    }
                }
                let inv = mat.try_inverse()?;
                // a target twist δt moves e by −δt and turns the guide axis: the force
                // condition z_gᵀ f = 0 gets −(z_g × f)·δθ on its right-hand side
                let f: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
                let zf = z.cross(&f);
                for (p, &i) in active.iter().enumerate() {
                    for (q, &j) in active.iter().enumerate() {
                        let turn = if j < 3 { -zf[j] } else { 0.0 };
                        k[(i, j)] = inv[(p, q)] + inv[(p, a)] * turn;
                    }
                }
            }
        }
        k.iter().all(|v| v.is_finite()).then_some(k)
    }
}
