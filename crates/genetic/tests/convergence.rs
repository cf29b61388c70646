//! The engine finds known optima within a stated budget.

use genetic::{
    BinaryCrossover, BinaryLayout, BinarySpace, Bounds, Coding, Field, Ga, GaConfig, GaError,
    RealSpace, Selection, StopReason,
};

// The engine hands the genome as `&Vec<bool>`, so the fitness takes that type.
#[allow(clippy::ptr_arg)]
fn ones(g: &Vec<bool>) -> f64 {
    g.iter().filter(|&&b| b).count() as f64
}

/// 30-bit OneMax, paper population 20, roulette selection, elitism 1, mutation
/// 1/30 per bit. Budget: 300 generations (at most 20 + 299 * 19 = 5701
/// evaluations), seed 2009. The optimum (30 ones) must be reached.
#[test]
fn onemax_30_roulette() -> Result<(), GaError> {
    let layout = BinaryLayout::new(vec![Field::Integer { bits: 30 }], Coding::Binary)?;
    let config = GaConfig {
        generations: 300,
        mutation_rate: 1.0 / 30.0,
        target_fitness: Some(30.0),
        seed: 2009,
        ..GaConfig::default()
    };
    let out = Ga::new(BinarySpace::new(layout, BinaryCrossover::TwoPoint), config)?.run(ones)?;
    eprintln!("onemax roulette: {} generations", out.history.len());
    assert_eq!(
        out.stop,
        StopReason::TargetReached,
        "history length {}",
        out.history.len()
    );
    assert_eq!(out.best.genome, vec![true; 30]);
    assert_eq!(out.best.fitness, 30.0);
    assert!(out.evaluations <= 20 + 299 * 19);
    Ok(())
}

/// Same problem with tournament selection (k = 3) and uniform crossover:
/// budget 100 generations, seed 7.
#[test]
fn onemax_30_tournament() -> Result<(), GaError> {
    let layout = BinaryLayout::new(vec![Field::Integer { bits: 30 }], Coding::Gray)?;
    let config = GaConfig {
        generations: 100,
        mutation_rate: 1.0 / 30.0,
        selection: Selection::Tournament { size: 3 },
        target_fitness: Some(30.0),
        seed: 7,
        ..GaConfig::default()
    };
    let out = Ga::new(BinarySpace::new(layout, BinaryCrossover::Uniform), config)?.run(ones)?;
    eprintln!("onemax tournament: {} generations", out.history.len());
    assert_eq!(out.stop, StopReason::TargetReached);
    assert_eq!(out.best.genome, vec![true; 30]);
    Ok(())
}

/// Shifted sphere in 5-D, optimum at (1, 2, 3, 4, 5) in [-10, 10]^5, fitness
/// 1 / (1 + |x - x*|^2). Real-coded, population 40, tournament 3, BLX-0.5,
/// Gaussian sigma 0.5 at rate 0.2, elitism 2. Budget: 300 generations, seed 11.
/// Required: every coordinate within 0.05 of the optimum.
#[test]
fn shifted_sphere_5d() -> Result<(), GaError> {
    let optimum = [1.0, 2.0, 3.0, 4.0, 5.0];
    let space = RealSpace::new(vec![Bounds::new(-10.0, 10.0)?; 5])?.with_sigma(vec![0.5; 5])?;
    let config = GaConfig {
        population: 40,
        generations: 300,
        elitism: 2,
        mutation_rate: 0.2,
        selection: Selection::Tournament { size: 3 },
        seed: 11,
        ..GaConfig::default()
    };
    let out = Ga::new(space, config)?.run(|g: &Vec<f64>| {
        1.0 / (1.0
            + g.iter()
                .zip(&optimum)
                .map(|(x, o)| (x - o).powi(2))
                .sum::<f64>())
    })?;
    eprintln!("sphere 5-D best {:?}", out.best.genome);
    for (x, o) in out.best.genome.iter().zip(&optimum) {
        assert!((x - o).abs() < 0.05, "best {:?}", out.best.genome);
    }
    assert_eq!(out.stop, StopReason::GenerationLimit);
    assert_eq!(out.history.len(), 300);
    Ok(())
}

/// A binary-coded sphere via real fields (paper-style encoding): 3 fields of
/// 16 Gray bits in [-5, 5], optimum at (0.5, -1, 2). The grid step is 10/65535,
/// so the best reachable error per coordinate is under 1e-4; require 0.05.
/// Budget: population 30, 200 generations, seed 3.
#[test]
fn binary_coded_sphere() -> Result<(), GaError> {
    let optimum = [0.5, -1.0, 2.0];
    let field = Field::Real {
        lo: -5.0,
        hi: 5.0,
        bits: 16,
    };
    let layout = BinaryLayout::new(vec![field; 3], Coding::Gray)?;
    let space = BinarySpace::new(layout.clone(), BinaryCrossover::TwoPoint);
    let config = GaConfig {
        population: 30,
        generations: 200,
        mutation_rate: 1.0 / 48.0,
        selection: Selection::Tournament { size: 3 },
        seed: 3,
        ..GaConfig::default()
    };
    let out = Ga::new(space, config)?.run(|g: &Vec<bool>| match layout.decode_f64(g) {
        Ok(x) => {
            1.0 / (1.0
                + x.iter()
                    .zip(&optimum)
                    .map(|(a, o)| (a - o).powi(2))
                    .sum::<f64>())
        }
        Err(_) => 0.0,
    })?;
    let x = layout.decode_f64(&out.best.genome)?;
    eprintln!("binary sphere best {x:?}");
    for (a, o) in x.iter().zip(&optimum) {
        assert!((a - o).abs() < 0.05, "best {x:?}");
    }
    Ok(())
}
