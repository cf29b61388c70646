//! Markings: the state of a net, one token count per place.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::net::PlaceId;

/// Token count per place, indexed by [`PlaceId::index`] (the paper's m x 1 vector M).
///
/// Dense on purpose: state-space search hashes and compares whole markings, and a
/// flat `Vec<u32>` is the cheapest thing to hash. `Ord` and `Hash` make it usable
/// as a map key; the order is lexicographic on the token vector.
///
/// ```
/// use petri::{Marking, Net};
/// let mut net = Net::new();
/// let p = net.add_place("p", 2)?;
/// let m = net.initial_marking();
/// assert_eq!(m.tokens(p), 2);
/// assert_eq!(m.to_string(), "(2)");
/// # Ok::<(), petri::NetError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Marking(Vec<u32>);

impl Marking {
    /// A marking from token counts in place order.
    pub fn new(tokens: Vec<u32>) -> Self {
        Marking(tokens)
    }

    /// The empty marking of a net with `places` places.
    pub fn zeros(places: usize) -> Self {
        Marking(vec![0; places])
    }

    /// Tokens in `place`; 0 for a place outside this marking.
    pub fn tokens(&self, place: PlaceId) -> u32 {
        self.0.get(place.0).copied().unwrap_or(0)
    }

    /// Set the tokens of `place`; returns false (and changes nothing) if the
    /// place is outside this marking.
    #[must_use = "false means the place was not part of this marking"]
    pub fn set(&mut self, place: PlaceId, tokens: u32) -> bool {
        match self.0.get_mut(place.0) {
            Some(slot) => {
                *slot = tokens;
                true
            }
            None => false,
        }
    }

    /// Token counts in place order.
    pub fn as_slice(&self) -> &[u32] {
        &self.0
    }

    /// Number of places covered.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True for the marking of a net without places.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Sum of all tokens (u64 so it cannot overflow).
    pub fn total_tokens(&self) -> u64 {
        self.0.iter().map(|&n| u64::from(n)).sum()
    }

    /// The token vector.
    pub fn into_vec(self) -> Vec<u32> {
        self.0
    }
}

impl From<Vec<u32>> for Marking {
    fn from(v: Vec<u32>) -> Self {
        Marking(v)
    }
}

impl fmt::Display for Marking {
    /// The column vector written as a tuple, `(1, 0, 2)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(")?;
        for (i, n) in self.0.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{n}")?;
        }
        write!(f, ")")
    }
}
