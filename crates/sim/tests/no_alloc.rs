//! The simulator's step loop allocates nothing: a counting global allocator watches
//! this thread while the robot drives, teleports and turns in a maze with junctions.
#![cfg(not(target_arch = "wasm32"))]
#![allow(unsafe_code)] // a GlobalAlloc wrapper needs `unsafe impl`; it only counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use sim::{EpuckConfig, Pose, Sim};

struct Counting;

thread_local! {
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards every call unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCS.with(|a| a.get())
}

#[test]
fn stepping_allocates_nothing() {
    let rows = [
        "###########",
        "#.........#",
        "#.###.###.#",
        "#.###.###.#",
        "#.........#",
        "###########",
    ];
    let m = maze::Maze::from_rows("loops", &rows).expect("valid maze");
    let mut s = Sim::new(&m, EpuckConfig::default(), 3).expect("a checked configuration");
    let (x, y) = m.cell_center(maze::Cell::new(3, 1));
    let before = allocations();
    let mut collisions = 0;
    for i in 0..20_000u32 {
        let (l, r) = [(2.0, 2.0), (0.0, 2.0), (2.0, -2.0), (6.0, 5.0)][(i / 37 % 4) as usize];
        if s.step(l, r).collided {
            collisions += 1;
            s.set_pose(Pose::new(x, y, 0.0)).expect("free");
        }
        if i % 1000 == 0 {
            s.run_for(-2.0, 2.0, 2.0);
        }
    }
    let _ = s.set_pose(Pose::new(-1.0, 0.0, 0.0)); // refused, still no allocation
    assert_eq!(allocations() - before, 0, "allocations during 20 000 steps");
    assert!(collisions > 0, "the run should exercise the contact code");
    // The counter works: a Vec allocates.
    let v: Vec<u64> = Vec::with_capacity(8);
    assert!(allocations() - before > 0 && v.capacity() >= 8);
}
