//! The 48 words of Reeds & Shepp, generated from the eight base formulas by the
//! time-flip, reflection and backwards symmetries.
//!
//! The words visited, in this fixed order (which is also the order of
//! [`crate::all_paths`]): `CSC` (8 formula calls), `CCC` (8), `CCCC` (8), `CCSC` (16),
//! `CCSCC` (4). The 44 calls cover the paper's 48 words because formula 8.3/8.4 leaves
//! the sign of its last arc free, so one call yields either `C|C|C` or `C|CC`.

use crate::formulas::{
    lp_rm_l, lp_rm_s_lm_rp, lp_rm_sm_lm, lp_rm_sm_rm, lp_rum_lum_rp, lp_rup_lum_rm, lp_sp_lp,
    lp_sp_rp, Query,
};
use crate::segment::Steer;
use std::f64::consts::FRAC_PI_2;

use Steer::{Left as L, Right as R, Straight as S};

/// A candidate in normalised units (r = 1): up to five segments, lengths signed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Word {
    pub steers: [Steer; 5],
    pub lengths: [f64; 5],
    pub count: usize,
}

impl Word {
    /// Total length, the sum of absolute segment lengths.
    pub fn length(&self) -> f64 {
        self.lengths.iter().take(self.count).map(|l| l.abs()).sum()
    }

    /// The used steers and lengths, paired.
    pub fn segments(&self) -> impl Iterator<Item = (Steer, f64)> + '_ {
        self.steers
            .iter()
            .copied()
            .zip(self.lengths.iter().copied())
            .take(self.count)
    }
}

/// Builds a word from a pattern and lengths of the same size, applying the reflection
/// (`mirror`: swap left and right), the time flip (`flip`: negate lengths) and the
/// backwards symmetry (`reverse`: read in reverse order).
#[inline]
fn word<const N: usize>(
    pattern: [Steer; N],
    lengths: [f64; N],
    mirror: bool,
    flip: bool,
    reverse: bool,
) -> Word {
    const { assert!(N <= 5, "a Reeds-Shepp word has at most five segments") };
    let mut steers = [S; 5];
    let mut out = [0.0; 5];
    for i in 0..N {
        let j = if reverse { N - 1 - i } else { i };
        let steer = pattern[j];
        steers[i] = if mirror { steer.mirrored() } else { steer };
        out[i] = if flip { -lengths[j] } else { lengths[j] };
    }
    Word {
        steers,
        lengths: out,
        count: N,
    }
}

/// Applies a base formula under the four combinations of time flip and reflection,
/// optionally also to the backwards query, and hands each solution to `visit`.
#[inline]
fn symmetric<const N: usize>(
    q: Query,
    formula: fn(Query) -> Option<[f64; 3]>,
    pattern: [Steer; N],
    expand: fn([f64; 3]) -> [f64; N],
    backwards: bool,
    visit: &mut impl FnMut(Word),
) {
    let mut run = |base: Query, reverse: bool| {
        let variants = [
            (base, false, false),
            (base.timeflip(), false, true),
            (base.reflect(), true, false),
            (base.timeflip().reflect(), true, true),
        ];
        for (query, mirror, flip) in variants {
            if let Some(p) = formula(query) {
                visit(word(pattern, expand(p), mirror, flip, reverse));
            }
        }
    };
    run(q, false);
    if backwards {
        run(q.backwards(), true);
    }
}

fn tuv(p: [f64; 3]) -> [f64; 3] {
    p
}
fn t_u_minus_u_v(p: [f64; 3]) -> [f64; 4] {
    [p[0], p[1], -p[1], p[2]]
}
fn t_u_u_v(p: [f64; 3]) -> [f64; 4] {
    [p[0], p[1], p[1], p[2]]
}
fn t_half_u_v(p: [f64; 3]) -> [f64; 4] {
    [p[0], -FRAC_PI_2, p[1], p[2]]
}
fn t_half_u_half_v(p: [f64; 3]) -> [f64; 5] {
    [p[0], -FRAC_PI_2, p[1], -FRAC_PI_2, p[2]]
}

/// Visits every word that solves the normalised query `q`, in the fixed order described
/// in the module documentation.
pub(crate) fn visit_words(q: Query, visit: &mut impl FnMut(Word)) {
    // CSC
    symmetric(q, lp_sp_lp, [L, S, L], tuv, false, visit);
    symmetric(q, lp_sp_rp, [L, S, R], tuv, false, visit);
    // CCC: C|C|C, C|CC and (backwards) CC|C
    symmetric(q, lp_rm_l, [L, R, L], tuv, true, visit);
    // CCCC: C Cu|Cu C and C|Cu Cu|C
    symmetric(q, lp_rup_lum_rm, [L, R, L, R], t_u_minus_u_v, false, visit);
    symmetric(q, lp_rum_lum_rp, [L, R, L, R], t_u_u_v, false, visit);
    // CCSC: C|C(pi/2) S C and (backwards) C S C(pi/2)|C
    symmetric(q, lp_rm_sm_lm, [L, R, S, L], t_half_u_v, true, visit);
    symmetric(q, lp_rm_sm_rm, [L, R, S, R], t_half_u_v, true, visit);
    // CCSCC: C|C(pi/2) S C(pi/2)|C
    symmetric(
        q,
        lp_rm_s_lm_rp,
        [L, R, S, L, R],
        t_half_u_half_v,
        false,
        visit,
    );
}

/// The shortest word for `q`; on ties the first visited wins, so results are stable.
pub(crate) fn shortest_word(q: Query) -> Option<Word> {
    let mut best: Option<(f64, Word)> = None;
    visit_words(q, &mut |w| {
        let len = w.length();
        if best.as_ref().is_none_or(|(b, _)| len < *b) {
            best = Some((len, w));
        }
    });
    best.map(|(_, w)| w)
}
