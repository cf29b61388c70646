//! The same seed gives the same run, bit for bit, on 1 and 2 rayon threads.

use genetic::{
    BinaryCrossover, BinaryLayout, BinarySpace, Bounds, Coding, Field, Ga, GaConfig, RealSpace,
};

type Boxed = Box<dyn std::error::Error>;

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, Boxed> {
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?
        .install(f))
}

#[test]
fn real_run_identical_on_one_and_two_threads() -> Result<(), Boxed> {
    let space = RealSpace::new(vec![Bounds::new(-3.0, 3.0)?; 4])?;
    let config = GaConfig {
        generations: 40,
        mutation_rate: 0.3,
        seed: 123,
        ..GaConfig::default()
    };
    let ga = Ga::new(space, config)?;
    // The fitness uses its context seed, so per-individual randomness is covered too.
    let run = || {
        ga.run_scored(
            |g: &Vec<f64>, ctx| {
                let noise = (ctx.seed >> 11) as f64 / (1_u64 << 53) as f64 * 1e-3;
                g.iter().map(|x| x * x).sum::<f64>() + noise
            },
            |raw: &[f64]| raw.iter().map(|r| 1.0 / (1.0 + r)).collect(),
        )
    };
    let one = in_pool(1, run)??;
    let two = in_pool(2, run)??;
    assert_eq!(one, two);
    // Bit-for-bit, not just approximately.
    for (a, b) in one.history.iter().zip(&two.history) {
        assert_eq!(a.best.to_bits(), b.best.to_bits());
        assert_eq!(a.mean.to_bits(), b.mean.to_bits());
    }
    let other_seed = Ga::new(
        ga.space().clone(),
        GaConfig {
            seed: 124,
            ..ga.config().clone()
        },
    )?;
    let different =
        other_seed.run(|g: &Vec<f64>| 1.0 / (1.0 + g.iter().map(|x| x * x).sum::<f64>()))?;
    assert_ne!(different.best.genome, one.best.genome);
    Ok(())
}

#[test]
fn binary_run_identical_on_one_and_two_threads() -> Result<(), Boxed> {
    let layout = BinaryLayout::new(
        vec![Field::Integer { bits: 20 }, Field::Choice { count: 5 }],
        Coding::Gray,
    )?;
    let ga = Ga::new(
        BinarySpace::new(layout, BinaryCrossover::OnePoint),
        GaConfig {
            seed: 5,
            ..GaConfig::default()
        },
    )?;
    let f = |g: &Vec<bool>| {
        g.iter()
            .enumerate()
            .filter(|(i, &b)| b == (i % 3 == 0))
            .count() as f64
    };
    let one = in_pool(1, || ga.run(f))??;
    let two = in_pool(2, || ga.run(f))??;
    assert_eq!(one, two);
    Ok(())
}
