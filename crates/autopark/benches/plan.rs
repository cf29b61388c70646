//! One GA plan of `scenarios/paper-lot.toml` at the paper's setting (population
//! 20, 50 generations) on ONE core (a 1-thread rayon pool), the per-space caches
//! and the kernel's routes built outside the timed part. Target: under 20 ms.
//!
//! Before the timing it prints where a plan's time goes, measured on one thread
//! over the 1000 evaluations a plan makes: decoding (joins from the start through
//! the waypoints to the ready-for-parking point, the swept-footprint collision
//! check of the whole path, the merge of runs) and Eq. 11's objectives, against
//! the whole plan (the rest is the GA itself: selection, crossover, mutation).

use autopark::collision::ValidityChecker;
use autopark::kernel::routes::KernelRoutes;
use autopark::manoeuvre::cache::{space_caches, SpaceCache};
use autopark::manoeuvre::join::{join, join_from_any};
use autopark::manoeuvre::quintic::Quintic;
use autopark::model::path::Path;
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;
use autopark::planning::optimiser::{Optimiser, OptimiserConfig};
use autopark::planning::route::RouteSource;
use autopark::planning::route::RouteSpec;
use criterion::{criterion_group, criterion_main, Criterion};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::{Duration, Instant};

const SCENARIO: &str = include_str!("../../../scenarios/paper-lot.toml");

/// Random gene values laid out as the optimiser decodes them: route choice,
/// (dx, dy) in [-1, 1] per waypoint, then the ready-for-parking pick in [0, 1].
fn random_values(rng: &mut ChaCha8Rng, routes: &[RouteSpec]) -> Vec<f64> {
    let max_wp = routes.iter().map(|r| r.waypoints.len()).max().unwrap_or(0);
    let mut v = vec![rng.random_range(0..routes.len()) as f64];
    for _ in 0..2 * max_wp {
        v.push(rng.random_range(-1.0..=1.0));
    }
    v.push(rng.random_range(0.0..=1.0));
    v
}

