//! Siphons and traps: sets of places that, once empty, stay empty (siphons) or,
//! once marked, stay marked (traps).
//!
//! They matter because they tie deadlocks to the structure: in an ordinary net
//! the places empty at a dead marking form a siphon, so a net whose siphons all
//! keep a token can never deadlock (see [`crate::CommonerReport`]). A siphon is
//! a set `S` with `•S ⊆ S•` (every transition that puts tokens into `S` also takes
//! from `S`); a trap is a set with `S• ⊆ •S` (every transition that takes from `S`
//! also puts back). Both are read off the arcs only, whatever their weights.
//!
//! The largest siphon (trap) inside a set is found in linear time by deleting
//! places that break the definition until none does. Minimal siphons can be
//! exponentially many, so their enumeration is bounded by a number of search
//! nodes and says, through [`Finding::exact`], whether it saw them all.

use crate::finding::Finding;
use crate::net::{Net, PlaceId};

/// The bound on search nodes used by [`Net::minimal_siphons`] and
/// [`Net::minimal_traps`]. Each node costs `O(places * arcs)`; each minimal
/// siphon found costs at most `places` nodes, so this admits thousands of them.
pub const DEFAULT_MAX_SIPHON_NODES: usize = 100_000;

/// Which of the two dual notions a computation is about. A trap of a net is a
/// siphon of the net with every arc reversed, so one fixed point serves both.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Siphon,
    Trap,
}

/// The arcs seen from the side a [`Kind`] needs: for a siphon, `guard[p]` are the
/// transitions that produce into `p` (`•p`) and `need[t]` the input places of `t`
/// (`•t`); for a trap, `guard[p] = p•` and `need[t] = t•`. `S` qualifies iff for
/// every `p` in `S` and every `t` in `guard[p]`, some place of `need[t]` is in `S`.
struct Sides {
    guard: Vec<Vec<usize>>,
    need: Vec<Vec<usize>>,
    /// `guarded[t]`: the places whose guard holds `t`.
    guarded: Vec<Vec<usize>>,
    /// `users[q]`: the transitions whose need holds `q`.
    users: Vec<Vec<usize>>,
}

impl Sides {
    fn new(net: &Net, kind: Kind) -> Self {
        let mut guard = vec![Vec::new(); net.place_count()];
        let mut need = vec![Vec::new(); net.transition_count()];
        for (t, tr) in net.transitions() {
            let (into, from) = match kind {
                Kind::Siphon => (tr.outputs(), tr.inputs()),
                Kind::Trap => (tr.inputs(), tr.outputs()),
            };
            for &(p, _) in into {
                if let Some(g) = guard.get_mut(p.index()) {
                    g.push(t.index());
                }
            }
            if let Some(n) = need.get_mut(t.index()) {
                n.extend(from.iter().map(|&(p, _)| p.index()));
            }
        }
        let mut guarded = vec![Vec::new(); need.len()];
        for (p, g) in guard.iter().enumerate() {
            for &t in g {
                if let Some(x) = guarded.get_mut(t) {
                    x.push(p);
                }
            }
        }
        let mut users = vec![Vec::new(); guard.len()];
        for (t, n) in need.iter().enumerate() {
            for &q in n {
                if let Some(u) = users.get_mut(q) {
                    u.push(t);
                }
            }
        }
        Sides {
            guard,
            need,
            guarded,
            users,
        }
    }

    fn holds(&self, set: &[bool]) -> bool {
        set.iter()
            .enumerate()
            .filter(|(_, &in_s)| in_s)
            .all(|(p, _)| {
                self.guard.get(p).into_iter().flatten().all(|&t| {
                    self.need
                        .get(t)
                        .into_iter()
                        .flatten()
                        .any(|&q| set.get(q).copied().unwrap_or(false))
                })
            })
    }

    /// The largest qualifying subset of `set`, in place: a place goes when a
    /// transition of its guard has no place of its need left; counting the need
    /// places still in the set makes the whole deletion linear in the arcs.
    fn shrink(&self, set: &mut [bool]) {
        let mut left: Vec<usize> = self
            .need
            .iter()
            .map(|n| {
                n.iter()
                    .filter(|&&q| set.get(q).copied().unwrap_or(false))
                    .count()
            })
            .collect();
        let mut dead_t: Vec<bool> = left.iter().map(|&c| c == 0).collect();
        let mut stack: Vec<usize> = Vec::new();
        for (p, in_s) in set.iter_mut().enumerate() {
            let bad = self
                .guard
                .get(p)
                .into_iter()
                .flatten()
                .any(|&t| dead_t.get(t).copied().unwrap_or(false));
            if *in_s && bad {
                *in_s = false;
                stack.push(p);
            }
        }
        while let Some(q) = stack.pop() {
            for &t in self.users.get(q).into_iter().flatten() {
                let Some(c) = left.get_mut(t) else { continue };
                *c = c.saturating_sub(1);
                if *c == 0 && !dead_t.get(t).copied().unwrap_or(true) {
                    if let Some(d) = dead_t.get_mut(t) {
                        *d = true;
                    }
                    for &p in self.guarded.get(t).into_iter().flatten() {
                        if let Some(in_s) = set.get_mut(p) {
                            if *in_s {
                                *in_s = false;
                                stack.push(p);
                            }
                        }
                    }
                }
            }
        }
    }

