//! Faults as tests: sensor noise, a steering-rate limit, the target space taken during
//! the final reverse manoeuvre, and an obstacle appearing on the path ahead, on the
//! ideal car with the faults laid over it. Each run drives with the safety guard off and
//! must end without a single step or motion in contact, parked or failed with a reason.
//!
//! Every test runs paper-lot, whose caches are built once for the file (they do not
//! depend on the events or the faults: occupancy is the same in every test).

mod common;

use autopark::collision::Margins;
use autopark::collision::{Obstacle, ObstacleId, ObstacleKind, World};
use autopark::control::TwoStageController;
use autopark::geometry::Polygon;
use autopark::io::run_record::{Outcome, RunRecord};
use autopark::kernel::routes::KernelRoutes;
use autopark::manoeuvre::cache::{space_caches, SpaceCache};
use autopark::model::path::Gear;
use autopark::model::plant::{Noise, PlantParams};
use autopark::model::scenario::{Event, EventKind, Scenario};
use autopark::model::vehicle::Pose;
use autopark::sim::{simulate_with_caches, SimOptions};
use glam::DVec2;
use std::sync::OnceLock;

fn lot() -> Scenario {
    common::paper_lot()
}

fn caches() -> Vec<SpaceCache> {
    static C: OnceLock<Vec<SpaceCache>> = OnceLock::new();
    C.get_or_init(|| space_caches(&lot())).clone()
}

fn run(sc: &Scenario, noise: Noise) -> RunRecord {
    let mut ctrl = TwoStageController::paper_unoptimised();
    let mut source = KernelRoutes::new(sc).expect("lot net");
    let mut opts = SimOptions::from_scenario(sc);
    opts.set_plant(PlantParams::ideal().with_noise(&noise));
    opts.plant_seed = 11;
    opts.guard = false;
    let r = simulate_with_caches(sc, &mut ctrl, &mut source, &opts, &caches());
    println!(
        "{:?} `{}` space {:?} replans {} contacts {} err {:.3} m {:.2} deg events {:?}",
        r.outcome,
        r.reason,
        r.space,
        r.replans,
        r.collisions,
        r.final_error_m,
        r.final_error_deg,
        r.events
            .iter()
            .map(|e| format!("{:.2}:{}:{}", e.t, e.kind, e.detail))
            .collect::<Vec<_>>()
    );
    r
}

/// No contact (the guard is off), and either parked within the tolerance or failed with
/// a reason.
fn safe_end(r: &RunRecord) {
    assert_eq!(r.collisions, 0, "{:?}", r.events);
    assert_eq!(r.touching_motions, 0, "{:?}", r.events);
    assert_eq!(r.guard_stops, 0);
    match r.outcome {
        Outcome::Parked => assert!(r.reason.is_empty()),
        Outcome::Failed | Outcome::Timeout => assert!(!r.reason.is_empty()),
    }
}

fn baseline() -> &'static RunRecord {
    static B: OnceLock<RunRecord> = OnceLock::new();
    B.get_or_init(|| run(&lot(), Noise::default()))
}

#[test]
fn the_fault_free_baseline_parks() {
    let r = baseline();
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.replans, 0);
}

#[test]
fn pose_and_heading_noise_cause_no_contact() {
    let noise = Noise {
        pose_m: 0.02,
        heading_rad: 0.5f64.to_radians(),
        ..Noise::default()
    };
    let r = run(&lot(), noise);
    safe_end(&r);
    // The faults were applied: the trajectory differs from the fault-free one.
    let b = baseline();
    let differs = r
        .steps
        .iter()
        .zip(&b.steps)
        .any(|(a, b)| (a.x - b.x).abs() + (a.y - b.y).abs() > 1e-6);
    assert!(differs, "the noise changed nothing");
}

/// Runs with a steering-rate limit and checks what can be asserted whatever the outcome:
/// the applied steering never moved faster than the limit between driven steps.
fn rate_limited(rate_deg_s: f64) -> RunRecord {
    let rate = rate_deg_s.to_radians();
    let noise = Noise {
        steer_rad: 0.5f64.to_radians(),
        steer_rate_limit_rad_s: Some(rate),
        ..Noise::default()
    };
    let sc = lot();
    let r = run(&sc, noise);
    let dt = sc.controller.dt_s;
    for w in r.steps.windows(2) {
        // A segment's closing record (v = 0) reports phi = 0, not the wheels.
        if w[0].plan == w[1].plan && w[0].v != 0.0 && w[1].v != 0.0 {
            assert!(
                (w[1].phi - w[0].phi).abs() <= rate * dt + 1e-9,
                "steering jumped {} rad in {dt} s at t = {}",
                (w[1].phi - w[0].phi).abs(),
                w[1].t
            );
        }
    }
    r
}

/// At 180 deg/s the wheels lag the arcs family's full-lock switches only a little: no
/// contact, though the car may end outside the parking tolerance. It then plans again
/// from where it stopped; if every re-plan also ends outside, it gives up (`failed`,
/// with the count in the reason).
#[test]
fn steering_noise_and_a_fast_rate_limit_cause_no_contact() {
    let r = rate_limited(180.0);
    safe_end(&r);
    if r.outcome == Outcome::Failed {
        assert!(
            r.reason.contains("outside tolerance") || r.reason.starts_with("gave up after"),
            "{}",
            r.reason
        );
        assert!(
            r.events
                .iter()
                .any(|e| e.detail.contains("outside tolerance")),
            "{:?}",
            r.events
        );
    }
}

