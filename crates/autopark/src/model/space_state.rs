//! What a lot's sensor says of a space: the vocabulary of live occupancy, shared by the
//! scenario's events and the lot state.

/// What a sensor says of a space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpaceState {
    /// A car stands in it.
    Occupied,
    /// Empty.
    Free,
    /// No fresh report (older than the feed's time to live): not planned into, and held
    /// as taken, since a car may stand there.
    Unknown,
}
