//! The shape of a cross-section, for its stresses: its [`Section`] properties and, at each
//! recovery point on its boundary, the shear stress per unit torque and per unit shear force.
//!
//! Coordinates (x, y) are in the section's principal axes, the centroid at the origin (the
//! rod runs along z). Shear stresses are the vectors (τ_xz, τ_yz).
//!
//! | shape | A, I_xx, I_yy, J | torsion τ per unit T | τ per unit shear force V_y (V_x alike) |
//! |---|---|---|---|
//! | circle r, tube r_o > r_i | πr², πr⁴/4, πr⁴/2 (tube: differences) | (−y, x)/J, exact | Jourawski: V Q(y)/(I b(y)) in V's direction, 4V/3A (circle) and 4V/3A·(r_o²+r_o r_i+r_i²)/(r_o²+r_i²) (tube) at the neutral axis |
//! | ellipse a (x), b (y) | πab, πab³/4, πa³b/4, πa³b³/(a²+b²) | 2(−y/b², x/a²)/(πab), exact (Prandtl φ ∝ x²/a² + y²/b² − 1) | Jourawski: 4V/3A·(1 − y²/b²) |
//! | rectangle w (x) × h (y) | wh, wh³/12, hw³/12, β a t³ | Saint-Venant's series (below) | Jourawski: 3V/2A·(1 − 4y²/h²) |
//! | general | given | (−y, x)/J (exact only for circles and tubes) | the mean V/A |
//!
//! **The rectangle in torsion** (Saint-Venant; Timoshenko & Goodier, *Theory of
//! Elasticity*, 3rd ed. 1970, §109). With the long side a along u, the short side t along
//! v (|u| ≤ a/2, |v| ≤ t/2) and Gθ′ = T/J, Prandtl's stress function is
//!
//! ```text
//! φ/Gθ′ = t²/4 − v² − (8t²/π³) Σ_{n odd} (−1)^((n−1)/2) n⁻³ cosh(nπu/t)/cosh(nπa/2t) cos(nπv/t)
//! τ_u = ∂φ/∂v,   τ_v = −∂φ/∂u,
//! J = β a t³,    β = 1/3 − (64/π⁵)(t/a) Σ_{n odd} tanh(nπa/2t)/n⁵,
//! τ_max = T/(α a t²) at the middle of the long sides,  α = β/k,  k = 1 − (8/π²) Σ_{n odd} 1/(n² cosh(nπa/2t)).
//! ```
//!
//! Each is summed here (not read from a table): [`saint_venant`].

use std::f64::consts::PI;

use nalgebra::Vector2;

use super::section::Section;

/// A cross-section's shape (lengths in m; x and y its principal axes).
#[derive(Clone, Debug, PartialEq)]
pub enum SectionShape {
    /// A solid circle.
    Circle {
        /// r \[m\].
        radius: f64,
    },
    /// A circular tube.
    Tube {
        /// r_o \[m\].
        outer_radius: f64,
        /// r_i \[m\], 0 ≤ r_i < r_o.
        inner_radius: f64,
    },
    /// A solid rectangle.
    Rectangle {
        /// w \[m\], the side along x.
        width: f64,
        /// h \[m\], the side along y.
        height: f64,
    },
    /// A solid ellipse.
    Ellipse {
        /// a \[m\], the semi-axis along x.
        semi_x: f64,
        /// b \[m\], the semi-axis along y.
        semi_y: f64,
    },
    /// Any section: its properties, and the recovery points (x, y) \[m\] its stresses are
    /// evaluated at.
    General {
        /// A, I_xx, I_yy, J.
        section: Section,
        /// The recovery points.
        points: Vec<[f64; 2]>,
    },
}

/// One recovery point and the shear stresses a unit torque and unit shear forces cause there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecoveryPoint {
    /// (x, y) \[m\].
    pub position: Vector2<f64>,
    /// (τ_xz, τ_yz) per unit torque T \[1/m³\].
    pub torsion: Vector2<f64>,
    /// (τ_xz, τ_yz) per unit shear force V_x \[1/m²\].
    pub shear_x: Vector2<f64>,
    /// (τ_xz, τ_yz) per unit shear force V_y \[1/m²\].
    pub shear_y: Vector2<f64>,
}

