//! Engine behaviour: elitism, stop conditions, the scored API, error paths.

use std::sync::atomic::{AtomicUsize, Ordering};

use genetic::{
    BinaryCrossover, BinaryLayout, BinarySpace, Bounds, Coding, Field, Ga, GaConfig, GaError,
    RealSpace, Selection, StopReason,
};

fn onemax_space(bits: u32) -> Result<BinarySpace, GaError> {
    Ok(BinarySpace::new(
        BinaryLayout::new(vec![Field::Integer { bits }], Coding::Binary)?,
        BinaryCrossover::OnePoint,
    ))
}

// The engine hands the genome as `&Vec<bool>`, so the fitness takes that type.
#[allow(clippy::ptr_arg)]
fn ones(g: &Vec<bool>) -> f64 {
    g.iter().filter(|&&b| b).count() as f64
}

/// With elitism the best fitness never decreases, and the recorded statistics
/// are consistent (worst <= mean <= best, best genome scores best).
#[test]
fn elitism_makes_best_monotone_and_stats_consistent() -> Result<(), GaError> {
    let ga = Ga::new(
        onemax_space(40)?,
        GaConfig {
            mutation_rate: 0.1,
            seed: 9,
            ..GaConfig::default()
        },
    )?;
    let out = ga.run(ones)?;
    assert_eq!(out.history.len(), 50);
    for w in out.history.windows(2) {
        assert!(
            w[1].best >= w[0].best,
            "best fell from {} to {}",
            w[0].best,
            w[1].best
        );
    }
    for (i, h) in out.history.iter().enumerate() {
        assert_eq!(h.generation, i);
        assert!(h.worst <= h.mean && h.mean <= h.best);
        assert_eq!(ones(&h.best_genome), h.best);
        assert_eq!(h.best_raw, h.best);
    }
    // Evaluations: 20 initial + 49 generations of 19 children.
    assert_eq!(out.evaluations, 20 + 49 * 19);
    let last = out.history.last().map(|h| h.best);
    assert_eq!(Some(out.best.fitness), last);
    assert_eq!(out.population.len(), 20);
    Ok(())
}

/// With elitism 0 and mutation rate 1 every bit of every child flips, so the
/// all-ones seed cannot survive into generation 1 unchanged: its copy becomes all
/// zeros. Elitism 1 keeps it at position 0.
#[test]
fn elite_is_copied_unchanged() -> Result<(), GaError> {
    let base = GaConfig {
        population: 4,
        generations: 2,
        crossover_rate: 0.0,
        mutation_rate: 1.0,
        seed: 1,
        ..GaConfig::default()
    };
    let seeded = vec![vec![true; 8]];
    let keep = Ga::new(onemax_space(8)?, base.clone())?
        .with_initial(seeded.clone())?
        .run(ones)?;
    assert_eq!(keep.population[0].genome, vec![true; 8]);
    assert_eq!(keep.history[1].best, 8.0);
    let drop = Ga::new(onemax_space(8)?, GaConfig { elitism: 0, ..base })?
        .with_initial(seeded)?
        .run(ones)?;
    assert_eq!(drop.history[0].best, 8.0);
    assert!(drop.population.iter().all(|i| i.genome != vec![true; 8]));
    Ok(())
}

#[test]
fn target_stops_at_first_generation_that_reaches_it() -> Result<(), GaError> {
    let ga = Ga::new(
        onemax_space(10)?,
        GaConfig {
            target_fitness: Some(0.0),
            generations: 50,
            ..GaConfig::default()
        },
    )?;
    let out = ga.run(ones)?;
    assert_eq!(out.stop, StopReason::TargetReached);
    assert_eq!(out.history.len(), 1);
    assert_eq!(out.evaluations, 20);
    Ok(())
}

