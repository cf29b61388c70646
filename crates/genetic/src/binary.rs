//! Binary chromosomes: a bit vector cut into fields that decode to integers,
//! choices among `n` items, or reals in `[lo, hi]`.
//!
//! A chromosome is a plain `Vec<bool>`, most significant bit first within each
//! field, so it can be printed, stored and compared without any wrapper. The
//! [`BinaryLayout`] says how the bits are split and whether each field is read as
//! plain binary or Gray code ([`Coding`]).

use serde::{Deserialize, Serialize};

use crate::error::GaError;
use crate::gray::{gray_decode, gray_encode};

/// How the bits of a field are read as an unsigned integer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Coding {
    /// Plain positional binary.
    #[default]
    Binary,
    /// Reflected Gray code: adjacent integers differ in one bit, so bit-flip
    /// mutation makes small moves more often.
    Gray,
}

/// One field of a binary chromosome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Field {
    /// An unsigned integer in `[0, 2^bits)`; `bits` in `1..=64`.
    Integer {
        /// Number of bits.
        bits: u32,
    },
    /// An index in `[0, count)`, for instance which route or which parking space.
    ///
    /// It takes `ceil(log2 count)` bits (at least one) and maps the field's
    /// integer `k` to `floor(k * count / 2^bits)`, so every bit pattern decodes to
    /// a valid index and each index gets one or two patterns.
    Choice {
        /// Number of alternatives, at least 1.
        count: u64,
    },
    /// A real in `[lo, hi]` on a uniform grid of `2^bits` points, ends included;
    /// `bits` in `1..=53` so every grid point is exact in `f64`.
    Real {
        /// Lower bound (finite).
        lo: f64,
        /// Upper bound (finite, greater than `lo`).
        hi: f64,
        /// Number of bits.
        bits: u32,
    },
}

impl Field {
    /// Number of bits the field occupies.
    #[must_use]
    pub fn bits(&self) -> u32 {
        match *self {
            Field::Integer { bits } | Field::Real { bits, .. } => bits,
            Field::Choice { count } => choice_bits(count),
        }
    }

    fn validate(&self, index: usize) -> Result<(), GaError> {
        let gene_err = |field: &'static str, value: String, rule: &'static str| {
            Err(GaError::InvalidGene {
                index,
                field,
                value,
                rule,
            })
        };
        match *self {
            Field::Integer { bits } => {
                if bits == 0 || bits > 64 {
                    return gene_err(
                        "bits",
                        bits.to_string(),
                        "an integer field needs 1..=64 bits",
                    );
                }
            }
            Field::Choice { count } => {
                if count == 0 {
                    return gene_err(
                        "count",
                        count.to_string(),
                        "a choice needs at least one alternative",
                    );
                }
            }
            Field::Real { lo, hi, bits } => {
                if bits == 0 || bits > 53 {
                    return gene_err("bits", bits.to_string(), "a real field needs 1..=53 bits");
                }
                if !lo.is_finite() {
                    return gene_err("lo", lo.to_string(), "bounds must be finite");
                }
                if !hi.is_finite() {
                    return gene_err("hi", hi.to_string(), "bounds must be finite");
                }
                if lo >= hi {
                    return gene_err("lo", format!("{lo} (hi = {hi})"), "lo must be less than hi");
                }
                if !(hi - lo).is_finite() {
                    return gene_err("hi", format!("{hi} (lo = {lo})"), "hi - lo must be finite");
                }
            }
        }
        Ok(())
    }
}

fn choice_bits(count: u64) -> u32 {
    if count <= 2 {
        1
    } else {
        64 - (count - 1).leading_zeros()
    }
}

/// A decoded field value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// From [`Field::Integer`] or [`Field::Choice`].
    Int(u64),
    /// From [`Field::Real`].
    Real(f64),
}

impl Value {
    /// The value as `f64` (integers above 2^53 round).
    #[must_use]
    pub fn as_f64(&self) -> f64 {
        match *self {
            Value::Int(k) => k as f64,
            Value::Real(x) => x,
        }
    }

    /// The integer, or `None` for a real.
    #[must_use]
    pub fn as_u64(&self) -> Option<u64> {
        match *self {
            Value::Int(k) => Some(k),
            Value::Real(_) => None,
        }
    }
}