/// Points per boundary of a round section (circle, tube, ellipse); the points of the
/// largest bending stress are added for each section's moment.
pub const ROUND_POINTS: usize = 72;
/// Points per side of a rectangle, corners included.
pub const SIDE_POINTS: usize = 9;
/// Odd terms of Saint-Venant's series summed for the stress at a point. Away from the
/// corners the terms fall off exponentially along the long sides and like 1/n² along the
/// short ones; the components along the boundary normal, which converge like 1/n, are set
/// to their exact 0 (and both at a corner, where the stress of a convex corner vanishes).
const SERIES_TERMS: usize = 4_000;

/// Saint-Venant's coefficients of a rectangle of aspect ratio a/t ≥ 1 (long over short
/// side): (β, α) with J = β a t³ and τ_max = T/(α a t²) (module docs). β → α → 1/3 as
/// a/t → ∞ (a thin strip); the square's β = 0.1406, α = 0.208.
pub fn saint_venant(aspect: f64) -> (f64, f64) {
    let r = aspect.max(1.0);
    let (mut beta_sum, mut k_sum) = (0.0, 0.0);
    for i in 0..200 {
        let n = (2 * i + 1) as f64;
        let x = n * PI * r / 2.0;
        beta_sum += x.tanh() / n.powi(5);
        // 1/cosh(x) without overflow
        k_sum += 2.0 * (-x).exp() / (1.0 + (-2.0 * x).exp()) / (n * n);
    }
    let beta = 1.0 / 3.0 - 64.0 / PI.powi(5) / r * beta_sum;
    let k = 1.0 - 8.0 / (PI * PI) * k_sum;
    (beta, beta / k)
}

/// Cowper's shear coefficient of a circular tube with ν = 0.3 (Cowper 1966, J. Appl. Mech.
/// 33, 335): κ = 6(1+ν)(1+m²)²/((7+6ν)(1+m²)² + (20+12ν)m²), m = r_i/r_o.
fn tube_shear_coefficient(m: f64) -> f64 {
    let nu = 0.3;
    let q = (1.0 + m * m).powi(2);
    6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m * m)
}

