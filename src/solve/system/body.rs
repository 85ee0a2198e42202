//! A held tip's Newton step in body coordinates: the Hessian of the Lagrangian is block
//! tridiagonal there, factored by block LDLᵀ, and the tip's constraint rows border it as a
//! few extra right-hand sides (`docs/solver.md` §5.3, design §10).
//!
//! The joint-coordinate step solves K δθ − Aᵀδλ = −τ, A δθ + C δλ = −e by a forward sweep
//! that carries the chain's lever arms like a shooting method and loses ~e^(2kL)·ε on a
//! tensioned rod (kL = L√(T/EI)). Substituting δθ = T δψ (T the block-bidiagonal map of
//! `docs/solver.md` §1, exact to first order) and multiplying the joint rows by Tᵀ gives the
//! same step as
//!
//!   (TᵀKT) δψ − Bᵀ δF = −g,   L B δψ + C L δF = −e,   g = Tᵀτ,  B = J T,
//!
//! B δψ the tip's spatial twist \[ω_s; v_s\] = \[R_n ψ_n; δp + p × ω_s\] (only the last body n
//! turns the tip frame; δp = Σ_e ∂p/∂ψ_e ψ_e). TᵀKT is the body Hessian H of the energy
//! with the reaction force f as a dead force at the tip (`energy::assemble_hessian`), up to
//! terms in τ (zero at an equilibrium, so Newton stays quadratic), and up to the reaction
//! couple's own term: the reaction F = \[m; f\] about B's origin does virtual work
//! Fᵀ B δψ = μ·ψ_n + f·δp with μ = R_nᵀ(m − p × f) the couple in the tip frame, which moves
//! with the chain: δμ = μ × ψ_n + R_nᵀ(f × δp). H is the symmetric Hessian along the
//! retraction, while the body gradient at the moved chain is measured in the moved bodies:
//! exp(ψ̂)exp(η̂) = exp((ψ + η + ½ψ × η)^) + O(3) (Baker–Campbell–Hausdorff) makes the
//! Jacobian of body n's gradient H + ½ĝ_n^ on its own block, and at an equilibrium the
//! energy's gradient on body n balances the couple, g_n = μ. Together, the joint rows'
//! Jacobian at fixed F is TᵀKT = H − P_nᵀG (P_n picks ψ_n) with
//!
//!   G δψ = ½ μ × ψ_n + R_nᵀ(f × δp)
//!
//! (checked against central differences in `body_tests`). Since P_nᵀu = Bᵀ\[R_n u; 0\], the substitution δF′ = δF + Γ δψ, Γ = \[R_n G; 0\], makes
//! the joint rows the symmetric H δψ − Bᵀ δF′ = −g, and with A = L B:
//!
//!   δψ = Y δλ′ − y_g,  Y = H⁻¹Aᵀ, y_g = H⁻¹g,
//!   \[(A − C L Γ) Y + C\] δλ′ = (A − C L Γ) y_g − e,   δF = Lᵀδλ′ − Γ δψ.
//!
//! A pin's reaction is a force at the tip point alone (μ = 0, Γ = 0, A = ∂p/∂ψ). Every
//! product with H⁻¹ is one O(N) block solve, so the step costs one factorisation and m + 1
//! solves (m = 3 or 6, 2 or 3 planar) and no sweep through the lever arms.

use nalgebra::{DVector, Matrix3, Matrix6, SMatrix, SVector, Vector3, Vector6};

use super::super::block_tridiagonal::{BlockTridiagonal, Factor};
use super::super::energy::{body_coordinates, body_gradient, tip_jacobian, with_block_size};
use super::super::loads::point_velocity_map;
use super::super::params::LinearSolver;
use super::super::report::State;
use super::step::{solve_small, BORDER};
use super::{Eval, Kind, System};
use crate::math::so3;
use crate::rod::ElementModel;

/// The tension, in units of EI/L², above which a clamp's or pin's Newton step is taken in
/// body coordinates: kL = L√(T/EI) ≥ 20. The sweep's error grows like e^(2kL)·ε; measured
/// (`cargo bench --bench held_step`, `body_tests`), its steps are as good as the body
/// step's up to kL ≈ 26 and wrong at 50, and it is about twice as fast and reuses the
/// factorisation the tip stiffness keeps, so it keeps the steps below.
pub(crate) const BODY_TENSION: f64 = 400.0;

