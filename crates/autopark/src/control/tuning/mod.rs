//! GA tuning of the two-stage fuzzy controller's membership functions (paper
//! §4.2, Eqs. 16-18).
//!
//! # Chromosome
//!
//! Real-coded (the [`genetic`] crate's [`RealSpace`]: BLX-alpha crossover,
//! Gaussian mutation). The paper codes the `(a, b, c)` of every Eq. 16 triangle
//! and asks them to be symmetric about zero; coding the raw triples would let
//! crossover produce feet past peaks, terms out of order or gaps where no rule
//! fires. So each variable is coded by positive increments from which the triples
//! are built, and symmetry, order and coverage hold by construction:
//!
//! **Angle variables** `u1`, `u2`, `theta_e_in` (stage 2's copy of `theta_e`),
//! `theta_e` and `phi`, range `[-R, R]`, 8 genes each, in this order:
//!
//! | gene | bounds | meaning |
//! |------|--------|---------|
//! | `f1` | 0.05-0.8 | PS peak `c1 = f1 R` |
//! | `f2` | 0.1-0.9 | PM peak `c2 = c1 + f2 (R - c1)`; PB peaks at `c3 = R` |
//! | `s_ZE` | 0.6-2 | ZE = `(-s c1, 0, s c1)` |
//! | `s_PS_L`, `s_PS_R` | 0.6-2 | PS feet `c1 - s c1`, `c1 + s (c2 - c1)` |
//! | `s_PM_L`, `s_PM_R` | 0.6-2 | PM feet `c2 - s (c2 - c1)`, `c2 + s (c3 - c2)` |
//! | `s_PB_L` | 0.6-2 | PB left foot `c3 - s (c3 - c2)` (its right foot, past the locked range, is `c3 + (c3 - c2)`) |
//!
//! NS, NM, NB are the mirror images of PS, PM, PB. Peaks are ordered because
//! `0 < c1 < c2 < c3`; each foot is on the right side of its peak because the
//! factors are positive; and two neighbours' facing factors sum to at least
//! 1.2, more than 1, so neighbouring supports overlap and every input fires some
//! rule. PB
//! keeps its peak at the range end (saturation at full lock, as in the
//! unoptimised design).
//!
//! **Distance** `d_e` (VN, NR, MD, FR on `[0, 100]` m), 9 genes: increments
//! `q1` (0.5-5 m), `q2` (1-15 m), `q3` (2-40 m) give the peaks `n1 = q1`,
//! `n2 = n1 + q2` and FR's full point `n3 = n2 + q3`; factors (0.6-2) give VN =
//! `(-s n1, 0, s n1)`, NR feet `n1 - s n1`, `n1 + s (n2 - n1)`, MD feet
//! `n2 - s (n2 - n1)`, `n2 + s (n3 - n2)` and FR's ramp start `n3 - s (n3 - n2)`.
//!
//! The paper's unoptimised controller is the genome with `f1 = 1/3`, `f2 = 1/2`,
//! `q = (2, 4, 14)` and every factor 1 ([`paper_genome`]); [`encode`] finds the
//! genome of any controller of this family (e.g. one tuned before and loaded
//! from FLL), so tuning can start from it.
//!
//! # Objective
//!
//! Each [`TuningCase`] is a closed-loop [`seek_goal`] run; its cost is Eq. 17's
//! `E` over the run, and a run that does not reach the goal adds
//! `failure_penalty * (1 + d_f^2 / d_0^2 + (psi_f / pi)^2)` (`d_f`, `psi_f` the
//! final distance and heading error, `d_0` the start distance), so any failure
//! costs more than the typical success and a near miss less than a wild one.
//! The objective is the sum over cases, the fitness `1 / E` (Eq. 18).
//!
//! The base controller's genome (if it is of this family) is put in the initial
//! population, and the elite survives, so the GA's best is never worse than the
//! base; should it not be strictly better, [`tune`] returns the base unchanged.

mod error;
mod genome;

pub use error::TuningError;

use genome::engine_with;
pub use genome::{
    apply_genome, encode, gene_bounds, paper_genome, ANGLE_GENES, DISTANCE_GENES, GENOME_LEN,
};

use genetic::{Ga, GaConfig, GenerationStats, RealSpace, StopReason};
use serde::{Deserialize, Serialize};

use crate::control::{seek_goal, DriveOptions, TwoStageController};
use crate::model::path::Gear;
use crate::model::vehicle::{Pose, Vehicle};