/// Reads up to 64 bits (most significant first) as an unsigned integer under
/// `coding`.
///
/// ```
/// use genetic::{decode_uint, Coding};
/// let bits = [true, true, false, false];
/// assert_eq!(decode_uint(&bits, Coding::Binary)?, 12);
/// assert_eq!(decode_uint(&bits, Coding::Gray)?, 8); // Gray 1100 is 8
/// # Ok::<(), genetic::GaError>(())
/// ```
pub fn decode_uint(bits: &[bool], coding: Coding) -> Result<u64, GaError> {
    if bits.len() > 64 {
        return Err(GaError::LengthMismatch {
            what: "integer field (at most 64 bits)",
            expected: 64,
            got: bits.len(),
        });
    }
    let raw = bits.iter().fold(0_u64, |acc, &b| (acc << 1) | u64::from(b));
    Ok(match coding {
        Coding::Binary => raw,
        Coding::Gray => gray_decode(raw),
    })
}

/// Writes the low `n` bits of `value` (most significant first) under `coding`.
///
/// ```
/// use genetic::{encode_uint, Coding};
/// assert_eq!(encode_uint(8, 4, Coding::Gray), vec![true, true, false, false]);
/// ```
#[must_use]
pub fn encode_uint(value: u64, n: u32, coding: Coding) -> Vec<bool> {
    let code = match coding {
        Coding::Binary => value,
        Coding::Gray => gray_encode(value),
    };
    (0..n.min(64)).rev().map(|i| (code >> i) & 1 == 1).collect()
}

fn grid_max(bits: u32) -> u64 {
    if bits >= 64 {
        u64::MAX
    } else {
        (1_u64 << bits) - 1
    }
}

/// Decodes `bits` (1..=53 of them) to a real on the uniform grid of `2^n`
/// points from `lo` to `hi`, ends included.
///
/// ```
/// use genetic::{decode_real, Coding};
/// // 3 bits over [0, 7]: the grid step is 1, so the integer comes back as is.
/// assert_eq!(decode_real(&[true, false, true], 0.0, 7.0, Coding::Binary)?, 5.0);
/// assert_eq!(decode_real(&[true, true, true], -1.0, 1.0, Coding::Binary)?, 1.0);
/// # Ok::<(), genetic::GaError>(())
/// ```
pub fn decode_real(bits: &[bool], lo: f64, hi: f64, coding: Coding) -> Result<f64, GaError> {
    let n = u32::try_from(bits.len()).unwrap_or(u32::MAX);
    Field::Real { lo, hi, bits: n }.validate(0)?;
    let k = decode_uint(bits, coding)?;
    Ok(real_from_grid(k, n, lo, hi))
}

fn real_from_grid(k: u64, bits: u32, lo: f64, hi: f64) -> f64 {
    let max = grid_max(bits);
    if k >= max {
        return hi;
    }
    // Multiply before dividing so grid points that are exact in decimal (k * step
    // with an integral width) come out exact; the clamp absorbs last-ulp rounding
    // so the result is always inside [lo, hi].
    (lo + (hi - lo) * k as f64 / max as f64).clamp(lo, hi)
}

/// How a binary chromosome is split into fields, and how fields are coded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BinaryLayout {
    fields: Vec<Field>,
    coding: Coding,
}

impl BinaryLayout {
    /// Checks every field (bit counts, bounds) and builds the layout.
    ///
    /// ```
    /// use genetic::{BinaryLayout, Coding, Field};
    /// let layout = BinaryLayout::new(
    ///     vec![Field::Choice { count: 3 }, Field::Real { lo: -2.0, hi: 2.0, bits: 10 }],
    ///     Coding::Gray,
    /// )?;
    /// assert_eq!(layout.len_bits(), 12);
    /// assert!(BinaryLayout::new(vec![Field::Real { lo: 1.0, hi: 1.0, bits: 4 }], Coding::Binary).is_err());
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn new(fields: Vec<Field>, coding: Coding) -> Result<Self, GaError> {
        if fields.is_empty() {
            return Err(GaError::InvalidParameter {
                field: "fields",
                value: "[]".into(),
                rule: "a layout needs at least one field",
            });
        }
        for (i, f) in fields.iter().enumerate() {
            f.validate(i)?;
        }
        Ok(Self { fields, coding })
    }

    /// The fields, in chromosome order.
    #[must_use]
    pub fn fields(&self) -> &[Field] {
        &self.fields
    }

    /// The coding used by every field.
    #[must_use]
    pub fn coding(&self) -> Coding {
        self.coding
    }

    /// Total chromosome length in bits.
    #[must_use]
    pub fn len_bits(&self) -> usize {
        self.fields.iter().map(|f| f.bits() as usize).sum()
    }

