//! The tripod (`urdf/tripod.urdf`) as a running scene, and its platform's equilibrium
//! computed independently: the three rods by shooting (Reissner's extensible rod of the
//! `rodchain-reference` crate) with the platform's force and moment balance, solved together
//! by Newton on the rods' 18 base unknowns.
//!
//! Frames: W the world; B_i rod i's base frame on its carriage; P the platform's frame (its
//! tip circle's centre, world-aligned at load); T_i rod i's tip frame, P_from_T_i fixed.
#![allow(
    dead_code,
    reason = "shared by the example and the test; each uses part"
)]

use std::path::Path;

use nalgebra::{DVector, Isometry3, Point3, Vector3};
use rapier3d::prelude::PhysicsWorld;
use rodchain::rapier::convert::{pose_to_na, vector_to_na};
use rodchain::rapier::{LinkTip, Rods, StepReport};
use rodchain::urdf::{load, UrdfLoadOptions, UrdfScene};
use rodchain_reference::kirchhoff;

use super::shooting::{newton, pose_error, ShotRod, COARSE_STEPS, FINE_STEPS};

/// The scene file, relative to the crate's root.
pub const FILE: &str = "urdf/tripod.urdf";
/// The carriages' joints.
pub const LIFTS: [&str; 3] = ["lift1", "lift2", "lift3"];
/// The rods.
pub const RODS: [&str; 3] = ["rod1", "rod2", "rod3"];

/// The tripod in a world.
pub struct Tripod {
    /// The rapier world.
    pub world: PhysicsWorld,
    /// The rods.
    pub rods: Rods,
    /// What the loader handed back.
    pub scene: UrdfScene,
}

impl Tripod {
    /// Loads the shipped file into `world`.
    pub fn load(world: PhysicsWorld) -> Result<Self, String> {
        Self::load_with(world, true)
    }

    /// Loads the shipped file into `world`, with the rods' mass lumped into their end bodies
    /// or not (`Rods::lump_mass`).
    pub fn load_with(mut world: PhysicsWorld, lump_mass: bool) -> Result<Self, String> {
        Self::load_text_with(&mut world, None, lump_mass).map(|(rods, scene)| Self {
            world,
            rods,
            scene,
        })
    }

    /// Loads `text` (or the shipped file) into `world`.
    pub fn load_text(
        world: &mut PhysicsWorld,
        text: Option<&str>,
    ) -> Result<(Rods, UrdfScene), String> {
        Self::load_text_with(world, text, true)
    }

    /// [`Tripod::load_text`], with the rods' mass lumped or not.
    pub fn load_text_with(
        world: &mut PhysicsWorld,
        text: Option<&str>,
        lump_mass: bool,
    ) -> Result<(Rods, UrdfScene), String> {
        let mut rods = Rods::new();
        rods.lump_mass = lump_mass;
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(FILE);
        let scene = match text {
            None => load(&path, world, &mut rods, &UrdfLoadOptions::default()),
            Some(t) => {
                rodchain::urdf::load_str(t, FILE, world, &mut rods, &UrdfLoadOptions::default())
            }
        }
        .map_err(|e| e.to_string())?;
        Ok((rods, scene))
    }

    /// Sets the carriages' targets \[m\] and steps the world.
    pub fn step(&mut self, targets: &[f64; 3]) -> Result<StepReport, String> {
        for (joint, t) in LIFTS.iter().zip(targets) {
            self.scene
                .set_joint_target(&mut self.world, joint, *t)
                .map_err(|e| e.to_string())?;
        }
        Ok(self.rods.step(&mut self.world))
    }

    /// W_from_P, the platform's frame as rapier has it.
    pub fn platform(&self) -> Isometry3<f64> {
        pose_to_na(self.world.bodies[self.scene.links["platform"]].position())
    }

    /// The carriages' positions \[m\] along their rails.
    pub fn lifts(&self) -> [f64; 3] {
        LIFTS.map(|j| {
            self.scene
                .joint_position(&self.world, j)
                .unwrap_or(f64::NAN)
        })
    }

    /// The platform's equilibrium at the carriages' poses rapier has now, computed
    /// independently (see [`Reference`]), from the rods' solutions as the guess.
    pub fn reference(&self) -> Result<(Isometry3<f64>, f64), String> {
        Reference::of(self)?.solve()
    }

    /// The residual of the platform's balance (the rods' reactions and its weight) over its
    /// weight: the settled state's statics.
    pub fn balance(&self) -> f64 {
        // the platform's own mass: rapier's includes the rods' lumped halves, whose weight
        // the rods carry
        let (mass, _) = self
            .rods
            .own_mass(&self.world, self.scene.links["platform"])
            .unwrap_or((f64::NAN, nalgebra::Point3::origin()));
        let weight = vector_to_na(self.world.gravity) * mass;
        let force: Vector3<f64> = RODS
            .iter()
            .filter_map(|r| self.rods.by_name(r).and_then(|l| l.tip_reaction()))
            .map(|w| w.force)
            .sum();
        (force + weight).norm() / weight.norm()
    }
}

