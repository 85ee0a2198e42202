//! The energy of a state, and a planar system's spatial twin (to judge it in 3-D).

use nalgebra::DVector;

use super::super::energy::potential_energy;
use super::super::loads::Loads;
use super::super::report::State;
use super::super::setup::planar_target;
use super::{Kind, System, Target};
use crate::rod::ElementModel;

impl System {
    /// The potential energy of x under the problem's own loads: elastic energy minus the
    /// work of the dead tip loads (load problems) and of the weight. A held tip's reaction
    /// is left out: every state that holds the tip does the same work against it.
    pub(crate) fn energy(&self, x: &State) -> f64 {
        let chain = self.chain(x.length);
        let (stiffness, _) = chain.stiffness();
        let kin = chain.forward(&x.q);
        let loads = match self.kind {
            super::Kind::Load => self.loads,
            _ => Loads {
                gravity: self.loads.gravity,
                mass_per_length: self.loads.mass_per_length,
                ..Loads::default()
            },
        };
        potential_energy(&chain, &kin, &stiffness, &x.q, &loads)
    }

    /// How far x's tip is from a held tip's target: the distance over L plus the angle of
    /// R_tᵀR \[rad\] (the position alone for a pin); 0 for a free tip.
    pub(crate) fn tip_error(&self, x: &State) -> f64 {
        let tip = self.chain(x.length).forward(&x.q).tip;
        match self.kind {
            Kind::Pose(t) | Kind::Guide { target: t, .. } => {
                let target = crate::rod::chain::Frame {
                    rotation: t.rotation,
                    position: t.position,
                };
                tip.distance(&target, self.rod.length)
            }
            Kind::Pin(p) => (tip.position - p).norm() / self.rod.length,
            Kind::Load => 0.0,
        }
    }

    /// For a thin or thin-extensible system whose loads and target stay in B's x–z plane
    /// (to 1e-12 relative), the same rod and boundary with the planar model of the same
    /// extensibility: its equilibria are the spatial system's in-plane ones, found at a
    /// fraction of the cost and without a spatial iteration breaking the symmetry on the way.
    pub(crate) fn planar_twin(&self) -> Option<System> {
        let model = match self.model {
            ElementModel::Thin => ElementModel::Planar,
            ElementModel::ThinExtensible => ElementModel::PlanarExtensible,
            _ => return None,
        };
        self.in_plane_kind().map(|kind| {
            let mut loads = self.loads;
            loads.tip_force.y = 0.0;
            loads.tip_couple.x = 0.0;
            loads.tip_couple.z = 0.0;
            loads.gravity.y = 0.0;
            System {
                model,
                kind,
                loads,
                ..self.clone()
            }
        })
    }

    /// Whether a spatial system's loads and target stay in B's x–z plane (to 1e-12
    /// relative), so that its in-plane equilibria can be sought within the plane.
    pub(crate) fn is_in_plane(&self) -> bool {
        !self.model.is_planar() && self.in_plane_kind().is_some()
    }

    /// The tip condition projected into the plane, if the system stays in it.
    fn in_plane_kind(&self) -> Option<Kind> {
        let tol = 1e-12;
        let small = |x: f64, scale: f64| x.abs() <= tol * scale.max(f64::MIN_POSITIVE);
        let l = &self.loads;
        let loads_planar = small(l.tip_force.y, l.tip_force.norm())
            && small(l.tip_couple.x, l.tip_couple.norm())
            && small(l.tip_couple.z, l.tip_couple.norm())
            && l.follower.force == nalgebra::Vector3::zeros()
            && l.follower.moment == nalgebra::Vector3::zeros()
            && small(l.gravity.y, l.gravity.norm());
        let target_planar = |t: &Target| {
            let r = &t.rotation;
            small(t.position.y, self.rod.length)
                && small(r[(0, 1)], 1.0)
                && small(r[(1, 0)], 1.0)
                && small(r[(1, 2)], 1.0)
                && small(r[(2, 1)], 1.0)
                && t.rotation_vector
                    .is_none_or(|phi| small(phi.x, phi.norm()) && small(phi.z, phi.norm()))
        };
        let kind = match self.kind {
            Kind::Load => Kind::Load,
            Kind::Pose(t) if target_planar(&t) => Kind::Pose(planar_target(&t)),
            Kind::Guide {
                target: t,
                total_length,
            } if target_planar(&t) => Kind::Guide {
                target: planar_target(&t),
                total_length,
            },
            Kind::Pin(p) if small(p.y, self.rod.length) => {
                Kind::Pin(nalgebra::Vector3::new(p.x, 0.0, p.z))
            }
            _ => return None,
        };
        loads_planar.then_some(kind)
    }

    /// For a planar system, the same rod and boundary with the spatial model that adds
    /// bending about x and torsion to each element (`thin`, or `thin-extensible` for
    /// `planar-extensible`), and x in it (φ = θ e_y); `None` for a spatial system.
    pub(crate) fn spatial_equivalent(&self, x: &State) -> Option<(System, State)> {
        let model = match self.model {
            ElementModel::Planar => ElementModel::Thin,
            ElementModel::PlanarExtensible => ElementModel::ThinExtensible,
            _ => return None,
        };
        let (d2, d3) = (self.model.dofs(), model.dofs());
        let mut q = DVector::zeros(self.segments * d3);
        for e in 0..self.segments {
            q[e * d3 + 1] = x.q[e * d2];
            if d2 == 2 {
                q[e * d3 + 3] = x.q[e * d2 + 1];
            }
        }
        let system = System {
            model,
            ..self.clone()
        };
        let state = State { q, ..x.clone() };
        Some((system, state))
    }
}
