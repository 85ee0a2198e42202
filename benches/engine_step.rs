//! Per-step cost of rod links in a moving rapier world, beside rapier's own step and beside one
//! forward-kinematics pass of the same chain.
//!
//! Every scene but one keeps moving (a sinusoidal drive of period 2 s), so each measured step
//! is the warm step of a running simulation, not a re-solve of a settled one:
//! - `cantilever_xK_n50`: K = 1, 10, 100 steel cantilevers (n = 50, thin-extensible, implicit
//!   coupling with its tip stiffness), each clamping a 0.1 kg ball to a wall that a kinematic
//!   body moves ±1 cm; `pinned_x1_n50` the same rod pinning its ball;
//! - `settled_cantilever_x1_n50`: the one scene that does not move, a clamped rod between two
//!   kinematic bodies at rest (the settled warm step);
//! - `manipulator_2x_n50`: the paper's manipulator from `urdf/planar_manipulator.urdf` (two
//!   guided planar rods, n = 50), q1 driven 0.4 ± 0.2 rad;
//! - `flexible_arm_n40`: `urdf/flexible_arm.urdf` (one spatial rod, n = 40, between the elbow
//!   and the 0.5 kg payload), shoulder and elbow driven ±0.2 rad.
//!
//! The rods' update is timed on every core (rayon's global pool, with the default `parallel`
//! feature) and, for several rods, on one thread; the speed-up is their ratio in this run.
//!
//! `cargo bench --bench engine_step` measures, then prints the table from this run's medians.

#[path = "support/medians.rs"]
mod medians;

use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{black_box, Criterion};
use nalgebra::DVector;
use rapier3d::prelude::*;
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Chain, ElementModel, Material, Rod, Section};
use rodchain::urdf::{load, UrdfLoadOptions, UrdfScene};

/// The time step of every scene \[s\].
const DT: f64 = 1.0 / 60.0;
/// The drive's period \[s\].
const PERIOD: f64 = 2.0;
/// The cantilever counts.
const COUNTS: [usize; 3] = [1, 10, 100];

/// Sets a scene's motor targets or kinematic poses for time t.
type Drive = Box<dyn FnMut(&mut PhysicsWorld, f64)>;

/// A scene and how it is driven at time t.
struct Scene {
    name: String,
    world: PhysicsWorld,
    rods: Rods,
    drive: Drive,
    t: f64,
    /// n and model of its rods, for the forward-pass comparison.
    chain: (usize, ElementModel),
    count: usize,
}

impl Scene {
    /// One step of the running scene, in `Rods::step`'s order (drive, rods, world step) but
    /// without its substeps: the time of the world step and of the rods' update.
    fn step(&mut self) -> (Duration, Duration) {
        self.step_on(None)
    }

    /// [`Scene::step`], the rods' update run inside `pool` if one is given.
    fn step_on(&mut self, pool: Option<&rayon::ThreadPool>) -> (Duration, Duration) {
        self.t += DT;
        (self.drive)(&mut self.world, self.t);
        let (rods, world) = (&mut self.rods, &mut self.world);
        let start = Instant::now();
        match pool {
            Some(pool) => black_box(pool.install(|| rods.update(world))),
            None => black_box(rods.update(world)),
        };
        let rods = start.elapsed();
        let start = Instant::now();
        self.world.step();
        (start.elapsed(), rods)
    }
}

fn phase(t: f64) -> f64 {
    (2.0 * std::f64::consts::PI * t / PERIOD).sin()
}

/// K cantilevers 0.1 m long (steel, r = 2 mm) along +x from walls that move ±1 cm in z, each
/// clamping (or, with `pin`, pinning) a 0.1 kg ball; the pairs are 0.5 m apart, so that
/// nothing else touches.
fn cantilevers(count: usize) -> Scene {
    held(count, false)
}

