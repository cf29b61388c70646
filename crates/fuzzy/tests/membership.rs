//! Each membership shape at hand-computed points.

use fuzzy::Membership;

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

#[test]
fn triangle_at_hand_points() {
    let t = Membership::Triangle {
        a: 1.0,
        b: 3.0,
        c: 7.0,
    };
    close(t.eval(0.0), 0.0);
    close(t.eval(1.0), 0.0);
    close(t.eval(2.0), 0.5); // (2-1)/(3-1)
    close(t.eval(3.0), 1.0);
    close(t.eval(5.0), 0.5); // (7-5)/(7-3)
    close(t.eval(6.0), 0.25);
    close(t.eval(8.0), 0.0);
}

#[test]
fn paper_eq16_order_is_peak_left_right() {
    // Eq. 16: mu = 1 + (x - a)/(a - b) on [b, a], 1 + (a - x)/(c - a) on [a, c].
    let t = Membership::triangle_eq16(3.0, 1.0, 7.0);
    for x in [1.5, 2.0, 2.9] {
        close(t.eval(x), 1.0 + (x - 3.0) / (3.0 - 1.0));
    }
    for x in [3.5, 5.0, 6.9] {
        close(t.eval(x), 1.0 + (3.0 - x) / (7.0 - 3.0));
    }
    close(t.eval(0.5), 0.0);
    close(t.eval(7.5), 0.0);
}

#[test]
fn degenerate_triangle_is_a_shoulder_inside_the_range() {
    let t = Membership::Triangle {
        a: 0.0,
        b: 0.0,
        c: 2.0,
    };
    close(t.eval(0.0), 1.0);
    close(t.eval(0.5), 0.75);
    close(t.eval(-0.1), 0.0);
}

#[test]
fn trapezoid_at_hand_points() {
    let t = Membership::Trapezoid {
        a: 0.0,
        b: 2.0,
        c: 4.0,
        d: 8.0,
    };
    close(t.eval(-1.0), 0.0);
    close(t.eval(1.0), 0.5);
    close(t.eval(2.0), 1.0);
    close(t.eval(3.0), 1.0);
    close(t.eval(6.0), 0.5);
    close(t.eval(7.0), 0.25);
    close(t.eval(9.0), 0.0);
}

#[test]
fn gaussian_at_hand_points() {
    let g = Membership::Gaussian {
        mean: 1.0,
        sigma: 2.0,
    };
    close(g.eval(1.0), 1.0);
    close(g.eval(3.0), (-0.5f64).exp()); // one sigma
    close(g.eval(-3.0), (-2.0f64).exp()); // two sigma
}

#[test]
fn shoulders_and_ramps() {
    let r = Membership::right_shoulder(2.0, 6.0);
    close(r.eval(1.0), 0.0);
    close(r.eval(3.0), 0.25);
    close(r.eval(6.0), 1.0);
    close(r.eval(100.0), 1.0);
    let l = Membership::left_shoulder(2.0, 6.0);
    close(l.eval(-100.0), 1.0);
    close(l.eval(2.0), 1.0);
    close(l.eval(3.0), 0.75);
    close(l.eval(6.0), 0.0);
    assert_eq!(
        l,
        Membership::Ramp {
            start: 6.0,
            end: 2.0
        }
    );
}

#[test]
fn piecewise_linear_is_constant_outside() {
    let p = Membership::PiecewiseLinear(vec![(0.0, 0.2), (2.0, 1.0), (4.0, 0.0)]);
    close(p.eval(-1.0), 0.2);
    close(p.eval(1.0), 0.6);
    close(p.eval(3.0), 0.5);
    close(p.eval(5.0), 0.0);
}

#[test]
fn validation_names_the_values() {
    let bad = Membership::Triangle {
        a: 3.0,
        b: 1.0,
        c: 7.0,
    };
    let msg = bad.validate().unwrap_err();
    assert!(msg.contains("3 1 7"), "{msg}");
    assert!(Membership::Gaussian {
        mean: 0.0,
        sigma: 0.0
    }
    .validate()
    .is_err());
    assert!(Membership::Ramp {
        start: 1.0,
        end: 1.0
    }
    .validate()
    .is_err());
    assert!(Membership::PiecewiseLinear(vec![(1.0, 0.0), (0.0, 1.0)])
        .validate()
        .is_err());
    assert!(Membership::PiecewiseLinear(vec![(0.0, 1.5)])
        .validate()
        .is_err());
}
