//! The residual of a contact problem at one state: the joint torques with the contact
//! forces, the tip's constraint rows, and one complementarity row per edge–obstacle pair
//! \[contact.md §2\].
//!
//! | symbol | identifier |
//! |---|---|
//! | τ̃ = τ − Σ_c J_cᵀ λ_c n_c | `ContactEval::ev.tau` |
//! | C_c = min(λ_c/(κL), (g_c + ελ_c)/L), κ = 3EI/L³, ε = 10⁻⁶/κ_e, κ_e = 3EI/ℓ³ | `ContactEval::scaled` (after the tip rows), [`compliance`] |
//! | F_t/(κL), F_t = λ_t − proj_{μλ_n⁺}(λ_t − κ(s + ε₀λ_t)), ε₀ = 10⁻⁶/κ, two per slot | `ContactEval::scaled` (last rows), [`ContactEval::friction`] |

use nalgebra::{DVector, Matrix3x2, Vector2, Vector3};

use super::super::system::{rows_converged, Eval, System};
use super::super::tangent::joint_residual;
use super::friction::{basis, coulomb, Coulomb};
use super::pairs::{add_point_forces, pairs, point_forces, slot, Pair, Spot};
use super::self_pairs::{self_pairs, self_slots, NO_OBSTACLE};
use crate::contact::Environment;

pub use super::state::ContactState;

/// `x` with `slots` normal forces (and friction forces, when it stores them): a state of
/// the obstacles alone (`ContactState::straight`, a warm state from a solve without
/// self-contact) padded with the rod's own slots at zero force.
fn with_self_slots(x: &ContactState, slots: usize) -> std::borrow::Cow<'_, ContactState> {
    if x.normal_forces.len() >= slots {
        return std::borrow::Cow::Borrowed(x);
    }
    let mut out = x.clone();
    out.normal_forces.resize(slots, 0.0);
    if !out.friction_forces.is_empty() {
        out.friction_forces.resize(slots, Vector3::zeros());
    }
    std::borrow::Cow::Owned(out)
}

/// The anchor chain of a configuration: its nodes and joint centres, p₀, c₀, p₁, c₁, …, p_n
/// (2n + 1 points, the control points of the centreline's curves).
pub(crate) fn anchor_points(kin: &crate::rod::chain::Kinematics) -> Vec<Vector3<f64>> {
    let n = kin.shape.len() - 1;
    let mut out = Vec::with_capacity(2 * n + 1);
    for e in 0..n {
        out.push(kin.shape[e]);
        out.push(kin.joint_frames[e].position);
    }
    out.push(kin.shape[n]);
    out
}

/// a_c: where the material point of candidate `p` was in the anchor chain `anchors` (the
/// same weights on the anchor's control points: node e → p_e; a curve at u →
/// (1−u)² p_e + 2u(1−u) c_e + u² p_{e+1}); `p.point` itself when there is no anchor chain.
pub(crate) fn anchor_of(anchors: &[Vector3<f64>], p: &Pair) -> Vector3<f64> {
    match p.spot {
        Spot::Node(e) => anchors.get(2 * e).copied().unwrap_or(p.point),
        Spot::Curve(e, u) => match anchors.get(2 * e..2 * e + 3) {
            Some(a) => a[0] * (1.0 - u).powi(2) + a[1] * (2.0 * u * (1.0 - u)) + a[2] * (u * u),
            None => p.point,
        },
        // (frictionless: no slip is measured)
        Spot::Between { .. } => p.point,
    }
}

