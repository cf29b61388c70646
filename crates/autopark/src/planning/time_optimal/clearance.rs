//! How far each row may move: the clearance of the last iterate's motion.

use crate::collision::ValidityChecker;
use crate::model::vehicle::Pose;

/// Per row, the clearance its box may use: the smaller swept clearance (over the
/// checker's margins) of the two intervals it ends or starts, less `keep_m` or halved,
/// whichever leaves more.
pub(super) fn row_clearance(
    poses: &[Pose],
    checker: &ValidityChecker,
    rho: f64,
    keep_m: f64,
) -> Vec<f64> {
    let at: Vec<f64> = poses.iter().map(|p| checker.slack(*p).slack_m).collect();
    let swept: Vec<f64> = poses
        .windows(2)
        .zip(at.windows(2))
        .map(|(w, c)| swept_clearance((w[0], c[0]), (w[1], c[1]), checker, rho, 0))
        .collect();
    (0..poses.len())
        .map(|j| {
            let before = if j > 0 { swept[j - 1] } else { f64::INFINITY };
            let after = swept.get(j).copied().unwrap_or(f64::INFINITY);
            // Keep `keep_m` in hand, but never freeze a row that has clearance at all:
            // moving by half of it keeps the rest.
            let c = before.min(after);
            (c - keep_m).max(0.5 * c)
        })
        .collect()
}

/// A lower bound of the clearance over the linearly interpolated motion from `a` to
/// `b` (each with its clearance): the ends' clearance less half the largest point
/// displacement between them, halved until the loss is small against the clearance.
fn swept_clearance(
    (a, ca): (Pose, f64),
    (b, cb): (Pose, f64),
    checker: &ValidityChecker,
    rho: f64,
    depth: u32,
) -> f64 {
    let reach = (b.position() - a.position()).length() + rho * (b.theta - a.theta).abs();
    let near = ca.min(cb);
    // Halving costs a clearance query; stop once the loss is a tenth of what is there,
    // or 5 mm where 5 mm is still left, or 1 mm (a row with no clearance left cannot
    // move, and a tight spot's rows need what there is).
    let loss = 0.5 * reach;
    if loss <= 0.1 * near || (loss <= 0.005 && near - loss >= 0.005) || loss <= 0.001 || depth >= 9
    {
        return near - 0.5 * reach;
    }
    let mid = Pose::new(
        0.5 * (a.x + b.x),
        0.5 * (a.y + b.y),
        0.5 * (a.theta + b.theta),
    );
    let cm = checker.slack(mid).slack_m;
    swept_clearance((a, ca), (mid, cm), checker, rho, depth + 1).min(swept_clearance(
        (mid, cm),
        (b, cb),
        checker,
        rho,
        depth + 1,
    ))
}