/// A constant fitness never improves: stagnation N stops after the initial
/// generation plus N more.
#[test]
fn stagnation_counts_generations_without_improvement() -> Result<(), GaError> {
    let ga = Ga::new(
        onemax_space(10)?,
        GaConfig {
            stagnation: Some(5),
            ..GaConfig::default()
        },
    )?;
    let out = ga.run(|_| 1.0)?;
    assert_eq!(out.stop, StopReason::Stagnation);
    assert_eq!(out.history.len(), 6);
    // A generation limit shorter than the window wins.
    let ga = Ga::new(
        onemax_space(10)?,
        GaConfig {
            stagnation: Some(5),
            generations: 3,
            ..GaConfig::default()
        },
    )?;
    assert_eq!(ga.run(|_| 1.0)?.stop, StopReason::GenerationLimit);
    Ok(())
}

/// All-zero fitness (every individual "infeasible") still runs: roulette falls
/// back to uniform choice.
#[test]
fn all_zero_fitness_runs() -> Result<(), GaError> {
    let ga = Ga::new(onemax_space(10)?, GaConfig::default())?;
    let out = ga.run(|_| 0.0)?;
    assert_eq!(out.stop, StopReason::GenerationLimit);
    assert!(out.history.iter().all(|h| h.best == 0.0 && h.worst == 0.0));
    Ok(())
}

/// The scored API: raw objectives, normalised by the current population's
/// maxima as in Eq. 11. The scoring sees the whole population each generation;
/// elites are not re-evaluated.
#[test]
fn scored_api_normalises_over_population() -> Result<(), GaError> {
    let calls = AtomicUsize::new(0);
    let space = RealSpace::new(vec![Bounds::new(0.0, 10.0)?; 2])?;
    let ga = Ga::new(
        space,
        GaConfig {
            generations: 60,
            mutation_rate: 0.2,
            seed: 4,
            ..GaConfig::default()
        },
    )?;
    let mut sizes = Vec::new();
    let out = ga.run_scored(
        |g: &Vec<f64>, _| {
            calls.fetch_add(1, Ordering::Relaxed);
            (g[0], g[1] * g[1])
        },
        |raw: &[(f64, f64)]| {
            sizes.push(raw.len());
            let m0 = raw.iter().map(|r| r.0).fold(f64::MIN_POSITIVE, f64::max);
            let m1 = raw.iter().map(|r| r.1).fold(f64::MIN_POSITIVE, f64::max);
            raw.iter()
                .map(|r| 1.0 / (0.01 + r.0 / m0 + r.1 / m1))
                .collect()
        },
    )?;
    assert_eq!(calls.load(Ordering::Relaxed), out.evaluations);
    assert_eq!(out.evaluations, 20 + 59 * 19);
    assert_eq!(sizes, vec![20; 60]);
    // Both objectives are minimised at 0.
    assert!(
        out.best.raw.0 < 0.5 && out.best.raw.1 < 0.25,
        "best raw {:?}",
        out.best.raw
    );
    assert_eq!(out.history.last().map(|h| h.best_raw), Some(out.best.raw));
    Ok(())
}

#[test]
fn bad_scores_are_typed_errors() -> Result<(), GaError> {
    let ga = Ga::new(onemax_space(4)?, GaConfig::default())?;
    assert!(matches!(
        ga.run_scored(|_, _| 0.0, |raw: &[f64]| vec![1.0; raw.len() - 1]),
        Err(GaError::ScoreLength {
            expected: 20,
            got: 19
        })
    ));
    assert!(matches!(
        ga.run(|g| if g[0] { f64::NAN } else { 1.0 }),
        Err(GaError::InvalidFitness { value, .. }) if value.is_nan()
    ));
    assert!(matches!(
        ga.run(|_| -1.0),
        Err(GaError::InvalidFitness {
            generation: 0,
            index: 0,
            ..
        })
    ));
    assert!(ga.run(|_| f64::INFINITY).is_err());
    Ok(())
}