/// One closed-loop run of the objective.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TuningCase {
    /// Start pose.
    pub start: Pose,
    /// Goal pose.
    pub goal: Pose,
    /// Gear of the run.
    pub gear: Gear,
}

/// How tuning runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TuningOptions {
    /// GA settings. Default: the paper's population 20, 50 generations, roulette,
    /// elitism 1; crossover 0.8; mutation 0.1 per gene (a tenth of the 49 genes
    /// move per child).
    pub ga: GaConfig,
    /// Gaussian mutation sigma as a fraction of each gene's width (default 0.1).
    pub sigma_fraction: f64,
    /// How each closed-loop run is driven.
    pub drive: DriveOptions,
    /// Penalty scale for a run that does not reach the goal (default 1000).
    pub failure_penalty: f64,
}

impl Default for TuningOptions {
    fn default() -> Self {
        TuningOptions {
            ga: GaConfig {
                mutation_rate: 0.1,
                ..GaConfig::default()
            },
            sigma_fraction: 0.1,
            drive: DriveOptions::default(),
            failure_penalty: 1000.0,
        }
    }
}

/// The cost of one case for one controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CaseCost {
    /// Eq. 17 over the run, before any penalty.
    pub e_run: f64,
    /// The penalty added (0 when the goal was reached).
    pub penalty: f64,
    /// Whether the run reached the goal.
    pub reached: bool,
    /// Distance from the goal at the stop, metres.
    pub final_distance_m: f64,
    /// Heading error at the stop, radians.
    pub final_heading_error_rad: f64,
    /// Control steps taken.
    pub steps: usize,
}

/// A controller's objective over all cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Objective {
    /// Sum over cases of `e_run + penalty` (infinite if a run errored).
    pub e: f64,
    /// Per-case breakdown, in case order.
    pub cases: Vec<CaseCost>,
}

impl Objective {
    /// How many cases reached their goal.
    pub fn reached(&self) -> usize {
        self.cases.iter().filter(|c| c.reached).count()
    }
}

/// Eq. 17 with the failure penalty, summed over `cases`, for `ctrl`.
///
/// ```
/// use autopark::control::{seek_goal, DriveOptions, TwoStageController};
/// use autopark::model::path::Gear;
/// use autopark::control::tuning::{objective, TuningCase};
/// use autopark::model::vehicle::{Pose, Vehicle};
/// let case = TuningCase { start: Pose::new(0.0, 0.0, 0.0), goal: Pose::new(8.0, 1.0, 0.0), gear: Gear::Forward };
/// let ctrl = TwoStageController::paper_unoptimised();
/// let o = objective(&ctrl, &Vehicle::camry(), &[case], &DriveOptions::default(), 1000.0).unwrap();
/// let run = seek_goal(&mut ctrl.clone(), &Vehicle::camry(), case.start, case.goal, case.gear, &DriveOptions::default()).unwrap();
/// assert!(run.reached);
/// assert_eq!(o.e, run.objective_e);
/// ```
pub fn objective(
    ctrl: &TwoStageController,
    vehicle: &Vehicle,
    cases: &[TuningCase],
    drive: &DriveOptions,
    failure_penalty: f64,
) -> Result<Objective, TuningError> {
    let mut ctrl = ctrl.clone();
    let mut costs = Vec::with_capacity(cases.len());
    for case in cases {
        let run = seek_goal(&mut ctrl, vehicle, case.start, case.goal, case.gear, drive)?;
        let penalty = if run.reached {
            0.0
        } else {
            let d0 = (case.goal.position() - case.start.position()).length();
            let d_ratio = if d0 > 0.0 {
                run.final_distance_m / d0
            } else {
                run.final_distance_m
            };
            let h_ratio = run.final_heading_error_rad / std::f64::consts::PI;
            failure_penalty * (1.0 + d_ratio * d_ratio + h_ratio * h_ratio)
        };
        costs.push(CaseCost {
            e_run: run.objective_e,
            penalty,
            reached: run.reached,
            final_distance_m: run.final_distance_m,
            final_heading_error_rad: run.final_heading_error_rad,
            steps: run.steps.len().saturating_sub(1),
        });
    }
    Ok(Objective {
        e: costs.iter().map(|c| c.e_run + c.penalty).sum(),
        cases: costs,
    })
}

