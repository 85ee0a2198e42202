//! A warm solve of a settled problem allocates nothing: `Solver` confirms the kept
//! equilibrium with one evaluation into its buffers and rewrites its solution in place.
//! Counted by a global allocator that tallies the allocations of the measuring thread.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{LoadFrame, Problem, SolveParams, Solver, TipCondition};

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: forwards to the system allocator; the bookkeeping touches const-initialised
// thread-locals only, which do not allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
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
            COUNT.with(|c| c.set(c.get() + 1));
        }
        // SAFETY: as for alloc and dealloc.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(Cell::get)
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
/// paper mechanism's guided rod (planar), n = 50, stability assessed: solved once from cold
/// and once more, then ten more warm solves of the settled problem allocate nothing.
#[test]
fn a_warm_solve_of_a_settled_problem_allocates_nothing() {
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
    let params = SolveParams::default();
    for (name, problem) in [("free", free), ("clamp", clamp), ("guide", guide)] {
        let mut solver = Solver::new();
        let cold = solver
            .solve(&problem, &params)
            .expect("cold")
            .report
            .iterations;
        assert!(cold > 0, "{name}: the first solve is cold");
        solver.solve(&problem, &params).expect("settled");
        let count = allocations(|| {
            for _ in 0..10 {
                let s = solver.solve(&problem, &params).expect("settled");
                assert_eq!(s.report.iterations, 0);
            }
        });
        assert_eq!(
            count, 0,
            "{name}: {count} allocations in ten settled warm solves"
        );
    }
}
