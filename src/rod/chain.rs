//! The chain: n elements along the base frame's +z, its product-of-exponentials forward
//! kinematics and spatial Jacobian \[CZ18 §3.1, eqs. 14–16\].
//!
//! All poses and twists here are in the base frame B (the rod starts at B's origin).

use nalgebra::{
    DVector, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};

use super::model::{BlockKind, ElementModel};
use super::section::Rod;
use crate::math::so3;

/// A rod discretised into `segments` elements of one model, over an effective length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chain {
    /// The rod (section, material; `rod.length` is its total length).
    pub rod: Rod,
    /// The element model.
    pub model: ElementModel,
    /// n, the number of elements.
    pub segments: usize,
    /// l \[m\], the length the elements cover (equals `rod.length` except for a guide).
    pub length: f64,
}

/// One joint group of the chain: where its coordinates start, what it is, which element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Block {
    /// Index of the block's first coordinate.
    pub start: usize,
    /// The joint type.
    pub kind: BlockKind,
    /// The element (0-based) the block belongs to.
    pub element: usize,
}

impl Block {
    /// The number of coordinates.
    pub fn dim(&self) -> usize {
        self.kind.dim()
    }
}

/// A rotation and a position: the pose of a frame in the base frame (`Default`: B itself).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Columns are the frame's axes in the base frame.
    pub rotation: Matrix3<f64>,
    /// The frame's origin in the base frame \[m\].
    pub position: Vector3<f64>,
}

impl Default for Frame {
    fn default() -> Self {
        Self {
            rotation: Matrix3::identity(),
            position: Vector3::zeros(),
        }
    }
}

impl Frame {
    /// A distance between two frames: |p_a − p_b|/`length` plus the angle of R_aᵀR_b \[rad\].
    pub fn distance(&self, other: &Frame, length: f64) -> f64 {
        let r = self.rotation.transpose() * other.rotation;
        let cos = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
        (self.position - other.position).norm() / length + cos.acos()
    }

    /// The frame as an isometry (base_from_frame).
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.position),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.rotation)),
        )
    }
}

/// The chain evaluated at one configuration q: joint frames, current joint twists ξ′ (the
/// columns of the spatial Jacobian, eq. 16), tip pose and centreline. `Default` is empty,
/// to be filled by [`Chain::forward_into`].
#[derive(Clone, Debug, Default)]
pub struct Kinematics {
    /// ξ′_k for every coordinate, in the base frame: the tip's spatial velocity per unit q̇_k.
    pub columns: Vec<Vector6<f64>>,
    /// The joint groups in chain order.
    pub blocks: Vec<Block>,
    /// Per element: the frame at the element's centre before its rotation (the frame G_i in
    /// which its joints act); its origin is also where the element's weight is lumped.
    pub joint_frames: Vec<Frame>,
    /// Per element: the rotation vector φ of its rotation joint (θ e_y for a revolute).
    pub rotation_vectors: Vec<Vector3<f64>>,
    /// The tip frame T (base_from_tip).
    pub tip: Frame,
    /// The centreline at the element boundaries, base first, tip last (n + 1 points).
    pub shape: Vec<Vector3<f64>>,
}

impl Chain {
    /// A chain of `segments` elements over the rod's full length.
    pub fn new(rod: Rod, model: ElementModel, segments: usize) -> Self {
        Self {
            rod,
            model,
            segments,
            length: rod.length,
        }
    }

    /// δ = l/n \[m\].
    pub fn segment_length(&self) -> f64 {
        self.length / self.segments as f64
    }

    /// N, the number of joint coordinates.
    pub fn num_coordinates(&self) -> usize {
        self.segments * self.model.dofs()
    }

    /// The joint groups in chain order.
    pub fn blocks(&self) -> Vec<Block> {
        let mut out = Vec::with_capacity(self.segments * self.model.blocks().len());
        self.blocks_into(&mut out);
        out
    }

    /// [`Chain::blocks`] into `out`, reusing its storage.
    pub fn blocks_into(&self, out: &mut Vec<Block>) {
        out.clear();
        let mut start = 0;
        for element in 0..self.segments {
            for &kind in self.model.blocks() {
                out.push(Block {
                    start,
                    kind,
                    element,
                });
                start += kind.dim();
            }
        }
    }

    /// The joint stiffnesses K_θ (diagonal) and their derivatives ∂K_θ/∂l.
    ///
    /// Rotations: EI_xx/δ, EI_yy/δ, GJ/δ (the inverse principal compliances, design §3).
    /// Strains ε = u/δ of a prismatic joint with compliance λ(δ): k = δ²/λ, with
    /// λ_x = δ³/(12EI_yy) + δ/(κGA), λ_y = δ³/(12EI_xx) + δ/(κGA), λ_z = δ/(EA).
    pub fn stiffness(&self) -> (DVector<f64>, DVector<f64>) {
        let n = self.num_coordinates();
        let (mut k, mut dk) = (DVector::zeros(n), DVector::zeros(n));
        self.stiffness_into(&mut k, &mut dk);
        (k, dk)
    }

