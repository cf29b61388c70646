//! The controller's definition: tables, terms, hand-computed evaluations, FLL.

use autopark::control::{control_inputs, TwoStageController, ANGLE_TERMS, TABLE1, TABLE2};
use autopark::model::path::Gear;
use autopark::model::vehicle::Pose;
use fuzzy::Membership;

#[test]
fn paper_controller_builds_and_table1_is_its_formula() {
    let c = TwoStageController::paper_unoptimised();
    assert_eq!(c.stage1().rule_blocks()[0].rules.len(), 49);
    assert_eq!(c.stage2().rule_blocks()[0].rules.len(), 28);
    // Table 1 = clamp(2 i1 - c(i2)) with the documented saturation of the correction.
    for i1 in -3..=3i32 {
        for i2 in -3..=3i32 {
            let lim = match i1.abs() {
                0 | 1 => 2,
                2 => 1,
                _ => 0,
            };
            let want = (2 * i1 - i2.clamp(-lim, lim)).clamp(-3, 3) + 3;
            assert_eq!(
                i32::from(TABLE1[(i1 + 3) as usize][(i2 + 3) as usize]),
                want,
                "u1 {i1} u2 {i2}"
            );
        }
    }
    // both tables are antisymmetric, and phi is monotone in theta_e in every row
    for i in 0..7 {
        for j in 0..7 {
            assert_eq!(TABLE1[i][j] + TABLE1[6 - i][6 - j], 6);
        }
    }
    for row in &TABLE2 {
        for j in 0..7 {
            assert_eq!(row[j] + row[6 - j], 6);
        }
        assert!(row.windows(2).all(|w| w[0] <= w[1]));
    }
    // stage 2 steers no harder near the goal than far from it
    let mag = |r: usize, j: usize| (i32::from(TABLE2[r][j]) - 3).abs();
    for j in 0..7 {
        assert!(mag(0, j) <= mag(1, j) && mag(1, j) <= mag(2, j) && mag(2, j) <= mag(3, j));
    }
}

#[test]
fn angle_terms_equally_partition_the_domain() {
    let c = TwoStageController::paper_unoptimised();
    let e = c.combined_engine();
    for v in e.inputs().iter().filter(|v| v.name != "d_e") {
        assert_eq!((v.min, v.max), (-180.0, 180.0));
        for (k, t) in v.terms.iter().enumerate() {
            assert_eq!(t.name, ANGLE_TERMS[k]);
            let peak = -180.0 + 60.0 * k as f64;
            assert_eq!(
                t.membership,
                Membership::Triangle {
                    a: peak - 60.0,
                    b: peak,
                    c: peak + 60.0
                }
            );
        }
    }
    let phi = &e.outputs()[1];
    assert_eq!((phi.name.as_str(), phi.min, phi.max), ("phi", -45.0, 45.0));
    assert_eq!(
        phi.terms[6].membership,
        Membership::Triangle {
            a: 30.0,
            b: 45.0,
            c: 60.0
        }
    );
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-9, "{a} != {b}");
}

#[test]
fn hand_computed_evaluations() {
    let mut c = TwoStageController::paper_unoptimised();
    // u1 = u2 = 0: only (ZE, ZE) -> ZE fires; symmetric triangle -> 0; phi 0.
    let o = c.evaluate_deg(0.0, 0.0, 30.0).unwrap();
    close(o.theta_e_deg, 0.0);
    close(o.phi_deg, 0.0);
    // u1 = 60 (PS = 1), u2 = 0 (ZE = 1): only (PS, ZE) -> PM fires fully; the PM
    // triangle 60-120-180 lies inside the range, centroid 120. Stage 2 at d_e = 50
    // (FR = 1) and theta_e = 120 (PM = 1) -> PB: the triangle 30-45-60 cut at 45
    // is the right triangle on [30, 45], centroid 30 + 2/3 * 15 = 40.
    let o = c.evaluate_deg(60.0, 0.0, 50.0).unwrap();
    close(o.theta_e_deg, 120.0);
    close(o.phi_deg, 40.0);
    // Same heading command at the goal (d_e = 0, VN = 1): PM -> phi PM = 30.
    let o = c.evaluate_deg(60.0, 0.0, 0.0).unwrap();
    close(o.phi_deg, 30.0);
    // Half-way u1 = 30 (ZE = PS = 0.5), u2 = 0: ZE and PM clipped at 0.5, equal
    // areas 0.5 * (120 + 60) / 2 = 45 each, centroids 0 and 120 -> 60.
    let o = c.evaluate_deg(30.0, 0.0, 50.0).unwrap();
    close(o.theta_e_deg, 60.0);
    // Mirror symmetry: negating both inputs negates both outputs.
    for (u1, u2, d) in [(17.0, -33.0, 3.0), (-95.0, 140.0, 12.0), (5.0, 170.0, 0.4)] {
        let a = c.evaluate_deg(u1, u2, d).unwrap();
        let b = c.evaluate_deg(-u1, -u2, d).unwrap();
        close(a.theta_e_deg, -b.theta_e_deg);
        close(a.phi_deg, -b.phi_deg);
    }
}