#[test]
fn initial_genomes_are_checked() -> Result<(), GaError> {
    let ga = Ga::new(
        onemax_space(4)?,
        GaConfig {
            population: 2,
            ..GaConfig::default()
        },
    )?;
    assert!(matches!(
        ga.clone().with_initial(vec![vec![true; 3]]),
        Err(GaError::LengthMismatch {
            expected: 4,
            got: 3,
            ..
        })
    ));
    assert!(ga.clone().with_initial(vec![vec![true; 4]; 3]).is_err());
    let real = Ga::new(
        RealSpace::new(vec![Bounds::new(0.0, 1.0)?])?,
        GaConfig::default(),
    )?;
    assert!(matches!(
        real.with_initial(vec![vec![2.0]]),
        Err(GaError::InvalidGene { index: 0, .. })
    ));
    assert!(Ga::new(
        onemax_space(4)?,
        GaConfig {
            population: 0,
            ..GaConfig::default()
        }
    )
    .is_err());
    Ok(())
}

/// Tournament of size = population with crossover and mutation off always picks
/// the best, so generation 1 is 20 copies of the initial best.
#[test]
fn full_tournament_without_variation_clones_the_best() -> Result<(), GaError> {
    let ga = Ga::new(
        onemax_space(16)?,
        GaConfig {
            generations: 2,
            crossover_rate: 0.0,
            mutation_rate: 0.0,
            selection: Selection::Tournament { size: 200 },
            seed: 21,
            ..GaConfig::default()
        },
    )?;
    let out = ga.run(ones)?;
    let best0 = &out.history[0].best_genome;
    // 200 draws with replacement from 20 miss the best with probability (19/20)^200 < 4e-5.
    assert!(out.population.iter().all(|i| &i.genome == best0));
    assert_eq!(out.history[1].worst, out.history[0].best);
    Ok(())
}

/// Eq. 11-style scoring through `NormalisedCost`: minimise (x, y) on [0, 10]^2
/// subject to x + y >= 2 (infeasible -> `None` -> fitness 0). Every feasible
/// point has x + y >= 2 and the cost falls towards the constraint line, so the
/// final best must be feasible and close to it.
#[test]
fn normalised_cost_with_infeasible_individuals() -> Result<(), GaError> {
    let scorer = genetic::NormalisedCost::new(vec![1.0, 1.0])?;
    let space = RealSpace::new(vec![Bounds::new(0.0, 10.0)?; 2])?;
    let ga = Ga::new(
        space,
        GaConfig {
            generations: 80,
            mutation_rate: 0.2,
            seed: 8,
            ..GaConfig::default()
        },
    )?;
    let out = ga.run_scored(
        |g: &Vec<f64>, _| (g[0] + g[1] >= 2.0).then(|| g.clone()),
        |raw: &[Option<Vec<f64>>]| scorer.score(raw),
    )?;
    let best = out.best.raw.as_ref().ok_or(GaError::EmptyPopulation)?;
    let sum = best[0] + best[1];
    assert!((2.0..2.5).contains(&sum), "best {best:?}");
    Ok(())
}

/// A time limit stops the run after the first generation that ends past it, and says so;
/// without one the same run goes to its generation limit.
#[test]
fn a_time_limit_stops_the_run_and_says_so() -> Result<(), GaError> {
    let base = GaConfig {
        population: 10,
        generations: 300,
        seed: 4,
        ..GaConfig::default()
    };
    let limited = GaConfig {
        time_limit_s: Some(1e-9),
        ..base.clone()
    };
    let out = Ga::new(onemax_space(30)?, limited)?.run(ones)?;
    assert_eq!(out.stop, StopReason::TimeLimit);
    assert_eq!(out.history.len(), 1);
    let full = Ga::new(onemax_space(30)?, base)?.run(ones)?;
    assert_eq!(full.stop, StopReason::GenerationLimit);
    assert_eq!(full.history.len(), 300);
    let bad = GaConfig {
        time_limit_s: Some(f64::NAN),
        ..GaConfig::default()
    };
    assert!(bad.validate().is_err());
    Ok(())
}