/// The result of [`tune`].
#[derive(Debug, Clone)]
pub struct TuningOutcome {
    /// The tuned controller (the base itself if the GA found nothing better).
    pub controller: TwoStageController,
    /// Its genome; `None` only when the base is returned and is not of the coded
    /// family (see [`encode`]). Write the controller out with
    /// [`TwoStageController::to_fll`].
    pub genome: Option<Vec<f64>>,
    /// The base controller's objective.
    pub before: Objective,
    /// The tuned controller's objective.
    pub after: Objective,
    /// Why the GA stopped.
    pub stop: StopReason,
    /// Per generation: fitness 1/E statistics, best genome and its objective.
    pub history: Vec<GenerationStats<Vec<f64>, Objective>>,
}

fn validate(cases: &[TuningCase], opts: &TuningOptions) -> Result<(), TuningError> {
    if cases.is_empty() {
        return Err(TuningError::Invalid {
            field: "cases",
            value: "[]".into(),
            rule: "the objective needs at least one closed-loop case",
        });
    }
    if let Some((i, c)) = cases
        .iter()
        .enumerate()
        .find(|(_, c)| !c.start.is_finite() || !c.goal.is_finite())
    {
        return Err(TuningError::Invalid {
            field: "cases",
            value: format!("case {i}: {c:?}"),
            rule: "poses must be finite",
        });
    }
    if !(opts.failure_penalty.is_finite() && opts.failure_penalty >= 0.0) {
        return Err(TuningError::Invalid {
            field: "failure_penalty",
            value: opts.failure_penalty.to_string(),
            rule: "must be finite and >= 0",
        });
    }
    if !(opts.sigma_fraction.is_finite() && opts.sigma_fraction >= 0.0) {
        return Err(TuningError::Invalid {
            field: "sigma_fraction",
            value: opts.sigma_fraction.to_string(),
            rule: "must be finite and >= 0",
        });
    }
    opts.ga.validate()?;
    Ok(())
}

/// Tunes the membership functions of `base` by GA over the closed-loop `cases`.
///
/// Reproducible from `opts.ga.seed` on any thread count (the runs are
/// deterministic; the GA is seeded).
pub fn tune(
    base: &TwoStageController,
    vehicle: &Vehicle,
    cases: &[TuningCase],
    opts: &TuningOptions,
) -> Result<TuningOutcome, TuningError> {
    validate(cases, opts)?;
    let cost = |ctrl: &TwoStageController| {
        objective(ctrl, vehicle, cases, &opts.drive, opts.failure_penalty)
    };
    tune_by(base, &cost, opts)
}

/// [`tune`] with any objective over controllers (lower is better): how the simulator
/// tunes against a car that is not Eq. 1 (`sim::track_bench::tracking_objective`).
/// `opts.drive` and `opts.failure_penalty` are the objective's business, not read here.
pub fn tune_by(
    base: &TwoStageController,
    cost: &(dyn Fn(&TwoStageController) -> Result<Objective, TuningError> + Sync),
    opts: &TuningOptions,
) -> Result<TuningOutcome, TuningError> {
    opts.ga.validate()?;
    // Fail early, with the reason, if the base lacks a coded variable or term.
    engine_with(base, &paper_genome())?;
    let before = cost(base)?;

    let bounds = gene_bounds()?;
    let sigma = bounds
        .iter()
        .map(|b| opts.sigma_fraction * b.width())
        .collect();
    let space = RealSpace::new(bounds)?.with_sigma(sigma)?;
    let mut ga = Ga::new(space, opts.ga.clone())?;
    let seed_genome = encode(base);
    if let Some(g) = &seed_genome {
        ga = ga.with_initial(vec![g.clone()])?;
    }
    let evaluate = |genome: &Vec<f64>, _: &genetic::EvalContext| -> Objective {
        let failed = Objective {
            e: f64::INFINITY,
            cases: Vec::new(),
        };
        match apply_genome(base, genome) {
            Ok(ctrl) => cost(&ctrl).unwrap_or(failed),
            Err(_) => failed,
        }
    };
    let score = |raw: &[Objective]| -> Vec<f64> {
        raw.iter()
            .map(|o| {
                if o.e.is_finite() {
                    1.0 / o.e.max(1e-12)
                } else {
                    0.0
                }
            })
            .collect()
    };
    let out = ga.run_scored(evaluate, score)?;

    let (controller, genome, after) = if out.best.raw.e < before.e {
        (
            apply_genome(base, &out.best.genome)?,
            Some(out.best.genome.clone()),
            out.best.raw.clone(),
        )
    } else {
        (base.clone(), seed_genome, before.clone())
    };
    Ok(TuningOutcome {
        controller,
        genome,
        before,
        after,
        stop: out.stop,
        history: out.history,
    })
}

