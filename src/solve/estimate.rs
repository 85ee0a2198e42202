//! What a result's error is measured on: the position the `tolerance` bounds by default,
//! and every other quantity a user reads, the tip rotation and the end wrenches
//! (issue 22), each from the same sequence of results at n, 2n, … that
//! [`super::resolution`] measures.
//!
//! | symbol | identifier |
//! |---|---|
//! | d_Q(a, b), the difference of quantity Q between two results | `Quantity::distance` |
//! | e_Q, Q's estimated error | [`Estimates`] |
//!
//! - **Position** (over L): the tip point's distance; where the tip position is prescribed,
//!   the next thing a user reads: for a guide the free end beyond it, for a pose or a pin the
//!   largest distance of the centreline points the two results share.
//! - **Rotation** \[rad\]: the angle of R_aᵀR_b between the two tip frames, |log(R_aᵀR_b)|.
//! - **Force, moment** (relative): at each end, |f_a − f_b|/s_f and |m_a − m_b|/s_m, with
//!   the scales those of that end's wrench in b, s_f = max(|f|, |m|/L) and
//!   s_m = max(|m|, L|f|): a relative error of the force where it carries the wrench, and
//!   of the wrench's size where the force vanishes (a pure moment). Zero where both are
//!   exact (a tip load's own wrench; an unloaded end).
//!
//! Each obeys the same even expansion in the element length as the position (every element
//! is symmetric about its centre, `solve::richardson`), so Richardson's rule estimates each
//! alike: e_Q(c) = d_Q(b, c)/(2ᵖ − 1).

use nalgebra::{Isometry3, Point3};

use super::problem::TipCondition;
use super::report::Solution;
use super::richardson::Extrapolated;
use crate::math::{so3, Wrench};

/// What a `tolerance` bounds ([`super::solve_to_tolerance_on`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ToleranceOn {
    /// The position (over L): the tip's, or where it is prescribed the free end's or the
    /// centreline's ([`Estimates::position`]). The default.
    #[default]
    Position,
    /// The tip frame's rotation \[rad\] ([`Estimates::rotation`]).
    Rotation,
    /// The end forces, relative: the larger of [`Estimates::tip_force`] and
    /// [`Estimates::base_force`].
    Force,
    /// The end moments, relative: the larger of [`Estimates::tip_moment`] and
    /// [`Estimates::base_moment`].
    Moment,
}

impl ToleranceOn {
    /// Every choice, by its case-format name.
    pub const ALL: [(&'static str, ToleranceOn); 4] = [
        ("position", ToleranceOn::Position),
        ("rotation", ToleranceOn::Rotation),
        ("force", ToleranceOn::Force),
        ("moment", ToleranceOn::Moment),
    ];

    /// The case-format name (`tolerance_on`).
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, on)| *on == self)
            .map_or("position", |(name, _)| name)
    }

    /// The choice of a case-format name, `None` if it names none.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, on)| *on)
    }

    /// The quantities whose largest estimate this bounds.
    pub(crate) fn quantities(self) -> &'static [Quantity] {
        match self {
            ToleranceOn::Position => &[Quantity::Position],
            ToleranceOn::Rotation => &[Quantity::Rotation],
            ToleranceOn::Force => &[Quantity::TipForce, Quantity::BaseForce],
            ToleranceOn::Moment => &[Quantity::TipMoment, Quantity::BaseMoment],
        }
    }
}

/// The estimated errors of one result, each from the same results at several n (see the
/// module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Estimates {
    /// The position's, as a fraction of the length: the tip's, or where it is prescribed
    /// the free end's (guide) or the centreline's largest (pose, pin). Equal to
    /// [`super::Resolution::estimated_error`].
    pub position: f64,
    /// The tip frame's rotation's \[rad\].
    pub rotation: f64,
    /// The tip force's, relative.
    pub tip_force: f64,
    /// The tip moment's, relative.
    pub tip_moment: f64,
    /// The base force's, relative.
    pub base_force: f64,
    /// The base moment's, relative.
    pub base_moment: f64,
}

impl Estimates {
    /// The estimate `on` names (the largest of its quantities').
    pub fn of(&self, on: ToleranceOn) -> f64 {
        on.quantities()
            .iter()
            .map(|q| self.get(*q))
            .fold(0.0, f64::max)
    }

    pub(crate) fn get(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Position => self.position,
            Quantity::Rotation => self.rotation,
            Quantity::TipForce => self.tip_force,
            Quantity::TipMoment => self.tip_moment,
            Quantity::BaseForce => self.base_force,
            Quantity::BaseMoment => self.base_moment,
        }
    }

    pub(crate) fn set(&mut self, q: Quantity, value: f64) {
        match q {
            Quantity::Position => self.position = value,
            Quantity::Rotation => self.rotation = value,
            Quantity::TipForce => self.tip_force = value,
            Quantity::TipMoment => self.tip_moment = value,
            Quantity::BaseForce => self.base_force = value,
            Quantity::BaseMoment => self.base_moment = value,
        }
    }

    /// Whether every estimate is finite.
    pub fn is_finite(&self) -> bool {
        Quantity::ALL.iter().all(|q| self.get(*q).is_finite())
    }
}

