//! Every defuzzifier on aggregates computed by hand, and the exact centroid
//! against a 100000-point numeric centroid on random aggregates.

use fuzzy::{
    Defuzzifier, Engine, InputVariable, Membership, OutputVariable, Rule, RuleBlock, SNorm, TNorm,
    Term,
};

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() < tol, "{a} != {b}");
}

/// One input per output term, each with a rising ramp on [0, 1], so the input
/// value is the firing degree of rule k "if xk is p then y is tk".
fn engine(
    terms: Vec<Membership>,
    lo: f64,
    hi: f64,
    agg: SNorm,
    imp: TNorm,
    d: Defuzzifier,
) -> Engine {
    let ramp = Membership::right_shoulder(0.0, 1.0);
    let ins: Vec<InputVariable> = (0..terms.len())
        .map(|k| {
            InputVariable::new(
                format!("x{k}"),
                0.0,
                1.0,
                vec![Term::new("p", ramp.clone())],
            )
        })
        .collect();
    let mut out = OutputVariable::new(
        "y",
        lo,
        hi,
        terms
            .into_iter()
            .enumerate()
            .map(|(k, m)| Term::new(format!("t{k}"), m))
            .collect(),
    );
    out.aggregation = agg;
    out.defuzzifier = d;
    out.resolution = 20_000;
    let outs = vec![out];
    let rules: Vec<Rule> = (0..ins.len())
        .map(|k| Rule::parse(&format!("if x{k} is p then y is t{k}"), &ins, &outs).unwrap())
        .collect();
    let mut b = RuleBlock::mamdani("r", rules);
    b.implication = imp;
    Engine::new("t", ins, outs, vec![b]).unwrap()
}

fn tri(a: f64, b: f64, c: f64) -> Membership {
    Membership::Triangle { a, b, c }
}

fn run(e: &mut Engine, h: &[f64]) -> f64 {
    e.evaluate(h).unwrap()[0].value
}

/// A = Tri(0,2,4) fired 1 (area 2, centroid 2); B = Trap(6,7,9,10) clipped at
/// 0.5 (plateau [6.5, 9.5], area 1.75, centroid 8).
fn hand_pair(d: Defuzzifier) -> Engine {
    engine(
        vec![
            tri(0.0, 2.0, 4.0),
            Membership::Trapezoid {
                a: 6.0,
                b: 7.0,
                c: 9.0,
                d: 10.0,
            },
        ],
        0.0,
        10.0,
        SNorm::Maximum,
        TNorm::Minimum,
        d,
    )
}

#[test]
fn all_defuzzifiers_on_a_hand_checked_aggregate() {
    let h = [1.0, 0.5];
    // centroid (2*2 + 1.75*8) / 3.75 = 4.8
    close(run(&mut hand_pair(Defuzzifier::Centroid), &h), 4.8, 1e-12);
    // half area 1.875 lies in A: 1 + (1 - (4 - x)^2 / 4) = 1.875 -> x = 4 - sqrt(0.5)
    close(
        run(&mut hand_pair(Defuzzifier::Bisector), &h),
        4.0 - 0.5f64.sqrt(),
        1e-12,
    );
    // single maximum (mu = 1) at the peak of A
    for d in [
        Defuzzifier::SmallestOfMaximum,
        Defuzzifier::MeanOfMaximum,
        Defuzzifier::LargestOfMaximum,
    ] {
        close(run(&mut hand_pair(d), &h), 2.0, 1e-12);
    }
    // A at 0.4: A's clipped area 0.4 * (2.4 + 4) / 2 = 1.28; maximum is B's plateau.
    let h = [0.4, 0.5];
    close(
        run(&mut hand_pair(Defuzzifier::Centroid), &h),
        (1.28 * 2.0 + 1.75 * 8.0) / 3.03,
        1e-12,
    );
    close(
        run(&mut hand_pair(Defuzzifier::SmallestOfMaximum), &h),
        6.5,
        1e-12,
    );
    close(
        run(&mut hand_pair(Defuzzifier::LargestOfMaximum), &h),
        9.5,
        1e-12,
    );
    close(
        run(&mut hand_pair(Defuzzifier::MeanOfMaximum), &h),
        8.0,
        1e-12,
    );
}

