//! Our exact footprint collision test behind a C ABI, so that another planner (OMPL's
//! RRTConnect, driven from Python through `ctypes`; see `scripts/ompl_rrtconnect.py`)
//! can use it as its state validity checker. Comparing planners on the same geometry
//! is only fair when both ask the same question of it: a pose is free exactly when
//! [`World::slack`] of the footprint is at least [`CONTACT_TOLERANCE_M`], the test that
//! hybrid A* applies to its own poses.
//!
//! The hybrid A* planner is exported too, so the comparison script reads our path
//! length from the same library and the same loaded world.
//!
//! `cargo build --release -p autopark --example collision_ffi` builds
//! `target/release/examples/libcollision_ffi.so`.
//!
//! Conventions: every function takes the handle from [`autopark_world_load`]; a null
//! handle or pointer, a non-UTF-8 string or a non-finite number is an error, never a
//! crash, and every body runs under `catch_unwind`, so no panic crosses the boundary.
//! Functions returning `i32` give 1 for "yes / done", 0 for "no", -1 for an error;
//! [`autopark_last_error`] then tells what went wrong.

#![warn(missing_docs)]

use autopark::collision::swept::CONTACT_TOLERANCE_M;
use autopark::collision::{Margins, World};
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::{Pose, Vehicle};
use autopark::planning::hybrid_astar::{search, HybridOptions};
use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What a handle points to: the world and the car of one scenario, loaded once.
struct Handle {
    world: World,
    scenario: Scenario,
}

impl Handle {
    fn vehicle(&self) -> &Vehicle {
        &self.scenario.vehicle
    }
    fn margins(&self) -> &Margins {
        &self.scenario.margins
    }
    fn slack(&self, pose: Pose) -> f64 {
        self.world
            .slack(&self.vehicle().footprint(pose), self.margins())
            .slack_m
    }
}

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_error(msg: impl Into<String>) {
    let msg = msg.into();
    LAST_ERROR.with(|e| *e.borrow_mut() = msg);
}

/// Runs `f`, turning a panic into `on_panic` and a recorded error.
fn guarded<T>(on_panic: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| {
        set_error("internal panic caught at the FFI boundary");
        on_panic
    })
}

/// The handle behind a pointer, if it is not null.
///
/// # Safety
/// `h` is null or a pointer returned by [`autopark_world_load`] and not yet freed.
unsafe fn handle<'a>(h: *const c_void) -> Option<&'a Handle> {
    if h.is_null() {
        set_error("null handle");
        return None;
    }
    // SAFETY: the caller promises `h` came from `autopark_world_load` and is live.
    Some(unsafe { &*(h as *const Handle) })
}

/// Reads a C string as UTF-8.
///
/// # Safety
/// `s` is null or a NUL-terminated string valid for reads.
unsafe fn c_str<'a>(s: *const c_char, what: &str) -> Option<&'a str> {
    if s.is_null() {
        set_error(format!("null {what}"));
        return None;
    }
    // SAFETY: the caller promises a NUL-terminated string.
    match unsafe { CStr::from_ptr(s) }.to_str() {
        Ok(t) => Some(t),
        Err(_) => {
            set_error(format!("{what} is not UTF-8"));
            None
        }
    }
}

/// Writes a pose to `out[0..3]` as x, y, theta.
///
/// # Safety
/// `out` is null or valid for writing three `f64`.
unsafe fn write_pose(out: *mut f64, p: Pose) -> i32 {
    if out.is_null() {
        set_error("null output pointer");
        return -1;
    }
    // SAFETY: the caller promises room for three f64.
    unsafe {
        *out = p.x;
        *out.add(1) = p.y;
        *out.add(2) = p.theta;
    }
    1
}

/// Loads a scenario TOML file and builds its world (drivable boundary, obstacles and a
/// parked car in every occupied space). Returns an opaque handle, or null on error.
///
/// # Safety
/// `path` is null or a NUL-terminated string. The handle must be released with
/// [`autopark_world_free`] exactly once.
#[no_mangle]
pub unsafe extern "C" fn autopark_world_load(path: *const c_char) -> *mut c_void {
    guarded(std::ptr::null_mut(), || {
        // SAFETY: forwarded from the caller.
        let Some(p) = (unsafe { c_str(path, "path") }) else {
            return std::ptr::null_mut();
        };
        let text = match std::fs::read_to_string(p) {
            Ok(t) => t,
            Err(e) => {
                set_error(format!("{p}: cannot read: {e}"));
                return std::ptr::null_mut();
            }
        };
        match autopark::io::scenario_toml::parse(&text, p) {
            Ok(scenario) => {
                let world = scenario.world();
                Box::into_raw(Box::new(Handle { world, scenario })) as *mut c_void
            }
            Err(e) => {
                set_error(e.to_string());
                std::ptr::null_mut()
            }
        }
    })
}

