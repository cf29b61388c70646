//! Runs the GA on a 2-D shifted sphere and prints the per-generation history.
//!
//! ```text
//! cargo run -p genetic --example sphere                 # table only
//! cargo run -p genetic --example sphere -- --svg out.svg  # plus a convergence plot
//! ```
//!
//! f(x, y) = (x - 1)^2 + (y + 2)^2 on [-5, 5]^2, fitness 1 / (1 + f), paper
//! defaults (population 20, 50 generations, roulette, elitism 1), real-coded.

use std::error::Error;
use std::fmt::Write as _;

use genetic::{Bounds, Ga, GaConfig, GenerationStats, RealSpace};

type Stats = GenerationStats<Vec<f64>, f64>;
/// A plotted series: label, accessor, colour.
type Series = (&'static str, fn(&Stats) -> f64, &'static str);

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let svg_path = match args.as_slice() {
        [] => None,
        [flag, path] if flag == "--svg" => Some(path.clone()),
        _ => return Err("usage: sphere [--svg PATH]".into()),
    };

    let space = RealSpace::new(vec![Bounds::new(-5.0, 5.0)?; 2])?.with_sigma(vec![0.3; 2])?;
    let config = GaConfig {
        mutation_rate: 0.2,
        seed: 2009,
        ..GaConfig::default()
    };
    let f = |g: &Vec<f64>| {
        g.first().zip(g.get(1)).map_or(f64::INFINITY, |(x, y)| {
            (x - 1.0).powi(2) + (y + 2.0).powi(2)
        })
    };
    let out = Ga::new(space, config)?.run(|g| 1.0 / (1.0 + f(g)))?;

    println!(
        "{:>4} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "gen", "best", "mean", "worst", "x", "y"
    );
    for h in &out.history {
        let (x, y) = (
            h.best_genome.first().copied().unwrap_or(f64::NAN),
            h.best_genome.get(1).copied().unwrap_or(f64::NAN),
        );
        println!(
            "{:>4} {:>10.6} {:>10.6} {:>10.6} {:>10.5} {:>10.5}",
            h.generation, h.best, h.mean, h.worst, x, y
        );
    }
    println!(
        "stopped: {:?} after {} generations, {} evaluations; best f = {:.3e} at {:?}",
        out.stop,
        out.history.len(),
        out.evaluations,
        f(&out.best.genome),
        out.best.genome
    );

    if let Some(path) = svg_path {
        std::fs::write(&path, convergence_svg(&out.history))?;
        println!("wrote {path}");
    }
    Ok(())
}

/// A 640 x 400 plot of best, mean and worst fitness per generation, written with
/// plain string formatting (fitness is in (0, 1], so the y axis is fixed).
fn convergence_svg(history: &[Stats]) -> String {
    let (w, h, m) = (640.0, 400.0, 50.0);
    let last = history.len().saturating_sub(1).max(1) as f64;
    let px = |g: usize| m + (w - 2.0 * m) * g as f64 / last;
    let py = |f: f64| h - m - (h - 2.0 * m) * f.clamp(0.0, 1.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<line x1="{m}" y1="{}" x2="{}" y2="{}" stroke="black"/>"#,
        h - m,
        w - m,
        h - m
    );
    let _ = writeln!(
        s,
        r#"<line x1="{m}" y1="{m}" x2="{m}" y2="{}" stroke="black"/>"#,
        h - m
    );
    for k in 0..=4 {
        let f = f64::from(k) / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{f:.2}</text>"#,
            m - 6.0,
            py(f) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">generation (0..{})</text>"#,
        w / 2.0,
        h - 15.0,
        last
    );
    let _ = writeln!(s, r#"<text x="{m}" y="30">fitness 1/(1+f)</text>"#);
    let series: [Series; 3] = [
        ("best", |g| g.best, "#d62728"),
        ("mean", |g| g.mean, "#1f77b4"),
        ("worst", |g| g.worst, "#7f7f7f"),
    ];
    for (i, (name, get, colour)) in series.iter().enumerate() {
        let points: Vec<String> = history
            .iter()
            .map(|g| format!("{:.1},{:.1}", px(g.generation), py(get(g))))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="2" points="{}"/>"#,
            points.join(" ")
        );
        let ly = m + 15.0 * i as f64 + 10.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{ly}" fill="{colour}">{name}</text>"#,
            w - m - 40.0
        );
    }
    s.push_str("</svg>\n");
    s
}