/// The bordered system in body coordinates at one evaluation, dense (for the tests that
/// check it against central differences): H − P_nᵀG (the joint rows' Jacobian in ψ at
/// fixed F), B (the tip's spatial twist, 6 × N) and −Bᵀ (the joint rows in F).
#[cfg(test)]
pub(crate) struct DenseKkt {
    pub(crate) hessian: nalgebra::DMatrix<f64>,
    pub(crate) twist: nalgebra::DMatrix<f64>,
}

impl System {
    /// Whether the step at `ev` is taken in body coordinates: a clamp or a pin with the
    /// O(N) solver, its reaction pulling along the tip's tangent by more than
    /// [`BODY_TENSION`]·EI/L².
    pub(crate) fn body_step_applies(&self, x: &State, ev: &Eval) -> bool {
        if self.solver != LinearSolver::Structured
            || !matches!(self.kind, Kind::Pose(_) | Kind::Pin(_))
        {
            return false;
        }
        let l = self.rod.length;
        let tangent = ev.kin.tip.rotation.column(2);
        let tension = x.reaction.fixed_rows::<3>(3).dot(&tangent);
        tension * l * l > BODY_TENSION * self.reference_bending()
    }

    /// The Newton step δx at `ev` in body coordinates (see the module's equations) into
    /// `dx`; false (and `dx` unusable) when H has a singular pivot or the small system is
    /// singular, or for a problem it does not cover (loads alone, a guide).
    pub(crate) fn body_step_into(&self, x: &State, ev: &Eval, lambda: f64, dx: &mut State) -> bool {
        if !matches!(self.kind, Kind::Pose(_) | Kind::Pin(_)) {
            return false;
        }
        with_block_size!(self.model, D => self.body_step_blocks::<D>(x, ev, lambda, dx))
    }

    /// The constraint rows as a map L of the tip twist (its first a rows): the active
    /// components of a pose, Λ(p) = \[−p̂, I\] for a pin (so that L B δψ = δp).
    pub(crate) fn constraint_map(&self, tip: &Vector3<f64>) -> Matrix6<f64> {
        let (rows, offset) = self.border_rows();
        let mut map = Matrix6::zeros();
        let lam = point_velocity_map(tip);
        for (i, &r) in rows.iter().enumerate() {
            if offset == 3 {
                map.set_row(i, &lam.row(r));
            } else {
                map[(i, r)] = 1.0;
            }
        }
        map
    }

    /// H factored at `ev`, the constraint rows A = L B, Y = H⁻¹Aᵀ and the couple's term.
    fn body_border<const D: usize>(&self, x: &State, ev: &Eval) -> Option<BodyBorder<D>> {
        let (n, size) = (self.segments, x.q.len());
        let mut h = BlockTridiagonal::<D>::zeros(n);
        ev.assemble_hessian::<D>(&x.q, &mut h);
        let mut factor = Factor::<D>::default();
        if !h.factor_into(0.0, None, &mut factor) {
            return None;
        }
        let twist = tip_twist::<D>(x, ev);
        let a = self.border_rows().0.len();
        let map = self.constraint_map(&ev.kin.tip.position);
        let mut rows = vec![DVector::zeros(size); a];
        for (e, block) in twist.iter().enumerate() {
            let held = map * block;
            for (i, row) in rows.iter_mut().enumerate() {
                for j in 0..D {
                    row[e * D + j] = held[(i, j)];
                }
            }
        }
        let mut solved = rows.clone();
        for y in solved.iter_mut() {
            factor.solve_in_place(y);
        }
        let couple = Couple::new(self, x, ev, &twist);
        Some(BodyBorder {
            factor,
            rows,
            solved,
            couple,
            map,
        })
    }

