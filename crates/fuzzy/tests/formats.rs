//! FLL and FCL: round trips give equal engines; malformed files give line errors.

use fuzzy::fcl::{from_fcl, to_fcl};
use fuzzy::fll::{from_fll, to_fll};
use fuzzy::{Defuzzifier, FuzzyError, SNorm, TNorm};

const TIPPER_FLL: &str = "\
# the classic tipper, with every construct this crate reads
Engine: tipper
  description: tip from service and food
InputVariable: service
  description: 0 bad .. 10 excellent
  enabled: true
  range: 0 10
  lock-range: true
  term: poor Gaussian 0 1.5
  term: good Triangle 2 5 8
  term: excellent Ramp 7 10
InputVariable: food
  enabled: true
  range: 0 10
  lock-range: false
  term: rancid Trapezoid 0 0 1 3
  term: delicious Discrete 7 0 9 1 10 1
OutputVariable: tip
  enabled: true
  range: 0 30
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 500
  default: 15
  lock-previous: false
  term: cheap Triangle 0 5 10
  term: average Triangle 10 15 20
  term: generous Triangle 20 25 30
RuleBlock: mamdani
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if service is poor or food is rancid then tip is cheap
  rule: if service is good then tip is average
  rule: if service is excellent and food is not rancid then tip is generous with 0.75
  rule: if (service is good or service is excellent) and food is delicious then tip is generous
";

#[test]
fn fll_round_trip_gives_an_equal_engine() {
    let a = from_fll(TIPPER_FLL).unwrap();
    assert_eq!(a.inputs().len(), 2);
    assert!(a.inputs()[0].lock_range);
    assert_eq!(a.outputs()[0].resolution, 500);
    assert_eq!(a.rule_blocks()[0].rules.len(), 4);
    assert_eq!(a.rule_blocks()[0].rules[2].weight, 0.75);
    let text = to_fll(&a);
    let b = from_fll(&text).unwrap();
    assert_eq!(a, b);
    assert_eq!(text, to_fll(&b));
}

#[test]
fn fll_with_other_operators_round_trips() {
    let text = TIPPER_FLL
        .replace("aggregation: Maximum", "aggregation: AlgebraicSum")
        .replace("conjunction: Minimum", "conjunction: AlgebraicProduct")
        .replace("implication: Minimum", "implication: AlgebraicProduct")
        .replace("Centroid 500", "Bisector 500");
    let a = from_fll(&text).unwrap();
    assert_eq!(a.outputs()[0].aggregation, SNorm::AlgebraicSum);
    assert_eq!(a.outputs()[0].defuzzifier, Defuzzifier::Bisector);
    assert_eq!(a.rule_blocks()[0].implication, TNorm::AlgebraicProduct);
    assert_eq!(from_fll(&to_fll(&a)).unwrap(), a);
}

#[test]
fn fll_to_fcl_to_engine_evaluates_the_same() {
    // FCL cannot say lock-range or resolution, and points replace Discrete, but the
    // inference must agree wherever the input lies in range.
    let text = TIPPER_FLL
        .replace("lock-range: true", "lock-range: false")
        .replace("Centroid 500", "Centroid 1000");
    let mut a = from_fll(&text).unwrap();
    let mut b = from_fcl(&to_fcl(&a)).unwrap();
    for (s, f) in [(1.0, 2.0), (5.0, 5.0), (8.5, 9.5), (9.9, 0.2)] {
        let va = a.evaluate(&[s, f]).unwrap()[0].value;
        let vb = b.evaluate(&[s, f]).unwrap()[0].value;
        assert!((va - vb).abs() < 1e-12, "{s} {f}: {va} vs {vb}");
    }
}

const TIPPER_FCL: &str = "\
(* tipper in IEC 61131-7 form *)
FUNCTION_BLOCK tipper
VAR_INPUT
    service : REAL;
    food : REAL;
END_VAR
VAR_OUTPUT
    tip : REAL;
END_VAR
FUZZIFY service
    TERM poor := (0, 1) (4, 0);
    TERM good := (1, 0) (4, 1) (6, 1) (9, 0);
    TERM excellent := (6, 0) (9, 1);
    TERM odd := (0, 0) (3, 0.5) (5, 0.5) (10, 0);
END_FUZZIFY
FUZZIFY food
    RANGE := (0 .. 10);
    TERM rancid := TRIAN 0 0 3;
    TERM delicious := GAUSS 9 1.5;
END_FUZZIFY
DEFUZZIFY tip
    TERM cheap := (0,0) (5,1) (10,0);
    TERM average := (10,0) (15,1) (20,0);
    TERM generous := (20,0) (25,1) (30,0);
    METHOD : COA;
    DEFAULT := 0;
    RANGE := (0 .. 30);