impl SectionShape {
    /// Whether the shape's dimensions are valid: `Err((parameter, message))` naming the
    /// first that is not.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err((
                    name,
                    format!("must be a positive finite number [m], got {v}"),
                ))
            }
        };
        match self {
            SectionShape::Circle { radius } => positive("radius", *radius),
            SectionShape::Tube {
                outer_radius,
                inner_radius,
            } => {
                positive("outer_radius", *outer_radius)?;
                if !(inner_radius.is_finite()
                    && *inner_radius >= 0.0
                    && inner_radius < outer_radius)
                {
                    return Err((
                        "inner_radius",
                        format!("must be at least 0 and below outer_radius = {outer_radius} m, got {inner_radius}"),
                    ));
                }
                Ok(())
            }
            SectionShape::Rectangle { width, height } => {
                positive("width", *width)?;
                positive("height", *height)
            }
            SectionShape::Ellipse { semi_x, semi_y } => {
                positive("semi_x", *semi_x)?;
                positive("semi_y", *semi_y)
            }
            SectionShape::General { points, .. } => {
                match points.iter().find(|p| !p.iter().all(|c| c.is_finite())) {
                    Some(p) => Err((
                        "points",
                        format!("must be pairs of finite numbers [m], got {p:?}"),
                    )),
                    None => Ok(()),
                }
            }
        }
    }

    /// The section's properties A, I_xx, I_yy, J (table in the module docs) and Timoshenko's
    /// shear coefficient κ: 0.9 for the circle (as [`Section::circle`]) and the ellipse,
    /// Cowper's for the tube (ν = 0.3), 5/6 for the rectangle.
    pub fn section(&self) -> Section {
        match self {
            SectionShape::Circle { radius } => Section::circle(*radius),
            SectionShape::Tube {
                outer_radius: ro,
                inner_radius: ri,
            } => {
                let (ro2, ri2) = (ro * ro, ri * ri);
                let i = PI * (ro2 * ro2 - ri2 * ri2) / 4.0;
                Section {
                    area: PI * (ro2 - ri2),
                    ixx: i,
                    iyy: i,
                    izz: 2.0 * i,
                    shear_coefficient: tube_shear_coefficient(ri / ro),
                }
            }
            SectionShape::Rectangle { width, height } => {
                let (a, t) = (width.max(*height), width.min(*height));
                let (beta, _) = saint_venant(a / t);
                Section {
                    area: width * height,
                    ixx: width * height.powi(3) / 12.0,
                    iyy: height * width.powi(3) / 12.0,
                    izz: beta * a * t.powi(3),
                    shear_coefficient: 5.0 / 6.0,
                }
            }
            SectionShape::Ellipse {
                semi_x: a,
                semi_y: b,
            } => Section {
                area: PI * a * b,
                ixx: PI * a * b.powi(3) / 4.0,
                iyy: PI * a.powi(3) * b / 4.0,
                izz: PI * a.powi(3) * b.powi(3) / (a * a + b * b),
                shear_coefficient: 0.9,
            },
            SectionShape::General { section, .. } => *section,
        }
    }

    /// The radius of the smallest circle about the centroid that holds the shape \[m\]
    /// (a tube's outer radius, an ellipse's larger semi-axis, half a rectangle's diagonal;
    /// for a general section the farthest recovery point, or 2√(I_max/A) without any).
    pub fn outer_radius(&self) -> f64 {
        match self {
            SectionShape::Circle { radius } => *radius,
            SectionShape::Tube { outer_radius, .. } => *outer_radius,
            SectionShape::Rectangle { width, height } => 0.5 * width.hypot(*height),
            SectionShape::Ellipse { semi_x, semi_y } => semi_x.max(*semi_y),
            SectionShape::General { section, points } => {
                let farthest = points.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
                if points.is_empty() {
                    2.0 * (section.ixx.max(section.iyy) / section.area).sqrt()
                } else {
                    farthest
                }
            }
        }
    }

    /// Whether the shape is a circle, tube or ellipse (the boundary x²/a² + y²/b² = 1 on
    /// which the largest bending stress lies at a point found for each moment).
    pub fn round_boundary(&self) -> Option<(f64, f64)> {
        match self {
            SectionShape::Circle { radius } => Some((*radius, *radius)),
            SectionShape::Tube { outer_radius, .. } => Some((*outer_radius, *outer_radius)),
            SectionShape::Ellipse { semi_x, semi_y } => Some((*semi_x, *semi_y)),
            _ => None,
        }
    }

    /// The shear stresses per unit load at the point (x, y) of the boundary (module docs).
    pub fn recovery_point(&self, x: f64, y: f64) -> RecoveryPoint {
        let s = self.section();
        let position = Vector2::new(x, y);
        let jourawski_round = |c: f64, extent: f64, outer_area: f64| {
            // 4V/3A·(1 − c²/R²) of a solid round section of extent R
            4.0 / (3.0 * outer_area) * (1.0 - (c / extent).powi(2)).max(0.0)
        };
        let (torsion, vx, vy) = match self {
            SectionShape::Circle { radius } => (
                Vector2::new(-y, x) / s.izz,
                jourawski_round(x, *radius, s.area),
                jourawski_round(y, *radius, s.area),
            ),
            SectionShape::Tube {
                outer_radius,
                inner_radius,
            } => (
                Vector2::new(-y, x) / s.izz,
                tube_jourawski(x, *outer_radius, *inner_radius, s.iyy),
                tube_jourawski(y, *outer_radius, *inner_radius, s.ixx),
            ),
            SectionShape::Ellipse {
                semi_x: a,
                semi_y: b,
            } => (
                Vector2::new(-y / (b * b), x / (a * a)) * (2.0 / (PI * a * b)),
                jourawski_round(x, *a, s.area),
                jourawski_round(y, *b, s.area),
            ),
            SectionShape::Rectangle { width, height } => (
                rectangle_torsion(*width, *height, x, y) / s.izz,
                1.5 / s.area * (1.0 - (2.0 * x / width).powi(2)).max(0.0),
                1.5 / s.area * (1.0 - (2.0 * y / height).powi(2)).max(0.0),
            ),
            SectionShape::General { .. } => {
                (Vector2::new(-y, x) / s.izz, 1.0 / s.area, 1.0 / s.area)
            }
        };
        RecoveryPoint {
            position,
            torsion,
            shear_x: Vector2::new(vx, 0.0),
            shear_y: Vector2::new(0.0, vy),
        }
    }

    /// The fixed recovery points: [`ROUND_POINTS`] on a round boundary, [`SIDE_POINTS`] on
    /// each side of a rectangle, the given ones of a general section.
    pub fn recovery_points(&self) -> Vec<RecoveryPoint> {
        let points: Vec<(f64, f64)> = match self {
            SectionShape::Rectangle { width, height } => {
                let (hw, hh) = (width / 2.0, height / 2.0);
                let m = SIDE_POINTS - 1;
                let mut out = Vec::with_capacity(4 * m);
                for i in 0..m {
                    let t = -1.0 + 2.0 * i as f64 / m as f64;
                    out.push((t * hw, -hh));
                    out.push((hw, t * hh));
                    out.push((-t * hw, hh));
                    out.push((-hw, -t * hh));
                }
                out
            }
            SectionShape::General { points, .. } => points.iter().map(|p| (p[0], p[1])).collect(),
            _ => {
                let (a, b) = self.round_boundary().unwrap_or((0.0, 0.0));
                (0..ROUND_POINTS)
                    .map(|i| {
                        let t = 2.0 * PI * i as f64 / ROUND_POINTS as f64;
                        (a * t.cos(), b * t.sin())
                    })
                    .collect()
            }
        };
        points
            .into_iter()
            .map(|(x, y)| self.recovery_point(x, y))
            .collect()
    }
}