/// κ = max(3EI/L³, q/100) \[N/m\]: the scale between a force and a gap in the
/// complementarity rows. 3EI/L³ is the cantilever's tip stiffness; q = ρA|g| the weight per
/// length, the sideways stiffness T/L of a rope hanging by its own weight's tension T ~ qL.
/// A hundredth of it takes over only for a rope (qL³/EI > 300: cosseratbench's capstan rope
/// has 4·10⁴, where 3EI/L³ alone made the compliance ε λ below half the rope's radius),
/// so that every rod of qL³/EI ≤ 300 keeps κ = 3EI/L³.
pub(crate) fn force_scale(system: &System) -> f64 {
    let l = system.rod.length;
    let ei = system
        .rod
        .bending_stiffness_x()
        .min(system.rod.bending_stiffness_y());
    let q = system.loads.mass_per_length * system.loads.gravity.norm();
    (3.0 * ei / (l * l * l)).max(q / 100.0)
}

/// ε = 10⁻⁶/κ_e \[m/N\], κ_e = 3EI/ℓ³ the tip stiffness of one element (ℓ = L/n) as a
/// cantilever: each contact is given this compliance, g + ελ ≥ 0 in place of g ≥ 0, so that
/// two pairs at one point (a node and the end of a neighbouring curve) share its force
/// instead of making the Newton system singular (their Schur block
/// \[\[s, s\], \[s, s\]\] + εI has the eigenvalue ε, s the compliance at the point).
///
/// Scaled by the element, not the rod: the stiffest the rod is against a point force is
/// over the shortest span between two neighbouring contacts, one element (κ_e = n³κ), so a
/// contact is 10⁶ times stiffer than any stretch of rod between contacts and the reactions
/// are the rigid-support ones to ~10⁻⁶. (10⁻⁶/κ of the whole rod made 50 rollers at n = 100
/// 16× softer than one span: 27 % of a roller's load off, `tests/contact/rollers.rs`.) The
/// gap it leaves is 10⁻⁶ λ/κ_e = 10⁻⁶ λ ℓ³/(3EI); the pair at one point is then
/// conditioned 2s/ε ≤ 2·10⁶ n³ (s ≤ L³/(3EI)), 2·10¹² at n = 100, and only the split of
/// its force between the two, which nothing reads, is lost to it.
/// With `Environment::whole_rod_compliance`, the whole rod's, [`path_compliance`].
pub(crate) fn compliance(system: &System, env: &Environment) -> f64 {
    if env.whole_rod_compliance {
        return path_compliance(system);
    }
    let n = system.segments as f64;
    1e-6 / (force_scale(system) * n * n * n)
}

/// The compliance of the way to an equilibrium, 10⁻⁶/κ of the whole rod \[m/N\]: each
/// Newton iteration converges with it first, then with the local [`compliance`] from there
/// (`newton`). The soft contacts keep the big early steps of a cold solve from trading a
/// node pushed deep into an obstacle for the joints' residual: with the local compliance a
/// node that a step carried past a cylinder's axis is pushed out on its far side at once
/// (`tests/contact/tunnel.rs`). From the soft equilibrium the stiff one is 10⁻⁶ of the
/// deflections away, a few iterations.
pub(crate) fn path_compliance(system: &System) -> f64 {
    1e-6 / force_scale(system)
}

/// The friction of one pair at a state.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PairFriction {
    /// T, the tangent basis at the pair's normal.
    pub(crate) basis: Matrix3x2<f64>,
    /// μ of its obstacle.
    pub(crate) mu: f64,
    /// F_t and its Jacobian.
    pub(crate) law: Coulomb,
    /// ∂(x_c − a_c)/∂u = x_u − a_u for a contact sliding along its curve (zero at a node):
    /// the slip's share of the contact point's own motion, ∂s/∂θ ∋ Tᵀ(x_u − a_u) ∂u*/∂θ.
    pub(crate) slide: Vector3<f64>,
}

/// The force on the rod at pair `p` of state `x`: λ_n n + T Tᵀ λ_t (only λ_t's tangential
/// part acts).
pub(crate) fn pair_force(x: &ContactState, p: &Pair) -> Vector3<f64> {
    let n = p.proximity.normal;
    let t = x.friction(p.slot);
    n * x.normal_forces[p.slot] + (t - n * n.dot(&t))
}

