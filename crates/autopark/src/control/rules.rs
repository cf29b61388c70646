//! The paper-unoptimised design: terms, rule tables 1 and 2, and the FLL engine
//! that holds both stages.
//!
//! See the [module documentation](super) for the tables and the reasons behind
//! each pattern.

use fuzzy::{Engine, InputVariable, Membership, OutputVariable, Rule, RuleBlock, Term};

/// Names of the seven angle terms, from most negative to most positive.
pub const ANGLE_TERMS: [&str; 7] = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"];

/// Names of the distance terms of `d_e`, from nearest to farthest.
pub const DISTANCE_TERMS: [&str; 4] = ["VN", "NR", "MD", "FR"];

/// Range of `u1`, `u2` and `theta_e`, degrees.
pub const ANGLE_RANGE_DEG: f64 = 180.0;
/// Range of `phi`, degrees.
pub const PHI_RANGE_DEG: f64 = 45.0;
/// Range of `d_e`, metres.
pub const DISTANCE_RANGE_M: f64 = 100.0;

/// Table 1: `theta_e` term index (0 = NB .. 6 = PB) for `[u1][u2]`, both indexed
/// NB..PB. Built as `clamp(2 i1 - c, -3, 3)` with `i` the signed index (-3..3)
/// and `c` the u2 correction `clamp(i2, -2, 2)` when `|i1| <= 1`, `clamp(i2, -1, 1)`
/// when `|i1| = 2` (where it no longer changes the saturated result), none when
/// `|i1| = 3`; see the module docs for why.
pub const TABLE1: [[u8; 7]; 7] = [
    //  u2: NB  NM  NS  ZE  PS  PM  PB
    [0, 0, 0, 0, 0, 0, 0], // u1 NB
    [0, 0, 0, 0, 0, 0, 0], // u1 NM
    [3, 3, 2, 1, 0, 0, 0], // u1 NS
    [5, 5, 4, 3, 2, 1, 1], // u1 ZE
    [6, 6, 6, 5, 4, 3, 3], // u1 PS
    [6, 6, 6, 6, 6, 6, 6], // u1 PM
    [6, 6, 6, 6, 6, 6, 6], // u1 PB
];

/// Table 2: `phi` term index (0 = NB .. 6 = PB) for `[d_e][theta_e]`, `d_e`
/// indexed VN, NR, MD, FR and `theta_e` NB..PB.
pub const TABLE2: [[u8; 7]; 4] = [
    // theta_e: NB NM NS ZE PS PM PB
    [0, 1, 2, 3, 4, 5, 6], // d_e VN: proportional, the gentlest
    [0, 0, 1, 3, 5, 6, 6], // d_e NR: twice as steep
    [0, 0, 0, 3, 6, 6, 6], // d_e MD: full lock from PS/NS on
    [0, 0, 0, 3, 6, 6, 6], // d_e FR: as MD
];

/// Seven triangles of Eq. 16 equally partitioning `[-r, r]`, peaks at
/// `-r, -2r/3, ..., r`, neighbours crossing at 0.5; the end triangles reach
/// past the range so their peak is at the range end.
pub fn seven_terms(r: f64) -> Vec<Term> {
    let step = r / 3.0;
    ANGLE_TERMS
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let c = step * (i as f64 - 3.0);
            Term::new(*n, Membership::triangle_eq16(c, c - step, c + step))
        })
        .collect()
}

/// Distance terms, finer near the goal: VN peaks at 0 m, NR at 2 m, MD at 6 m,
/// FR is a right shoulder from 6 m, full from 20 m to the 100 m range end.
pub fn distance_terms() -> Vec<Term> {
    vec![
        Term::new(
            "VN",
            Membership::Triangle {
                a: -2.0,
                b: 0.0,
                c: 2.0,
            },
        ),
        Term::new(
            "NR",
            Membership::Triangle {
                a: 0.0,
                b: 2.0,
                c: 6.0,
            },
        ),
        Term::new(
            "MD",
            Membership::Triangle {
                a: 2.0,
                b: 6.0,
                c: 20.0,
            },
        ),
        Term::new(
            "FR",
            Membership::Ramp {
                start: 6.0,
                end: 20.0,
            },
        ),
    ]
}

