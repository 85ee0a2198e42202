//! Cross-sections, materials and the rod they make.

use std::f64::consts::PI;

/// Cross-section properties in the section's principal axes (x, y; the rod runs along z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// A \[m²\], the area.
    pub area: f64,
    /// I_xx \[m⁴\], the second moment of area about x (bending about x, deflection along y).
    pub ixx: f64,
    /// I_yy \[m⁴\], the second moment of area about y (bending about y, deflection along x).
    pub iyy: f64,
    /// I_zz = J \[m⁴\], the torsion constant about z.
    pub izz: f64,
    /// κ, Timoshenko's shear coefficient (used only by models with shear joints).
    pub shear_coefficient: f64,
}

impl Section {
    /// A solid circle of radius r: A = πr², I_xx = I_yy = πr⁴/4, J = πr⁴/2, κ = 0.9.
    pub fn circle(radius: f64) -> Self {
        let r2 = radius * radius;
        Self {
            area: PI * r2,
            ixx: PI * r2 * r2 / 4.0,
            iyy: PI * r2 * r2 / 4.0,
            izz: PI * r2 * r2 / 2.0,
            shear_coefficient: 0.9,
        }
    }
    /// A general section from its area, principal second moments and torsion constant (κ = 5/6).
    pub fn general(area: f64, ixx: f64, iyy: f64, izz: f64) -> Self {
        Self {
            area,
            ixx,
            iyy,
            izz,
            shear_coefficient: 5.0 / 6.0,
        }
    }
}

/// An isotropic linear-elastic material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// E \[Pa\], Young's modulus.
    pub youngs_modulus: f64,
    /// G \[Pa\], the shear modulus.
    pub shear_modulus: f64,
    /// ρ \[kg/m³\], the density (only used with gravity).
    pub density: f64,
}

impl Material {
    /// Structural steel: E = 200 GPa, G = 80 GPa, ρ = 7850 kg/m³.
    pub const STEEL: Material = Material {
        youngs_modulus: 200e9,
        shear_modulus: 80e9,
        density: 7850.0,
    };
    /// Aluminium alloy: E = 70 GPa, G = 26 GPa, ρ = 2700 kg/m³.
    pub const ALUMINIUM: Material = Material {
        youngs_modulus: 70e9,
        shear_modulus: 26e9,
        density: 2700.0,
    };
    /// The glass-fibre rod of Chen, Zhang & Wang's experiments: E = 56 GPa, G = 21.5 GPa
    /// (CZ18 Table 1); ρ = 1900 kg/m³, a typical glass-fibre composite (the paper gives none).
    pub const GLASS_FIBRE: Material = Material {
        youngs_modulus: 56e9,
        shear_modulus: 21.5e9,
        density: 1900.0,
    };
}

/// A straight uniform rod: length, section and material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rod {
    /// L \[m\], the undeformed length (for a guide: the total length beyond which nothing is elastic).
    pub length: f64,
    /// The cross-section.
    pub section: Section,
    /// The material.
    pub material: Material,
}

impl Rod {
    /// A rod of this length \[m\], section and material.
    pub fn new(length: f64, section: Section, material: Material) -> Self {
        Self {
            length,
            section,
            material,
        }
    }
    /// E·I_xx \[N·m²\].
    pub fn bending_stiffness_x(&self) -> f64 {
        self.material.youngs_modulus * self.section.ixx
    }
    /// E·I_yy \[N·m²\].
    pub fn bending_stiffness_y(&self) -> f64 {
        self.material.youngs_modulus * self.section.iyy
    }
    /// G·J \[N·m²\].
    pub fn torsional_stiffness(&self) -> f64 {
        self.material.shear_modulus * self.section.izz
    }
    /// E·A \[N\].
    pub fn axial_stiffness(&self) -> f64 {
        self.material.youngs_modulus * self.section.area
    }
    /// κ·G·A \[N\].
    pub fn shear_stiffness(&self) -> f64 {
        self.section.shear_coefficient * self.material.shear_modulus * self.section.area
    }
    /// ρ·A \[kg/m\], the mass per unit length.
    pub fn mass_per_length(&self) -> f64 {
        self.material.density * self.section.area
    }
}