/// A contact problem evaluated at one state.
pub(crate) struct ContactEval {
    /// The state evaluated (the forces of vanished candidates moved to their neighbours).
    pub(crate) state: ContactState,
    /// The chain's evaluation, its loads and τ including the contact forces.
    pub(crate) ev: Eval,
    /// Every edge–obstacle pair at this configuration.
    pub(crate) pairs: Vec<Pair>,
    /// Per pair, its friction law when it is kept and its obstacle has μ > 0; empty when
    /// no obstacle has friction (read it through [`ContactEval::friction_at`]).
    pub(crate) friction: Vec<Option<PairFriction>>,
    /// Joint rows τ̃/k, the tip's rows, then C_c per slot of λ.
    pub(crate) scaled: DVector<f64>,
    /// The rounding floor of each row.
    pub(crate) floor: DVector<f64>,
    /// ‖scaled‖∞ (∞ when not finite).
    pub(crate) norm: f64,
    /// ε, the contact compliance of its rows \[m/N\] ([`compliance`], or on the way there
    /// [`path_compliance`]).
    pub(crate) eps: f64,
}

impl ContactEval {
    /// ½‖scaled‖², the line-search merit.
    pub(crate) fn merit(&self) -> f64 {
        0.5 * self.scaled.norm_squared()
    }

    /// The friction law of pair `k`, if it has one.
    pub(crate) fn friction_at(&self, k: usize) -> Option<&PairFriction> {
        self.friction.get(k).and_then(Option::as_ref)
    }

    /// Every row within `tolerance` of zero above its rounding floor.
    pub(crate) fn converged(&self, tolerance: f64) -> bool {
        rows_converged(self.norm, &self.scaled, &self.floor, tolerance)
    }
}

/// The slots a force moves to when its own candidate is gone or implied: a curve's
/// neighbours are the nodes at its ends and the neighbouring curves; a node's, the two
/// curves it joins. (A contact sliding past a node changes candidate, not force.)
fn neighbours(slot_index: usize, m: usize, elements: usize) -> Vec<usize> {
    let (element, within) = (slot_index / (2 * m), slot_index % (2 * m));
    let (is_curve, o) = (within >= m, within % m);
    let node = |e: usize| slot(Spot::Node(e), o, m);
    let curve = |e: usize| slot(Spot::Curve(e, 0.5), o, m);
    let mut out = Vec::new();
    if is_curve {
        // element e's curve: nodes e (if e ≥ 1) and e + 1, curves e − 1 and e + 1
        if element >= 1 {
            out.push(node(element));
            out.push(curve(element - 1));
        }
        out.push(node(element + 1));
        if element + 1 < elements {
            out.push(curve(element + 1));
        }
    } else {
        // node e = element + 1: the curves of elements e − 1 (= element) and e
        out.push(curve(element));
        if element + 1 < elements {
            out.push(curve(element + 1));
        }
    }
    out
}