/// The platform's static equilibrium on three clamped Reissner rods: unknowns, each rod's
/// internal force n(0) and moment m(0) at its base (W axes, over EI/L² and EI/L); equations,
/// rods 2 and 3's tips on the platform where rod 1's tip puts it (12), and the platform's
/// force and moment balance under its weight (6).
pub struct Reference {
    /// The rods, base first.
    pub rods: [ShotRod; 3],
    /// P_from_T_i.
    pub platform_from_tip: [Isometry3<f64>; 3],
    /// The platform's weight \[N\], W axes.
    pub weight: Vector3<f64>,
    /// The platform's centre of mass in P.
    pub com: Point3<f64>,
    /// The guess: the unknowns from the rods' solutions.
    pub guess: DVector<f64>,
}

impl Reference {
    /// The reference problem of the tripod's current state.
    pub fn of(t: &Tripod) -> Result<Self, String> {
        // the platform's own mass and centre of mass (rapier's include the rods' lumped halves,
        // whose weight the rods carry)
        let (platform_mass, platform_com) = t
            .rods
            .own_mass(&t.world, t.scene.links["platform"])
            .ok_or("no platform")?;
        let world_from_platform = t.platform();
        let gravity = vector_to_na(t.world.gravity);
        let mut rods = Vec::new();
        let mut platform_from_tip = Vec::new();
        let mut guess = Vec::new();
        for name in RODS {
            let link = t
                .rods
                .by_name(name)
                .ok_or_else(|| format!("no rod `{name}`"))?;
            let rod = link.desc.rod;
            let kr = kirchhoff::Rod::isotropic(
                rod.length,
                rod.bending_stiffness_x(),
                rod.torsional_stiffness(),
            )
            .and_then(|k| k.with_strains(rod.axial_stiffness(), f64::INFINITY, f64::INFINITY))
            .map_err(|e| e.to_string())?;
            let base = pose_to_na(t.world.bodies[link.desc.base.body].position())
                * link.desc.base.body_from_frame;
            let LinkTip::Clamp(tip) = link.desc.tip else {
                return Err(format!("`{name}`: not a clamp"));
            };
            let shot = ShotRod {
                rod: kr,
                world_from_base: base,
                weight_per_length: gravity * rod.mass_per_length(),
            };
            let s = link
                .solution()
                .ok_or_else(|| format!("`{name}` has no solution"))?;
            guess.extend(shot.unknowns_of(&s.base_wrench.force, &s.base_wrench.moment));
            rods.push(shot);
            platform_from_tip.push(tip.body_from_frame);
        }
        let com = world_from_platform.inverse() * platform_com;
        Ok(Self {
            rods: [rods[0], rods[1], rods[2]],
            platform_from_tip: [
                platform_from_tip[0],
                platform_from_tip[1],
                platform_from_tip[2],
            ],
            weight: gravity * platform_mass,
            com,
            guess: DVector::from_vec(guess),
        })
    }

    /// The residual at `x`, and the platform's pose rod 1 implies.
    pub fn residual(&self, x: &DVector<f64>, fine: bool) -> (DVector<f64>, Isometry3<f64>) {
        let steps = if fine { FINE_STEPS } else { COARSE_STEPS };
        let tips: Vec<_> = self
            .rods
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let (n0, m0) = r.base_of(x, 6 * i);
                r.tip(&n0, &m0, steps, fine)
            })
            .collect();
        let platform = tips[0].pose * self.platform_from_tip[0].inverse();
        let mut out = Vec::with_capacity(18);
        for ((tip, rod), platform_from_tip) in tips
            .iter()
            .zip(&self.rods)
            .zip(&self.platform_from_tip)
            .skip(1)
        {
            out.extend(pose_error(
                &tip.pose,
                &(platform * platform_from_tip),
                rod.rod.length,
            ));
        }
        // the rods apply −n(L), −m(L) to the platform at their tips
        let c = platform * self.com;
        let mut force = self.weight;
        let mut moment = Vector3::zeros();
        for tip in &tips {
            force -= tip.force;
            moment -= tip.moment + (tip.pose.translation.vector - c.coords).cross(&tip.force);
        }
        let (fs, ms) = self.rods[0].scales();
        out.extend((force / fs).iter().chain((moment / ms).iter()));
        (DVector::from_vec(out), platform)
    }

    /// Newton from the guess; the platform's pose W_from_P and the final residual.
    pub fn solve(&self) -> Result<(Isometry3<f64>, f64), String> {
        let (x, r) = newton(
            self.guess.clone(),
            |x, fine| self.residual(x, fine).0,
            1e-11,
        )?;
        Ok((self.residual(&x, true).1, r))
    }
}
