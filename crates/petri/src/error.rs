//! Typed errors of net construction, firing and state-space search.
//!
//! Each variant carries the ids (not indices) of the elements involved so that a
//! message printed to a user points at something they wrote.

use thiserror::Error;

/// Why a net could not be built as asked.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum NetError {
    /// Ids are how PNML and DOT refer to nodes, so an empty one cannot be written out.
    #[error("node ids must not be empty")]
    EmptyId,
    /// PNML requires ids to be unique across places *and* transitions, so the
    /// builder enforces the same rule.
    #[error("duplicate node id '{id}' (ids are shared by places and transitions)")]
    DuplicateId {
        /// The id that was already taken.
        id: String,
    },
    /// A zero weight arc has no effect on firing and usually hides a bug.
    #[error("arc between place '{place}' and transition '{transition}' has weight 0 (weights must be >= 1)")]
    ZeroWeight {
        /// Place end of the arc.
        place: String,
        /// Transition end of the arc.
        transition: String,
    },
    /// At most one arc per direction between a place and a transition; add the
    /// weights instead of adding a second arc.
    #[error("duplicate {direction} arc between place '{place}' and transition '{transition}'")]
    DuplicateArc {
        /// Place end of the arc.
        place: String,
        /// Transition end of the arc.
        transition: String,
        /// `"input"` (place to transition) or `"output"` (transition to place).
        direction: &'static str,
    },
    /// A [`crate::PlaceId`] that does not belong to this net.
    #[error("unknown place index {index}")]
    UnknownPlace {
        /// The raw index held by the id.
        index: usize,
    },
    /// A [`crate::TransitionId`] that does not belong to this net.
    #[error("unknown transition index {index}")]
    UnknownTransition {
        /// The raw index held by the id.
        index: usize,
    },
    /// The initial marking must respect the capacity, or M0 itself would be illegal.
    #[error("place '{place}' holds {tokens} initial tokens, above its capacity {capacity}")]
    InitialExceedsCapacity {
        /// Place id.
        place: String,
        /// Its initial tokens.
        tokens: u32,
        /// Its capacity.
        capacity: u32,
    },
}

/// Why a transition or a firing vector could not fire from a marking.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FireError {
    /// The marking was made for a net with a different number of places.
    #[error("marking has {found} entries but the net has {expected} places")]
    MarkingSize {
        /// Places in the net.
        expected: usize,
        /// Entries in the marking.
        found: usize,
    },
    /// The firing vector has a different length than the number of transitions.
    #[error("firing vector has {found} entries but the net has {expected} transitions")]
    VectorSize {
        /// Transitions in the net.
        expected: usize,
        /// Entries in the vector.
        found: usize,
    },
    /// A [`crate::TransitionId`] that does not belong to this net.
    #[error("unknown transition index {index}")]
    UnknownTransition {
        /// The raw index held by the id.
        index: usize,
    },
    /// Not enough tokens: for a single transition `needed` is its arc weight, for a
    /// firing vector it is the entry of W- sigma.
    #[error(
        "'{transition}' is not enabled: place '{place}' holds {available} tokens, {needed} needed"
    )]
    NotEnabled {
        /// Transition id (for a firing vector: `"step"`).
        transition: String,
        /// The first place (in place order) lacking tokens.
        place: String,
        /// Tokens required.
        needed: u64,
        /// Tokens present.
        available: u32,
    },
    /// Firing would put more tokens in a place than its capacity allows.
    #[error("firing '{transition}' would put {would_hold} tokens in place '{place}', above its capacity {capacity}")]
    CapacityExceeded {
        /// Transition id (for a firing vector: `"step"`).
        transition: String,
        /// The first place (in place order) that would overflow its capacity.
        place: String,
        /// Its capacity.
        capacity: u32,
        /// Tokens it would hold.
        would_hold: u64,
    },
    /// Token counts are `u32`; the result would not fit.
    #[error("firing '{transition}' would overflow the token count of place '{place}'")]
    TokenOverflow {
        /// Transition id (for a firing vector: `"step"`).
        transition: String,
        /// The place whose count would overflow.
        place: String,
    },
}

/// Why a state-space search could not start.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SearchError {
    /// The initial marking does not fit the net.
    #[error("initial marking has {found} entries but the net has {expected} places")]
    MarkingSize {
        /// Places in the net.
        expected: usize,
        /// Entries in the marking.
        found: usize,
    },
    /// A search bounded to zero markings could not even hold M0.
    #[error("the bound on markings must be at least 1 (got 0)")]
    ZeroBound,
}

/// Why a structural analysis (invariants, siphons, Commoner's condition) could
/// not give an answer.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum AnalysisError {
    /// The Farkas algorithm can need exponentially many intermediate rows; past
    /// the bound it stops rather than exhaust memory, naming the bound so the
    /// caller can raise it deliberately.
    #[error("Farkas algorithm for {what}: more than {bound} rows after eliminating '{column}' (raise the bound to go on)")]
    TooManyRows {
        /// `"P-invariants"` or `"T-invariants"`.
        what: &'static str,
        /// The bound on rows that was exceeded.
        bound: usize,
        /// Id of the place or transition whose column was being eliminated.
        column: String,
    },
    /// Intermediate coefficients are integers; one did not fit in an `i64`.
    #[error("Farkas algorithm for {what}: an intermediate coefficient overflowed i64 while eliminating '{column}'")]
    Overflow {
        /// `"P-invariants"` or `"T-invariants"`.
        what: &'static str,
        /// Id of the place or transition whose column was being eliminated.
        column: String,
    },
    /// A marking or a weight vector of the wrong length for the net.
    #[error("{what} has {found} entries but the net has {expected}")]
    Size {
        /// What was passed (`"marking"`, `"invariant"`).
        what: &'static str,
        /// Entries the net needs.
        expected: usize,
        /// Entries given.
        found: usize,
    },
}