/// Releases a handle. Null is accepted and ignored.
///
/// # Safety
/// `h` is null or a live handle from [`autopark_world_load`]; it is invalid afterwards.
#[no_mangle]
pub unsafe extern "C" fn autopark_world_free(h: *mut c_void) {
    guarded((), || {
        if !h.is_null() {
            // SAFETY: the caller promises a live handle from `Box::into_raw`.
            drop(unsafe { Box::from_raw(h as *mut Handle) });
        }
    })
}

/// 1 when the car's footprint at this rear-axle pose keeps every margin of the scenario
/// (slack at least the contact tolerance, as hybrid A* requires), 0 when it does not or a
/// coordinate is not finite, -1 for a null handle.
///
/// # Safety
/// `h` is null or a live handle.
#[no_mangle]
pub unsafe extern "C" fn autopark_pose_free(h: *const c_void, x: f64, y: f64, theta: f64) -> i32 {
    guarded(-1, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return -1;
        };
        let p = Pose::new(x, y, theta);
        if !p.is_finite() {
            return 0;
        }
        i32::from(hd.slack(p) >= CONTACT_TOLERANCE_M)
    })
}

/// The footprint's clearance over the margins at this pose, metres (negative: a margin is
/// broken). NaN for a null handle or a non-finite pose. Used to audit a finished path.
///
/// # Safety
/// `h` is null or a live handle.
#[no_mangle]
pub unsafe extern "C" fn autopark_pose_slack(h: *const c_void, x: f64, y: f64, theta: f64) -> f64 {
    guarded(f64::NAN, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return f64::NAN;
        };
        let p = Pose::new(x, y, theta);
        if !p.is_finite() {
            return f64::NAN;
        }
        hd.slack(p)
    })
}

/// How many of the `n` poses in `poses` (x, y, theta triples, `3 * n` values) are free
/// by the test of [`autopark_pose_free`]; -1 for a null pointer. One call for many poses,
/// so that timing it gives the cost of the check itself without the per-call overhead of
/// the caller's language.
///
/// # Safety
/// `h` is null or a live handle; `poses` is null or valid for reading `3 * n` `f64`.
#[no_mangle]
pub unsafe extern "C" fn autopark_count_free(h: *const c_void, poses: *const f64, n: usize) -> i64 {
    guarded(-1, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return -1;
        };
        if poses.is_null() && n > 0 {
            set_error("null poses pointer");
            return -1;
        }
        let Some(len) = n.checked_mul(3) else {
            set_error("pose count overflows");
            return -1;
        };
        let values: &[f64] = if len == 0 {
            &[]
        } else {
            // SAFETY: the caller promises `3 * n` readable f64 at `poses`.
            unsafe { std::slice::from_raw_parts(poses, len) }
        };
        values
            .chunks_exact(3)
            .map(|c| Pose::new(c[0], c[1], c[2]))
            .filter(|p| p.is_finite() && hd.slack(*p) >= CONTACT_TOLERANCE_M)
            .count() as i64
    })
}

/// The scenario's start pose into `out[0..3]` (x, y, theta in radians). 1, or -1.
///
/// # Safety
/// `h` is null or a live handle; `out` is null or has room for three `f64`.
#[no_mangle]
pub unsafe extern "C" fn autopark_start_pose(h: *const c_void, out: *mut f64) -> i32 {
    guarded(-1, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return -1;
        };
        // SAFETY: forwarded from the caller.
        unsafe { write_pose(out, hd.scenario.start) }
    })
}

/// The goal pose of the space `space_id` (e.g. "S2") for the scenario's car, into
/// `out[0..3]`. 1, or -1 (no such space, null pointer).
///
/// # Safety
/// `h` is null or a live handle; `space_id` is null or a NUL-terminated string; `out` is
/// null or has room for three `f64`.
#[no_mangle]
pub unsafe extern "C" fn autopark_goal_pose(
    h: *const c_void,
    space_id: *const c_char,
    out: *mut f64,
) -> i32 {
    guarded(-1, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return -1;
        };
        // SAFETY: forwarded from the caller.
        let Some(id) = (unsafe { c_str(space_id, "space id") }) else {
            return -1;
        };
        let Some(space) = hd.scenario.space(id) else {
            set_error(format!("no space {id:?} in the scenario"));
            return -1;
        };
        // SAFETY: forwarded from the caller.
        unsafe { write_pose(out, space.goal_pose(hd.vehicle())) }
    })
}

