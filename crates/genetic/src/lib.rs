//! A general, seeded genetic-algorithm engine.
//!
//! Built for the two GAs of Lee, Lin & Shiu (2009) — the binary path optimiser
//! of §3.3 and the membership-function tuner of §4.2 — but it knows nothing about
//! parking:
//!
//! - genomes: bit vectors decoded by a [`BinaryLayout`] (integers, choices,
//!   reals on a grid; plain binary or [`Coding::Gray`]), or bounded real vectors
//!   ([`RealSpace`]); other encodings plug in through [`SearchSpace`];
//! - operators: roulette and tournament selection, one-point, two-point and
//!   uniform crossover, BLX-alpha, bit-flip and Gaussian mutation, elitism; each
//!   has a deterministic core (`one_point_at`, [`RouletteWheel::pick_at`], ...)
//!   for exact tests;
//! - fitness: a plain closure ([`Ga::run`]) or a per-individual raw evaluation
//!   plus a population-level scoring ([`Ga::run_scored`]) for fitnesses
//!   normalised by population maxima (the paper's Eq. 11, ready-made as
//!   [`NormalisedCost`]);
//! - reproducibility: the same [`GaConfig::seed`] gives the same
//!   [`GaOutcome`] on any number of rayon threads.
//!
//! ```
//! use genetic::{Bounds, Ga, GaConfig, RealSpace, Selection};
//! // Minimise (x - 1)^2 + (y + 2)^2 with fitness 1 / (1 + f).
//! let space = RealSpace::new(vec![Bounds::new(-5.0, 5.0)?; 2])?;
//! let config = GaConfig {
//!     generations: 100,
//!     mutation_rate: 0.2,
//!     selection: Selection::Tournament { size: 3 },
//!     seed: 42,
//!     ..GaConfig::default()
//! };
//! let out = Ga::new(space, config)?.run(|g: &Vec<f64>| {
//!     1.0 / (1.0 + (g[0] - 1.0).powi(2) + (g[1] + 2.0).powi(2))
//! })?;
//! assert!((out.best.genome[0] - 1.0).abs() < 0.1 && (out.best.genome[1] + 2.0).abs() < 0.1);
//! # Ok::<(), genetic::GaError>(())
//! ```
#![warn(missing_docs)]

mod binary;
mod config;
mod crossover;
mod engine;
mod error;
mod gray;
mod mutation;
mod normalised;
mod outcome;
mod real;
mod seed;
mod selection;
mod space;

pub use binary::{decode_real, decode_uint, encode_uint, BinaryLayout, Coding, Field, Value};
pub use config::GaConfig;
pub use crossover::{
    blend_gene, blx_alpha, one_point, one_point_at, two_point, two_point_at, uniform,
    uniform_with_mask, BinaryCrossover,
};
pub use engine::{EvalContext, Ga};
pub use error::GaError;
pub use gray::{gray_decode, gray_encode};
pub use mutation::{bit_flip, gaussian, gaussian_step, standard_normal};
pub use normalised::NormalisedCost;
pub use outcome::{GaOutcome, GenerationStats, Individual, StopReason};
pub use real::Bounds;
pub use seed::{individual_seed, splitmix64};
pub use selection::{tournament, tournament_among, RouletteWheel, Selection};
pub use space::{BinarySpace, RealSpace, SearchSpace};
