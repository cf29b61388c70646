//! Seed derivation for evaluations that need their own randomness.
//!
//! Fitness evaluations run in parallel, so they cannot share the engine's
//! generator without making the result depend on thread scheduling. Instead each
//! evaluation gets a seed that is a pure function of the run seed, the generation
//! and the individual's index: the same run gives the same seeds on any number of
//! threads.

/// One step of Sebastiano Vigna's SplitMix64 finaliser: a bijective mix of 64 bits
/// in which every input bit affects every output bit.
///
/// ```
/// // Reference value: the first output of SplitMix64 seeded with 0 is the mix of
/// // 0 + golden gamma.
/// assert_eq!(genetic::splitmix64(0x9E37_79B9_7F4A_7C15), 0xE220_A839_7B1D_CDAF);
/// ```
#[must_use]
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The seed handed to the evaluation of individual `index` in `generation` of the
/// run seeded with `run_seed`.
///
/// Each coordinate is folded in through a full SplitMix64 round, so neighbouring
/// individuals or generations get unrelated seeds.
///
/// ```
/// use genetic::individual_seed;
/// assert_eq!(individual_seed(7, 3, 5), individual_seed(7, 3, 5));
/// assert_ne!(individual_seed(7, 3, 5), individual_seed(7, 5, 3));
/// ```
#[must_use]
pub fn individual_seed(run_seed: u64, generation: usize, index: usize) -> u64 {
    let a = splitmix64(run_seed.wrapping_add(GAMMA));
    let b = splitmix64(a ^ (generation as u64).wrapping_add(GAMMA).wrapping_mul(3));
    splitmix64(b ^ (index as u64).wrapping_add(GAMMA).wrapping_mul(5))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published SplitMix64 stream for seed 1234567 starts
    /// 6457827717110365317, 3203168211198807973 (Vigna's reference C code).
    #[test]
    fn splitmix_matches_reference_stream() {
        let mut state: u64 = 1_234_567;
        let mut next = || {
            state = state.wrapping_add(GAMMA);
            splitmix64(state)
        };
        assert_eq!(next(), 6_457_827_717_110_365_317);
        assert_eq!(next(), 3_203_168_211_198_807_973);
    }

    #[test]
    fn seeds_differ_across_coordinates() {
        let mut seen = std::collections::BTreeSet::new();
        for g in 0..20 {
            for i in 0..20 {
                assert!(seen.insert(individual_seed(42, g, i)));
            }
        }
        assert_ne!(individual_seed(1, 0, 0), individual_seed(2, 0, 0));
    }
}