    /// A minimal non-empty qualifying set inside `allowed`, if any: the largest
    /// one, then each place in turn dropped whenever something non-empty is left
    /// (places of `keep_last` tried last, so that the result tends to contain
    /// them). One pass suffices: if nothing non-empty is left without `p` in a
    /// set, nothing is left without `p` in any subset of it either.
    fn minimal_within(&self, allowed: &[bool], keep_last: &[bool]) -> Option<Vec<bool>> {
        let mut s = allowed.to_vec();
        self.shrink(&mut s);
        if !s.contains(&true) {
            return None;
        }
        let n = s.len();
        let order = (0..n)
            .filter(|&p| !keep_last.get(p).copied().unwrap_or(false))
            .chain((0..n).filter(|&p| keep_last.get(p).copied().unwrap_or(false)));
        for p in order.collect::<Vec<_>>() {
            if !s.get(p).copied().unwrap_or(false) {
                continue;
            }
            let mut t = s.clone();
            if let Some(x) = t.get_mut(p) {
                *x = false;
            }
            self.shrink(&mut t);
            if t.contains(&true) {
                s = t;
            }
        }
        Some(s)
    }

    /// All minimal non-empty qualifying sets, by partition: a subproblem is
    /// (allowed places, places every answer must contain). Find any minimal set
    /// `T` inside the allowed places; report it if it holds the required ones;
    /// every *other* answer misses some place of `T` not required, so split on
    /// the first such place missing (`p1` out; `p1` in and `p2` out; ...). Every
    /// answer is found exactly once.
    fn enumerate(&self, places: usize, max_nodes: usize) -> Finding<Vec<Vec<usize>>> {
        let mut found: Vec<Vec<usize>> = Vec::new();
        let mut stack: Vec<(Vec<bool>, Vec<bool>)> =
            vec![(vec![true; places], vec![false; places])];
        let mut nodes = 0usize;
        while let Some((allowed, required)) = stack.pop() {
            if nodes >= max_nodes {
                return finish(found, false);
            }
            nodes += 1;
            let mut largest = allowed.clone();
            self.shrink(&mut largest);
            let has_required = required.iter().zip(&largest).all(|(&r, &l)| !r || l);
            if !has_required {
                continue;
            }
            let Some(t) = self.minimal_within(&allowed, &required) else {
                continue;
            };
            if required.iter().zip(&t).all(|(&r, &x)| !r || x) {
                found.push(indices(&t));
            }
            let free: Vec<usize> = (0..places)
                .filter(|&p| t.get(p).copied().unwrap_or(false))
                .filter(|&p| !required.get(p).copied().unwrap_or(false))
                .collect();
            let mut req = required.clone();
            for &p in &free {
                let mut al = allowed.clone();
                if let Some(x) = al.get_mut(p) {
                    *x = false;
                }
                stack.push((al, req.clone()));
                if let Some(x) = req.get_mut(p) {
                    *x = true;
                }
            }
        }
        finish(found, true)
    }
}

fn finish(mut found: Vec<Vec<usize>>, exact: bool) -> Finding<Vec<Vec<usize>>> {
    found.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    found.dedup();
    Finding {
        value: found,
        exact,
    }
}

fn indices(set: &[bool]) -> Vec<usize> {
    set.iter()
        .enumerate()
        .filter(|(_, &x)| x)
        .map(|(i, _)| i)
        .collect()
}

fn to_ids(sets: Finding<Vec<Vec<usize>>>) -> Finding<Vec<Vec<PlaceId>>> {
    Finding {
        value: sets
            .value
            .into_iter()
            .map(|s| s.into_iter().map(PlaceId).collect())
            .collect(),
        exact: sets.exact,
    }
}

impl Net {
    fn mask(&self, set: &[PlaceId]) -> Vec<bool> {
        let mut m = vec![false; self.place_count()];
        for p in set {
            if let Some(x) = m.get_mut(p.index()) {
                *x = true;
            }
        }
        m
    }

