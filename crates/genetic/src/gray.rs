//! Reflected binary Gray code.
//!
//! With plain binary, neighbouring integers can differ in many bits (7 = 0111,
//! 8 = 1000), so a one-bit mutation rarely moves a decoded value by one step
//! ("Hamming cliffs"). In Gray code neighbours differ in exactly one bit, which
//! makes bit-flip mutation a local move.

/// The Gray code of `n`: `n ^ (n >> 1)`.
///
/// ```
/// use genetic::gray_encode;
/// assert_eq!(gray_encode(0), 0);
/// assert_eq!(gray_encode(7), 0b0100);
/// assert_eq!(gray_encode(8), 0b1100);
/// ```
#[must_use]
pub fn gray_encode(n: u64) -> u64 {
    n ^ (n >> 1)
}

/// The integer whose Gray code is `g` (inverse of [`gray_encode`]): the prefix XOR
/// of `g`'s bits from the most significant down, done in six shift steps.
///
/// ```
/// use genetic::{gray_decode, gray_encode};
/// assert_eq!(gray_decode(0b1100), 8);
/// assert_eq!(gray_decode(gray_encode(u64::MAX)), u64::MAX);
/// ```
#[must_use]
pub fn gray_decode(g: u64) -> u64 {
    let mut n = g;
    n ^= n >> 32;
    n ^= n >> 16;
    n ^= n >> 8;
    n ^= n >> 4;
    n ^= n >> 2;
    n ^= n >> 1;
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 3-bit reflected Gray sequence, written out by hand.
    #[test]
    fn three_bit_table() {
        let table = [0b000, 0b001, 0b011, 0b010, 0b110, 0b111, 0b101, 0b100];
        for (n, &g) in table.iter().enumerate() {
            assert_eq!(gray_encode(n as u64), g, "encode {n}");
            assert_eq!(gray_decode(g), n as u64, "decode {g:b}");
        }
    }

    #[test]
    fn neighbours_differ_in_one_bit_and_round_trip() {
        for n in 0..5000_u64 {
            assert_eq!(gray_decode(gray_encode(n)), n);
            assert_eq!((gray_encode(n) ^ gray_encode(n + 1)).count_ones(), 1);
        }
        for n in [u64::MAX, u64::MAX - 1, 1 << 63, 0xDEAD_BEEF_1234_5678] {
            assert_eq!(gray_decode(gray_encode(n)), n);
        }
    }

    /// Decoding by the textbook bit-serial rule b_i = b_{i+1} xor g_i.
    #[test]
    fn decode_matches_bit_serial_rule() {
        for g in [
            0_u64,
            1,
            0b1011_0110,
            0xFFFF,
            0x8000_0000_0000_0001,
            u64::MAX,
        ] {
            let mut n = 0_u64;
            let mut prev = 0_u64;
            for i in (0..64).rev() {
                let bit = ((g >> i) & 1) ^ prev;
                n |= bit << i;
                prev = bit;
            }
            assert_eq!(gray_decode(g), n);
        }
    }
}
