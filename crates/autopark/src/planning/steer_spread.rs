//! Steering jumps turned into steering at (almost) a standstill.
//!
//! The evaluator reads a change of steering between two intervals over the time between
//! their midpoints. A jump of `dphi` at one junction therefore needs the two intervals
//! around it to last `2 dphi / omega` together: at a cusp between full-lock runs (1.3
//! rad) that is 5.3 s of creeping. Split into `m` steps over `m` intervals a few tens of
//! micrometres long, the same change needs only `dphi / omega` in all, spent nearly
//! standing, as a driver turns the wheel at a stop. The geometry moves by nothing that
//! matters: the steps run along the next interval's chord, and the heading differs from
//! the unspread rows' by at most the steps' length times the change of curvature (1.3 mm
//! x 0.5 /m here, well inside the 1 cm the smoothed rows keep).
//!
//! Whether that pays depends on the jump: the car must come (almost) to rest at it, which
//! at a cusp it does anyway but inside a run it does not; [`time_runs`] tries a few
//! thresholds and keeps the fastest.
//!
//! [`time_runs`]: super::time_profile::time_runs

use super::trajectory::steer_between;
use crate::model::path::Gear;
use crate::model::vehicle::Pose;
use glam::DVec2;

/// Largest change of steering between two of the micro-intervals, rad.
pub const STEP_RAD: f64 = 0.05;

/// Length of one micro-interval near the origin, m: small enough that the rows barely
/// move, large enough that coordinates printed to 1e-10 m give each step's steering to
/// 1e-5 of itself.
pub const STEP_M: f64 = 5e-5;

/// Steps per unit of rounding in the coordinates: at 4e4 ulps a step's length, hence
/// its steering, is read to 5e-5 of itself, and the evaluator's steering rate between
/// two steps (0.1 s apart) to 0.1 %, inside the profile's 0.5 % headroom.
const STEP_ULPS: f64 = 4e4;

/// The step for rows written `offset_m` from this frame's origin: [`STEP_M`], or longer
/// where coordinates that far round coarser. At TPCAP's 10^10 m the step is longer than
/// an interval can lend, and jumps there stay as they are.
pub fn step_m(offset_m: f64) -> f64 {
    let ulp = offset_m.abs().max(1.0) * f64::EPSILON;
    STEP_M.max(STEP_ULPS * ulp)
}

/// The share of an interval its micro-steps may take.
const MAX_SHARE: f64 = 0.25;

/// `poses` and their intervals' gears and steering `iv`, with every jump larger than
/// `threshold_rad` spread over micro-intervals of `step` metres at the start of the
/// interval after it. The wheels
/// are straight before the first interval, so a first interval's steering is a jump
/// from zero. A jump is left as it is where its interval is too short to lend the steps
/// their length, or where the rest of it would steer past `phi_cap_rad`. Returns the
/// rows and the gear of each interval between them.
pub(super) fn spread(
    poses: &[Pose],
    iv: &[(Gear, f64)],
    threshold_rad: f64,
    wheelbase_m: f64,
    step: f64,
    phi_cap_rad: f64,
) -> (Vec<Pose>, Vec<Gear>) {
    let mut out_p = Vec::with_capacity(poses.len());
    let mut gears = Vec::with_capacity(iv.len());
    let Some(first) = poses.first() else {
        return (out_p, gears);
    };
    out_p.push(*first);
    for (k, &(gear, phi_k)) in iv.iter().enumerate() {
        let before = if k == 0 { 0.0 } else { iv[k - 1].1 };
        let (from, to) = (poses[k], poses[k + 1]);
        let ds = (to.position() - from.position()).length();
        let jump = phi_k - before;
        let mut steps = if jump.abs() > threshold_rad {
            (jump.abs() / STEP_RAD).ceil() as usize - 1
        } else {
            0
        };
        if steps as f64 * step > MAX_SHARE * ds {
            steps = 0;
        }
        let dir: DVec2 = (to.position() - from.position()) / ds;
        // Steps from the steering before the junction to this interval's, along its
        // chord; the rest of the interval then ends on its own end pose.
        let mut rows = Vec::with_capacity(steps + 1);
        let mut at = from;
        for i in 1..=steps {
            let phi = before + jump * i as f64 / (steps + 1) as f64;
            let pos = from.position() + dir * (step * i as f64);
            let turn = gear.sign() * step * phi.tan() / wheelbase_m;
            at = Pose::new(pos.x, pos.y, at.theta + turn);
            rows.push(at);
        }
        // The rest of the interval turns by what the steps did not, so its steering is
        // a little further from the one before: not past `phi_cap` (nor past its own).
        let rest = steer_between(at, to, gear, wheelbase_m);
        if rest.abs() > phi_cap_rad.max(phi_k.abs()) {
            rows.clear();
        }
        rows.push(to);
        gears.extend(std::iter::repeat_n(gear, rows.len()));
        out_p.extend(rows);
    }
    (out_p, gears)
}