    fn body_step_blocks<const D: usize>(
        &self,
        x: &State,
        ev: &Eval,
        lambda: f64,
        dx: &mut State,
    ) -> bool {
        let Some(border) = self.body_border::<D>(x, ev) else {
            return false;
        };
        let BodyBorder {
            factor,
            rows: constraint_rows,
            solved,
            couple,
            map,
        } = &border;
        let (rows, offset) = self.border_rows();
        let a = rows.len();
        let mut y_g = DVector::zeros(x.q.len());
        body_gradient(self.model, &x.q, &ev.tau, &mut y_g);
        factor.solve_in_place(&mut y_g);
        let spring = self.spring(lambda);
        // (A − C L Γ) v, a rows
        let constrained = |v: &DVector<f64>| -> SVector<f64, BORDER> {
            let lg = map * couple.apply::<D>(self.model, v);
            SVector::from_fn(|i, _| {
                if i < a {
                    constraint_rows[i].dot(v) - spring[offset + rows[i]] * lg[i]
                } else {
                    0.0
                }
            })
        };
        let mut m = SMatrix::<f64, BORDER, BORDER>::identity();
        for (j, y) in solved.iter().enumerate() {
            let column = constrained(y);
            for i in 0..a {
                m[(i, j)] = column[i];
            }
            m[(j, j)] += spring[offset + rows[j]];
        }
        let mut b = constrained(&y_g);
        for i in 0..a {
            b[i] -= ev.constraint[rows[i]];
        }
        let Some(z) = solve_small(&m, &b) else {
            return false;
        };
        // δψ = Y δλ′ − y_g, then δF = Lᵀδλ′ − Γ δψ and δθ = T δψ
        let mut psi = -y_g;
        for (j, y) in solved.iter().enumerate() {
            psi.axpy(z[j], y, 1.0);
        }
        dx.reaction = -couple.apply::<D>(self.model, &psi);
        for (j, &r) in rows.iter().enumerate() {
            dx.reaction[offset + r] += z[j];
        }
        joint_step(self.model, &x.q, &psi, &mut dx.q);
        dx.q.iter().all(|v| v.is_finite()) && dx.reaction.iter().all(|v| v.is_finite())
    }

    /// A clamp's or pin's tip stiffness at the equilibrium x from the body-coordinate
    /// border: moving the target by δξ asks L B δψ = L δξ with H δψ = Bᵀ δF′, so
    /// δλ′ = (A Y)⁻¹ L δξ and δF = (Lᵀ − Γ Y)(A Y)⁻¹ L δξ. A clamp's K_s is that matrix
    /// (`tip_stiffness`); a pin's force block (A Y)⁻¹ (Γ = 0) is lifted to the spatial
    /// wrench as the sweep's is ([`super::super::tip_stiffness`]). `None` for other
    /// problems or a singular factor.
    pub(crate) fn body_tip_stiffness(&self, x: &State, ev: &Eval) -> Option<Matrix6<f64>> {
        if !matches!(self.kind, Kind::Pose(_) | Kind::Pin(_)) {
            return None;
        }
        with_block_size!(self.model, D => self.body_tip_stiffness_blocks::<D>(x, ev))
    }

    fn body_tip_stiffness_blocks<const D: usize>(
        &self,
        x: &State,
        ev: &Eval,
    ) -> Option<Matrix6<f64>> {
        let border = self.body_border::<D>(x, ev)?;
        let (rows, offset) = self.border_rows();
        let a = rows.len();
        let mut m = SMatrix::<f64, BORDER, BORDER>::identity();
        for (i, row) in border.rows.iter().enumerate() {
            for (j, y) in border.solved.iter().enumerate() {
                m[(i, j)] = row.dot(y);
            }
        }
        let inv = m.try_inverse()?;
        // (Lᵀ − Γ Y) in the six-layout, a columns
        let mut lift = SMatrix::<f64, 6, BORDER>::zeros();
        for (j, y) in border.solved.iter().enumerate() {
            let column = -border.couple.apply::<D>(self.model, y);
            lift.set_column(j, &SVector::<f64, 6>::from_fn(|i, _| column[i]));
            lift[(offset + rows[j], j)] += 1.0;
        }
        let mut held = Matrix6::zeros();
        for i in 0..6 {
            for (q, &r) in rows.iter().enumerate() {
                held[(i, offset + r)] = (0..a).map(|p| lift[(i, p)] * inv[(p, q)]).sum();
            }
        }
        let k = match self.kind {
            Kind::Pin(_) => {
                let kp: Matrix3<f64> = held.fixed_view::<3, 3>(3, 3).into_owned();
                let f: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
                super::super::tip_stiffness::pin_lift(&ev.kin.tip.position, &f, &kp)
            }
            _ => held,
        };
        k.iter().all(|v| v.is_finite()).then_some(k)
    }

