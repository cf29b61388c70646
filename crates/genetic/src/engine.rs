//! The generational loop.
//!
//! Reproducibility rests on two rules. All breeding (initial genomes, selection,
//! crossover, mutation) draws from one `ChaCha8Rng` seeded from
//! [`GaConfig::seed`], in a fixed order on one thread. Evaluations run in
//! parallel with rayon but see only their genome and an [`EvalContext`] whose seed
//! is a pure function of (run seed, generation, index), and their results are
//! collected in population order. So the thread count cannot change the outcome.

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::config::GaConfig;
use crate::error::GaError;
use crate::outcome::{GaOutcome, GenerationStats, Individual, StopReason};
use crate::seed::individual_seed;
use crate::selection::{tournament, RouletteWheel, Selection};
use crate::space::SearchSpace;

/// Where an evaluation sits in the run, with its own seed for any randomness it
/// needs (random start poses, noisy simulations).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct EvalContext {
    /// Generation, 0 for the initial population.
    pub generation: usize,
    /// Index of the individual in its population.
    pub index: usize,
    /// [`individual_seed`] of the run seed, generation and index.
    pub seed: u64,
}

/// A configured genetic algorithm over a [`SearchSpace`].
///
/// ```
/// use genetic::{BinaryCrossover, BinaryLayout, BinarySpace, Coding, Field, Ga, GaConfig};
/// // Maximise the number of ones in 12 bits.
/// let layout = BinaryLayout::new(vec![Field::Integer { bits: 12 }], Coding::Binary)?;
/// let space = BinarySpace::new(layout, BinaryCrossover::OnePoint);
/// let config = GaConfig { generations: 200, mutation_rate: 1.0 / 12.0, target_fitness: Some(12.0), seed: 1, ..GaConfig::default() };
/// let out = Ga::new(space, config)?.run(|g: &Vec<bool>| g.iter().filter(|&&b| b).count() as f64)?;
/// assert_eq!(out.best.fitness, 12.0);
/// assert_eq!(out.stop, genetic::StopReason::TargetReached);
/// # Ok::<(), genetic::GaError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Ga<S: SearchSpace> {
    space: S,
    config: GaConfig,
    initial: Vec<S::Genome>,
}

impl<S: SearchSpace> Ga<S> {
    /// Validates the configuration and builds the engine.
    pub fn new(space: S, config: GaConfig) -> Result<Self, GaError> {
        config.validate()?;
        Ok(Self {
            space,
            config,
            initial: Vec::new(),
        })
    }

    /// Puts known genomes (e.g. a hand-designed solution) at the front of the
    /// initial population; the rest is random. At most `population` of them.
    pub fn with_initial(mut self, genomes: Vec<S::Genome>) -> Result<Self, GaError> {
        if genomes.len() > self.config.population {
            return Err(GaError::InvalidParameter {
                field: "initial",
                value: format!(
                    "{} genomes (population = {})",
                    genomes.len(),
                    self.config.population
                ),
                rule: "cannot seed more genomes than the population holds",
            });
        }
        for g in &genomes {
            self.space.check(g)?;
        }
        self.initial = genomes;
        Ok(self)
    }

    /// The search space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The configuration.
    pub fn config(&self) -> &GaConfig {
        &self.config
    }

    /// Runs with a plain fitness (finite, >= 0, maximised); the raw value kept in
    /// the history is the fitness itself.
    pub fn run<F>(&self, fitness: F) -> Result<GaOutcome<S::Genome, f64>, GaError>
    where
        F: Fn(&S::Genome) -> f64 + Sync,
    {
        self.run_scored(|g, _| fitness(g), |raw: &[f64]| raw.to_vec())
    }