#[test]
fn overlapping_terms_max_and_sum() {
    // A = Tri(0,4,8) at 1, B = Tri(4,8,12) clipped at 0.5 on [0, 12]: the envelope
    // is A up to x = 6, 0.5 on [6, 10], then B down to 0 at 12.
    // Area 2 + 1.5 + 2 + 0.5 = 6; moment 16/3 + 22/3 + 16 + 16/3 = 34 -> 17/3.
    let terms = || vec![tri(0.0, 4.0, 8.0), tri(4.0, 8.0, 12.0)];
    let mut e = engine(
        terms(),
        0.0,
        12.0,
        SNorm::Maximum,
        TNorm::Minimum,
        Defuzzifier::Centroid,
    );
    close(run(&mut e, &[1.0, 0.5]), 17.0 / 3.0, 1e-12);
    // Product implication and unbounded sum: area 4 + 2, moment 4*4 + 2*8 -> 16/3.
    let mut e = engine(
        terms(),
        0.0,
        12.0,
        SNorm::UnboundedSum,
        TNorm::AlgebraicProduct,
        Defuzzifier::Centroid,
    );
    close(run(&mut e, &[1.0, 0.5]), 16.0 / 3.0, 1e-12);
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_term(r: &mut Lcg, lo: f64, hi: f64) -> Membership {
    let w = hi - lo;
    let mut p: Vec<f64> = (0..4).map(|_| lo - 0.1 * w + 1.2 * w * r.next()).collect();
    p.sort_by(f64::total_cmp);
    match (r.next() * 5.0) as usize {
        0 => tri(p[0], p[1], p[3]),
        1 => Membership::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        2 => Membership::Ramp {
            start: p[0],
            end: p[2],
        },
        3 => Membership::Ramp {
            start: p[3],
            end: p[1],
        },
        _ => Membership::PiecewiseLinear(vec![
            (p[0], 0.0),
            (p[1], r.next()),
            (p[2], 1.0),
            (p[3], 0.0),
        ]),
    }
}

fn numeric_centroid(e: &Engine, lo: f64, hi: f64, n: usize) -> f64 {
    let dx = (hi - lo) / n as f64;
    let (mut a, mut m) = (0.0, 0.0);
    for i in 0..n {
        let x = lo + (i as f64 + 0.5) * dx;
        let mu = e.aggregate_at(0, x);
        a += mu;
        m += x * mu;
    }
    m / a
}

#[test]
fn exact_centroid_matches_dense_numeric_integration() {
    let mut r = Lcg(42);
    let mut checked = 0;
    for case in 0..60 {
        let (lo, hi) = (-50.0 + 20.0 * r.next(), 10.0 + 90.0 * r.next());
        let n = 2 + (r.next() * 6.0) as usize;
        let terms: Vec<Membership> = (0..n).map(|_| random_term(&mut r, lo, hi)).collect();
        let agg = [SNorm::Maximum, SNorm::BoundedSum, SNorm::UnboundedSum][case % 3];
        let imp = [
            TNorm::Minimum,
            TNorm::AlgebraicProduct,
            TNorm::BoundedDifference,
        ][(case / 3) % 3];
        let mut e = engine(terms, lo, hi, agg, imp, Defuzzifier::Centroid);
        let h: Vec<f64> = (0..n)
            .map(|_| if r.next() < 0.2 { 0.0 } else { r.next() })
            .collect();
        let o = e.evaluate(&h).unwrap()[0];
        let numeric = numeric_centroid(&e, lo, hi, 100_000);
        if numeric.is_nan() {
            assert_eq!(o.value, e.outputs()[0].default);
            continue;
        }
        assert!(
            (o.value - numeric).abs() < 1e-6 * (hi - lo),
            "case {case} {agg:?} {imp:?}: exact {} numeric {numeric}",
            o.value
        );
        checked += 1;
    }
    assert!(checked > 40, "only {checked} non-empty aggregates");
}

#[test]
fn sampled_fallback_for_gaussian_and_algebraic_sum() {
    // Sampling at resolution 20000: trapezoid error is far below 1e-6 of the range.
    let mut r = Lcg(7);
    for case in 0..10 {
        let mut terms = vec![
            random_term(&mut r, 0.0, 10.0),
            random_term(&mut r, 0.0, 10.0),
        ];
        terms.push(Membership::Gaussian {
            mean: 10.0 * r.next(),
            sigma: 0.5 + r.next(),
        });
        let agg = if case % 2 == 0 {
            SNorm::AlgebraicSum
        } else {
            SNorm::Maximum
        };
        let mut e = engine(terms, 0.0, 10.0, agg, TNorm::Minimum, Defuzzifier::Centroid);
        let o = e.evaluate(&[r.next(), r.next(), 0.1 + r.next()]).unwrap()[0];
        close(o.value, numeric_centroid(&e, 0.0, 10.0, 100_000), 1e-5);
    }
}

#[test]
fn bounded_sum_caps_at_one() {
    // Two identical triangles fired at 0.75 each: sum 1.5 min 1 -> Tri(0,5,10)
    // clipped at... min(1, 2 * min(0.75, tri)): symmetric, centroid 5; SoM where
    // 2 tri = 1 -> tri = 0.5 -> x = 2.5.
    let t = || vec![tri(0.0, 5.0, 10.0), tri(0.0, 5.0, 10.0)];
    let mut e = engine(
        t(),
        0.0,
        10.0,
        SNorm::BoundedSum,
        TNorm::Minimum,
        Defuzzifier::SmallestOfMaximum,
    );
    close(run(&mut e, &[0.75, 0.75]), 2.5, 1e-12);
    let mut e = engine(
        t(),
        0.0,
        10.0,
        SNorm::BoundedSum,
        TNorm::Minimum,
        Defuzzifier::Centroid,
    );
    close(run(&mut e, &[0.75, 0.75]), 5.0, 1e-12);
}
