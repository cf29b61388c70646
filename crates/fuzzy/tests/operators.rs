//! Norms at hand points, and AND/OR/NOT/weights/implication through an engine.

use fuzzy::{
    Defuzzifier, Engine, InputVariable, Membership, OutputVariable, RuleBlock, SNorm, TNorm, Term,
};

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

#[test]
fn norms_at_hand_points() {
    close(TNorm::Minimum.apply(0.3, 0.6), 0.3);
    close(TNorm::AlgebraicProduct.apply(0.3, 0.6), 0.18);
    close(TNorm::BoundedDifference.apply(0.3, 0.6), 0.0);
    close(TNorm::BoundedDifference.apply(0.7, 0.6), 0.3);
    close(SNorm::Maximum.apply(0.3, 0.6), 0.6);
    close(SNorm::AlgebraicSum.apply(0.3, 0.6), 0.72);
    close(SNorm::BoundedSum.apply(0.3, 0.6), 0.9);
    close(SNorm::BoundedSum.apply(0.7, 0.6), 1.0);
    close(SNorm::UnboundedSum.apply(0.7, 0.6), 1.3);
}

/// Two inputs on [0, 1] with a rising ramp `p` (so the degree equals the input)
/// and an output whose only term is a rising ramp: with min implication and
/// SmallestOfMaximum the output is exactly the firing degree of the rule.
fn degree_probe(rule: &str, conj: TNorm, disj: SNorm) -> Engine {
    let ramp = Membership::right_shoulder(0.0, 1.0);
    let ins = vec![
        InputVariable::new("a", 0.0, 1.0, vec![Term::new("p", ramp.clone())]),
        InputVariable::new("b", 0.0, 1.0, vec![Term::new("p", ramp.clone())]),
    ];
    let mut out = OutputVariable::new("y", 0.0, 1.0, vec![Term::new("up", ramp)]);
    out.defuzzifier = Defuzzifier::SmallestOfMaximum;
    out.default = -1.0;
    let mut block =
        RuleBlock::parse_mamdani("r", &[rule], &ins, std::slice::from_ref(&out)).unwrap();
    block.conjunction = Some(conj);
    block.disjunction = Some(disj);
    Engine::new("probe", ins, vec![out], vec![block]).unwrap()
}

fn degree(rule: &str, conj: TNorm, disj: SNorm, a: f64, b: f64) -> f64 {
    let mut e = degree_probe(rule, conj, disj);
    e.evaluate(&[a, b]).unwrap()[0].value
}

#[test]
fn and_or_not_weights_through_rules() {
    let (mn, pr, mx, ps) = (
        TNorm::Minimum,
        TNorm::AlgebraicProduct,
        SNorm::Maximum,
        SNorm::AlgebraicSum,
    );
    let r_and = "if a is p and b is p then y is up";
    let r_or = "if a is p or b is p then y is up";
    close(degree(r_and, mn, mx, 0.8, 0.5), 0.5);
    close(degree(r_and, pr, mx, 0.8, 0.5), 0.4);
    close(degree(r_or, mn, mx, 0.8, 0.5), 0.8);
    close(degree(r_or, mn, ps, 0.8, 0.5), 0.9);
    close(degree("if a is not p then y is up", mn, mx, 0.8, 0.5), 0.2);
    close(
        degree("if not (a is p and b is p) then y is up", mn, mx, 0.8, 0.5),
        0.5,
    );
    close(
        degree("if a is p then y is up with 0.5", mn, mx, 0.8, 0.5),
        0.4,
    );
    // precedence: a or (b and not a) = max(0.3, min(0.6, 0.7)) = 0.6
    close(
        degree(
            "if a is p or b is p and a is not p then y is up",
            mn,
            mx,
            0.3,
            0.6,
        ),
        0.6,
    );
    close(
        degree(
            "if (a is p or b is p) and a is not p then y is up",
            mn,
            mx,
            0.3,
            0.6,
        ),
        0.6,
    );
    close(
        degree(
            "if (a is p or b is p) and a is p then y is up",
            mn,
            mx,
            0.3,
            0.6,
        ),
        0.3,
    );
}