/// The car's largest curvature, 1/m (the Reeds-Shepp turning radius is its inverse).
/// NaN for a null handle.
///
/// # Safety
/// `h` is null or a live handle.
#[no_mangle]
pub unsafe extern "C" fn autopark_kappa_max(h: *const c_void) -> f64 {
    guarded(f64::NAN, || {
        // SAFETY: forwarded from the caller.
        unsafe { handle(h) }.map_or(f64::NAN, |hd| hd.vehicle().kappa_max())
    })
}

/// The bounding box of the drivable area into `out[0..4]` as x_min, y_min, x_max, y_max:
/// the bounds of a sampling-based planner's state space. 1, or -1.
///
/// # Safety
/// `h` is null or a live handle; `out` is null or has room for four `f64`.
#[no_mangle]
pub unsafe extern "C" fn autopark_drivable_bounds(h: *const c_void, out: *mut f64) -> i32 {
    guarded(-1, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return -1;
        };
        if out.is_null() {
            set_error("null output pointer");
            return -1;
        }
        let (lo, hi) = (
            hd.scenario.drivable.aabb_min(),
            hd.scenario.drivable.aabb_max(),
        );
        // SAFETY: the caller promises room for four f64.
        unsafe {
            *out = lo.x;
            *out.add(1) = lo.y;
            *out.add(2) = hi.x;
            *out.add(3) = hi.y;
        }
        1
    })
}

/// Plans with our hybrid A* (default options, the scenario's margins) from the start to
/// the goal of `space_id`, writing the path length in metres, the planner's own elapsed
/// time in milliseconds and the number of gear changes to `out[0..3]`. 1 on a plan, 0 when
/// the planner finds none (the reason is in [`autopark_last_error`]), -1 on bad input.
///
/// # Safety
/// `h` is null or a live handle; `space_id` is null or a NUL-terminated string; `out` is
/// null or has room for three `f64`.
#[no_mangle]
pub unsafe extern "C" fn autopark_hybrid_astar(
    h: *const c_void,
    space_id: *const c_char,
    out: *mut f64,
) -> i32 {
    guarded(-1, || {
        // SAFETY: forwarded from the caller.
        let Some(hd) = (unsafe { handle(h) }) else {
            return -1;
        };
        // SAFETY: forwarded from the caller.
        let Some(id) = (unsafe { c_str(space_id, "space id") }) else {
            return -1;
        };
        if out.is_null() {
            set_error("null output pointer");
            return -1;
        }
        let Some(space) = hd.scenario.space(id) else {
            set_error(format!("no space {id:?} in the scenario"));
            return -1;
        };
        let goal = space.goal_pose(hd.vehicle());
        let opts = HybridOptions::default();
        match search(
            &hd.world,
            hd.vehicle(),
            hd.margins(),
            hd.scenario.start,
            goal,
            &opts,
        ) {
            Ok(p) => {
                // SAFETY: the caller promises room for three f64.
                unsafe {
                    *out = p.path.length_m();
                    *out.add(1) = p.stats.elapsed_ms;
                    *out.add(2) = p.path.gear_runs() as f64;
                }
                1
            }
            Err(e) => {
                set_error(e.to_string());
                0
            }
        }
    })
}

/// Copies the message of the last error on this thread into `buf` (NUL-terminated,
/// truncated to `len - 1` bytes) and returns the full message length in bytes. With a
/// null `buf` or `len == 0` it only returns the length.
///
/// # Safety
/// `buf` is null or valid for writing `len` bytes.
#[no_mangle]
pub unsafe extern "C" fn autopark_last_error(buf: *mut c_char, len: usize) -> usize {
    guarded(0, || {
        LAST_ERROR.with(|e| {
            let msg = e.borrow();
            let bytes = msg.as_bytes();
            if !buf.is_null() && len > 0 {
                let n = bytes.len().min(len - 1);
                // SAFETY: `n + 1 <= len` bytes, which the caller promises are writable.
                unsafe {
                    std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf as *mut u8, n);
                    *buf.add(n) = 0;
                }
            }
            bytes.len()
        })
    })
}