/// `x` with every force whose candidate is gone or implied moved to the neighbouring kept
/// candidate of the same obstacle with the smallest gap (unchanged when there is none).
fn settled(x: &ContactState, pairs: &[Pair], m: usize, elements: usize) -> ContactState {
    let mut by_slot = vec![None; x.normal_forces.len()];
    for (k, p) in pairs.iter().enumerate() {
        if p.kept {
            by_slot[p.slot] = Some(k);
        }
    }
    let mut out = x.clone();
    // (a self slot without its pair keeps its force: its row λ/(κL) takes it to zero)
    for (i, lam) in x.normal_forces.iter().enumerate().take(2 * m * elements) {
        if *lam == 0.0 || by_slot[i].is_some() {
            continue;
        }
        let target = neighbours(i, m, elements)
            .into_iter()
            .filter_map(|j| by_slot.get(j).copied().flatten().map(|k| (j, pairs[k].gap)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((j, _)) = target {
            out.normal_forces[j] += lam;
            out.normal_forces[i] = 0.0;
            if !out.friction_forces.is_empty() {
                let t = out.friction_forces[i];
                out.friction_forces[j] += t;
                out.friction_forces[i] = Vector3::zeros();
            }
        }
    }
    out
}

/// Evaluates the contact problem `system` with `env` (in B) at `x` and continuation λ, with
/// the local compliance ([`evaluate_with`]).
pub(crate) fn evaluate(
    system: &System,
    env: &Environment,
    x: &ContactState,
    lambda: f64,
) -> ContactEval {
    evaluate_with(system, env, x, lambda, compliance(system, env))
}

/// Evaluates the contact problem `system` with `env` (in B) at `x` and continuation λ, the
/// contacts' compliance `eps`. The evaluation is of [`ContactEval::state`]: `x` with the
/// forces of vanished candidates moved to their neighbours.
pub(crate) fn evaluate_with(
    system: &System,
    env: &Environment,
    x: &ContactState,
    lambda: f64,
    eps: f64,
) -> ContactEval {
    let mut ev = system.eval(&x.state, lambda);
    // (element, obstacle) carrying a force at its node or curve slot, or next to one
    let m = env.obstacles.len();
    let elements = system.segments;
    // the obstacle slots, then the rod's own (`self_pairs`)
    let obstacle_slots = 2 * elements * m;
    let x = &with_self_slots(x, obstacle_slots + self_slots(elements, env));
    let mut loaded = vec![false; elements * m];
    for (k, lam) in x.normal_forces.iter().enumerate().take(obstacle_slots) {
        if *lam != 0.0 || x.friction(k) != Vector3::zeros() {
            loaded[(k / (2 * m)) * m + k % m] = true;
        }
    }
    let held = |e: usize, o: usize| {
        (e.saturating_sub(1)..=(e + 1).min(elements - 1)).any(|f| loaded[f * m + o])
    };
    let mut pairs = pairs(&ev.kin, &env.obstacles, env.radius, system.rod.length, held);
    if env.self_contact {
        let loaded = |k: usize| x.normal_forces[k] != 0.0;
        pairs.extend(self_pairs(&ev.kin, env.radius, obstacle_slots, loaded));
    }
    let x = &settled(x, &pairs, m, elements);
    let forces: Vec<(usize, Vector3<f64>, Vector3<f64>)> = pairs
        .iter()
        .map(|p| (p, pair_force(x, p)))
        .filter(|(_, f)| *f != Vector3::zeros())
        .flat_map(|(p, f)| point_forces(p, &f))
        .collect();
    add_point_forces(&mut ev.load_state, &forces);
    ev.tau = joint_residual(&ev.stiffness, &x.state.q, &ev.kin, &ev.load_state);
    let n = ev.tau.len();
    let tip_rows = ev.scaled.len() - n;
    let slots = x.normal_forces.len();
    // the friction rows only where some obstacle has friction or some λ_t ≠ 0 is stored (a
    // frictionless problem's rows would all read 0: it carries none, nor their storage)
    let with_friction =
        env.has_friction() || x.friction_forces.iter().any(|t| *t != Vector3::zeros());
    let friction_rows = if with_friction { 2 * slots } else { 0 };
    let mut scaled = DVector::zeros(n + tip_rows + slots + friction_rows);
    let mut floor = DVector::zeros(scaled.len());
    let factor = 16.0 * (1.0 + (system.segments as f64).sqrt()) * f64::EPSILON;
    // the contact forces' share of each joint row's rounding: ε Σ_c |Λ(p_c)ξ′_j|·|f_c| / k_j
    let mut contact_magnitude = DVector::<f64>::zeros(n);
    let dofs = system.model.dofs();
    for (proximal, point, f) in &forces {
        let lam = super::super::loads::point_velocity_map(point);
        for j in 0..(proximal * dofs).min(n) {
            contact_magnitude[j] += (lam * ev.kin.columns[j]).abs().dot(&f.abs());
        }
    }
    for i in 0..n {
        scaled[i] = ev.tau[i] / ev.stiffness[i];
        floor[i] = ev.floor[i] + factor * contact_magnitude[i] / ev.stiffness[i];
    }
    for i in 0..tip_rows {
        scaled[n + i] = ev.scaled[n + i];
        floor[n + i] = ev.floor[n + i];
    }
    let (kappa, l) = (force_scale(system), system.rod.length);
    // a slot without a candidate, or whose pair is implied by another, carries no force:
    // its row is λ alone
    for (k, lam) in x.normal_forces.iter().enumerate() {
        scaled[n + tip_rows + k] = lam / (kappa * l);
        floor[n + tip_rows + k] = factor;
    }
    for p in pairs.iter().filter(|p| p.kept) {
        let (row, lam) = (n + tip_rows + p.slot, x.normal_forces[p.slot]);
        scaled[row] = (lam / (kappa * l)).min((p.gap + eps * lam) / l);
        floor[row] = factor * (1.0 + p.point.norm() / l);
    }
    // two friction rows per slot: F_t/(κL) where the pair is kept and μ > 0, else λ_t/(κL)
    // (the force vanishes)
    let t0 = n + tip_rows + slots;
    for k in 0..friction_rows / 2 {
        let t = x.friction(k);
        for i in 0..2 {
            // the zero force's rows: |λ_t| in both (any tangent basis)
            scaled[t0 + 2 * k + i] = if i == 0 { t.norm() / (kappa * l) } else { 0.0 };
            floor[t0 + 2 * k + i] = factor;
        }
    }
    let mut friction = vec![None; if env.has_friction() { pairs.len() } else { 0 }];
    for (index, p) in pairs.iter().enumerate().take(friction.len()) {
        // the rod against itself is frictionless
        if p.obstacle == NO_OBSTACLE {
            continue;
        }
        let mu = env.friction_of(p.obstacle);
        if !p.kept || mu == 0.0 {
            continue;
        }
        let basis = basis(&p.proximity.normal);
        let anchor = anchor_of(&x.anchors, p);
        let slip: Vector2<f64> = basis.transpose() * (p.point - anchor);
        let lambda_t: Vector2<f64> = basis.transpose() * x.friction(p.slot);
        // the tangential compliance stays the whole rod's (`path_compliance`): a sticking
        // contact on a rod stiff along its axis is otherwise held by an enormous force
        let law = coulomb(
            x.normal_forces[p.slot],
            &lambda_t,
            &slip,
            mu,
            kappa,
            path_compliance(system),
        );
        for i in 0..2 {
            scaled[t0 + 2 * p.slot + i] = law.residual[i] / (kappa * l);
            floor[t0 + 2 * p.slot + i] = factor * (1.0 + p.point.norm() / l);
        }
        let slide = match p.spot {
            Spot::Curve(e, u) if p.sliding.is_some() => {
                let wu = [-2.0 * (1.0 - u), 2.0 - 4.0 * u, 2.0 * u];
                let xu: Vector3<f64> = p
                    .points
                    .iter()
                    .flatten()
                    .map(|w| w.point * w.weight_u)
                    .sum();
                let au: Vector3<f64> = match x.anchors.get(2 * e..2 * e + 3) {
                    Some(a) => a[0] * wu[0] + a[1] * wu[1] + a[2] * wu[2],
                    None => xu,
                };
                xu - au
            }
            _ => Vector3::zeros(),
        };
        friction[index] = Some(PairFriction {
            basis,
            mu,
            law,
            slide,
        });
    }
    let norm = if scaled.iter().all(|v| v.is_finite()) {
        scaled.amax()
    } else {
        f64::INFINITY
    };
    ContactEval {
        state: x.clone(),
        ev,
        pairs,
        friction,
        scaled,
        floor,
        norm,
        eps,
    }
}