/// [`cantilevers`], the tip pinned or clamped.
fn held(count: usize, pin: bool) -> Scene {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = DT as Real;
    let mut rods = Rods::new();
    let mut walls = Vec::new();
    for k in 0..count {
        let y = 0.5 * k as Real;
        let wall_at = move |z: Real| {
            Pose::from_parts(
                Vector::new(-0.1, y, z),
                Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
            )
        };
        let wall =
            world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(wall_at(0.0)));
        let (ball, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, y, 0.0))
                .can_sleep(false),
            ColliderBuilder::ball(0.01).mass(0.1),
        );
        let rod = Rod::new(
            0.1,
            Section::circle(2e-3),
            Material {
                density: 0.0,
                ..Material::STEEL
            },
        );
        let link = if pin {
            RodLinkBuilder::pin(rod, wall, ball)
        } else {
            RodLinkBuilder::clamp(rod, wall, ball)
        };
        rods.insert(&mut world, link.segments(50))
            .expect("a cantilever");
        walls.push((wall, wall_at));
    }
    let drive = move |world: &mut PhysicsWorld, t: f64| {
        for (wall, at) in &walls {
            world.bodies[*wall].set_next_kinematic_position(at((0.01 * phase(t)) as Real));
        }
    };
    let kind = if pin { "pinned" } else { "cantilever" };
    Scene {
        name: format!("{kind}_x{count}_n50"),
        world,
        rods,
        drive: Box::new(drive),
        t: 0.0,
        chain: (50, ElementModel::ThinExtensible),
        count,
    }
}

/// A shipped scene at `simulate`'s settings (32 substeps × 8 sweeps), its motors driven by
/// `drive(scene, world, t)`.
fn shipped(
    name: &str,
    file: &str,
    chain: (usize, ElementModel),
    count: usize,
    drive: impl Fn(&UrdfScene, &mut PhysicsWorld, f64) + 'static,
) -> Scene {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = DT as Real;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(file);
    let scene =
        load(&path, &mut world, &mut rods, &UrdfLoadOptions::default()).expect("a shipped scene");
    for body in world.bodies.iter_mut() {
        body.1.activation_mut().normalized_linear_threshold = -1.0; // never asleep
    }
    Scene {
        name: name.into(),
        world,
        rods,
        drive: Box::new(move |world, t| drive(&scene, world, t)),
        t: 0.0,
        chain,
        count,
    }
}

/// A settled rod: the cantilever of [`cantilevers`] clamped between a wall and a holder that
/// both stay put (kinematic), its tip 1 cm aside and turned 0.2 rad: every warm step
/// confirms the kept equilibrium (one evaluation, its tip stiffness kept).
fn settled() -> Scene {
    let mut world = PhysicsWorld::default();
    world.integration_parameters.dt = DT as Real;
    let mut rods = Rods::new();
    let wall = world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(
        Pose::from_parts(
            Vector::new(-0.1, 0.0, 0.0),
            Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
        ),
    ));
    let holder = world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(
        Pose::from_parts(
            Vector::new(0.0, 0.0, 0.01),
            Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2 - 0.2),
        ),
    ));
    let rod = Rod::new(0.1, Section::circle(2e-3), Material::STEEL);
    rods.insert(
        &mut world,
        RodLinkBuilder::clamp(rod, wall, holder).segments(50),
    )
    .expect("a settled cantilever");
    Scene {
        name: "settled_cantilever_x1_n50".into(),
        world,
        rods,
        drive: Box::new(|_, _| {}),
        t: 0.0,
        chain: (50, ElementModel::ThinExtensible),
        count: 1,
    }
}

fn scenes() -> Vec<Scene> {
    let mut out: Vec<Scene> = COUNTS.iter().map(|&k| cantilevers(k)).collect();
    out.push(held(1, true));
    out.push(settled());
    out.push(shipped(
        "manipulator_2x_n50",
        "planar_manipulator.urdf",
        (50, ElementModel::Planar),
        2,
        |scene, world, t| {
            let _ = scene.set_joint_target(world, "q1", 0.4 + 0.2 * phase(t));
        },
    ));
    out.push(shipped(
        "flexible_arm_n40",
        "flexible_arm.urdf",
        (40, ElementModel::ThinExtensible),
        1,
        |scene, world, t| {
            let _ = scene.set_joint_target(world, "shoulder", -0.5 + 0.2 * phase(t));
            let _ = scene.set_joint_target(world, "elbow", 1.0 + 0.2 * phase(t));
        },
    ));
    out
}