#[cfg(test)]
mod tests {
    use super::genome::*;
    use super::*;
    use fuzzy::Membership;
    use genetic::SearchSpace;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    fn tri_of(m: &Membership) -> (f64, f64, f64) {
        match *m {
            Membership::Triangle { a, b, c } => (a, b, c),
            _ => (f64::NAN, f64::NAN, f64::NAN),
        }
    }

    #[test]
    fn paper_genome_reproduces_the_unoptimised_controller() {
        let base = TwoStageController::paper_unoptimised();
        let g = paper_genome();
        assert_eq!(g.len(), GENOME_LEN);
        assert_eq!(GENOME_LEN, 49);
        let same = apply_genome(&base, &g).unwrap();
        assert_eq!(same.combined_engine(), base.combined_engine());
        assert_eq!(encode(&base), Some(g));
    }

    /// Hand values: R = 180, f1 = 0.25 -> c1 = 45; f2 = 0.5 -> c2 = 112.5; c3 = 180.
    /// s_ZE = 2 -> ZE (-90, 0, 90); s_PS = (0.6, 1.5) -> PS (18, 45, 146.25);
    /// s_PM = (1, 2) -> PM (45, 112.5, 247.5); s_PB = 0.8 -> PB (126, 180, 247.5).
    #[test]
    fn angle_terms_by_hand() {
        let t = angle_terms(&[0.25, 0.5, 2.0, 0.6, 1.5, 1.0, 2.0, 0.8], 180.0);
        let want = [
            (-90.0, 0.0, 90.0),
            (18.0, 45.0, 146.25),
            (45.0, 112.5, 247.5),
            (126.0, 180.0, 247.5),
        ];
        for (k, w) in want.iter().enumerate() {
            let (a, b, c) = tri_of(&t[3 + k]);
            assert!(
                (a - w.0).abs() < 1e-9 && (b - w.1).abs() < 1e-9 && (c - w.2).abs() < 1e-9,
                "term {k}: {:?}",
                t[3 + k]
            );
        }
        // Mirror: NB = -PB reversed.
        assert_eq!(tri_of(&t[0]), (-247.5, -180.0, -126.0));
    }