    /// Runs with a two-level fitness: `evaluate` maps each individual to a raw
    /// value (in parallel), then `score` maps the whole generation's raw values to
    /// fitnesses, so a fitness can be normalised by population maxima as in the
    /// paper's Eq. 11.
    ///
    /// Elites keep their raw value and are not re-evaluated, so `evaluate` should
    /// be a function of the genome and context only. `score` must return one
    /// finite, non-negative value per individual; it runs on one thread, once per
    /// generation, in generation order.
    ///
    /// ```
    /// use genetic::{Bounds, Ga, GaConfig, RealSpace};
    /// // Two objectives, each normalised by its population maximum.
    /// let space = RealSpace::new(vec![Bounds::new(-5.0, 5.0)?; 2])?;
    /// let ga = Ga::new(space, GaConfig { seed: 3, ..GaConfig::default() })?;
    /// let out = ga.run_scored(
    ///     |g: &Vec<f64>, _| [g[0].abs(), g[1].abs()],
    ///     |raw: &[[f64; 2]]| {
    ///         let m0 = raw.iter().map(|r| r[0]).fold(1e-12, f64::max);
    ///         let m1 = raw.iter().map(|r| r[1]).fold(1e-12, f64::max);
    ///         raw.iter().map(|r| 1.0 / (1e-9 + r[0] / m0 + r[1] / m1)).collect()
    ///     },
    /// )?;
    /// assert!(out.best.raw[0] < 1.0 && out.best.raw[1] < 1.0);
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn run_scored<R, E, Sc>(
        &self,
        evaluate: E,
        mut score: Sc,
    ) -> Result<GaOutcome<S::Genome, R>, GaError>
    where
        R: Clone + Send + Sync,
        E: Fn(&S::Genome, &EvalContext) -> R + Sync,
        Sc: FnMut(&[R]) -> Vec<f64> + Send,
    {
        // Run the whole loop on a rayon worker (the current one if called inside a
        // pool): each generation's parallel evaluation is then a cheap local
        // fork instead of a cross-thread injection, which alone cost ~15 us per
        // generation in the benchmark.
        rayon::scope(|_| self.generations(&evaluate, &mut score))
    }

    fn generations<R, E, Sc>(
        &self,
        evaluate: &E,
        score: &mut Sc,
    ) -> Result<GaOutcome<S::Genome, R>, GaError>
    where
        R: Clone + Send + Sync,
        E: Fn(&S::Genome, &EvalContext) -> R + Sync,
        Sc: FnMut(&[R]) -> Vec<f64>,
    {
        let cfg = &self.config;
        let n = cfg.population;
        let started = std::time::Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);

        let mut genomes: Vec<S::Genome> = self.initial.clone();
        while genomes.len() < n {
            genomes.push(self.space.random_genome(&mut rng));
        }
        let mut raws = self.evaluate_all(&genomes, 0, 0, evaluate);
        let mut evaluations = n;
        let mut fitness = checked_scores(score, &raws, 0)?;

        let mut history = vec![stats(0, &genomes, &raws, &fitness)?];
        let mut best_so_far = history.first().map_or(f64::NEG_INFINITY, |s| s.best);
        let mut since_improvement = 0_usize;
        let mut generation = 0_usize;

        let stop = loop {
            let best_now = history.last().map_or(f64::NEG_INFINITY, |s| s.best);
            if generation > 0 {
                if best_now > best_so_far {
                    best_so_far = best_now;
                    since_improvement = 0;
                } else {
                    since_improvement += 1;
                }
            }
            if cfg.target_fitness.is_some_and(|t| best_now >= t) {
                break StopReason::TargetReached;
            }
            if cfg.stagnation.is_some_and(|w| since_improvement >= w) {
                break StopReason::Stagnation;
            }
            if history.len() >= cfg.generations {
                break StopReason::GenerationLimit;
            }
            if cfg
                .time_limit_s
                .is_some_and(|t| started.elapsed().as_secs_f64() >= t)
            {
                break StopReason::TimeLimit;
            }

            generation += 1;
            let (next, elites) = self.breed(&genomes, &fitness, &mut rng)?;
            let mut next_raws: Vec<R> = elites
                .iter()
                .filter_map(|&i| raws.get(i).cloned())
                .collect();
            let children = next.get(elites.len()..).unwrap_or_default();
            next_raws.extend(self.evaluate_all(children, generation, elites.len(), evaluate));
            evaluations += children.len();
            genomes = next;
            raws = next_raws;
            fitness = checked_scores(score, &raws, generation)?;
            history.push(stats(generation, &genomes, &raws, &fitness)?);
        };

