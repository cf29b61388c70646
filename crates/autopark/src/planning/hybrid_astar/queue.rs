//! The open list's entry of the searches here: the node with the smallest cost first,
//! ties broken by insertion order so that a search is deterministic.

use std::cmp::Ordering;

/// A node index on the open list with its priority.
#[derive(Debug, Clone, Copy)]
pub(super) struct QItem {
    /// Priority: `f = g + w h` in the main search, the cost so far in the escape's.
    pub f: f64,
    /// Insertion counter.
    pub seq: u64,
    /// Index of the node.
    pub node: usize,
}

impl PartialEq for QItem {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for QItem {}
impl PartialOrd for QItem {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for QItem {
    /// Reversed, so that `BinaryHeap` pops the smallest `(f, seq)`.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.seq.cmp(&self.seq))
    }
}