#[test]
fn split_stages_match_the_combined_engine_evaluated_twice() {
    // How another tool runs the FLL file: pass 1 gives theta_e, pass 2 gives phi.
    let mut c = TwoStageController::paper_unoptimised();
    let mut e = c.combined_engine().clone();
    for (u1, u2, d) in [
        (12.0, -40.0, 4.0),
        (-150.0, 20.0, 70.0),
        (33.0, 33.0, 1.0),
        (-7.5, 100.0, 9.0),
    ] {
        let te = e.evaluate(&[u1, u2, d, 0.0]).unwrap()[0].value;
        let phi = e.evaluate(&[u1, u2, d, te]).unwrap()[1].value;
        let o = c.evaluate_deg(u1, u2, d).unwrap();
        close(o.theta_e_deg, te);
        close(o.phi_deg, phi);
    }
}

#[test]
fn fll_round_trip_and_the_shipped_file() {
    let c = TwoStageController::paper_unoptimised();
    let text = c.to_fll();
    let again = TwoStageController::from_fll(&text).unwrap();
    assert_eq!(again.combined_engine(), c.combined_engine());
    let shipped = include_str!("../../../controllers/paper-unoptimised.fll");
    assert_eq!(
        shipped, text,
        "controllers/paper-unoptimised.fll is out of date"
    );
    // a file without the stage-2 block is refused with a layout error, not a panic
    let cut = text.split("RuleBlock: stage2").next().unwrap_or("");
    assert!(matches!(
        TwoStageController::from_fll(cut),
        Err(autopark::control::ControllerError::Layout(_))
    ));
    assert!(TwoStageController::from_fll("Engine: x\n").is_err());
}

#[test]
fn steering_signs_forward_and_reverse() {
    let mut c = TwoStageController::paper_unoptimised();
    let car = Pose::new(0.0, 0.0, 0.0);
    // forward, goal ahead-left: steer left
    let s = c
        .steer(car, Pose::new(10.0, 3.0, 0.0), Gear::Forward)
        .unwrap();
    assert!(s.phi_rad > 0.0);
    // reverse, goal behind-left: reversing with phi > 0 turns the heading clockwise,
    // which swings the rear (the direction of travel) to the left
    let s = c
        .steer(car, Pose::new(-10.0, 3.0, 0.0), Gear::Reverse)
        .unwrap();
    assert!(s.phi_rad > 0.0, "{}", s.phi_rad);
    // the virtual car faces theta + pi: its u1 is the bearing error seen from the rear
    let ci = control_inputs(
        Pose::new(0.0, 0.0, std::f64::consts::PI),
        Pose::new(-10.0, 3.0, std::f64::consts::PI),
    );
    close(s.inputs.u1, ci.u1);
    // mirrored goal, mirrored steering
    let a = c
        .steer(car, Pose::new(8.0, 2.0, 0.3), Gear::Forward)
        .unwrap();
    let b = c
        .steer(car, Pose::new(8.0, -2.0, -0.3), Gear::Forward)
        .unwrap();
    close(a.phi_rad, -b.phi_rad);
}
