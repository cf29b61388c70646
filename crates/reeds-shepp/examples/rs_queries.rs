//! Prints our shortest lengths for seeded random queries as CSV, for the cross-check
//! against an independent implementation (`scripts/rs_crosscheck.py`).
//!
//! Usage: `cargo run --release -p reeds_shepp --example rs_queries -- [N] [SEED]`
//! (defaults: 2000 queries, seed 1). Half the goals are within 3 m of the start, where
//! the four- and five-segment words win; the rest anywhere in a 20 m square. Columns:
//! `x0,y0,th0,x1,y1,th1,r,length,word,end_err` where `end_err` is our end pose's
//! distance from the goal (metres plus radians), so a disagreement can be blamed.
//! Numbers are printed in Rust's shortest round-trip form, so the script reads back the
//! exact same doubles.

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::f64::consts::{PI, TAU};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    println!("x0,y0,th0,x1,y1,th1,r,length,word,end_err");
    for i in 0..n {
        let start: (f64, f64, f64) = (
            rng.random_range(-10.0..10.0),
            rng.random_range(-10.0..10.0),
            rng.random_range(-PI..PI),
        );
        let reach = if i % 2 == 0 { 3.0 } else { 10.0 };
        let goal = (
            start.0 + rng.random_range(-reach..reach),
            start.1 + rng.random_range(-reach..reach),
            rng.random_range(-PI..PI),
        );
        let r: f64 = rng.random_range(0.5..6.0);
        let Some(path) = reeds_shepp::shortest_path(start, goal, r) else {
            eprintln!("query {i}: no path");
            continue;
        };
        let end_err = path.end_pose(start, r).map_or(f64::NAN, |e| {
            let d = (e.2 - goal.2).rem_euclid(TAU);
            (e.0 - goal.0).hypot(e.1 - goal.1) + d.min(TAU - d)
        });
        println!(
            "{},{},{},{},{},{},{},{},{},{:e}",
            start.0,
            start.1,
            start.2,
            goal.0,
            goal.1,
            goal.2,
            r,
            path.length,
            path.word().replace(' ', ""),
            end_err
        );
    }
}