    /// Random genomes inside the bounds always give symmetric, ordered,
    /// gap-free terms that the fuzzy engine accepts.
    #[test]
    fn random_genomes_give_valid_ordered_symmetric_terms() {
        let space = RealSpace::new(gene_bounds().unwrap()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let base = TwoStageController::paper_unoptimised();
        for _ in 0..100 {
            let g = space.random_genome(&mut rng);
            assert!(apply_genome(&base, &g).is_ok());
            for k in 0..ANGLE_VARIABLES.len() {
                let t = angle_terms(&g[k * ANGLE_GENES..(k + 1) * ANGLE_GENES], 180.0);
                let tris: Vec<_> = t.iter().map(tri_of).collect();
                for (i, &(a, b, c)) in tris.iter().enumerate() {
                    assert!(a < b && b < c, "term {i} {:?}", (a, b, c));
                    let (ma, mb, mc) = tris[6 - i];
                    assert_eq!((a, b, c), (-mc, -mb, -ma), "symmetry of term {i}");
                }
                for w in tris.windows(2) {
                    assert!(w[0].1 < w[1].1, "peaks ordered");
                    assert!(w[0].2 > w[1].0, "neighbours overlap: no gap");
                }
                // Every point of the range fires at least one term.
                for x in (-180..=180).map(f64::from) {
                    assert!(t.iter().any(|m| m.eval(x) > 0.0), "gap at {x}");
                }
            }
            let d = distance_terms(&g[ANGLE_VARIABLES.len() * ANGLE_GENES..]);
            for x in (0..=100).map(f64::from) {
                assert!(d.iter().any(|m| m.eval(x) > 0.0), "d_e gap at {x}");
            }
        }
    }

    #[test]
    fn encode_round_trips_a_tuned_controller() {
        let base = TwoStageController::paper_unoptimised();
        let space = RealSpace::new(gene_bounds().unwrap()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let g = space.random_genome(&mut rng);
        let tuned = apply_genome(&base, &g).unwrap();
        let back = encode(&tuned).unwrap();
        for (a, b) in g.iter().zip(&back) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        // And through the FLL file.
        let reloaded = TwoStageController::from_fll(&tuned.to_fll()).unwrap();
        assert!(encode(&reloaded).is_some());
    }

    #[test]
    fn bad_genomes_and_options_are_errors() {
        let base = TwoStageController::paper_unoptimised();
        assert!(matches!(
            apply_genome(&base, &[0.5; 3]),
            Err(TuningError::Invalid { .. })
        ));
        let mut g = paper_genome();
        g[0] = 0.9;
        assert!(apply_genome(&base, &g).is_err());
        let v = Vehicle::camry();
        let case = TuningCase {
            start: Pose::new(0.0, 0.0, 0.0),
            goal: Pose::new(5.0, 0.0, 0.0),
            gear: Gear::Forward,
        };
        assert!(tune(&base, &v, &[], &TuningOptions::default()).is_err());
        let bad = TuningOptions {
            failure_penalty: -1.0,
            ..TuningOptions::default()
        };
        assert!(tune(&base, &v, &[case], &bad).is_err());
        let bad = TuningOptions {
            ga: GaConfig {
                population: 0,
                ..GaConfig::default()
            },
            ..TuningOptions::default()
        };
        assert!(matches!(
            tune(&base, &v, &[case], &bad),
            Err(TuningError::Ga(_))
        ));
    }

    /// A run cut short by max_steps fails: its cost is E + P (1 + (d_f/d_0)^2 + (psi_f/pi)^2).
    #[test]
    fn failure_penalty_by_formula() {
        let base = TwoStageController::paper_unoptimised();
        let v = Vehicle::camry();
        let case = TuningCase {
            start: Pose::new(0.0, 0.0, 0.0),
            goal: Pose::new(10.0, 0.0, 0.0),
            gear: Gear::Forward,
        };
        let drive = DriveOptions {
            max_steps: 10,
            ..DriveOptions::default()
        };
        let o = objective(&base, &v, &[case], &drive, 100.0).unwrap();
        let c = o.cases[0];
        assert!(!c.reached);
        // Straight ahead for 10 steps at 5 km/h, 0.05 s: 10 * 0.05 * 5/3.6 m covered.
        let covered = 10.0 * 0.05 * 5.0 / 3.6;
        assert!((c.final_distance_m - (10.0 - covered)).abs() < 1e-9);
        let expected = 100.0 * (1.0 + ((10.0 - covered) / 10.0f64).powi(2));
        assert!(
            (c.penalty - expected).abs() < 1e-9,
            "{} vs {expected}",
            c.penalty
        );
        assert!((o.e - (c.e_run + c.penalty)).abs() < 1e-12);
    }

    /// Small budget (population 6, 4 generations, seed 5, two short cases): the
    /// tuned objective never exceeds the base's, and it is what a fresh
    /// evaluation of the returned controller gives.
    #[test]
    fn tuning_small_budget_does_not_worsen_and_is_consistent() {
        let base = TwoStageController::paper_unoptimised();
        let v = Vehicle::camry();
        let cases = [
            TuningCase {
                start: Pose::new(0.0, 0.0, 0.0),
                goal: Pose::new(8.0, 2.0, 0.0),
                gear: Gear::Forward,
            },
            TuningCase {
                start: Pose::new(8.0, 2.0, 0.0),
                goal: Pose::new(0.0, 0.0, 0.0),
                gear: Gear::Reverse,
            },
        ];
        let opts = TuningOptions {
            ga: GaConfig {
                population: 6,
                generations: 4,
                mutation_rate: 0.2,
                seed: 5,
                ..GaConfig::default()
            },
            ..TuningOptions::default()
        };
        let out = tune(&base, &v, &cases, &opts).unwrap();
        assert_eq!(out.history.len(), 4);
        assert!(out.after.e <= out.before.e);
        let fresh = objective(
            &out.controller,
            &v,
            &cases,
            &opts.drive,
            opts.failure_penalty,
        )
        .unwrap();
        assert_eq!(fresh.e, out.after.e);
        let direct = objective(&base, &v, &cases, &opts.drive, opts.failure_penalty).unwrap();
        assert_eq!(direct.e, out.before.e);
        // Elitism and the seeded base genome: the best fitness is at least 1/E_before from generation 0.
        assert!(out
            .history
            .iter()
            .all(|h| h.best >= 1.0 / out.before.e - 1e-15));
    }
}