/// A realistic road-wheel rate (30 deg/s) makes the tracker lag every full-lock switch;
/// before the simulator's safety stop the car drifted into a parked car (179 steps in
/// contact on paper-lot; 60 deg/s: 141, 120 deg/s: 56, 180 deg/s: 0). Now it stops
/// before the step that would touch and plans again (or fails with the reason).
#[test]
fn steering_rate_limit_30_deg_s_causes_no_contact() {
    safe_end(&rate_limited(30.0));
}

/// The steps of the first plan's last run of reverse gear: the final reverse manoeuvre.
fn final_reverse(r: &RunRecord) -> Vec<&autopark::io::run_record::SimStep> {
    let first: Vec<_> = r.steps.iter().filter(|s| s.plan == 0).collect();
    let end = first
        .iter()
        .rposition(|s| s.gear == Gear::Reverse && s.v != 0.0);
    let Some(end) = end else { return Vec::new() };
    let mut start = end;
    while start > 0 && first[start - 1].gear == Gear::Reverse {
        start -= 1;
    }
    first[start..=end].to_vec()
}

#[test]
fn target_taken_during_the_final_reverse_stops_without_contact() {
    let base = lot();
    let b = baseline();
    let target = b.plans[0].space.clone();
    let space = base.space(&target).expect("target exists");
    let outline = World {
        boundary: None,
        obstacles: vec![Obstacle {
            id: ObstacleId::Named(target.clone()),
            kind: ObstacleKind::ParkedCar,
            polygon: space.polygon().expect("space outline"),
        }],
    };
    let rev = final_reverse(b);
    assert!(!rev.is_empty(), "the first plan ends in reverse");
    // The last step of that manoeuvre at which the car is still clear of the space:
    // another car can take the space only while ours is not in it.
    let clear = |s: &&&autopark::io::run_record::SimStep| -> bool {
        let fp = base.vehicle.footprint(Pose::new(s.x, s.y, s.theta));
        outline.slack(&fp, &Margins::ZERO).distance_m > 0.05
    };
    let at = rev
        .iter()
        .rev()
        .find(clear)
        .expect("the manoeuvre starts outside");
    let mut sc = base.clone();
    sc.events.push(Event {
        at_s: at.t,
        kind: EventKind::Occupy(target.clone()),
    });
    let r = run(&sc, Noise::default());
    safe_end(&r);
    // The car stopped at that step and planned again for another space, or gave up.
    assert!(r
        .events
        .iter()
        .any(|e| e.kind == "stop" && e.detail.contains(&target)));
    assert!(r.replans >= 1 || r.outcome == Outcome::Failed);
    if r.outcome == Outcome::Parked {
        assert_ne!(r.space.as_deref(), Some(target.as_str()));
    }
}

#[test]
fn obstacle_on_the_path_ahead_stops_without_contact() {
    let base = lot();
    let b = baseline();
    // At 2 s the car drives the first segment; put a 0.6 m box on the plan 3 m ahead of
    // the front bumper (the path is the rear axle's).
    let now = b
        .steps
        .iter()
        .find(|s| s.t >= 2.0)
        .expect("the run lasts 2 s");
    let here = DVec2::new(now.x, now.y);
    let mut travelled = 0.0;
    let mut prev = here;
    let mut ahead = None;
    for p in b.plans[0].segments.iter().flat_map(|s| s.poses.iter()) {
        let q = DVec2::new(p[0], p[1]);
        if ahead.is_none() && (q - here).length() < 0.3 {
            travelled = 0.0;
            prev = q;
            ahead = Some(q);
            continue;
        }
        if ahead.is_some() {
            travelled += (q - prev).length();
            prev = q;
            if travelled >= 3.0 + base.vehicle.wheelbase + base.vehicle.front_overhang {
                ahead = Some(q);
                break;
            }
        }
    }
    let c = ahead.expect("the plan passes the car's position");
    let h = 0.3;
    let box_ = Polygon::new(vec![
        c + DVec2::new(-h, -h),
        c + DVec2::new(h, -h),
        c + DVec2::new(h, h),
        c + DVec2::new(-h, h),
    ])
    .expect("a square");
    let mut sc = base.clone();
    sc.events.push(Event {
        at_s: now.t,
        kind: EventKind::Obstacle(Obstacle {
            id: ObstacleId::Named("cone".into()),
            kind: ObstacleKind::Other,
            polygon: box_,
        }),
    });
    let r = run(&sc, Noise::default());
    safe_end(&r);
    assert!(r
        .events
        .iter()
        .any(|e| e.kind == "stop" && e.detail.contains("cone blocks")));
    // The car stopped at the step the cone appeared.
    let stop = r.events.iter().find(|e| e.kind == "stop").expect("stopped");
    assert!((stop.t - now.t).abs() < 1e-9);
    assert!(r.replans >= 1 || r.outcome == Outcome::Failed);
}
