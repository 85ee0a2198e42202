//! One semismooth Newton step of a contact problem, the contact rows bordered onto the
//! structured O(N) solve \[contact.md §3\].
//!
//! The active set is A = {c : λ_c − κ ĝ_c > 0}, ĝ = g + ελ (the generalised Jacobian of
//! min(λ, κĝ)): an active pair gets the row n_cᵀ J_c δθ + ε δλ_c = −ĝ_c, an inactive one
//! δλ_c = −λ_c. With z = V δθ for the pairs S that carry a force or are active (V stacks
//! each pair's J_x and, for a contact sliding along its edge, w), D = blockdiag(λ_c H_c, and
//! −λ_c/F_ss on w's row: the obstacle's curvature turning the force and the contact point
//! sliding), N = blockdiag(n_c) over A, and the tip's rows B δθ + C δF = −e (pose, pin; C
//! the continuation spring):
//!
//! ```text
//! K δθ = r + Vᵀ (D z + N δλ) + Bᵀ δF,      r = −τ̃ − Σ_{c∉A} λ_c J_cᵀ n_c,
//! Y = K⁻¹ [r | Vᵀ | Bᵀ]                     (one O(N) factor, 1 + 3|S| + a sweeps)
//! (I − S_VV D) z − S_VV N δλ − S_VB δF = S_Vr
//! S_BV D z + S_BV N δλ + (S_BB + C) δF = −e − S_Br
//! Nᵀ z + ε δλ = −ĝ_A
//! δθ = Y_r + Y_V (D z + N δλ) + Y_B δF,
//! ```
//!
//! S_XY = X Y_Y. The dense system has ≤ 4|S| + |A| + a unknowns: O(N·|S| + |S|³) per step.
//!
//! With friction \[contact.md §2a\] an active pair's force unknowns are δλ_n and δλ_t (N's
//! columns n and T), its rows gain A_s Tᵀ z + A_t δλ_t + a_n δλ_n = −F_t, and D gains
//! −n (Hλ_t)ᵀ on its J_x rows and, sliding along its curve, −λ_t/F_uu from three J_u rows to
//! its w row.

use nalgebra::{DMatrix, DVector, Matrix3x6, Vector2, Vector3, Vector6};

use super::super::loads::point_velocity_map;
use super::super::report::State;
use super::super::structured::SingularMatrix;
use super::super::system::{active_components, Kind, System};
use super::super::tangent::Tangent;
use super::eval::{compliance, force_scale, pair_force, ContactEval, ContactState};
use super::pairs::pair_rows;

/// The tip's constraint rows B (a × N), their residual e and continuation spring C, and
/// where each row's reaction goes in the 6-vector `State::reaction`.
pub(super) fn tip_rows(
    system: &System,
    ce: &ContactEval,
    lambda: f64,
) -> (DMatrix<f64>, DVector<f64>, DVector<f64>, Vec<usize>) {
    let ev = &ce.ev;
    let n = ev.tau.len();
    let spring = system.spring(lambda);
    match system.kind {
        Kind::Pose(_) => {
            let active = active_components(system.model);
            let b = DMatrix::from_fn(active.len(), n, |i, j| ev.kin.columns[j][active[i]]);
            let e = DVector::from_fn(active.len(), |i, _| ev.constraint[active[i]]);
            let c = DVector::from_fn(active.len(), |i, _| spring[active[i]]);
            (b, e, c, active.to_vec())
        }
        Kind::Pin(_) => {
            let lam: Matrix3x6<f64> = point_velocity_map(&ev.kin.tip.position);
            let active: &[usize] = if system.model.is_planar() {
                &[0, 2]
            } else {
                &[0, 1, 2]
            };
            let b = DMatrix::from_fn(active.len(), n, |i, j| (lam * ev.kin.columns[j])[active[i]]);
            let e = DVector::from_fn(active.len(), |i, _| ev.constraint[active[i]]);
            let c = DVector::from_fn(active.len(), |i, _| spring[3 + active[i]]);
            (b, e, c, active.iter().map(|a| 3 + a).collect())
        }
        Kind::Load | Kind::Guide { .. } => (
            DMatrix::zeros(0, n),
            DVector::zeros(0),
            DVector::zeros(0),
            Vec::new(),
        ),
    }
}