    /// Decodes a chromosome into one [`Value`] per field.
    ///
    /// ```
    /// use genetic::{BinaryLayout, Coding, Field, Value};
    /// let layout = BinaryLayout::new(
    ///     vec![Field::Integer { bits: 2 }, Field::Real { lo: 0.0, hi: 3.0, bits: 2 }],
    ///     Coding::Binary,
    /// )?;
    /// let v = layout.decode(&[true, false, false, true])?;
    /// assert_eq!(v, vec![Value::Int(2), Value::Real(1.0)]);
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn decode(&self, bits: &[bool]) -> Result<Vec<Value>, GaError> {
        if bits.len() != self.len_bits() {
            return Err(GaError::LengthMismatch {
                what: "chromosome",
                expected: self.len_bits(),
                got: bits.len(),
            });
        }
        let mut out = Vec::with_capacity(self.fields.len());
        let mut rest = bits;
        for f in &self.fields {
            let (head, tail) = rest.split_at((f.bits() as usize).min(rest.len()));
            rest = tail;
            let k = decode_uint(head, self.coding)?;
            out.push(match *f {
                Field::Integer { .. } => Value::Int(k),
                Field::Choice { count } => {
                    Value::Int(((u128::from(k) * u128::from(count)) >> f.bits()) as u64)
                }
                Field::Real { lo, hi, bits } => Value::Real(real_from_grid(k, bits, lo, hi)),
            });
        }
        Ok(out)
    }

    /// Decodes and returns every field as `f64`, for callers that only use reals.
    pub fn decode_f64(&self, bits: &[bool]) -> Result<Vec<f64>, GaError> {
        Ok(self.decode(bits)?.iter().map(Value::as_f64).collect())
    }

    /// Encodes values (one per field) to a chromosome: reals go to the nearest grid
    /// point (clamped into the bounds), choices to the first pattern that decodes
    /// to them. Lets a caller seed the initial population with a known solution.
    ///
    /// ```
    /// use genetic::{BinaryLayout, Coding, Field, Value};
    /// let layout = BinaryLayout::new(
    ///     vec![Field::Choice { count: 3 }, Field::Real { lo: 0.0, hi: 1.0, bits: 8 }],
    ///     Coding::Gray,
    /// )?;
    /// let bits = layout.encode(&[Value::Int(2), Value::Real(0.5)])?;
    /// let back = layout.decode(&bits)?;
    /// assert_eq!(back[0], Value::Int(2));
    /// assert!((back[1].as_f64() - 0.5).abs() <= 0.5 / 255.0);
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn encode(&self, values: &[Value]) -> Result<Vec<bool>, GaError> {
        if values.len() != self.fields.len() {
            return Err(GaError::LengthMismatch {
                what: "values (one per field)",
                expected: self.fields.len(),
                got: values.len(),
            });
        }
        let mut bits = Vec::with_capacity(self.len_bits());
        for (i, (f, v)) in self.fields.iter().zip(values).enumerate() {
            let k = match (*f, *v) {
                (Field::Integer { bits }, Value::Int(k)) => {
                    if k > grid_max(bits) {
                        return Err(out_of_range(
                            i,
                            k.to_string(),
                            "integer does not fit the field's bits",
                        ));
                    }
                    k
                }
                (Field::Choice { count }, Value::Int(k)) => {
                    if k >= count {
                        return Err(out_of_range(i, k.to_string(), "choice must be below count"));
                    }
                    // Smallest pattern p with floor(p * count / 2^bits) == k.
                    let scale = 1_u128 << f.bits();
                    (u128::from(k) * scale).div_ceil(u128::from(count)) as u64
                }
                (Field::Real { lo, hi, bits }, Value::Real(x)) => {
                    if x.is_nan() {
                        return Err(out_of_range(i, x.to_string(), "real value must not be NaN"));
                    }
                    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
                    (t * grid_max(bits) as f64).round() as u64
                }
                _ => {
                    return Err(out_of_range(
                        i,
                        format!("{v:?}"),
                        "value kind does not match the field",
                    ))
                }
            };
            bits.extend(encode_uint(k, f.bits(), self.coding));
        }
        Ok(bits)
    }
}

