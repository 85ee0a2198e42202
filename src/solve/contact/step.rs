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
use super::banded;
use super::eval::{force_scale, pair_force, ContactEval, ContactState};
use super::pairs::pair_rows;

/// The tip's constraint rows as L (a × 6, on the tip twist: B = L J), their residual e and
/// continuation spring C, and where each row's reaction goes in the 6-vector
/// `State::reaction`.
pub(super) fn tip_rows(
    system: &System,
    ce: &ContactEval,
    lambda: f64,
) -> (DMatrix<f64>, DVector<f64>, DVector<f64>, Vec<usize>) {
    let ev = &ce.ev;
    let spring = system.spring(lambda);
    match system.kind {
        Kind::Pose(_) => {
            let active = active_components(system.model);
            let l = DMatrix::from_fn(active.len(), 6, |i, j| f64::from(active[i] == j));
            let e = DVector::from_fn(active.len(), |i, _| ev.constraint[active[i]]);
            let c = DVector::from_fn(active.len(), |i, _| spring[active[i]]);
            (l, e, c, active.to_vec())
        }
        Kind::Pin(_) => {
            let lam: Matrix3x6<f64> = point_velocity_map(&ev.kin.tip.position);
            let active: &[usize] = if system.model.is_planar() {
                &[0, 2]
            } else {
                &[0, 1, 2]
            };
            let l = DMatrix::from_fn(active.len(), 6, |i, j| lam[(active[i], j)]);
            let e = DVector::from_fn(active.len(), |i, _| ev.constraint[active[i]]);
            let c = DVector::from_fn(active.len(), |i, _| spring[3 + active[i]]);
            (l, e, c, active.iter().map(|a| 3 + a).collect())
        }
        Kind::Load | Kind::Guide { .. } => (
            DMatrix::zeros(0, 6),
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
    let (kappa, eps) = (force_scale(system), ce.eps);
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

/// One carried pair's part of the step: its D block (rows × rows), N (rows × m_c, the
/// directions of its force unknowns: none for an inactive pair) and its m_c contact rows
/// A_z z + A_λ δλ = c.
pub(super) struct PairPieces {
    pub(super) d: DMatrix<f64>,
    pub(super) n: DMatrix<f64>,
    pub(super) row_z: DMatrix<f64>,
    pub(super) row_l: DMatrix<f64>,
    pub(super) rhs: DVector<f64>,
}

/// Pair `k`'s pieces with `rows` rows of V; `slipping` as in [`step_with`].
fn pair_pieces(
    x: &ContactState,
    ce: &ContactEval,
    k: usize,
    rows: usize,
    active: bool,
    slipping: Option<Vector2<f64>>,
) -> PairPieces {
    let eps = ce.eps;
    let p = &ce.pairs[k];
    let lam = x.normal_forces[p.slot];
    let mut d = DMatrix::zeros(rows, rows);
    // D = λH on J_x's rows; −λ/F_ss on w's row (∇²g = J_xᵀHJ_x − wwᵀ/F_ss)
    // with friction, the tangential force keeps ⟂ n as n turns by H δx:
    // δf_t = −n (H λ_t)ᵀ δx
    let f_t = pair_force(x, p) - p.proximity.normal * lam;
    d.view_mut((0, 0), (3, 3)).copy_from(
        &(p.proximity.hessian * lam - p.proximity.normal * (p.proximity.hessian * f_t).transpose()),
    );
    if let Some(fss) = p.sliding {
        d[(3, 3)] = -lam / fss;
        // the tangential force's point sliding: ∂(J_xᵀ f_t)/∂θ ∋ −J_uᵀ f_t wᵀ/F_uu
        if rows == 7 {
            d.view_mut((4, 3), (3, 1)).copy_from(&(f_t * (-1.0 / fss)));
        }
    }
    // a self pair sliding along both chords: −λ/F_σσ on its second row too
    if let (Some((_, f2)), 5) = (p.second_slide, rows) {
        d[(4, 4)] = -lam / f2;
    }
    let friction = ce.friction_at(k);
    let m = match (active, friction.is_some()) {
        (false, _) => 0,
        (true, false) => 1,
        (true, true) => 3,
    };
    let mut pieces = PairPieces {
        d,
        n: DMatrix::zeros(rows, m),
        row_z: DMatrix::zeros(m, rows),
        row_l: DMatrix::zeros(m, m),
        rhs: DVector::zeros(m),
    };
    if !active {
        return pieces;
    }
    // N: n for δλ_n, then T for δλ_t where the pair has friction
    let normal = p.proximity.normal;
    pieces.n.view_mut((0, 0), (3, 1)).copy_from(&normal);
    // nᵀ z + ε δλ = −(g + ελ); with friction, its two rows
    // A_s Tᵀ z + A_t δλ_t + a_n δλ_n = −F_t (Tᵀ z = δs: the slip's linearisation)
    pieces
        .row_z
        .view_mut((0, 0), (1, 3))
        .copy_from(&normal.transpose());
    pieces.row_l[(0, 0)] = eps;
    pieces.rhs[0] = -(p.gap + eps * lam);
    let Some(f) = friction else {
        return pieces;
    };
    pieces.n.view_mut((0, 1), (3, 2)).copy_from(&f.basis);
    if let Some(dir) = slipping {
        // δλ_t − μ d δλ_n = μλ_n d − λ_t
        let lt: Vector2<f64> = f.basis.transpose() * x.friction(p.slot);
        pieces
            .row_l
            .view_mut((1, 1), (2, 2))
            .copy_from(&nalgebra::Matrix2::identity());
        pieces
            .row_l
            .view_mut((1, 0), (2, 1))
            .copy_from(&(-dir * f.mu));
        pieces
            .rhs
            .rows_mut(1, 2)
            .copy_from(&(dir * (f.mu * lam) - lt));
    } else {
        let a_z = f.law.a_s * f.basis.transpose();
        pieces.row_z.view_mut((1, 0), (2, 3)).copy_from(&a_z);
        // a sliding contact: δs ∋ Tᵀ(x_u − a_u) δu*, δu* = −w δθ/F_uu (z's w row)
        if let Some(fss) = p.sliding {
            let c = a_z * f.slide * (-1.0 / fss);
            pieces.row_z.view_mut((1, 3), (2, 1)).copy_from(&c);
        }
        pieces.row_l.view_mut((1, 1), (2, 2)).copy_from(&f.law.a_t);
        pieces.row_l.view_mut((1, 0), (2, 1)).copy_from(&f.law.a_n);
        pieces.rhs.rows_mut(1, 2).copy_from(&(-f.law.residual));
    }
    pieces
}

/// The rows of V of a pair (3, 4 with its w row when it slides, 7 with J_u for friction).
fn pair_row_count(ce: &ContactEval, k: usize) -> usize {
    match (ce.pairs[k].sliding.is_some(), ce.friction_at(k).is_some()) {
        (false, _) => 3,
        (true, false) => 4 + usize::from(ce.pairs[k].second_slide.is_some()),
        (true, true) => 7,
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
    let carried: Vec<usize> = (0..ce.pairs.len())
        .filter(|&k| active[k] || pair_force(x, &ce.pairs[k]) != Vector3::zeros())
        .collect();
    let pieces: Vec<PairPieces> = carried
        .iter()
        .map(|&k| {
            let rows = pair_row_count(ce, k);
            pair_pieces(x, ce, k, rows, active[k], slipping[k])
        })
        .collect();
    let (l, e, c, slots) = tip_rows(system, ce, lambda);
    let tangent = Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state);
    let solved = if banded::banded(carried.len()) {
        banded::solve(system, x, ce, &tangent, &carried, &pieces, (&l, &e, &c))?
    } else {
        None
    };
    let (dq, dl, df) = match solved {
        Some(found) => found,
        None => bordered_solve(
            x,
            ce,
            system.model.dofs(),
            &tangent,
            &carried,
            &pieces,
            (&l, &e, &c),
        )?,
    };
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
    let mut col = 0;
    let mut count = 0;
    for (i, &k) in carried.iter().enumerate() {
        if pieces[i].n.ncols() == 0 {
            continue;
        }
        count += 1;
        let slot = ce.pairs[k].slot;
        normal_forces[slot] = dl[col];
        if let Some(f) = ce.friction_at(k) {
            // the new λ_t = T(Tᵀλ_t + δλ_t), tangent at this normal
            let now = x.friction(slot);
            let lt = f.basis.transpose() * now + Vector2::new(dl[col + 1], dl[col + 2]);
            friction_forces[slot] = f.basis * lt - now;
        }
        col += pieces[i].n.ncols();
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
        count,
    ))
}

/// The tip's rows (L, e, C).
pub(super) type TipBorder<'a> = (&'a DMatrix<f64>, &'a DVector<f64>, &'a DVector<f64>);

/// (δθ, δλ of the active pairs in order, δF).
pub(super) type Solved = (DVector<f64>, DVector<f64>, DVector<f64>);

/// (δθ, δλ of the active pairs in order, δF) by the bordered O(N) sweep.
fn bordered_solve(
    x: &ContactState,
    ce: &ContactEval,
    dofs: usize,
    tangent: &Tangent,
    carried: &[usize],
    pieces: &[PairPieces],
    (l, e, c): TipBorder,
) -> Result<Solved, SingularMatrix> {
    let ev = &ce.ev;
    let n = ev.tau.len();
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
    let b = DMatrix::from_fn(l.nrows(), n, |i, j| {
        l.row(i).dot(&ev.kin.columns[j].transpose())
    });
    let a = b.nrows();
    let mut v = DMatrix::zeros(rows, n);
    let mut d = DMatrix::zeros(rows, rows);
    let mut r = -&ev.tau;
    let m: usize = pieces.iter().map(|p| p.n.ncols()).sum();
    let mut nm = DMatrix::zeros(rows, m);
    let mut firsts = Vec::with_capacity(carried.len());
    let mut col = 0;
    for (i, &k) in carried.iter().enumerate() {
        let block = &blocks[i];
        let (pc, rc) = (&pieces[i], block.nrows());
        if pc.n.ncols() == 0 {
            r -= block.rows(0, 3).transpose() * pair_force(x, &ce.pairs[k]);
        }
        v.rows_mut(starts[i], rc).copy_from(block);
        d.view_mut((starts[i], starts[i]), (rc, rc))
            .copy_from(&pc.d);
        nm.view_mut((starts[i], col), (rc, pc.n.ncols()))
            .copy_from(&pc.n);
        firsts.push(col);
        col += pc.n.ncols();
    }
    let mut rhs = DMatrix::zeros(n, 1 + rows + a);
    rhs.set_column(0, &r);
    rhs.columns_mut(1, rows).copy_from(&v.transpose());
    rhs.columns_mut(1 + rows, a).copy_from(&b.transpose());
    let y = tangent.solve(&rhs)?;
    let (y_r, y_v, y_b) = (
        y.column(0).into_owned(),
        y.columns(1, rows).into_owned(),
        y.columns(1 + rows, a).into_owned(),
    );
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
        .copy_from(&(&s_bb + DMatrix::from_diagonal(c)));
    rhs_small.rows_mut(f0, a).copy_from(&(-e - &s_br));
    // the pairs' own contact rows A_z z + A_λ δλ = c
    for (i, pc) in pieces.iter().enumerate() {
        let (mi, rc) = (pc.n.ncols(), pc.d.nrows());
        mat.view_mut((l0 + firsts[i], starts[i]), (mi, rc))
            .copy_from(&pc.row_z);
        mat.view_mut((l0 + firsts[i], l0 + firsts[i]), (mi, mi))
            .copy_from(&pc.row_l);
        rhs_small.rows_mut(l0 + firsts[i], mi).copy_from(&pc.rhs);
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
    Ok((dq, dl.into_owned(), df.into_owned()))
}
