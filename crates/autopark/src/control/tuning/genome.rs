//! The tuning chromosome (see the [module docs](super)): per-gene bounds, the paper's
//! genome, the triangles a genome builds and the genome of a given controller.

use super::error::TuningError;
use crate::control::{TwoStageController, ANGLE_TERMS, DISTANCE_TERMS};
use fuzzy::{Engine, Membership, Term};
use genetic::{Bounds, GaError};

/// Which side of the engine a tuned variable is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Side {
    Input,
    Output,
}

/// The symmetric angle variables, in chromosome order.
pub(super) const ANGLE_VARIABLES: [(&str, Side); 5] = [
    ("u1", Side::Input),
    ("u2", Side::Input),
    ("theta_e_in", Side::Input),
    ("theta_e", Side::Output),
    ("phi", Side::Output),
];

/// Genes per angle variable.
pub const ANGLE_GENES: usize = 8;
/// Genes of the distance variable.
pub const DISTANCE_GENES: usize = 9;
/// Chromosome length: five angle variables and `d_e`.
pub const GENOME_LEN: usize = ANGLE_VARIABLES.len() * ANGLE_GENES + DISTANCE_GENES;

pub(super) const FACTOR: (f64, f64) = (0.6, 2.0);
pub(super) const ANGLE_BOUNDS: [(f64, f64); ANGLE_GENES] = [
    (0.05, 0.8),
    (0.1, 0.9),
    FACTOR,
    FACTOR,
    FACTOR,
    FACTOR,
    FACTOR,
    FACTOR,
];
pub(super) const DISTANCE_BOUNDS: [(f64, f64); DISTANCE_GENES] = [
    (0.5, 5.0),
    (1.0, 15.0),
    (2.0, 40.0),
    FACTOR,
    FACTOR,
    FACTOR,
    FACTOR,
    FACTOR,
    FACTOR,
];

/// Per-gene bounds of the chromosome, in the order of the module docs.
pub fn gene_bounds() -> Result<Vec<Bounds>, GaError> {
    ANGLE_VARIABLES
        .iter()
        .flat_map(|_| ANGLE_BOUNDS.iter())
        .chain(DISTANCE_BOUNDS.iter())
        .enumerate()
        .map(|(i, &(lo, hi))| Bounds::checked(i, lo, hi))
        .collect()
}