/// How many times a step may drop the active pairs whose force it would make negative and
/// solve again.
const PASSES: usize = 8;

/// The Newton step at `ce` (full length; the caller damps it), and |A|. The active set
/// starts as {λ − κĝ > 0}; a pair to which the step would give a negative force leaves it
/// and the step is solved again (at most [`PASSES`] times), so that the step is that of
/// the linearised complementarity problem more nearly than of one guess of its active set
/// (a rod pressed onto a drum along its whole length otherwise asks every node for a force
/// of either sign, and no damping of that step lowers the residual).
pub(crate) fn step(
    system: &System,
    x: &ContactState,
    ce: &ContactEval,
    lambda: f64,
) -> Result<(ContactState, usize), SingularMatrix> {
    let (kappa, eps) = (force_scale(system), compliance(system));
    let force = |k: usize| x.normal_forces[ce.pairs[k].slot];
    let gap = |k: usize| ce.pairs[k].gap + eps * force(k);
    let mut active: Vec<bool> = (0..ce.pairs.len())
        .map(|k| ce.pairs[k].kept && force(k) - kappa * gap(k) > 0.0)
        .collect();
    let mut slipping: Vec<Option<Vector2<f64>>> = vec![None; ce.pairs.len()];
    let mut pass = 0;
    loop {
        let (dx, m) = step_with(system, x, ce, lambda, &active, &slipping)?;
        pass += 1;
        let negative: Vec<usize> = (0..ce.pairs.len())
            .filter(|&k| active[k] && force(k) + dx.normal_forces[ce.pairs[k].slot] < 0.0)
            .collect();
        // a sticking pair whose step leaves the cone: it slips, along the predicted force
        let mut left_cone = Vec::new();
        for (k, f) in ce.friction.iter().enumerate() {
            let Some(f) = f else { continue };
            if !active[k] || !f.law.sticks || slipping[k].is_some() || negative.contains(&k) {
                continue;
            }
            let slot = ce.pairs[k].slot;
            let lt: Vector2<f64> = f.basis.transpose() * (x.friction(slot) + dx.friction(slot));
            let ln = force(k) + dx.normal_forces[slot];
            if lt.norm() > f.mu * ln.max(0.0) * (1.0 + 1e-9) {
                left_cone.push((k, lt / lt.norm()));
            }
        }
        if (negative.is_empty() && left_cone.is_empty()) || pass == PASSES {
            return Ok((dx, m));
        }
        for k in negative {
            active[k] = false;
        }
        for (k, direction) in left_cone {
            slipping[k] = Some(direction);
        }
    }
}