    /// The dense pieces of [`System::body_step_into`]'s bordered system at `ev`.
    #[cfg(test)]
    pub(crate) fn body_kkt(&self, x: &State, ev: &Eval) -> DenseKkt {
        with_block_size!(self.model, D => self.body_kkt_blocks::<D>(x, ev))
    }

    #[cfg(test)]
    fn body_kkt_blocks<const D: usize>(&self, x: &State, ev: &Eval) -> DenseKkt {
        let size = x.q.len();
        let mut h = BlockTridiagonal::<D>::zeros(self.segments);
        ev.assemble_hessian::<D>(&x.q, &mut h);
        let twist = tip_twist::<D>(x, ev);
        let couple = Couple::new(self, x, ev, &twist);
        let mut hessian = h.to_dense();
        let last = body_coordinates(self.model);
        for k in 0..size {
            let unit = DVector::from_fn(size, |i, _| if i == k { 1.0 } else { 0.0 });
            // −P_nᵀ G: G's 3 rows on the last body's rotation coordinates
            let gk = couple.g::<D>(self.model, &unit);
            for (i, &c) in last.iter().enumerate() {
                if c < 3 {
                    hessian[((self.segments - 1) * D + i, k)] -= gk[c];
                }
            }
        }
        let twist = nalgebra::DMatrix::from_fn(6, size, |i, k| twist[k / D][(i, k % D)]);
        DenseKkt { hessian, twist }
    }
}

/// The body-coordinate border at one evaluation: H factored, A = L B (a rows),
/// Y = H⁻¹Aᵀ, the reaction couple's term and L.
struct BodyBorder<const D: usize> {
    factor: Factor<D>,
    rows: Vec<DVector<f64>>,
    solved: Vec<DVector<f64>>,
    couple: Couple,
    map: Matrix6<f64>,
}

/// B per body: the tip's spatial twist \[R_n ψ_n; δp + p × ω_s\] per unit body coordinate.
fn tip_twist<const D: usize>(x: &State, ev: &Eval) -> Vec<SMatrix<f64, 6, D>> {
    let mut jac = Vec::new();
    tip_jacobian::<D>(&ev.chain, &ev.kin, &x.q, &mut jac);
    let (r, p) = (ev.kin.tip.rotation, ev.kin.tip.position);
    jac.iter()
        .map(|block| {
            let rot = r * block.fixed_rows::<3>(0);
            let lin = block.fixed_rows::<3>(3) + so3::hat(&p) * rot;
            let mut out = SMatrix::<f64, 6, D>::zeros();
            out.fixed_rows_mut::<3>(0).copy_from(&rot);
            out.fixed_rows_mut::<3>(3).copy_from(&lin);
            out
        })
        .collect()
}

/// The reaction couple's term: μ = R_nᵀ(m − p × f) and the position rows of B, so that
/// G v = ½ μ × v_n + R_nᵀ(f × δp(v)) and Γ v = \[R_n G v; 0\] (zero for a pin).
struct Couple {
    active: bool,
    mu: Vector3<f64>,
    force: Vector3<f64>,
    rotation: Matrix3<f64>,
    /// ∂p/∂ψ, 3 × N.
    position: nalgebra::Matrix3xX<f64>,
}

impl Couple {
    fn new<const D: usize>(
        system: &System,
        x: &State,
        ev: &Eval,
        twist: &[SMatrix<f64, 6, D>],
    ) -> Self {
        let (r, p) = (ev.kin.tip.rotation, ev.kin.tip.position);
        let m: Vector3<f64> = x.reaction.fixed_rows::<3>(0).into();
        let force: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
        // δp = v_s − p × ω_s
        let mut position = nalgebra::Matrix3xX::zeros(twist.len() * D);
        let turn = so3::hat(&p);
        for (e, b) in twist.iter().enumerate() {
            let dp = b.fixed_rows::<3>(3) - turn * b.fixed_rows::<3>(0);
            position.columns_mut(e * D, D).copy_from(&dp);
        }
        Self {
            active: matches!(system.kind, Kind::Pose(_)),
            mu: r.transpose() * (m - p.cross(&force)),
            force,
            rotation: r,
            position,
        }
    }