/// What the table needs of a measured scene: its name, rod count, n and model.
type Measured = (String, usize, (usize, ElementModel));

fn engine_step(c: &mut Criterion) -> Vec<Measured> {
    let mut measured: Vec<Measured> = Vec::new();
    let mut group = c.benchmark_group("engine_step");
    group.warm_up_time(Duration::from_secs(1));
    for mut scene in scenes() {
        // one second of motion first: past the start-up transient
        for _ in 0..60 {
            scene.step();
        }
        let name = scene.name.clone();
        let scene = std::cell::RefCell::new(scene);
        // the rods' update on every core (rayon's global pool), on one thread, and the world
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a thread pool");
        let count = scene.borrow().count;
        for part in ["rods_update", "rods_update_1_thread", "rapier_step"] {
            if part == "rods_update_1_thread" && count == 1 {
                continue; // one rod is solved on the calling thread either way
            }
            group.bench_function(format!("{name}/{part}"), |b| {
                b.iter_custom(|iterations| {
                    let mut scene = scene.borrow_mut();
                    (0..iterations)
                        .map(|_| match part {
                            "rods_update_1_thread" => scene.step_on(Some(&one_thread)).1,
                            "rods_update" => scene.step().1,
                            _ => scene.step().0,
                        })
                        .sum()
                })
            });
        }
        let chain = scene.borrow().chain;
        if !measured.iter().any(|m| m.2 == chain) {
            forward_pass(&mut group, chain.0, chain.1);
        }
        measured.push((name, count, chain));
    }
    group.finish();
    measured
}

/// One `Chain::forward` of an n-element chain at a bent configuration.
fn forward_pass(
    group: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    n: usize,
    model: ElementModel,
) {
    let rod = Rod::new(0.1, Section::circle(2e-3), Material::STEEL);
    let chain = Chain::new(rod, model, n);
    let q = DVector::from_fn(chain.num_coordinates(), |i, _| {
        0.3 * ((i as f64) * 0.7).sin() / n as f64
    });
    group.bench_function(format!("forward/{}_n{n}", model.name()), |b| {
        b.iter(|| black_box(chain.forward(black_box(&q))))
    });
}

/// The README's per-step table.
fn print_table(measured: &[Measured], medians: &BTreeMap<String, f64>) {
    println!(
        "| scene | rods | Rods::update per step | per rod | per rod / one forward pass | \
         on 1 thread | speed-up | rapier step | rods / rapier |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (name, count, (n, model)) in measured {
        let get = |part: &str| medians.get(&format!("engine_step/{name}/{part}")).copied();
        let forward = medians
            .get(&format!("engine_step/forward/{}_n{n}", model.name()))
            .copied();
        let (Some(rods), Some(rapier)) = (get("rods_update"), get("rapier_step")) else {
            continue;
        };
        let per_rod = rods / *count as f64;
        let single = get("rods_update_1_thread");
        println!(
            "| {name} | {count} | {} | {} | {} | {} | {} | {} | {:.1} |",
            medians::format_seconds(rods),
            medians::format_seconds(per_rod),
            forward.map_or(String::new(), |f| format!("{:.1}", per_rod / f)),
            single.map_or(String::new(), medians::format_seconds),
            single.map_or(String::new(), |t| format!("{:.2}", t / rods)),
            medians::format_seconds(rapier),
            rods / rapier
        );
    }
}

fn main() {
    let run = medians::Run::start();
    let mut c = run.criterion();
    let measured = engine_step(&mut c);
    c.final_summary();
    println!();
    print_table(&measured, &run.medians());
}
