//! Element models: which elastic joints sit at each element's centre of compliance.
//!
//! Every element has its joints at the segment mid-point, its principal frame {P}
//! (design §3). The rotations are one joint in exponential coordinates φ (energy
//! ½ φᵀ A⁻¹ φ), not the paper's serial x–y–z revolutes, which would make the chain only
//! first-order accurate once bending and twist mix. Translations (shear along x, y and
//! extension along z) follow as prismatic joints in the rotated frame, with coordinates
//! ε = u/δ (strains), so that a chain of length l is the l-scaled copy of the unit chain.

use std::fmt;

/// The joints of one element, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementModel {
    /// One revolute joint about y: bending in the x–z plane only.
    Planar,
    /// Planar bending plus extension along z (for a planar rod whose tip position is held).
    PlanarExtensible,
    /// A spherical joint: bending about x and y, torsion about z.
    Thin,
    /// Thin plus extension along z (for a spatial rod whose tip position is held).
    ThinExtensible,
    /// Bending ×2, torsion, shear ×2 (Euler–Bernoulli δ³/12EI plus Timoshenko δ/κGA) and extension.
    Full,
}

/// The joint groups ("blocks") that an element contributes to the Newton matrix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BlockKind {
    /// A revolute joint about the element's y axis (one coordinate θ \[rad\]).
    RevoluteY,
    /// A spherical joint in exponential coordinates φ ∈ ℝ³ \[rad\].
    Spherical,
    /// Prismatic joints along the listed axes of the rotated element frame (strains ε).
    Prismatic(&'static [usize]),
}

impl BlockKind {
    /// The number of coordinates of the block.
    pub fn dim(&self) -> usize {
        match self {
            BlockKind::RevoluteY => 1,
            BlockKind::Spherical => 3,
            BlockKind::Prismatic(axes) => axes.len(),
        }
    }
}

impl ElementModel {
    /// The blocks of one element, proximal first.
    pub fn blocks(&self) -> &'static [BlockKind] {
        match self {
            ElementModel::Planar => &[BlockKind::RevoluteY],
            ElementModel::PlanarExtensible => &[BlockKind::RevoluteY, BlockKind::Prismatic(&[2])],
            ElementModel::Thin => &[BlockKind::Spherical],
            ElementModel::ThinExtensible => &[BlockKind::Spherical, BlockKind::Prismatic(&[2])],
            ElementModel::Full => &[BlockKind::Spherical, BlockKind::Prismatic(&[0, 1, 2])],
        }
    }
    /// Coordinates per element.
    pub fn dofs(&self) -> usize {
        self.blocks().iter().map(BlockKind::dim).sum()
    }
    /// Whether the model stays in the x–z plane.
    pub fn is_planar(&self) -> bool {
        matches!(self, ElementModel::Planar | ElementModel::PlanarExtensible)
    }
    /// Whether the element can stretch along its axis.
    pub fn is_extensible(&self) -> bool {
        !matches!(self, ElementModel::Planar | ElementModel::Thin)
    }
    /// The least model a rod needs (the one rule of `auto`, in the case format, the URDF
    /// extension and the rapier layer alike): planar when the rod stays in its base's x–z
    /// plane, spatial otherwise; with extension along the rod when its tip position is held
    /// (a clamp or pin: an inextensible straight rod cannot move its tip along its axis, so
    /// the held tip would be singular there; a guide has its free length instead)
    /// \[docs/design.md §3\].
    pub fn least(planar: bool, tip_position_held: bool) -> Self {
        match (planar, tip_position_held) {
            (true, false) => ElementModel::Planar,
            (true, true) => ElementModel::PlanarExtensible,
            (false, false) => ElementModel::Thin,
            (false, true) => ElementModel::ThinExtensible,
        }
    }
    /// The name used by the case format.
    pub fn name(&self) -> &'static str {
        match self {
            ElementModel::Planar => "planar",
            ElementModel::PlanarExtensible => "planar-extensible",
            ElementModel::Thin => "thin",
            ElementModel::ThinExtensible => "thin-extensible",
            ElementModel::Full => "full",
        }
    }
    /// The model of a name given by [`ElementModel::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Self::Planar,
            Self::PlanarExtensible,
            Self::Thin,
            Self::ThinExtensible,
            Self::Full,
        ]
        .into_iter()
        .find(|m| m.name() == name)
    }
}

impl fmt::Display for ElementModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