    /// [`Chain::stiffness`] into `k` and `dk` (resized to N if needed).
    pub fn stiffness_into(&self, k: &mut DVector<f64>, dk: &mut DVector<f64>) {
        let n = self.num_coordinates();
        if k.len() != n {
            *k = DVector::zeros(n);
        }
        if dk.len() != n {
            *dk = DVector::zeros(n);
        }
        let delta = self.segment_length();
        let dl = 1.0 / self.segments as f64; // ∂δ/∂l
        let rod = &self.rod;
        let rot = [
            rod.bending_stiffness_x(),
            rod.bending_stiffness_y(),
            rod.torsional_stiffness(),
        ];
        let ks = rod.shear_stiffness();
        let d = self.model.dofs();
        for element in 0..self.segments {
            let mut start = element * d;
            for &kind in self.model.blocks() {
                let mut set = |i: usize, value: f64, d_ddelta: f64| {
                    k[start + i] = value;
                    dk[start + i] = d_ddelta * dl;
                };
                match kind {
                    BlockKind::RevoluteY => set(0, rot[1] / delta, -rot[1] / (delta * delta)),
                    BlockKind::Spherical => {
                        for (i, s) in rot.iter().enumerate() {
                            set(i, s / delta, -s / (delta * delta));
                        }
                    }
                    BlockKind::Prismatic(axes) => {
                        for (i, &axis) in axes.iter().enumerate() {
                            match axis {
                                2 => set(i, rod.axial_stiffness() * delta, rod.axial_stiffness()),
                                _ => {
                                    // k = δ/(aδ² + b), a = 1/(12 EI), b = 1/(κGA);
                                    // dk/dδ = (b − aδ²)/(aδ² + b)².
                                    let ei = if axis == 0 { rot[1] } else { rot[0] };
                                    let (a, b) = (1.0 / (12.0 * ei), 1.0 / ks);
                                    let den = a * delta * delta + b;
                                    set(i, delta / den, (b - a * delta * delta) / (den * den));
                                }
                            }
                        }
                    }
                }
                start += kind.dim();
            }
        }
    }

    /// Forward kinematics at q (eqs. 14–16): each element is a δ/2 step along z, its
    /// rotation exp(φ̂) about the element centre, its strains as a translation δε in the
    /// rotated frame, and another δ/2 step.
    pub fn forward(&self, q: &DVector<f64>) -> Kinematics {
        let mut out = Kinematics::default();
        self.forward_into(q, &mut out);
        out
    }

    /// [`Chain::forward`] into `out`, reusing its storage (no allocation once it has the
    /// chain's size).
    pub fn forward_into(&self, q: &DVector<f64>, out: &mut Kinematics) {
        let n = self.segments;
        let delta = self.segment_length();
        // R (0, 0, δ/2) is R's third column times δ/2
        let half = 0.5 * delta;
        let Kinematics {
            columns,
            blocks,
            joint_frames,
            rotation_vectors,
            tip,
            shape,
        } = out;
        self.blocks_into(blocks);
        columns.clear();
        columns.resize(self.num_coordinates(), Vector6::zeros());
        joint_frames.clear();
        rotation_vectors.clear();
        shape.clear();
        let (mut r, mut p) = (Matrix3::identity(), Vector3::zeros());
        // a planar chain's rotations are all about y: R = R_y(Σθ), built from the running
        // angle (no Rodrigues, no matrix product)
        let mut angle = 0.0;
        let mut block_iter = blocks.iter().peekable();
        for element in 0..n {
            shape.push(p);
            p += r.column(2) * half;
            joint_frames.push(Frame {
                rotation: r,
                position: p,
            });
            let mut phi = Vector3::zeros();
            while let Some(block) = block_iter.next_if(|b| b.element == element) {
                let s = block.start;
                match block.kind {
                    BlockKind::RevoluteY => {
                        phi = Vector3::new(0.0, q[s], 0.0);
                        let w = r.column(1).into_owned();
                        columns[s] = crate::math::se3::stack(&w, &p.cross(&w));
                        angle += q[s];
                        let (sin, cos) = angle.sin_cos();
                        r = Matrix3::new(cos, 0.0, sin, 0.0, 1.0, 0.0, -sin, 0.0, cos);
                    }
                    BlockKind::Spherical => {
                        phi = Vector3::new(q[s], q[s + 1], q[s + 2]);
                        // ω′_c = R_G J_l(φ) e_c; v′_c = p_G × ω′_c.
                        let (rot, jl) = so3::exp_and_left_jacobian(&phi);
                        let w = r * jl;
                        for c in 0..3 {
                            let wc = w.column(c).into_owned();
                            columns[s + c] = crate::math::se3::stack(&wc, &p.cross(&wc));
                        }
                        r *= rot;
                    }
                    BlockKind::Prismatic(axes) => {
                        let mut u = Vector3::zeros();
                        for (i, &axis) in axes.iter().enumerate() {
                            let d = r.column(axis) * delta;
                            columns[s + i] = crate::math::se3::stack(&Vector3::zeros(), &d);
                            u += d * q[s + i];
                        }
                        p += u;
                    }
                }
            }
            rotation_vectors.push(phi);
            p += r.column(2) * half;
        }
        shape.push(p);
        *tip = Frame {
            rotation: r,
            position: p,
        };
    }
}