/// Jourawski's V Q(c)/(I b(c)) per unit V at the chord |c| of a tube, with
/// Q = ⅔[(r_o² − c²)^{3/2} − (r_i² − c²)₊^{3/2}] and b = 2[√(r_o² − c²) − √(r_i² − c²)₊];
/// beyond the bore (|c| ≥ r_i) that is (r_o² − c²)/(3I).
fn tube_jourawski(c: f64, ro: f64, ri: f64, i: f64) -> f64 {
    let o = (ro * ro - c * c).max(0.0);
    if c.abs() >= ri {
        return o / (3.0 * i);
    }
    let inner = ri * ri - c * c;
    let q = 2.0 / 3.0 * (o.powf(1.5) - inner.powf(1.5));
    let b = 2.0 * (o.sqrt() - inner.sqrt());
    q / (i * b)
}

/// J·(τ_xz, τ_yz)/T of a w × h rectangle at (x, y): Saint-Venant's series (module docs),
/// summed along the short side.
fn rectangle_torsion(width: f64, height: f64, x: f64, y: f64) -> Vector2<f64> {
    // local axes (u along the long side a, v along the short side t), turned, not mirrored
    let (a, t, u, v) = if height <= width {
        (width, height, x, y)
    } else {
        (height, width, y, -x)
    };
    let (mut su, mut sv) = (0.0, 0.0);
    for i in 0..SERIES_TERMS {
        let n = (2 * i + 1) as f64;
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        let w = n * PI / t;
        // cosh(wu)/cosh(wa/2) and sinh(wu)/cosh(wa/2), without overflow
        let decay = (w * (u.abs() - a / 2.0)).exp() / (1.0 + (-w * a).exp());
        let (ch, sh) = (
            decay * (1.0 + (-2.0 * w * u.abs()).exp()),
            decay * (1.0 - (-2.0 * w * u.abs()).exp()) * u.signum(),
        );
        let c = sign / (n * n);
        su += c * ch * (w * v).sin();
        sv += c * sh * (w * v).cos();
    }
    let k = 8.0 * t / (PI * PI);
    let on = |c: f64, half: f64| c.abs() >= half * (1.0 - 1e-12);
    let (on_short_side, on_long_side) = (on(u, a / 2.0), on(v, t / 2.0));
    let tu = if on_short_side {
        0.0
    } else {
        -2.0 * v + k * su
    };
    let tv = if on_long_side { 0.0 } else { k * sv };
    if height <= width {
        Vector2::new(tu, tv)
    } else {
        // e_u = e_y, e_v = −e_x
        Vector2::new(-tv, tu)
    }
}
