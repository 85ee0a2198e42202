//! The tangent stiffness of a held tip at an equilibrium [design §6, §9]: what the engine
//! coupling carries implicitly, from the factorisation of K the Newton step uses.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::loads::point_velocity_map;
use super::report::State;
use super::system::{Eval, Kind, System, Work};
use crate::math::so3::hat;

impl System {
    /// The tangent stiffness of a held tip at an equilibrium x: the change of the spatial
    /// wrench on the rod (about B's origin, B axes) per spatial twist of the target,
    /// δF = K_s δξ [design §6, §9]. `None` for a free tip. See [`System::tip_stiffness_with`].
    pub(crate) fn tip_stiffness(&self, x: &State) -> Option<Matrix6<f64>> {
        let ev = self.eval(x, 1.0);
        self.tip_stiffness_with(x, &ev, &mut Work::default())
    }

    /// [`System::tip_stiffness`] from the evaluation `ev` at x (the one that confirmed the
    /// equilibrium) with the storage of `work`: no allocation once `work` has this system's
    /// size, and K's factorisation in `work` reused if it was made at this evaluation. It is
    /// the inverse of the Schur complement of the Newton step's bordered matrix
    /// \[\[K, −Aᵀ\], \[A, 0\]\] at λ = 1, A = L J (L selects the held components of the tip
    /// twist; L = Λ(p) for a pin): A K⁻¹ Aᵀ = L S Lᵀ with S = J K⁻¹ Jᵀ the tip compliance,
    /// one O(N) sweep of the factorisation with Jᵀ as its right-hand sides.
    /// - Clamp: K_s = (L S Lᵀ)⁻¹.
    /// - Pin: the force block S_p⁻¹ = (Λ S Λᵀ)⁻¹ per tip displacement δp = Λ(p)δξ, lifted to
    ///   the spatial wrench [p × f; f], which moves with p too:
    ///   K_s = ([p̂; I] S_p⁻¹ + [−f̂; 0]) Λ(p).
    /// - Guide: with y_l = K⁻¹ ∂τ/∂l, the wrench block of the inverse of
    ///   [[L S Lᵀ, j_l − A y_l], [(0, z_g)ᵀ, 0]] (zero along the guide axis), the force
    ///   condition z_gᵀ f = 0 turning with the guide: −(z_g × f)·δθ on its right-hand side.
    ///
    /// Inactive components (planar chains: all but ω_y, v_x, v_z) are zero.
    ///
    /// A clamp or pin in tension (kL ≥ 20), where the sweep loses digits, takes it from the
    /// body-coordinate border instead (`System::body_tip_stiffness`).
    pub(crate) fn tip_stiffness_with(
        &self,
        x: &State,
        ev: &Eval,
        work: &mut Work,
    ) -> Option<Matrix6<f64>> {
        if self.body_step_applies(x, ev) {
            if let Some(k) = self.body_tip_stiffness(x, ev) {
                return Some(k);
            }
        }
        self.sweep_tip_stiffness_with(x, ev, work)
    }

    /// [`System::tip_stiffness_with`] from the sweep's factorisation alone.
    pub(crate) fn sweep_tip_stiffness_with(
        &self,
        x: &State,
        ev: &Eval,
        work: &mut Work,
    ) -> Option<Matrix6<f64>> {
        if let Kind::Load = self.kind {
            return None;
        }
        let border = self.border(x, ev, work, true, true).ok()?;
        let (rows, a) = (border.rows, border.rows.len());
        // the small matrix, padded with the identity to 7 × 7
        let m = border.small_matrix(self, x, ev);
        // (A K⁻¹ Aᵀ)⁻¹ = (A K_W⁻¹ Aᵀ)⁻¹ − W for a regularised K (`System::border`)
        let unregularised = || {
            let mut inv = m.try_inverse()?;
            for i in 0..a {
                inv[(i, i)] -= border.weights[i];
            }
            Some(inv)
        };
        let mut k = Matrix6::zeros();
        match self.kind {
            Kind::Load => return None,
            Kind::Pose(_) => {
                let inv = unregularised()?;
                for (p, &i) in rows.iter().enumerate() {
                    for (q, &j) in rows.iter().enumerate() {
                        k[(i, j)] = inv[(p, q)];
                    }
                }
            }
            Kind::Pin(_) => {
                let inv = unregularised()?;
                let p = ev.kin.tip.position;
                let mut kp = Matrix3::zeros();
                for (a, &i) in rows.iter().enumerate() {
                    for (b, &j) in rows.iter().enumerate() {
                        kp[(i, j)] = inv[(a, b)];
                    }
                }
                let f: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
                k = pin_lift(&p, &f, &kp);
            }
            Kind::Guide { target: t, .. } => {
                let z = t.rotation.column(2);
                let inv = m.try_inverse()?;
                // a target twist δt moves e by −δt and turns the guide axis: the force
                // condition z_gᵀ f = 0 gets −(z_g × f)·δθ on its right-hand side
                let f: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
                let zf = z.cross(&f);
                for (p, &i) in rows.iter().enumerate() {
                    for (q, &j) in rows.iter().enumerate() {
                        let turn = if j < 3 { -zf[j] } else { 0.0 };
                        k[(i, j)] = inv[(p, q)] + inv[(p, a)] * turn;
                    }
                }
            }
        }
        k.iter().all(|v| v.is_finite()).then_some(k)
    }
}

/// A pin's force block K_p (force per tip displacement δp = Λ(p)δξ) lifted to the spatial
/// wrench \[p × f; f\], which moves with p too (δm_s = p × δf + δp × f):
/// K_s = (\[p̂; I\] K_p + \[−f̂; 0\]) Λ(p).
pub(crate) fn pin_lift(p: &Vector3<f64>, f: &Vector3<f64>, kp: &Matrix3<f64>) -> Matrix6<f64> {
    let mut lift = nalgebra::Matrix6x3::zeros();
    lift.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat(p));
    lift.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&Matrix3::identity());
    let mut moved = nalgebra::Matrix6x3::zeros();
    moved.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-hat(f)));
    (lift * kp + moved) * point_velocity_map(p)
}