/// Rule texts of both tables, in FLL syntax.
pub fn rule_texts(table1: &[[u8; 7]; 7], table2: &[[u8; 7]; 4]) -> (Vec<String>, Vec<String>) {
    let name = |i: u8| ANGLE_TERMS.get(usize::from(i)).copied().unwrap_or("ZE");
    let mut r1 = Vec::new();
    for (a, row) in ANGLE_TERMS.iter().zip(table1) {
        for (b, &o) in ANGLE_TERMS.iter().zip(row) {
            r1.push(format!(
                "if u1 is {a} and u2 is {b} then theta_e is {}",
                name(o)
            ));
        }
    }
    let mut r2 = Vec::new();
    for (d, row) in DISTANCE_TERMS.iter().zip(table2) {
        for (t, &o) in ANGLE_TERMS.iter().zip(row) {
            r2.push(format!(
                "if d_e is {d} and theta_e_in is {t} then phi is {}",
                name(o)
            ));
        }
    }
    (r1, r2)
}

/// The outputs' `Centroid N` in an exported FLL. This engine never samples these
/// aggregates (triangles and ramps under min/max are piecewise linear, so the centroid is
/// exact, `fuzzy::aggregate`), so N changes nothing here; it is what an engine that
/// integrates by sampling, as fuzzylite does, needs to compute the same steering from
/// the exported file: its error falls as 1/N^2, and at N = 10,000 it is within 3e-8 of
/// the output range against 3e-6 at 1,000
/// (`python/bench/fuzzy_vs_pyfuzzylite.py`, `docs/python.md`).
pub const EXPORTED_RESOLUTION: usize = 10_000;

/// The combined engine of both stages (the FLL layout, see [`super`]) for the
/// given tables; the paper's unoptimised terms.
pub fn combined_engine(
    table1: &[[u8; 7]; 7],
    table2: &[[u8; 7]; 4],
) -> Result<Engine, fuzzy::FuzzyError> {
    let angle = |n: &str| {
        let mut v = InputVariable::new(
            n,
            -ANGLE_RANGE_DEG,
            ANGLE_RANGE_DEG,
            seven_terms(ANGLE_RANGE_DEG),
        );
        v.lock_range = true;
        v
    };
    let mut d_e = InputVariable::new("d_e", 0.0, DISTANCE_RANGE_M, distance_terms());
    d_e.lock_range = true;
    d_e.description = "distance to the goal, m".into();
    let mut u1 = angle("u1");
    u1.description = "theta_G - theta_c, deg".into();
    let mut u2 = angle("u2");
    u2.description = "theta_f - theta_G, deg".into();
    let mut te_in = angle("theta_e_in");
    te_in.description = "stage 2 input: the theta_e computed by stage 1, deg".into();
    let inputs = vec![u1, u2, d_e, te_in];
    let mut te = OutputVariable::new(
        "theta_e",
        -ANGLE_RANGE_DEG,
        ANGLE_RANGE_DEG,
        seven_terms(ANGLE_RANGE_DEG),
    );
    te.default = 0.0;
    te.resolution = EXPORTED_RESOLUTION;
    te.description = "stage 1 output, deg".into();
    let mut phi = OutputVariable::new(
        "phi",
        -PHI_RANGE_DEG,
        PHI_RANGE_DEG,
        seven_terms(PHI_RANGE_DEG),
    );
    phi.default = 0.0;
    phi.resolution = EXPORTED_RESOLUTION;
    phi.description = "front-wheel steering angle, deg, positive left".into();
    let outputs = vec![te, phi];
    let (t1, t2) = rule_texts(table1, table2);
    let parse = |v: &[String]| -> Result<Vec<Rule>, fuzzy::FuzzyError> {
        v.iter()
            .map(|t| Rule::parse(t, &inputs, &outputs))
            .collect()
    };
    let b1 = RuleBlock::mamdani("stage1", parse(&t1)?);
    let b2 = RuleBlock::mamdani("stage2", parse(&t2)?);
    Ok(Engine::new("two_stage_parking", inputs, outputs, vec![b1, b2])?
        .with_description("Lee, Lin & Shiu (2009) two-stage fuzzy steering controller; evaluate stage1, copy theta_e into theta_e_in, evaluate again for phi"))
}