#[test]
fn no_rule_fired_gives_the_default_and_says_so() {
    let mut e = degree_probe("if a is p then y is up", TNorm::Minimum, SNorm::Maximum);
    let o = e.evaluate(&[0.0, 0.7]).unwrap()[0];
    assert!(!o.fired);
    assert_eq!(o.value, -1.0);
    let o = e.evaluate(&[0.25, 0.7]).unwrap()[0];
    assert!(o.fired);
    close(o.value, 0.25);
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let mut e = degree_probe("if a is p then y is up", TNorm::Minimum, SNorm::Maximum);
    assert!(e.evaluate(&[0.5]).is_err());
    assert!(e.evaluate(&[f64::NAN, 0.0]).is_err());
}

#[test]
fn min_and_product_implication_centroids() {
    // y = ramp 0->1 on [0, 1] fired at h = 0.5.
    // min:  area = h - h^2/2 = 0.375, moment = h^3/3 + h(1 - h^2)/2 = 0.2291666...
    // prod: h*x, centroid 2/3 whatever h.
    for (imp, want) in [
        (
            TNorm::Minimum,
            (0.5f64.powi(3) / 3.0 + 0.5 * 0.75 / 2.0) / 0.375,
        ),
        (TNorm::AlgebraicProduct, 2.0 / 3.0),
    ] {
        let mut e = degree_probe("if a is p then y is up", TNorm::Minimum, SNorm::Maximum);
        e.modify(|_, outs, blocks| {
            outs[0].defuzzifier = Defuzzifier::Centroid;
            blocks[0].implication = imp;
        })
        .unwrap();
        close(e.evaluate(&[0.5, 0.0]).unwrap()[0].value, want);
    }
}

#[test]
fn missing_operator_is_refused() {
    let ramp = Membership::right_shoulder(0.0, 1.0);
    let ins = vec![
        InputVariable::new("a", 0.0, 1.0, vec![Term::new("p", ramp.clone())]),
        InputVariable::new("b", 0.0, 1.0, vec![Term::new("p", ramp.clone())]),
    ];
    let outs = vec![OutputVariable::new(
        "y",
        0.0,
        1.0,
        vec![Term::new("up", ramp)],
    )];
    let mut block =
        RuleBlock::parse_mamdani("r", &["if a is p and b is p then y is up"], &ins, &outs).unwrap();
    block.conjunction = None;
    let err = Engine::new("e", ins, outs, vec![block]).unwrap_err();
    assert!(err.to_string().contains("no conjunction"), "{err}");
}

#[test]
fn long_conjunctions_and_disabled_parts() {
    // Five inputs, degree = input value; a five-leaf AND (evaluated on its tree, past
    // the flat fast path) gives min = 0.2, product 0.9*0.8*0.7*0.6*0.2.
    let ramp = Membership::right_shoulder(0.0, 1.0);
    let names = ["a", "b", "c", "d", "e"];
    let ins: Vec<InputVariable> = names
        .iter()
        .map(|n| InputVariable::new(*n, 0.0, 1.0, vec![Term::new("p", ramp.clone())]))
        .collect();
    let mut out = OutputVariable::new("y", 0.0, 1.0, vec![Term::new("up", ramp)]);
    out.defuzzifier = Defuzzifier::SmallestOfMaximum;
    out.default = -1.0;
    let outs = vec![out];
    let rule = "if a is p and b is p and c is p and d is p and e is p then y is up";
    let x = [0.9, 0.8, 0.7, 0.6, 0.2];
    for (conj, want) in [
        (TNorm::Minimum, 0.2),
        (TNorm::AlgebraicProduct, 0.9 * 0.8 * 0.7 * 0.6 * 0.2),
    ] {
        let mut b = RuleBlock::parse_mamdani("r", &[rule], &ins, &outs).unwrap();
        b.conjunction = Some(conj);
        let mut e = Engine::new("long", ins.clone(), outs.clone(), vec![b]).unwrap();
        close(e.evaluate(&x).unwrap()[0].value, want);
        // a disabled block never fires
        e.modify(|_, _, blocks| blocks[0].enabled = false).unwrap();
        let o = e.evaluate(&x).unwrap()[0];
        assert!(!o.fired && o.value == -1.0);
        // a disabled input has all memberships zero
        e.modify(|ins, _, blocks| {
            blocks[0].enabled = true;
            ins[4].enabled = false;
        })
        .unwrap();
        assert!(!e.evaluate(&x).unwrap()[0].fired);
    }
}
