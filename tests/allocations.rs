//! A warm solve of a settled problem allocates nothing: `Solver` confirms the kept
//! equilibrium with one evaluation into its buffers and rewrites its solution in place; and
//! so does a warm `Rods::update` of settled rods with their tip stiffness, in a rapier world.
//! Counted by a global allocator that tallies the allocations of the measuring thread and of
//! rayon's workers while a test counts (not the test harness's other threads); the tests of
//! this binary take turns.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{PhysicsWorld, Pose, RigidBodyBuilder, Rotation, Vector};
use rodchain::math::Wrench;
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{LoadFrame, Problem, SolveParams, Solver, TipCondition};

thread_local! {
    /// Whether this thread's allocations count.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
static COUNT: AtomicUsize = AtomicUsize::new(0);
/// One test counts at a time (the count is global).
static TURN: Mutex<()> = Mutex::new(());

struct Counting;

// SAFETY: forwards to the system allocator; the bookkeeping touches an atomic and a
// const-initialised thread-local only, which do not allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: the caller's layout, passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: as for alloc and dealloc.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The allocations made while `f` runs on this thread and on rayon's global pool.
fn allocations(f: impl FnOnce()) -> usize {
    rayon::broadcast(|_| COUNTING.with(|c| c.set(true)));
    COUNTING.with(|c| c.set(true));
    COUNT.store(0, Ordering::SeqCst);
    f();
    COUNTING.with(|c| c.set(false));
    let count = COUNT.load(Ordering::SeqCst);
    rayon::broadcast(|_| COUNTING.with(|c| c.set(false)));
    count
}

fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 1900.0,
        },
    }
}

/// A free tip under a dead load and its weight (thin), a clamp (thin-extensible) and the
/// paper mechanism's guided rod (planar), n = 50, stability assessed, with and without the
/// tip stiffness: solved once from cold and once more, then ten more warm solves of the
/// settled problem allocate nothing.
#[test]
fn a_warm_solve_of_a_settled_problem_allocates_nothing() {
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let ei = rod().bending_stiffness_y();
    let mut free = Problem::new(
        rod(),
        ElementModel::Thin,
        50,
        TipCondition::Load {
            wrench: Wrench::new(Vector3::zeros(), Vector3::new(3.0 * ei, 0.5 * ei, 0.0)),
            frame: LoadFrame::World,
        },
    );
    free.gravity = Vector3::new(0.0, 0.0, -9.81);
    let clamp = Problem::new(
        rod(),
        ElementModel::ThinExtensible,
        50,
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::new(0.3, 0.1, 0.9),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.5, 0.1)),
        )),
    );
    let short = Rod {
        length: 0.08,
        ..rod()
    };
    let guide = Problem::new(
        short,
        ElementModel::Planar,
        50,
        TipCondition::Guide {
            world_from_guide: Isometry3::translation(0.029, 0.0, 0.074),
            total_length: 0.115,
        },
    );
    let plain = SolveParams::default();
    let stiff = SolveParams {
        tip_stiffness: true,
        ..plain
    };
    let cases = [("free", free), ("clamp", clamp), ("guide", guide)];
    for ((name, problem), params) in cases.iter().flat_map(|c| [(c, plain), (c, stiff)]) {
        let name = format!("{name}, tip stiffness {}", params.tip_stiffness);
        let mut solver = Solver::new();
        let cold = solver
            .solve(problem, &params)
            .expect("cold")
            .report
            .iterations;
        assert!(cold > 0, "{name}: the first solve is cold");
        solver.solve(problem, &params).expect("settled");
        let count = allocations(|| {
            for _ in 0..10 {
                let s = solver.solve(problem, &params).expect("settled");
                assert_eq!(s.report.iterations, 0);
            }
        });
        assert_eq!(
            count, 0,
            "{name}: {count} allocations in ten settled warm solves"
        );
    }
}