    /// G v (3: a couple in the tip frame).
    fn g<const D: usize>(&self, model: ElementModel, v: &DVector<f64>) -> Vector3<f64> {
        if !self.active {
            return Vector3::zeros();
        }
        let n = v.len() / D;
        let mut psi = Vector3::zeros();
        for (i, &c) in body_coordinates(model).iter().enumerate() {
            if c < 3 {
                psi[c] = v[(n - 1) * D + i];
            }
        }
        let dp = &self.position * v;
        self.mu.cross(&psi) * 0.5 + self.rotation.transpose() * self.force.cross(&dp)
    }

    /// Γ v = \[R_n G v; 0\].
    fn apply<const D: usize>(&self, model: ElementModel, v: &DVector<f64>) -> Vector6<f64> {
        let w = self.rotation * self.g::<D>(model, v);
        Vector6::new(w.x, w.y, w.z, 0.0, 0.0, 0.0)
    }
}

/// δθ = T δψ (`docs/solver.md` §1): δφ_e = J_r⁻¹(φ_e) ψ_e − J_l⁻¹(φ_e) ψ_{e−1}, the strains
/// unchanged (planar: δθ_e = ψ_e − ψ_{e−1}), into `out` (resized if needed).
pub(crate) fn joint_step(
    model: ElementModel,
    q: &DVector<f64>,
    psi: &DVector<f64>,
    out: &mut DVector<f64>,
) {
    if out.len() != q.len() {
        *out = DVector::zeros(q.len());
    }
    out.copy_from(psi);
    let d = model.dofs();
    let n = q.len() / d;
    if model.is_planar() {
        for e in 1..n {
            out[e * d] -= psi[(e - 1) * d];
        }
        return;
    }
    let v = |x: &DVector<f64>, e: usize| Vector3::new(x[e * d], x[e * d + 1], x[e * d + 2]);
    for e in 0..n {
        // J_l⁻¹(φ) = J_r⁻¹(φ)ᵀ (J_l(φ) = J_r(φ)ᵀ)
        let right_inverse = so3::left_jacobian_inv(&-v(q, e));
        let mut step = right_inverse * v(psi, e);
        if e > 0 {
            step -= right_inverse.transpose() * v(psi, e - 1);
        }
        out.fixed_rows_mut::<3>(e * d).copy_from(&step);
    }
}

/// One Newton step of a held tip at `state` (the full step δx), in body coordinates
/// (`body`) or by the joint-coordinate sweep, from one evaluation: what
/// `benches/newton.rs` times. `None` for a problem that is not a clamp or pin, or a
/// singular step.
pub fn held_tip_step(problem: &super::super::Problem, state: &State, body: bool) -> Option<State> {
    let params = super::super::SolveParams::default();
    let system = super::super::setup::system_of(problem, &params).ok()?;
    if !matches!(system.kind, Kind::Pose(_) | Kind::Pin(_)) {
        return None;
    }
    let ev = system.eval(state, 1.0);
    let mut dx = State {
        q: DVector::zeros(state.q.len()),
        ..State::default()
    };
    let ok = if body {
        system.body_step_into(state, &ev, 1.0, &mut dx)
    } else {
        system
            .sweep_step_into(state, &ev, 1.0, &mut super::Work::default(), &mut dx)
            .is_ok()
    };
    ok.then_some(dx)
}

/// The scaled residual ‖r‖∞ of a held tip's problem at `state` (the exact problem, λ = 1):
/// what `benches/held_step.rs` reads after a step.
pub fn held_tip_residual(problem: &super::super::Problem, state: &State) -> Option<f64> {
    let system =
        super::super::setup::system_of(problem, &super::super::SolveParams::default()).ok()?;
    Some(system.eval(state, 1.0).norm)
}
