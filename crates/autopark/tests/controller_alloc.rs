//! A steering decision allocates nothing (counted with a global allocator), so the
//! controller can run in a fixed-rate loop.

use autopark::control::TwoStageController;
use autopark::model::path::Gear;
use autopark::model::vehicle::Pose;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Set on the measuring thread only: the test harness's own threads allocate too
    /// (4 allocations seen once under load), and they are not the controller.
    static COUNTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if COUNTED.with(|c| c.get()) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steering_allocates_nothing() {
    let mut c = TwoStageController::paper_unoptimised();
    let goal = Pose::new(0.0, 0.0, 0.0);
    let _ = c.steer(Pose::new(5.0, 1.0, 0.1), goal, Gear::Reverse);
    COUNTED.with(|c| c.set(true));
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut sum = 0.0;
    let mut steered = 0usize;
    for k in 0..2000 {
        let a = f64::from(k) * 0.01;
        let car = Pose::new(8.0 * a.cos(), 5.0 * a.sin(), a);
        for gear in [Gear::Forward, Gear::Reverse] {
            if let Ok(s) = c.steer(car, goal, gear) {
                sum += s.phi_rad;
                steered += 1;
            }
        }
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    COUNTED.with(|c| c.set(false));
    // Every one of the 4000 evaluations steered: none took an early error path.
    assert_eq!(steered, 4000);
    assert!(sum.is_finite());
    assert_eq!(after - before, 0);
}