/// The step with a given active set; a pair with a `slipping` direction d takes the rows of
/// slip along d, λ_t + δλ_t = μ(λ_n + δλ_n) d, in place of its law's.
pub(super) fn step_with(
    system: &System,
    x: &ContactState,
    ce: &ContactEval,
    lambda: f64,
    active: &[bool],
    slipping: &[Option<Vector2<f64>>],
) -> Result<(ContactState, usize), SingularMatrix> {
    let ev = &ce.ev;
    let n = ev.tau.len();
    let eps = compliance(system);
    let dofs = system.model.dofs();
    let force = |k: usize| x.normal_forces[ce.pairs[k].slot];
    let gap = |k: usize| ce.pairs[k].gap + eps * force(k);
    let carried: Vec<usize> = (0..ce.pairs.len())
        .filter(|&k| active[k] || pair_force(x, &ce.pairs[k]) != Vector3::zeros())
        .collect();
    // each carried pair's rows of V (J_x, and w when it slides) and where they start
    let blocks: Vec<DMatrix<f64>> = carried
        .iter()
        .map(|&k| pair_rows(&ev.kin, &ce.pairs[k], dofs, ce.friction_at(k).is_some()))
        .collect();
    let starts: Vec<usize> = blocks
        .iter()
        .scan(0, |at, b| {
            let s = *at;
            *at += b.nrows();
            Some(s)
        })
        .collect();
    let rows: usize = blocks.iter().map(|b| b.nrows()).sum();
    let (b, e, c, slots) = tip_rows(system, ce, lambda);
    let a = b.nrows();
    let mut v = DMatrix::zeros(rows, n);
    let mut d = DMatrix::zeros(rows, rows);
    let mut r = -&ev.tau;
    for (i, &k) in carried.iter().enumerate() {
        let p = &ce.pairs[k];
        let lam = force(k);
        let block = &blocks[i];
        if !active[k] {
            r -= block.rows(0, 3).transpose() * pair_force(x, p);
        }
        v.rows_mut(starts[i], block.nrows()).copy_from(block);
        // D = λH on J_x's rows; −λ/F_ss on w's row (∇²g = J_xᵀHJ_x − wwᵀ/F_ss)
        // with friction, the tangential force keeps ⟂ n as n turns by H δx:
        // δf_t = −n (H λ_t)ᵀ δx
        let f_t = pair_force(x, p) - p.proximity.normal * lam;
        d.view_mut((starts[i], starts[i]), (3, 3)).copy_from(
            &(p.proximity.hessian * lam
                - p.proximity.normal * (p.proximity.hessian * f_t).transpose()),
        );
        if let Some(fss) = p.sliding {
            d[(starts[i] + 3, starts[i] + 3)] = -lam / fss;
            // the tangential force's point sliding: ∂(J_xᵀ f_t)/∂θ ∋ −J_uᵀ f_t wᵀ/F_uu
            if block.nrows() == 7 {
                d.view_mut((starts[i] + 4, starts[i] + 3), (3, 1))
                    .copy_from(&(f_t * (-1.0 / fss)));
            }
        }
    }
    let mut rhs = DMatrix::zeros(n, 1 + rows + a);
    rhs.set_column(0, &r);
    rhs.columns_mut(1, rows).copy_from(&v.transpose());
    rhs.columns_mut(1 + rows, a).copy_from(&b.transpose());
    let y = Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state).solve(&rhs)?;
    let (y_r, y_v, y_b) = (
        y.column(0).into_owned(),
        y.columns(1, rows).into_owned(),
        y.columns(1 + rows, a).into_owned(),
    );
    // (pair index in `carried`, pair, first force column) of the active pairs, and N
    // (rows × columns): n for δλ_n, then T for δλ_t where the pair has friction
    let mut act: Vec<(usize, usize, usize)> = Vec::new();
    let mut m = 0;
    for (i, &k) in carried.iter().enumerate() {
        if active[k] {
            act.push((i, k, m));
            m += if ce.friction_at(k).is_some() { 3 } else { 1 };
        }
    }
    let mut nm = DMatrix::zeros(rows, m);
    for &(i, k, col) in &act {
        nm.view_mut((starts[i], col), (3, 1))
            .copy_from(&ce.pairs[k].proximity.normal);
        if let Some(f) = ce.friction_at(k) {
            nm.view_mut((starts[i], col + 1), (3, 2))
                .copy_from(&f.basis);
        }
    }
    let (s_vv, s_vb, s_vr) = (&v * &y_v, &v * &y_b, &v * &y_r);
    let (s_bv, s_bb, s_br) = (&b * &y_v, &b * &y_b, &b * &y_r);
    let size = rows + m + a;
    let mut mat = DMatrix::zeros(size, size);
    let mut rhs_small = DVector::zeros(size);
    let (z0, l0, f0) = (0, rows, rows + m);
    // (I − S_VV D) z − S_VV N δλ − S_VB δF = S_Vr
    mat.view_mut((z0, z0), (rows, rows))
        .copy_from(&(DMatrix::identity(rows, rows) - &s_vv * &d));
    mat.view_mut((z0, l0), (rows, m)).copy_from(&(-&s_vv * &nm));
    mat.view_mut((z0, f0), (rows, a)).copy_from(&(-&s_vb));
    rhs_small.rows_mut(z0, rows).copy_from(&s_vr);
    // S_BV D z + S_BV N δλ + (S_BB + C) δF = −e − S_Br
    mat.view_mut((f0, z0), (a, rows)).copy_from(&(&s_bv * &d));
    mat.view_mut((f0, l0), (a, m)).copy_from(&(&s_bv * &nm));
    mat.view_mut((f0, f0), (a, a))
        .copy_from(&(&s_bb + DMatrix::from_diagonal(&c)));
    rhs_small.rows_mut(f0, a).copy_from(&(-&e - &s_br));
    // nᵀ z + ε δλ = −(g + ελ) on each active pair; with friction, on its two rows
    // A_s Tᵀ z + A_t δλ_t + a_n δλ_n = −F_t (Tᵀ z = δs: the slip's linearisation)
    for &(i, k, col) in &act {
        let normal = ce.pairs[k].proximity.normal;
        for j in 0..3 {
            mat[(l0 + col, starts[i] + j)] = normal[j];
        }
        mat[(l0 + col, l0 + col)] = eps;
        rhs_small[l0 + col] = -gap(k);
        if let (Some(f), Some(d)) = (ce.friction_at(k), slipping[k]) {
            // δλ_t − μ d δλ_n = μλ_n d − λ_t
            let row = l0 + col + 1;
            let lt: Vector2<f64> = f.basis.transpose() * x.friction(ce.pairs[k].slot);
            mat.view_mut((row, row), (2, 2))
                .copy_from(&nalgebra::Matrix2::identity());
            mat.view_mut((row, l0 + col), (2, 1))
                .copy_from(&(-d * f.mu));
            rhs_small
                .rows_mut(row, 2)
                .copy_from(&(d * (f.mu * force(k)) - lt));
        } else if let Some(f) = ce.friction_at(k) {
            let a_z = f.law.a_s * f.basis.transpose();
            let row = l0 + col + 1;
            mat.view_mut((row, starts[i]), (2, 3)).copy_from(&a_z);
            // a sliding contact: δs ∋ Tᵀ(x_u − a_u) δu*, δu* = −w δθ/F_uu (z's w row)
            if let Some(fss) = ce.pairs[k].sliding {
                let c = a_z * f.slide * (-1.0 / fss);
                mat.view_mut((row, starts[i] + 3), (2, 1)).copy_from(&c);
            }
            mat.view_mut((row, row), (2, 2)).copy_from(&f.law.a_t);
            mat.view_mut((row, l0 + col), (2, 1)).copy_from(&f.law.a_n);
            rhs_small.rows_mut(row, 2).copy_from(&(-f.law.residual));
        }
    }
    let sol = if size == 0 {
        DVector::zeros(0)
    } else {
        mat.lu()
            .solve(&rhs_small)
            .ok_or(SingularMatrix::Constraint)?
    };
    let (z, dl, df) = (sol.rows(z0, rows), sol.rows(l0, m), sol.rows(f0, a));
    let dq = &y_r + &y_v * (&d * z + &nm * dl) + &y_b * df;
    let mut reaction = Vector6::zeros();
    for (i, &slot) in slots.iter().enumerate() {
        reaction[slot] = df[i];
    }
    // every force not solved for goes to zero (inactive pairs, and slots whose candidate
    // is gone or implied)
    let mut normal_forces: Vec<f64> = x.normal_forces.iter().map(|l| -l).collect();
    // (none stored where none is solved for or held: a frictionless problem)
    let mut friction_forces: Vec<Vector3<f64>> =
        if x.friction_forces.is_empty() && ce.friction.is_empty() {
            Vec::new()
        } else {
            (0..x.normal_forces.len()).map(|j| -x.friction(j)).collect()
        };
    for &(_, k, col) in &act {
        let slot = ce.pairs[k].slot;
        normal_forces[slot] = dl[col];
        if let Some(f) = ce.friction_at(k) {
            // the new λ_t = T(Tᵀλ_t + δλ_t), tangent at this normal
            let now = x.friction(slot);
            let lt = f.basis.transpose() * now + Vector2::new(dl[col + 1], dl[col + 2]);
            friction_forces[slot] = f.basis * lt - now;
        }
    }
    Ok((
        ContactState {
            state: State {
                q: dq,
                reaction,
                length: 0.0,
                boundary: None,
            },
            normal_forces,
            friction_forces,
            anchors: Vec::new(),
        },
        act.len(),
    ))
}
