//! Evaluates the paper-unoptimised two-stage controller on a grid, as CSV, for the
//! scikit-fuzzy cross-check (`scripts/skfuzzy_check.py`); `fll` prints the FLL file.
//!
//! ```text
//! cargo run -p autopark --example controller_grid > grid.csv
//! cargo run -p autopark --example controller_grid -- fll > controllers/paper-unoptimised.fll
//! ```
//!
//! Stage 1 is sampled on u1, u2 in {-180, -165, ..., 180} deg (25 x 25 = 625 points);
//! stage 2 on d_e in {0, 0.5, ..., 4, 5, 6, 8, 10, 13, 16, 20, 30, 50, 100} m by
//! theta_e_in in {-180, -165, ..., 180} deg (23 x 25 = 575 points). Columns:
//! `stage,x1,x2,output` (stage 1: x1 = u1, x2 = u2, output theta_e; stage 2:
//! x1 = d_e, x2 = theta_e_in, output phi), full precision.

use autopark::control::TwoStageController;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let c = TwoStageController::paper_unoptimised();
    match std::env::args().nth(1).as_deref() {
        Some("fll") => {
            print!("{}", c.to_fll());
            return Ok(());
        }
        Some("time") => {
            // A fixed workload for `perf stat` (instructions per evaluation do not
            // depend on machine load the way wall-clock time does).
            let mut c = c;
            let n: u32 = std::env::var("N")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(1_000_000);
            let t0 = std::time::Instant::now();
            let mut acc = 0.0;
            for k in 0..n {
                let u1 = -170.0 + f64::from(k % 340);
                let u2 = 150.0 - f64::from(k.wrapping_mul(7) % 300);
                let d = f64::from(k % 40) * 0.5;
                acc += c.evaluate_deg(u1, u2, d)?.phi_deg;
            }
            let ns = t0.elapsed().as_secs_f64() * 1e9 / f64::from(n);
            println!("{n} two-stage evaluations: {ns:.0} ns each (checksum {acc:.3})");
            return Ok(());
        }
        _ => {}
    }
    let mut s1 = c.stage1().clone();
    let mut s2 = c.stage2().clone();
    let angles: Vec<f64> = (0..=24).map(|i| -180.0 + 15.0 * f64::from(i)).collect();
    let mut dists: Vec<f64> = (0..=8).map(|i| 0.5 * f64::from(i)).collect();
    dists.extend([
        5.0, 6.0, 8.0, 10.0, 13.0, 16.0, 20.0, 30.0, 50.0, 100.0, 2.25, 7.0, 25.0, 0.25,
    ]);
    println!("stage,x1,x2,output");
    for &u1 in &angles {
        for &u2 in &angles {
            let o = s1.evaluate(&[u1, u2])?[0];
            println!("1,{u1},{u2},{:?}", o.value);
        }
    }
    for &d in &dists {
        for &t in &angles {
            let o = s2.evaluate(&[d, t])?[0];
            println!("2,{d},{t},{:?}", o.value);
        }
    }
    Ok(())
}