/// A rapier world with a clamped spatial rod (thin-extensible, weight on) and a guided planar
/// rod (the paper mechanism's), n = 50, both coupled implicitly with their tip stiffness,
/// between kinematic bodies that stay put: after warm-up, ten `Rods::update`s (the solves
/// on rayon's threads, the wrenches, the springs re-anchored) allocate nothing; the world
/// steps between them, uncounted.
#[test]
fn a_warm_rods_update_of_settled_rods_allocates_nothing() {
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let mut world = PhysicsWorld::default();
    let mut rods = Rods::new();
    let fixed = |world: &mut PhysicsWorld, pose: Pose| {
        world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(pose))
    };
    let wall = fixed(
        &mut world,
        Pose::from_rotation(Rotation::from_rotation_y(0.3)),
    );
    let holder = fixed(
        &mut world,
        Pose::from_parts(
            Vector::new(0.35, 0.1, 0.85),
            Rotation::from_scaled_axis(Vector::new(0.1, 0.6, 0.05)),
        ),
    );
    let clamp = RodLinkBuilder::clamp(rod(), wall, holder)
        .segments(50)
        .model(ElementModel::ThinExtensible);
    let base = fixed(&mut world, Pose::IDENTITY);
    let guide = fixed(
        &mut world,
        Pose::from_translation(Vector::new(0.029, 0.0, 0.074)),
    );
    let short = Rod {
        length: 0.115,
        ..rod()
    };
    let guided = RodLinkBuilder::guide(short, base, guide)
        .segments(50)
        .model(ElementModel::Planar);
    rods.insert(&mut world, clamp).expect("a clamped rod");
    rods.insert(&mut world, guided).expect("a guided rod");
    for _ in 0..3 {
        let report = rods.update(&mut world);
        assert_eq!(report.failed, 0, "warm-up: {report:?}");
        world.step();
    }
    let mut count = 0;
    for _ in 0..10 {
        count += allocations(|| {
            let report = rods.update(&mut world);
            assert_eq!((report.solved, report.max_iterations), (2, 0));
        });
        // rapier's own step (not counted) empties the lists of modified joints that the
        // springs' re-anchoring appends to
        world.step();
    }
    assert_eq!(count, 0, "{count} allocations in ten warm updates");
    for (_, link) in rods.iter() {
        assert!(link.solution().is_some_and(|s| s.tip_stiffness.is_some()));
    }
}

/// A ball that only its rod holds, from a fixed wall, is stepped by the rods themselves with
/// the rod's tip stiffness and its mass (`docs/coupling.md`): settled (the rod's declared
/// damping, τ = 0.05 s, brings it to rest), ten `Rods::update`s of it allocate no more than
/// the same ball on the springs does at one rapier substep (where the rods do not step it):
/// one allocation an update, rapier's own, the first mark of a dynamic body as modified
/// after a step (its step empties that list). The world steps between updates, uncounted.
#[test]
fn a_warm_update_of_a_body_the_rods_step_allocates_no_more_than_the_springs() {
    use rapier3d::prelude::ColliderBuilder;
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let run = |substeps: usize| {
        let mut world = PhysicsWorld::default();
        world.integration_parameters.num_solver_iterations = substeps;
        let mut rods = Rods::new();
        let wall = world.insert_body(RigidBodyBuilder::fixed());
        let (ball, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, 0.3))
                .can_sleep(false),
            ColliderBuilder::ball(0.02).mass(0.1),
        );
        let rod = Rod::new(0.3, Section::circle(2e-3), Material::STEEL);
        rods.insert(
            &mut world,
            RodLinkBuilder::clamp(rod, wall, ball)
                .segments(20)
                .damping(0.05),
        )
        .expect("a clamped rod");
        for _ in 0..600 {
            rods.update(&mut world);
            world.step();
        }
        let mut count = 0;
        for _ in 0..10 {
            count += allocations(|| {
                let report = rods.update(&mut world);
                assert_eq!(report.failed, 0);
            });
            world.step();
        }
        (count, world.impulse_joints.iter().count())
    };
    let (stepped, joints) = run(4);
    let (springs, spring_joints) = run(1);
    assert!(
        joints == 0 && spring_joints > 0,
        "{joints} and {spring_joints} joints"
    );
    assert!(
        stepped <= springs && stepped <= 10,
        "{stepped} allocations in ten warm updates, {springs} on the springs"
    );
}