/// The genome of the paper's unoptimised controller
/// ([`TwoStageController::paper_unoptimised`]).
///
/// ```
/// use autopark::control::TwoStageController;
/// use autopark::control::tuning::{apply_genome, paper_genome};
/// let base = TwoStageController::paper_unoptimised();
/// let same = apply_genome(&base, &paper_genome()).unwrap();
/// assert_eq!(same.combined_engine(), base.combined_engine());
/// ```
pub fn paper_genome() -> Vec<f64> {
    let angle = [1.0 / 3.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    let distance = [2.0, 4.0, 14.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    ANGLE_VARIABLES
        .iter()
        .flat_map(|_| angle.iter().copied())
        .chain(distance)
        .collect()
}

pub(super) fn tri(a: f64, b: f64, c: f64) -> Membership {
    Membership::Triangle { a, b, c }
}

pub(super) fn mirror(m: &Membership) -> Membership {
    match *m {
        Membership::Triangle { a, b, c } => tri(-c, -b, -a),
        ref other => other.clone(),
    }
}

/// The seven terms NB..PB of an angle variable of range `[-r, r]` from its 8 genes.
pub(super) fn angle_terms(g: &[f64], r: f64) -> Vec<Membership> {
    let at = |i: usize| g.get(i).copied().unwrap_or(1.0);
    let c1 = at(0) * r;
    let c2 = c1 + at(1) * (r - c1);
    let c3 = r;
    let ze = tri(-at(2) * c1, 0.0, at(2) * c1);
    let ps = tri(c1 - at(3) * c1, c1, c1 + at(4) * (c2 - c1));
    let pm = tri(c2 - at(5) * (c2 - c1), c2, c2 + at(6) * (c3 - c2));
    let pb = tri(c3 - at(7) * (c3 - c2), c3, c3 + (c3 - c2));
    vec![mirror(&pb), mirror(&pm), mirror(&ps), ze, ps, pm, pb]
}

/// The four terms VN, NR, MD, FR of `d_e` from its 9 genes.
pub(super) fn distance_terms(g: &[f64]) -> Vec<Membership> {
    let at = |i: usize| g.get(i).copied().unwrap_or(1.0);
    let n1 = at(0);
    let n2 = n1 + at(1);
    let n3 = n2 + at(2);
    vec![
        tri(-at(3) * n1, 0.0, at(3) * n1),
        tri(n1 - at(4) * n1, n1, n1 + at(5) * (n2 - n1)),
        tri(n2 - at(6) * (n2 - n1), n2, n2 + at(7) * (n3 - n2)),
        Membership::Ramp {
            start: n3 - at(8) * (n3 - n2),
            end: n3,
        },
    ]
}

pub(super) fn check_genome(genome: &[f64]) -> Result<(), TuningError> {
    if genome.len() != GENOME_LEN {
        return Err(TuningError::Invalid {
            field: "genome",
            value: format!("{} genes", genome.len()),
            rule: "the chromosome has GENOME_LEN (49) genes",
        });
    }
    let bounds = gene_bounds()?;
    match genome
        .iter()
        .zip(&bounds)
        .position(|(x, b)| !b.contains(*x))
    {
        Some(i) => Err(TuningError::Invalid {
            field: "genome",
            value: format!("gene {i} = {}", genome.get(i).copied().unwrap_or(f64::NAN)),
            rule: "every gene must lie inside its bounds (see gene_bounds)",
        }),
        None => Ok(()),
    }
}

pub(super) fn set_terms(
    terms: &mut [Term],
    names: &[&str],
    shapes: Vec<Membership>,
    var: &str,
) -> Result<(), String> {
    for (name, shape) in names.iter().zip(shapes) {
        let t = terms
            .iter_mut()
            .find(|t| t.name == *name)
            .ok_or_else(|| format!("variable `{var}` has no term `{name}`"))?;
        t.membership = shape;
    }
    Ok(())
}

/// `max` of a variable that must span `[-max, max]`.
pub(super) fn symmetric_range(min: f64, max: f64, var: &str) -> Result<f64, String> {
    if max > 0.0 && (min + max).abs() <= 1e-9 * max {
        Ok(max)
    } else {
        Err(format!(
            "variable `{var}` spans [{min}, {max}], not [-R, R]"
        ))
    }
}

/// The engine of `base` with its terms replaced by those `genome` codes.
pub(super) fn engine_with(
    base: &TwoStageController,
    genome: &[f64],
) -> Result<Engine, TuningError> {
    check_genome(genome)?;
    let mut engine = base.combined_engine().clone();
    let mut problem: Option<String> = None;
    engine.modify(|inputs, outputs, _| {
        let mut apply = || -> Result<(), String> {
            for (k, (name, side)) in ANGLE_VARIABLES.iter().enumerate() {
                let genes = genome
                    .get(k * ANGLE_GENES..(k + 1) * ANGLE_GENES)
                    .unwrap_or(&[]);
                let (min, max, terms) = match side {
                    Side::Input => inputs
                        .iter_mut()
                        .find(|v| v.name == *name)
                        .map(|v| (v.min, v.max, &mut v.terms)),
                    Side::Output => outputs
                        .iter_mut()
                        .find(|v| v.name == *name)
                        .map(|v| (v.min, v.max, &mut v.terms)),
                }
                .ok_or_else(|| format!("no variable `{name}`"))?;
                let r = symmetric_range(min, max, name)?;
                set_terms(terms, &ANGLE_TERMS, angle_terms(genes, r), name)?;
            }
            let genes = genome
                .get(ANGLE_VARIABLES.len() * ANGLE_GENES..)
                .unwrap_or(&[]);
            let d_e = inputs
                .iter_mut()
                .find(|v| v.name == "d_e")
                .ok_or_else(|| "no variable `d_e`".to_string())?;
            set_terms(
                &mut d_e.terms,
                &DISTANCE_TERMS,
                distance_terms(genes),
                "d_e",
            )
        };
        if let Err(e) = apply() {
            problem = Some(e);
        }
    })?;
    match problem {
        Some(e) => Err(TuningError::Layout(e)),
        None => Ok(engine),
    }
}

/// The controller `base` with the membership functions `genome` codes (rules,
/// ranges and everything else kept).
pub fn apply_genome(
    base: &TwoStageController,
    genome: &[f64],
) -> Result<TwoStageController, TuningError> {
    Ok(TwoStageController::from_engine(engine_with(base, genome)?)?)
}

pub(super) fn triangle(m: Option<&Membership>) -> Option<(f64, f64, f64)> {
    match m {
        Some(&Membership::Triangle { a, b, c }) => Some((a, b, c)),
        _ => None,
    }
}

pub(super) fn find_terms(
    engine: &Engine,
    name: &str,
    names: &[&str],
) -> Option<(f64, f64, Vec<Membership>)> {
    let (min, max, terms) = engine
        .inputs()
        .iter()
        .find(|v| v.name == name)
        .map(|v| (v.min, v.max, &v.terms))
        .or_else(|| {
            engine
                .outputs()
                .iter()
                .find(|v| v.name == name)
                .map(|v| (v.min, v.max, &v.terms))
        })?;
    let shapes = names
        .iter()
        .map(|n| {
            terms
                .iter()
                .find(|t| t.name == *n)
                .map(|t| t.membership.clone())
        })
        .collect::<Option<Vec<_>>>()?;
    Some((min, max, shapes))
}

/// The genome of `ctrl`, if its terms belong to the family of the module docs
/// (same shapes, symmetric, PB peaking at the range end, genes inside their
/// bounds); `None` otherwise. Applying the result to `ctrl` gives its terms back
/// to within 1e-9 of the range.
///
/// ```
/// use autopark::control::TwoStageController;
/// use autopark::control::tuning::{encode, paper_genome};
/// let g = encode(&TwoStageController::paper_unoptimised()).unwrap();
/// assert_eq!(g, paper_genome());
/// ```
pub fn encode(ctrl: &TwoStageController) -> Option<Vec<f64>> {
    let engine = ctrl.combined_engine();
    let mut genome = Vec::with_capacity(GENOME_LEN);
    for (name, _) in ANGLE_VARIABLES {
        let (_, r, shapes) = find_terms(engine, name, &ANGLE_TERMS)?;
        let (ps_a, c1, ps_c) = triangle(shapes.get(4))?;
        let (pm_a, c2, pm_c) = triangle(shapes.get(5))?;
        let (pb_a, c3, _) = triangle(shapes.get(6))?;
        let (_, _, ze_c) = triangle(shapes.get(3))?;
        if !(0.0 < c1 && c1 < c2 && c2 < c3) || (c3 - r).abs() > 1e-9 * r {
            return None;
        }
        genome.extend([
            c1 / r,
            (c2 - c1) / (r - c1),
            ze_c / c1,
            (c1 - ps_a) / c1,
            (ps_c - c1) / (c2 - c1),
            (c2 - pm_a) / (c2 - c1),
            (pm_c - c2) / (c3 - c2),
            (c3 - pb_a) / (c3 - c2),
        ]);
    }
    let (_, _, shapes) = find_terms(engine, "d_e", &DISTANCE_TERMS)?;
    let (_, _, vn_c) = triangle(shapes.first())?;
    let (nr_a, n1, nr_c) = triangle(shapes.get(1))?;
    let (md_a, n2, md_c) = triangle(shapes.get(2))?;
    let (fr_start, n3) = match shapes.get(3) {
        Some(&Membership::Ramp { start, end }) => (start, end),
        _ => return None,
    };
    if !(0.0 < n1 && n1 < n2 && n2 < n3) {
        return None;
    }
    genome.extend([
        n1,
        n2 - n1,
        n3 - n2,
        vn_c / n1,
        (n1 - nr_a) / n1,
        (nr_c - n1) / (n2 - n1),
        (n2 - md_a) / (n2 - n1),
        (md_c - n2) / (n3 - n2),
        (n3 - fr_start) / (n3 - n2),
    ]);
    // Round-trip check: the family also fixes the mirrored and outer feet.
    let rebuilt = engine_with(ctrl, &genome).ok()?;
    let close = |a: &Membership, b: &Membership, scale: f64| match (a, b) {
        (
            Membership::Triangle {
                a: a1,
                b: b1,
                c: c1,
            },
            Membership::Triangle {
                a: a2,
                b: b2,
                c: c2,
            },
        ) => [a1 - a2, b1 - b2, c1 - c2]
            .iter()
            .all(|d| d.abs() <= 1e-9 * scale),
        (Membership::Ramp { start: s1, end: e1 }, Membership::Ramp { start: s2, end: e2 }) => {
            (s1 - s2).abs() <= 1e-9 * scale && (e1 - e2).abs() <= 1e-9 * scale
        }
        _ => false,
    };
    let vars = ANGLE_VARIABLES
        .iter()
        .map(|(n, _)| (*n, &ANGLE_TERMS[..]))
        .chain(std::iter::once(("d_e", &DISTANCE_TERMS[..])));
    for (name, names) in vars {
        let (_, r, old) = find_terms(engine, name, names)?;
        let (_, _, new) = find_terms(&rebuilt, name, names)?;
        if !old
            .iter()
            .zip(&new)
            .all(|(a, b)| close(a, b, r.abs().max(1.0)))
        {
            return None;
        }
    }
    Some(genome)
}
