//! The energy of a state, and a planar system's spatial twin (to judge it in 3-D).

use nalgebra::DVector;

use super::super::energy::potential_energy;
use super::super::loads::Loads;
use super::super::report::State;
use super::System;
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