        let population: Vec<Individual<S::Genome, R>> = genomes
            .into_iter()
            .zip(raws)
            .zip(fitness.iter().copied())
            .map(|((genome, raw), fitness)| Individual {
                genome,
                raw,
                fitness,
            })
            .collect();
        let best = population
            .get(best_index(&fitness))
            .cloned()
            .ok_or(GaError::EmptyPopulation)?;
        Ok(GaOutcome {
            best,
            stop,
            evaluations,
            history,
            population,
        })
    }

    /// Evaluates `genomes`, which sit at `offset..` in generation `generation`.
    fn evaluate_all<R, E>(
        &self,
        genomes: &[S::Genome],
        generation: usize,
        offset: usize,
        evaluate: &E,
    ) -> Vec<R>
    where
        R: Send,
        E: Fn(&S::Genome, &EvalContext) -> R + Sync,
    {
        let seed = self.config.seed;
        genomes
            .par_iter()
            .enumerate()
            .map(|(i, g)| {
                let index = offset + i;
                let ctx = EvalContext {
                    generation,
                    index,
                    seed: individual_seed(seed, generation, index),
                };
                evaluate(g, &ctx)
            })
            .collect()
    }

    /// The next generation's genomes and the indices (into the current one) of
    /// the elites that head it.
    fn breed(
        &self,
        genomes: &[S::Genome],
        fitness: &[f64],
        rng: &mut ChaCha8Rng,
    ) -> Result<(Vec<S::Genome>, Vec<usize>), GaError> {
        let cfg = &self.config;
        let n = cfg.population;
        let mut order: Vec<usize> = (0..fitness.len()).collect();
        // Stable sort: equal fitness keeps population order, so ties are deterministic.
        order.sort_by(|&a, &b| {
            let fa = fitness.get(a).copied().unwrap_or(0.0);
            let fb = fitness.get(b).copied().unwrap_or(0.0);
            fb.total_cmp(&fa)
        });
        let elites: Vec<usize> = order.into_iter().take(cfg.elitism).collect();
        let mut next: Vec<S::Genome> = elites
            .iter()
            .filter_map(|&i| genomes.get(i).cloned())
            .collect();

        let wheel = match cfg.selection {
            Selection::Roulette => Some(RouletteWheel::new(fitness)?),
            Selection::Tournament { .. } => None,
        };
        let select = |rng: &mut ChaCha8Rng| -> Result<&S::Genome, GaError> {
            let i = match (&wheel, cfg.selection) {
                (Some(w), _) => w.spin(rng),
                (None, Selection::Tournament { size }) => tournament(fitness, size, rng)?,
                (None, Selection::Roulette) => return Err(GaError::EmptyPopulation),
            };
            genomes.get(i).ok_or(GaError::EmptyPopulation)
        };

        while next.len() < n {
            let a = select(rng)?;
            let b = select(rng)?;
            let (mut c, mut d) = if rng.random::<f64>() < cfg.crossover_rate {
                self.space.crossover(a, b, rng)?
            } else {
                (a.clone(), b.clone())
            };
            self.space.mutate(&mut c, cfg.mutation_rate, rng)?;
            self.space.mutate(&mut d, cfg.mutation_rate, rng)?;
            next.push(c);
            if next.len() < n {
                next.push(d);
            }
        }
        Ok((next, elites))
    }
}

fn checked_scores<R, Sc>(score: &mut Sc, raws: &[R], generation: usize) -> Result<Vec<f64>, GaError>
where
    Sc: FnMut(&[R]) -> Vec<f64>,
{
    let fitness = score(raws);
    if fitness.len() != raws.len() {
        return Err(GaError::ScoreLength {
            expected: raws.len(),
            got: fitness.len(),
        });
    }
    if let Some((index, &value)) = fitness
        .iter()
        .enumerate()
        .find(|(_, f)| !(f.is_finite() && **f >= 0.0))
    {
        return Err(GaError::InvalidFitness {
            generation,
            index,
            value,
        });
    }
    Ok(fitness)
}

/// First index of the maximum (fitness is validated finite, so `>` is a total order).
fn best_index(fitness: &[f64]) -> usize {
    let mut best = 0;
    for (i, f) in fitness.iter().enumerate() {
        if fitness.get(best).is_some_and(|b| f > b) {
            best = i;
        }
    }
    best
}

fn stats<G: Clone, R: Clone>(
    generation: usize,
    genomes: &[G],
    raws: &[R],
    fitness: &[f64],
) -> Result<GenerationStats<G, R>, GaError> {
    let b = best_index(fitness);
    let (Some(&best), Some(best_genome), Some(best_raw)) =
        (fitness.get(b), genomes.get(b), raws.get(b))
    else {
        return Err(GaError::EmptyPopulation);
    };
    Ok(GenerationStats {
        generation,
        best,
        mean: fitness.iter().sum::<f64>() / fitness.len() as f64,
        worst: fitness.iter().copied().fold(f64::INFINITY, f64::min),
        best_genome: best_genome.clone(),
        best_raw: best_raw.clone(),
    })
}