END_DEFUZZIFY
RULEBLOCK No1
    AND : MIN;
    OR : MAX;
    ACT : MIN;
    ACCU : BSUM;
    RULE 1 : IF service IS poor OR food IS rancid THEN tip IS cheap;
    RULE 2 : IF service IS good THEN tip IS average;  // comment
    RULE 3 : IF service IS excellent AND NOT food IS rancid
             THEN tip IS generous WITH 0.5;
    RULE 4 : IF service IS odd THEN tip IS average;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn fcl_round_trip_gives_an_equal_engine() {
    let a = from_fcl(TIPPER_FCL).unwrap();
    // the range of `service` is inferred from its points, [0, 10]
    assert_eq!((a.inputs()[0].min, a.inputs()[0].max), (0.0, 10.0));
    assert_eq!(a.outputs()[0].aggregation, SNorm::BoundedSum);
    assert_eq!(a.outputs()[0].defuzzifier, Defuzzifier::Bisector);
    // points that spell standard shapes became those shapes
    assert!(
        matches!(a.inputs()[0].terms[0].membership, fuzzy::Membership::Ramp { start, end } if start == 4.0 && end == 0.0)
    );
    assert!(matches!(
        a.inputs()[0].terms[1].membership,
        fuzzy::Membership::Trapezoid { .. }
    ));
    assert!(matches!(
        a.inputs()[0].terms[3].membership,
        fuzzy::Membership::PiecewiseLinear(_)
    ));
    let text = to_fcl(&a);
    let b = from_fcl(&text).unwrap();
    assert_eq!(a, b);
    assert_eq!(text, to_fcl(&b));
    // and FCL -> FLL -> engine is the same engine too
    assert_eq!(from_fll(&to_fll(&a)).unwrap(), a);
}

fn line_of(e: FuzzyError) -> (usize, String) {
    match e {
        FuzzyError::Parse { line, message } => (line, message),
        other => panic!("not a parse error: {other}"),
    }
}

#[test]
fn malformed_fll_names_line_and_token() {
    let cases: [(&str, &str, usize, &str); 7] = [
        (
            "range: 0 10\n  lock-range: true",
            "range: 0 ten\n  lock-range: true",
            7,
            "`ten`",
        ),
        (
            "term: good Triangle 2 5 8",
            "term: good Triangel 2 5 8",
            10,
            "`Triangel`",
        ),
        (
            "term: good Triangle 2 5 8",
            "term: good Triangle 2 5",
            10,
            "needs 3 parameters",
        ),
        (
            "term: good Triangle 2 5 8",
            "term: good Triangle 8 5 2",
            10,
            "8 5 2",
        ),
        ("default: 15", "default: nan", 24, "finite"),
        ("then tip is average", "then tip is averag", 36, "`averag`"),
        (
            "implication: Minimum",
            "implication: Minimal",
            33,
            "`Minimal`",
        ),
    ];
    for (from, to, want_line, want) in cases {
        let bad = TIPPER_FLL.replacen(from, to, 1);
        assert_ne!(bad, TIPPER_FLL, "{from}");
        let (line, msg) = line_of(from_fll(&bad).unwrap_err());
        assert_eq!(line, want_line, "{msg}");
        assert!(msg.contains(want), "{msg}");
    }
    let (line, msg) = line_of(from_fll("Engine: e\nfoo bar\n").unwrap_err());
    assert_eq!((line, msg.contains("foo bar")), (2, true));
}

#[test]
fn malformed_fcl_names_line_and_token() {
    let cases: [(&str, &str, usize, &str); 6] = [
        (
            "TERM poor := (0, 1) (4, 0);",
            "TERM poor := (0, 1) (4 0);",
            11,
            "`0`",
        ),
        ("METHOD : COA;", "METHOD : XYZ;", 25, "`XYZ`"),
        ("ACCU : BSUM;", "ACCU : BSUMM;", 33, "`BSUMM`"),
        (
            "THEN tip IS average;  // comment",
            "THEN tipp IS average;",
            35,
            "`tipp`",
        ),
        (
            "TERM rancid := TRIAN 0 0 3;",
            "TERM rancid := TRIAN 0 3;",
            18,
            "needs 3",
        ),
        (
            "END_FUZZIFY\nDEFUZZIFY",
            "END_FUZZ\nDEFUZZIFY",
            20,
            "`END_FUZZ`",
        ),
    ];
    for (from, to, want_line, want) in cases {
        let bad = TIPPER_FCL.replacen(from, to, 1);
        assert_ne!(bad, TIPPER_FCL, "{from}");
        let (line, msg) = line_of(from_fcl(&bad).unwrap_err());
        assert_eq!(line, want_line, "{msg}");
        assert!(msg.contains(want), "{msg}");
    }
    let (line, _) = line_of(from_fcl("FUNCTION_BLOCK x\n(* never closed\n").unwrap_err());
    assert_eq!(line, 2);
    assert!(from_fcl("").is_err());
}

/// The sampling resolution is bounded in the engine too, not only in the FLL reader, so
/// an engine built in code cannot ask for 2*10^9 samples per evaluation either.
#[test]
fn a_resolution_past_the_bound_is_refused_by_the_engine() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../controllers/paper-unoptimised.fll"
    ))
    .unwrap();
    let engine = fuzzy::fll::from_fll(&text).unwrap();
    let build = |resolution: usize| {
        let mut outputs = engine.outputs().to_vec();
        outputs[0].resolution = resolution;
        fuzzy::Engine::new(
            "bounded",
            engine.inputs().to_vec(),
            outputs,
            engine.rule_blocks().to_vec(),
        )
    };
    let e = build(2_000_000_000).unwrap_err().to_string();
    assert!(e.contains("2000000000") && e.contains("1000000"), "{e}");
    assert!(build(fuzzy::MAX_RESOLUTION).is_ok());
}