fn out_of_range(index: usize, value: String, rule: &'static str) -> GaError {
    GaError::InvalidGene {
        index,
        field: "value",
        value,
        rule,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(s: &str) -> Vec<bool> {
        s.chars().map(|c| c == '1').collect()
    }

    #[test]
    fn uint_plain_and_gray_hand_values() {
        assert_eq!(decode_uint(&bits("1011"), Coding::Binary), Ok(11));
        // Gray 1011 -> binary 1101 = 13 (b3=1, b2=1^0=1, b1=1^1=0, b0=0^1=1).
        assert_eq!(decode_uint(&bits("1011"), Coding::Gray), Ok(13));
        assert_eq!(encode_uint(13, 4, Coding::Gray), bits("1011"));
        assert_eq!(decode_uint(&[], Coding::Binary), Ok(0));
        assert!(decode_uint(&[false; 65], Coding::Binary).is_err());
    }

    #[test]
    fn real_grid_hand_values() {
        // 2 bits over [-1, 2]: grid -1, 0, 1, 2.
        for (s, x) in [("00", -1.0), ("01", 0.0), ("10", 1.0), ("11", 2.0)] {
            assert_eq!(decode_real(&bits(s), -1.0, 2.0, Coding::Binary), Ok(x));
        }
        // Gray 11 is integer 2 -> 1.0.
        assert_eq!(decode_real(&bits("11"), -1.0, 2.0, Coding::Gray), Ok(1.0));
        assert!(decode_real(&bits("11"), 2.0, -1.0, Coding::Binary).is_err());
        assert!(decode_real(&[], 0.0, 1.0, Coding::Binary).is_err());
    }

    #[test]
    fn choice_maps_every_pattern_to_a_valid_index() {
        // count 3 -> 2 bits; patterns 0..4 -> floor(k*3/4) = 0, 0, 1, 2.
        let layout = BinaryLayout::new(vec![Field::Choice { count: 3 }], Coding::Binary).unwrap();
        let got: Vec<_> = ["00", "01", "10", "11"]
            .iter()
            .map(|s| layout.decode(&bits(s)).unwrap()[0])
            .collect();
        assert_eq!(
            got,
            vec![Value::Int(0), Value::Int(0), Value::Int(1), Value::Int(2)]
        );
        for k in 0..3 {
            let b = layout.encode(&[Value::Int(k)]).unwrap();
            assert_eq!(layout.decode(&b).unwrap()[0], Value::Int(k));
        }
        assert_eq!(Field::Choice { count: 1 }.bits(), 1);
        assert_eq!(Field::Choice { count: 2 }.bits(), 1);
        assert_eq!(Field::Choice { count: 5 }.bits(), 3);
        assert_eq!(Field::Choice { count: 8 }.bits(), 3);
        assert_eq!(Field::Choice { count: u64::MAX }.bits(), 64);
    }

    #[test]
    fn layout_splits_fields_in_order() {
        let layout = BinaryLayout::new(
            vec![
                Field::Integer { bits: 3 },
                Field::Real {
                    lo: 0.0,
                    hi: 15.0,
                    bits: 4,
                },
                Field::Integer { bits: 1 },
            ],
            Coding::Binary,
        )
        .unwrap();
        assert_eq!(layout.len_bits(), 8);
        let v = layout
            .decode(&bits("110_0111_1".replace('_', "").as_str()))
            .unwrap();
        assert_eq!(v, vec![Value::Int(6), Value::Real(7.0), Value::Int(1)]);
        assert!(matches!(
            layout.decode(&bits("1")),
            Err(GaError::LengthMismatch {
                expected: 8,
                got: 1,
                ..
            })
        ));
    }

    #[test]
    fn invalid_fields_are_typed_errors() {
        let cases = [
            Field::Integer { bits: 0 },
            Field::Integer { bits: 65 },
            Field::Choice { count: 0 },
            Field::Real {
                lo: 0.0,
                hi: 1.0,
                bits: 0,
            },
            Field::Real {
                lo: 0.0,
                hi: 1.0,
                bits: 54,
            },
            Field::Real {
                lo: 1.0,
                hi: 0.0,
                bits: 4,
            },
            Field::Real {
                lo: f64::NAN,
                hi: 0.0,
                bits: 4,
            },
            Field::Real {
                lo: 0.0,
                hi: f64::INFINITY,
                bits: 4,
            },
            Field::Real {
                lo: -f64::MAX,
                hi: f64::MAX,
                bits: 4,
            },
        ];
        for f in cases {
            let err = BinaryLayout::new(vec![Field::Integer { bits: 2 }, f], Coding::Binary);
            assert!(
                matches!(err, Err(GaError::InvalidGene { index: 1, .. })),
                "{f:?} -> {err:?}"
            );
        }
        assert!(BinaryLayout::new(vec![], Coding::Binary).is_err());
    }

    #[test]
    fn encode_round_trips_and_rejects_bad_values() {
        let layout = BinaryLayout::new(
            vec![
                Field::Integer { bits: 5 },
                Field::Real {
                    lo: -3.0,
                    hi: 5.0,
                    bits: 12,
                },
            ],
            Coding::Gray,
        )
        .unwrap();
        let b = layout.encode(&[Value::Int(19), Value::Real(1.25)]).unwrap();
        let v = layout.decode(&b).unwrap();
        assert_eq!(v[0], Value::Int(19));
        assert!((v[1].as_f64() - 1.25).abs() <= 0.5 * 8.0 / 4095.0);
        assert!(layout.encode(&[Value::Int(32), Value::Real(0.0)]).is_err());
        assert!(layout
            .encode(&[Value::Real(0.0), Value::Real(0.0)])
            .is_err());
        assert!(layout.encode(&[Value::Int(1)]).is_err());
    }
}
