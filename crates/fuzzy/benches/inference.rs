//! One evaluation of a 2-input 7x7 Mamdani rule base with exact centroid.

use criterion::{criterion_group, criterion_main, Criterion};
use fuzzy::{Engine, InputVariable, Membership, OutputVariable, Rule, RuleBlock, Term};
use std::hint::black_box;

const NAMES: [&str; 7] = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"];

fn seven(lo: f64, hi: f64) -> Vec<Term> {
    let step = (hi - lo) / 6.0;
    NAMES
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let c = lo + step * i as f64;
            Term::new(
                *n,
                Membership::Triangle {
                    a: c - step,
                    b: c,
                    c: c + step,
                },
            )
        })
        .collect()
}

fn engine() -> Engine {
    let ins = vec![
        InputVariable::new("a", -180.0, 180.0, seven(-180.0, 180.0)),
        InputVariable::new("b", -180.0, 180.0, seven(-180.0, 180.0)),
    ];
    let outs = vec![OutputVariable::new("y", -45.0, 45.0, seven(-45.0, 45.0))];
    let mut rules = Vec::new();
    for (i, a) in NAMES.iter().enumerate() {
        for (j, b) in NAMES.iter().enumerate() {
            let k = (i + j).saturating_sub(3).min(6);
            let text = format!("if a is {} and b is {} then y is {}", a, b, NAMES[k]);
            rules.push(Rule::parse(&text, &ins, &outs).expect("rule"));
        }
    }
    Engine::new("bench", ins, outs, vec![RuleBlock::mamdani("r", rules)]).expect("engine")
}

fn bench(c: &mut Criterion) {
    let mut e = engine();
    let mut k = 0u32;
    c.bench_function("fuzzy 7x7 min/min/max centroid", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let x = -170.0 + (k % 340) as f64;
            let y = 150.0 - (k.wrapping_mul(7) % 300) as f64;
            black_box(e.evaluate(black_box(&[x, y])).expect("eval")[0].value)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