/// One quantity a user reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Quantity {
    Position,
    Rotation,
    TipForce,
    TipMoment,
    BaseForce,
    BaseMoment,
}

impl Quantity {
    pub(crate) const ALL: [Quantity; 6] = [
        Quantity::Position,
        Quantity::Rotation,
        Quantity::TipForce,
        Quantity::TipMoment,
        Quantity::BaseForce,
        Quantity::BaseMoment,
    ];

    /// d_Q(a, b) (see the module documentation); `length` is L.
    pub(crate) fn distance(self, measure: Measure, a: &Sample, b: &Sample, length: f64) -> f64 {
        let relative = |x: f64, scale: f64| {
            if x == 0.0 {
                0.0
            } else {
                x / scale.max(f64::MIN_POSITIVE)
            }
        };
        let force = |wa: &Wrench, wb: &Wrench| {
            relative(
                (wa.force - wb.force).norm(),
                wb.force.norm().max(wb.moment.norm() / length),
            )
        };
        let moment = |wa: &Wrench, wb: &Wrench| {
            relative(
                (wa.moment - wb.moment).norm(),
                wb.moment.norm().max(wb.force.norm() * length),
            )
        };
        match self {
            Quantity::Position => measure.distance(a, b) / length,
            Quantity::Rotation => {
                so3::log(&(a.tip.rotation.inverse() * b.tip.rotation).to_rotation_matrix()).norm()
            }
            Quantity::TipForce => force(&a.tip_wrench, &b.tip_wrench),
            Quantity::TipMoment => moment(&a.tip_wrench, &b.tip_wrench),
            Quantity::BaseForce => force(&a.base_wrench, &b.base_wrench),
            Quantity::BaseMoment => moment(&a.base_wrench, &b.base_wrench),
        }
    }
}

/// What a result's quantities are read from: a plain solution or an extrapolated pair.
pub(crate) struct Sample<'a> {
    shape: &'a [Point3<f64>],
    end: Option<Point3<f64>>,
    tip: Isometry3<f64>,
    tip_wrench: Wrench,
    base_wrench: Wrench,
}

impl<'a> Sample<'a> {
    pub(crate) fn plain(s: &'a Solution) -> Self {
        Self {
            shape: &s.shape,
            end: s.end.map(|e| Point3::from(e.translation.vector)),
            tip: s.tip,
            tip_wrench: s.tip_wrench,
            base_wrench: s.base_wrench,
        }
    }

    pub(crate) fn richardson(r: &'a Extrapolated) -> Self {
        Self {
            shape: &r.shape,
            end: r.end.map(|e| Point3::from(e.translation.vector)),
            tip: r.tip,
            tip_wrench: r.tip_wrench,
            base_wrench: r.base_wrench,
        }
    }
}

/// What a result's position error is measured on (see the module documentation).
#[derive(Clone, Copy)]
pub(crate) enum Measure {
    /// The tip position (a tip load).
    Tip,
    /// The free end beyond a guide.
    End,
    /// The centreline points two results share (a pose or a pin).
    Centreline,
}

impl Measure {
    pub(crate) fn of(tip: &TipCondition) -> Self {
        match tip {
            TipCondition::Load { .. } => Measure::Tip,
            TipCondition::Guide { .. } => Measure::End,
            TipCondition::Pose(_) | TipCondition::TurnedPose { .. } | TipCondition::Pin(_) => {
                Measure::Centreline
            }
        }
    }

    /// d(a, b) \[m\]. Two centrelines of n_a and n_b elements share the g + 1 points at the
    /// multiples of 1/g of the length, g = gcd(n_a, n_b).
    fn distance(self, a: &Sample, b: &Sample) -> f64 {
        let last = |p: &Sample| p.shape[p.shape.len() - 1];
        match self {
            Measure::Tip => (last(a) - last(b)).norm(),
            Measure::End => match (a.end, b.end) {
                (Some(p), Some(q)) => (p - q).norm(),
                _ => (last(a) - last(b)).norm(),
            },
            Measure::Centreline => {
                let (na, nb) = (a.shape.len() - 1, b.shape.len() - 1);
                let g = gcd(na, nb).max(1);
                (0..=g)
                    .map(|i| (a.shape[i * na / g] - b.shape[i * nb / g]).norm())
                    .fold(0.0, f64::max)
            }
        }
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