/// Times the parts of `Optimiser::decode` by redoing its steps.
fn breakdown(sc: &Scenario, caches: &[SpaceCache], routes: &[RouteSpec], total_ms: f64) {
    let world = sc.world();
    let opt = Optimiser::new(&sc.vehicle, &sc.margins, &world, caches);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let samples: Vec<Vec<f64>> = (0..1000).map(|_| random_values(&mut rng, routes)).collect();
    let k = sc.vehicle.kappa_max();
    let (mut t_join, mut t_check, mut t_decode, mut t_obj) = (0.0, 0.0, 0.0, 0.0);
    let (mut joined_ok, mut feasible) = (0, 0);
    let (mut t_assemble, mut samples_total) = (0.0, 0usize);
    for values in &samples {
        let t = Instant::now();
        let decoded = opt.decode(sc.start, routes, values);
        t_decode += t.elapsed().as_secs_f64();
        if let Ok((_, p)) = &decoded {
            feasible += 1;
            let t = Instant::now();
            black_box(opt.objectives(p));
            t_obj += t.elapsed().as_secs_f64();
        }
        // The same steps again, timed separately.
        let ri = (values[0] as usize).min(routes.len() - 1);
        let route = &routes[ri];
        let Some(cache) = caches
            .iter()
            .find(|c| c.space == route.space && !c.entries.is_empty())
        else {
            continue;
        };
        let u = values[values.len() - 1];
        let pick = ((u * cache.entries.len() as f64) as usize).min(cache.entries.len() - 1);
        let (rfp, manoeuvre) = &cache.entries[pick];
        let mut points = vec![sc.start];
        for (i, w) in route.waypoints.iter().enumerate() {
            let dx = values[1 + 2 * i] * w.half_extent.x;
            let dy = values[2 + 2 * i] * w.half_extent.y;
            points.push(Pose::new(dx, dy, 0.0).to_world(&w.center));
        }
        points.push(*rfp);
        let t = Instant::now();
        let mut segments = Vec::new();
        let mut ok = true;
        for (leg, pair) in points.windows(2).enumerate() {
            let j = if leg == 0 {
                join_from_any(pair[0], pair[1], k)
            } else {
                join(pair[0], pair[1], k)
            };
            match j {
                Ok(s) => segments.extend(s),
                Err(_) => {
                    ok = false;
                    break;
                }
            }
        }
        t_join += t.elapsed().as_secs_f64();
        if ok {
            joined_ok += 1;
            let t = Instant::now();
            let mut path = Path::new(segments);
            path.extend(manoeuvre.clone());
            t_assemble += t.elapsed().as_secs_f64();
            samples_total += path.segments.iter().map(|s| s.points.len()).sum::<usize>();
            let t = Instant::now();
            let clear = ValidityChecker::new(&sc.vehicle, &world, sc.margins)
                .check_path(&path)
                .is_ok();
            t_check += t.elapsed().as_secs_f64();
            if clear {
                let t = Instant::now();
                black_box(autopark::manoeuvre::arcs::merge_runs(path));
                t_assemble += t.elapsed().as_secs_f64();
            }
        }
    }
    let ms = |s: f64| s * 1e3;
    eprintln!(
        "paper-lot: {} routes, {} caches",
        routes.len(),
        caches.len()
    );
    eprintln!("one plan (population 20, 50 generations, 1 thread): {total_ms:.1} ms");
    eprintln!(
        "1000 random decodes: {:.1} ms in all ({feasible} feasible, {joined_ok} joined)",
        ms(t_decode)
    );
    eprintln!("  joins start -> waypoints -> RFP: {:.1} ms", ms(t_join));
    eprintln!(
        "  collision check of the joined paths: {:.1} ms",
        ms(t_check)
    );
    eprintln!(
        "  path assembly (manoeuvre copy, merge of runs): {:.1} ms",
        ms(t_assemble)
    );
    eprintln!(
        "  joined paths hold {:.0} samples on average (5 cm spacing)",
        samples_total as f64 / f64::from(joined_ok.max(1))
    );
    eprintln!("  objectives of the feasible ones: {:.1} ms", ms(t_obj));
    // The pieces of a join: the quintic's curvature check (65 samples and a
    // golden-section refinement) and the bisection for the shortest feasible
    // quintic (60 curvature checks), per call.
    let n = 1000;
    let t = Instant::now();
    for i in 0..n {
        let q = Quintic {
            x_e: -8.0 - f64::from(i % 17),
            y_e: 0.5 + f64::from(i % 11) * 0.5,
        };
        black_box(q.is_feasible(k));
    }
    let per_check = t.elapsed().as_secs_f64() / f64::from(n);
    let t = Instant::now();
    for i in 0..n {
        black_box(Quintic::min_length_for_offset(
            0.5 + f64::from(i % 11) * 0.5,
            k,
        ));
    }
    let per_min = t.elapsed().as_secs_f64() / f64::from(n);
    eprintln!(
        "  per call: Quintic::is_feasible {:.2} us, Quintic::min_length_for_offset {:.1} us",
        per_check * 1e6,
        per_min * 1e6
    );
}

fn bench(c: &mut Criterion) {
    let Ok(sc) = autopark::io::scenario_toml::parse(SCENARIO, "scenarios/paper-lot.toml") else {
        eprintln!("paper-lot.toml does not load");
        return;
    };
    let caches = space_caches(&sc);
    let occupied: BTreeMap<String, bool> = sc
        .spaces
        .iter()
        .map(|s| (s.id.clone(), s.occupied))
        .collect();
    let routes = match KernelRoutes::new(&sc) {
        Ok(mut k) => k.routes(&sc, sc.start, &occupied),
        Err(e) => {
            eprintln!("kernel: {e}");
            return;
        }
    };
    let world = sc.world();
    let cfg = OptimiserConfig {
        population: 20,
        generations: 50,
        ..OptimiserConfig::from_scenario(&sc)
    };
    let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(1).build() else {
        eprintln!("no rayon pool");
        return;
    };
    let opt = Optimiser::new(&sc.vehicle, &sc.margins, &world, &caches);
    let t = Instant::now();
    let once = pool.install(|| opt.optimise(sc.start, &routes, &cfg));
    let total_ms = t.elapsed().as_secs_f64() * 1e3;
    if let Err(e) = &once {
        eprintln!("plan failed: {e}");
    }
    pool.install(|| breakdown(&sc, &caches, &routes, total_ms));

    let mut g = c.benchmark_group("plan");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(5));
    g.bench_function("paper-lot, population 20, 50 generations, 1 thread", |b| {
        b.iter(|| {
            pool.install(|| black_box(opt.optimise(sc.start, &routes, &cfg).map(|p| p.fitness)))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