    fn largest(&self, kind: Kind, set: &[PlaceId]) -> Vec<PlaceId> {
        let mut m = self.mask(set);
        Sides::new(self, kind).shrink(&mut m);
        indices(&m).into_iter().map(PlaceId).collect()
    }

    /// Whether `set` is a siphon: every transition with an output place in it
    /// has an input place in it (`•S ⊆ S•`). The empty set is one, trivially;
    /// places not of this net are ignored.
    pub fn is_siphon(&self, set: &[PlaceId]) -> bool {
        Sides::new(self, Kind::Siphon).holds(&self.mask(set))
    }

    /// Whether `set` is a trap: every transition with an input place in it has an
    /// output place in it (`S• ⊆ •S`).
    pub fn is_trap(&self, set: &[PlaceId]) -> bool {
        Sides::new(self, Kind::Trap).holds(&self.mask(set))
    }

    /// The largest siphon inside `set` (the union of all siphons inside it, since
    /// a union of siphons is a siphon), sorted by place; empty if none.
    pub fn max_siphon_in(&self, set: &[PlaceId]) -> Vec<PlaceId> {
        self.largest(Kind::Siphon, set)
    }

    /// The largest trap inside `set`, sorted by place; empty if none. A siphon
    /// "contains a marked trap" exactly when this trap of it is marked.
    pub fn max_trap_in(&self, set: &[PlaceId]) -> Vec<PlaceId> {
        self.largest(Kind::Trap, set)
    }

    /// The minimal non-empty siphons, each sorted by place, listed by size then
    /// lexicographically, searching at most [`DEFAULT_MAX_SIPHON_NODES`] nodes.
    ///
    /// Every set listed is a minimal siphon even when the search stopped at its
    /// bound; `exact` says whether the list is all of them.
    pub fn minimal_siphons(&self) -> Finding<Vec<Vec<PlaceId>>> {
        self.minimal_siphons_bounded(DEFAULT_MAX_SIPHON_NODES)
    }

    /// [`minimal_siphons`](Self::minimal_siphons) with an explicit bound on nodes.
    pub fn minimal_siphons_bounded(&self, max_nodes: usize) -> Finding<Vec<Vec<PlaceId>>> {
        to_ids(Sides::new(self, Kind::Siphon).enumerate(self.place_count(), max_nodes))
    }

    /// The minimal non-empty traps, ordered and bounded as
    /// [`minimal_siphons`](Self::minimal_siphons).
    pub fn minimal_traps(&self) -> Finding<Vec<Vec<PlaceId>>> {
        self.minimal_traps_bounded(DEFAULT_MAX_SIPHON_NODES)
    }

    /// [`minimal_traps`](Self::minimal_traps) with an explicit bound on nodes.
    pub fn minimal_traps_bounded(&self, max_nodes: usize) -> Finding<Vec<Vec<PlaceId>>> {
        to_ids(Sides::new(self, Kind::Trap).enumerate(self.place_count(), max_nodes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// a -t-> b -u-> a, plus c -v-> (nothing): {a, b} is a siphon and a trap;
    /// {c} is a siphon (nothing puts into c) but not a trap (v takes, puts nowhere).
    fn small() -> Net {
        let mut net = Net::new();
        let a = net.add_place("a", 1).unwrap();
        let b = net.add_place("b", 0).unwrap();
        let c = net.add_place("c", 1).unwrap();
        let t = net.add_transition("t").unwrap();
        let u = net.add_transition("u").unwrap();
        let v = net.add_transition("v").unwrap();
        net.add_arc_in(a, t, 1).unwrap();
        net.add_arc_out(t, b, 1).unwrap();
        net.add_arc_in(b, u, 1).unwrap();
        net.add_arc_out(u, a, 1).unwrap();
        net.add_arc_in(c, v, 1).unwrap();
        net
    }

    #[test]
    fn definitions_and_fixed_points() {
        let net = small();
        let (a, b, c) = (PlaceId(0), PlaceId(1), PlaceId(2));
        assert!(net.is_siphon(&[a, b]) && net.is_trap(&[a, b]));
        assert!(net.is_siphon(&[c]) && !net.is_trap(&[c]));
        assert!(!net.is_siphon(&[a]) && !net.is_trap(&[a]));
        assert_eq!(net.max_trap_in(&[a, b, c]), vec![a, b]);
        assert_eq!(net.max_siphon_in(&[a, c]), vec![c]);
        let s = net.minimal_siphons();
        assert!(s.exact);
        assert_eq!(s.value, vec![vec![c], vec![a, b]]);
        assert_eq!(net.minimal_traps().value, vec![vec![a, b]]);
        let cut = net.minimal_siphons_bounded(1);
        assert!(!cut.exact);
    }
}
