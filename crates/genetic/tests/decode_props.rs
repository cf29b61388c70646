//! Property tests of decoding and operators.

use genetic::{
    decode_real, decode_uint, encode_uint, gray_decode, gray_encode, BinaryLayout, Coding, Field,
    Value,
};
use proptest::prelude::*;

fn coding() -> impl Strategy<Value = Coding> {
    prop_oneof![Just(Coding::Binary), Just(Coding::Gray)]
}

proptest! {
    /// Any bit pattern decodes to a real inside [lo, hi].
    #[test]
    fn real_decoding_stays_in_bounds(
        bits in prop::collection::vec(any::<bool>(), 1..=53),
        lo in -1e6_f64..1e6,
        width in 1e-9_f64..1e6,
        c in coding(),
    ) {
        let hi = lo + width;
        prop_assume!(lo < hi);
        let x = decode_real(&bits, lo, hi, c).unwrap();
        prop_assert!(lo <= x && x <= hi, "{x} outside [{lo}, {hi}]");
    }

    /// Every field of a random layout decodes inside its range.
    #[test]
    fn layout_decoding_stays_in_bounds(
        spec in prop::collection::vec((0_u8..3, 1_u32..=20, -100.0_f64..100.0, 0.5_f64..50.0), 1..6),
        seed_bits in prop::collection::vec(any::<bool>(), 200),
        c in coding(),
    ) {
        let fields: Vec<Field> = spec
            .iter()
            .map(|&(kind, bits, lo, w)| match kind {
                0 => Field::Integer { bits },
                1 => Field::Choice { count: u64::from(bits) },
                _ => Field::Real { lo, hi: lo + w, bits },
            })
            .collect();
        let layout = BinaryLayout::new(fields.clone(), c).unwrap();
        let bits: Vec<bool> = seed_bits.iter().copied().cycle().take(layout.len_bits()).collect();
        let values = layout.decode(&bits).unwrap();
        for (f, v) in fields.iter().zip(&values) {
            match (*f, *v) {
                (Field::Integer { bits }, Value::Int(k)) => prop_assert!(k < 1_u64 << bits),
                (Field::Choice { count }, Value::Int(k)) => prop_assert!(k < count),
                (Field::Real { lo, hi, .. }, Value::Real(x)) => prop_assert!(lo <= x && x <= hi),
                other => prop_assert!(false, "kind mismatch {other:?}"),
            }
        }
        // Re-encoding the decoded values gives a chromosome that decodes the same.
        let again = layout.decode(&layout.encode(&values).unwrap()).unwrap();
        prop_assert_eq!(again, values);
    }

    #[test]
    fn gray_round_trip(n in any::<u64>()) {
        prop_assert_eq!(gray_decode(gray_encode(n)), n);
        prop_assert_eq!(gray_encode(gray_decode(n)), n);
    }

    #[test]
    fn uint_encode_decode_round_trip(n in any::<u64>(), bits in 1_u32..=64, c in coding()) {
        let v = if bits == 64 { n } else { n & ((1_u64 << bits) - 1) };
        prop_assert_eq!(decode_uint(&encode_uint(v, bits, c), c).unwrap(), v);
    }
}
