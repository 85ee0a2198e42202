//! External loads on the chain and the wrenches they put on each joint \[design §5\].
//!
//! Every load is held in the base frame B. Each joint k carries the wrench F_k of all loads
//! distal to it, as a spatial wrench about B's origin: τ_k = K_θ θ_k − ξ′_kᵀ F_k.

use nalgebra::{Matrix3, Matrix3x6, Vector3, Vector6};

use crate::math::se3::{stack, Wrench};
use crate::math::so3::hat;
use crate::rod::chain::{Frame, Kinematics};

/// The loads of one problem, in the base frame B.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Loads {
    /// A dead force at the moving tip point \[N\], components fixed in B.
    pub tip_force: Vector3<f64>,
    /// A dead couple at the tip \[N·m\], components fixed in B.
    pub tip_couple: Vector3<f64>,
    /// A constant spatial wrench on the tip body, about B's origin (the unknown reaction
    /// of a clamped or guided tip).
    pub spatial_wrench: Vector6<f64>,
    /// A follower wrench, components fixed in the tip frame T, moment about the tip point.
    pub follower: Wrench,
    /// The gravitational acceleration in B \[m/s²\] (zero: no weight).
    pub gravity: Vector3<f64>,
    /// ρA \[kg/m\], mass per unit length of the rod.
    pub mass_per_length: f64,
}

impl Loads {
    /// The same loads multiplied by λ (load continuation).
    pub fn scaled(&self, lambda: f64) -> Self {
        Self {
            tip_force: self.tip_force * lambda,
            tip_couple: self.tip_couple * lambda,
            spatial_wrench: self.spatial_wrench * lambda,
            follower: Wrench::new(self.follower.moment * lambda, self.follower.force * lambda),
            gravity: self.gravity * lambda,
            mass_per_length: self.mass_per_length,
        }
    }
    /// Whether the loads derive from a potential for the given model (dead forces, weight,
    /// and couples only in a planar chain).
    pub fn is_conservative(&self, planar: bool) -> bool {
        let couple_free =
            self.tip_couple == Vector3::zeros() && self.follower.moment == Vector3::zeros();
        let follower_force_free = self.follower.force == Vector3::zeros();
        follower_force_free && (planar || couple_free)
    }
}

/// Λ(x) = \[−x̂, I\]: the velocity of the point x per unit twist, ẋ = Λ(x) ξ.
pub fn point_velocity_map(x: &Vector3<f64>) -> Matrix3x6<f64> {
    let mut m = Matrix3x6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-hat(x)));
    m.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::identity());
    m
}

/// The loads evaluated at one configuration (`Default`: none, to be filled by
/// [`LoadState::update`]).
#[derive(Clone, Debug, Default)]
pub struct LoadState {
    /// The total tip wrench (dead, couple, constant and follower), spatial, about B's origin.
    pub tip: Vector6<f64>,
    /// The follower part of `tip`: Ad_g⁻ᵀ F_T.
    pub follower: Vector6<f64>,
    /// Per element e: Σ_{i>e} \[c_i × w_i; w_i\], the weight distal to element e's joints.
    pub distal_weight: Vec<Vector6<f64>>,
    /// Per element e: G_e = f̂ Λ(p) + Σ_{i>e} ŵ_i Λ(c_i) (3×6), so that
    /// ∂F_k/∂θ_j = \[G ξ′_j; 0\] for the dead point forces that joint j moves.
    pub dead_gradient: Vec<Matrix3x6<f64>>,
    /// m_e = ρAδ \[kg\], the mass of one element.
    pub element_mass: f64,
}

impl LoadState {
    /// Evaluates the loads at the kinematics `kin` of a chain with element length δ.
    ///
    /// Each element's weight m_e g acts at its centre c_e (mid-point rule: second order).
    pub fn new(loads: &Loads, kin: &Kinematics, delta: f64) -> Self {
        let mut out = Self::default();
        out.update(loads, kin, delta);
        out
    }

    /// [`LoadState::new`] into `self`, reusing its storage.
    pub fn update(&mut self, loads: &Loads, kin: &Kinematics, delta: f64) {
        let tip = &kin.tip;
        let p = tip.position;
        let follower = follower_spatial(&loads.follower, tip);
        let total = Wrench::at_point(loads.tip_force, loads.tip_couple, &p).as_vector()
            + loads.spatial_wrench
            + follower;
        let n = kin.joint_frames.len();
        let element_mass = loads.mass_per_length * delta;
        let w = loads.gravity * element_mass;
        let gh = hat(&loads.gravity);
        let tip_grad = hat(&loads.tip_force) * point_velocity_map(&p);
        self.distal_weight.clear();
        self.distal_weight.resize(n, Vector6::zeros());
        self.dead_gradient.clear();
        self.dead_gradient.resize(n, tip_grad);
        let (mut acc, mut first_moment, mut mass) = (Vector6::zeros(), Vector3::zeros(), 0.0);
        for e in (0..n).rev() {
            self.distal_weight[e] = acc;
            // Σ_{i>e} m ĝ Λ(c_i) = ĝ [−Ŝ_e, M_e I], S_e = Σ m c_i, M_e = Σ m.
            let mut g = Matrix3x6::zeros();
            g.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(-gh * hat(&first_moment)));
            g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(gh * mass));
            self.dead_gradient[e] += g;
            let c = kin.joint_frames[e].position;
            acc += stack(&c.cross(&w), &w);
            first_moment += c * element_mass;
            mass += element_mass;
        }
        self.tip = total;
        self.follower = follower;
        self.element_mass = element_mass;
    }

    /// F_e: the wrench on the joints of element e (tip loads plus the distal weight).
    pub fn joint_wrench(&self, element: usize) -> Vector6<f64> {
        self.tip + self.distal_weight[element]
    }

    /// The total weight of the chain as a spatial wrench about B's origin.
    pub fn total_weight(&self, kin: &Kinematics, gravity: &Vector3<f64>) -> Vector6<f64> {
        let w = gravity * self.element_mass;
        kin.joint_frames
            .iter()
            .map(|f| stack(&f.position.cross(&w), &w))
            .sum()
    }
}

/// Ad_g⁻ᵀ F_T: a wrench fixed in the tip frame, as a spatial wrench about B's origin.
pub(crate) fn follower_spatial(follower: &Wrench, tip: &Frame) -> Vector6<f64> {
    let f = tip.rotation * follower.force;
    let m = tip.rotation * follower.moment;
    Wrench::at_point(f, m, &tip.position).as_vector()
}
