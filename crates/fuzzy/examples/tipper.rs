//! Builds the classic tipper controller in code, prints its decision table,
//! writes it as FLL and FCL, and draws the output terms and one aggregate as SVG.
//!
//! `cargo run -p fuzzy --example tipper [out.svg]`

use fuzzy::{Engine, InputVariable, Membership, OutputVariable, RuleBlock, Term};
use std::fmt::Write;

fn tri(a: f64, b: f64, c: f64) -> Membership {
    Membership::Triangle { a, b, c }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let service = InputVariable::new(
        "service",
        0.0,
        10.0,
        vec![
            Term::new("poor", Membership::left_shoulder(0.0, 4.0)),
            Term::new("good", tri(2.0, 5.0, 8.0)),
            Term::new("excellent", Membership::right_shoulder(6.0, 10.0)),
        ],
    );
    let food = InputVariable::new(
        "food",
        0.0,
        10.0,
        vec![
            Term::new("rancid", Membership::left_shoulder(1.0, 4.0)),
            Term::new("delicious", Membership::right_shoulder(6.0, 9.0)),
        ],
    );
    let tip = OutputVariable::new(
        "tip",
        0.0,
        30.0,
        vec![
            Term::new("cheap", tri(0.0, 5.0, 10.0)),
            Term::new("average", tri(10.0, 15.0, 20.0)),
            Term::new("generous", tri(20.0, 25.0, 30.0)),
        ],
    );
    let rules = [
        "if service is poor or food is rancid then tip is cheap",
        "if service is good then tip is average",
        "if service is excellent or food is delicious then tip is generous",
    ];
    let (ins, outs) = (vec![service, food], vec![tip]);
    let block = RuleBlock::parse_mamdani("mamdani", &rules, &ins, &outs)?;
    let mut e = Engine::new("tipper", ins, outs, vec![block])?;

    println!("tip (%) by service (rows) and food (columns), exact centroid:");
    print!("{:>8}", "");
    for f in 0..=10 {
        print!("{f:>6}");
    }
    println!();
    for s in 0..=10 {
        print!("{s:>8}");
        for f in 0..=10 {
            print!("{:>6.1}", e.evaluate(&[s as f64, f as f64])?[0].value);
        }
        println!();
    }
    println!("\n--- FLL ---\n{}", fuzzy::fll::to_fll(&e));
    println!("--- FCL ---\n{}", fuzzy::fcl::to_fcl(&e));

    // SVG: the output terms (grey) and the aggregate for service 3, food 8 (blue),
    // with the centroid marked.
    let out = e.evaluate(&[3.0, 8.0])?[0];
    let (w, h, pad) = (600.0, 240.0, 30.0);
    let px = |x: f64| pad + (w - 2.0 * pad) * x / 30.0;
    let py = |mu: f64| h - pad - (h - 2.0 * pad) * mu;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n"
    );
    let _ = writeln!(
        svg,
        "<line x1=\"{pad}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>",
        py(0.0),
        w - pad,
        py(0.0)
    );
    for t in &e.outputs()[0].terms {
        let pts: Vec<String> = (0..=300)
            .map(|i| {
                let x = i as f64 * 0.1;
                format!("{:.1},{:.1}", px(x), py(t.membership.eval(x)))
            })
            .collect();
        let _ = writeln!(
            svg,
            "<polyline fill=\"none\" stroke=\"#999\" points=\"{}\"/>",
            pts.join(" ")
        );
    }
    let agg: Vec<String> = (0..=3000)
        .map(|i| {
            let x = i as f64 * 0.01;
            format!("{:.1},{:.1}", px(x), py(e.aggregate_at(0, x)))
        })
        .collect();
    let _ = writeln!(
        svg,
        "<polygon fill=\"#4a90d9\" fill-opacity=\"0.5\" stroke=\"#1f5fa8\" points=\"{},{} {} {},{}\"/>",
        px(0.0),
        py(0.0),
        agg.join(" "),
        px(30.0),
        py(0.0)
    );
    let _ = writeln!(
        svg,
        "<line x1=\"{0:.1}\" y1=\"{1}\" x2=\"{0:.1}\" y2=\"{2}\" stroke=\"red\"/><text x=\"{0:.1}\" y=\"{3}\" fill=\"red\">centroid {4:.2}</text>",
        px(out.value),
        py(0.0),
        py(1.0),
        py(1.0) - 5.0,
        out.value
    );
    svg.push_str("</svg>\n");
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "tipper.svg".to_string());
    std::fs::write(&path, svg)?;
    println!(
        "aggregate for service 3, food 8 -> tip {:.3} %, drawn in {path}",
        out.value
    );
    Ok(())
}
