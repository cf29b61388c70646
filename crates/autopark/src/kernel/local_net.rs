//! The paper's local net around one space (§3.2, Figs. 9-12, the demonstrative case).
//!
//! The aisle next to the space is cut into a 3 x 3 grid of regions the size of
//! the space's ready-for-parking region, numbered row by row `P1..P9` as in the
//! paper's Fig. 9 (row 1 = `P1 P2 P3` on top, columns growing toward +x), with
//! `P5`, the centre, the ready-for-parking region itself. Each transition is one
//! manoeuvre between neighbouring regions: straight forward `T5` (one column
//! toward +x) or backward `T6`, or a lateral shift that changes row *and* column
//! together (`T1` down-right, `T2` down-left, `T3` up-left, `T4` up-right). A car
//! cannot move sideways, so no transition changes the row alone. A `Free` place
//! holds a token while the space is free, and `park` moves the car from `P5` into
//! `PG` (parked), consuming it.

use petri::{Marking, Matrix, Net, NetError, PlaceId, SearchError, TransitionId};
use serde::{Deserialize, Serialize};

use crate::model::path::Gear;

/// The six manoeuvre kinds of the paper's Fig. 10.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ManoeuvreKind {
    /// Lateral shift down-right: row + 1, column + 1 (forward).
    T1,
    /// Lateral shift down-left: row + 1, column - 1 (backward).
    T2,
    /// Lateral shift up-left: row - 1, column - 1 (backward).
    T3,
    /// Lateral shift up-right: row - 1, column + 1 (forward).
    T4,
    /// Straight forward: column + 1.
    T5,
    /// Straight backward: column - 1.
    T6,
}

impl ManoeuvreKind {
    /// All kinds in the paper's column order T1..T6.
    pub const ALL: [ManoeuvreKind; 6] = [
        ManoeuvreKind::T1,
        ManoeuvreKind::T2,
        ManoeuvreKind::T3,
        ManoeuvreKind::T4,
        ManoeuvreKind::T5,
        ManoeuvreKind::T6,
    ];

    /// (row change, column change); rows count top to bottom, columns toward +x.
    pub fn delta(self) -> (i8, i8) {
        match self {
            ManoeuvreKind::T1 => (1, 1),
            ManoeuvreKind::T2 => (1, -1),
            ManoeuvreKind::T3 => (-1, -1),
            ManoeuvreKind::T4 => (-1, 1),
            ManoeuvreKind::T5 => (0, 1),
            ManoeuvreKind::T6 => (0, -1),
        }
    }

    /// The car keeps its heading along +x, so the gear follows the column change:
    /// forward when the column grows, reverse when it shrinks.
    pub fn gear(self) -> Gear {
        if self.delta().1 > 0 {
            Gear::Forward
        } else {
            Gear::Reverse
        }
    }

    /// `"T1"` .. `"T6"`.
    pub fn label(self) -> &'static str {
        match self {
            ManoeuvreKind::T1 => "T1",
            ManoeuvreKind::T2 => "T2",
            ManoeuvreKind::T3 => "T3",
            ManoeuvreKind::T4 => "T4",
            ManoeuvreKind::T5 => "T5",
            ManoeuvreKind::T6 => "T6",
        }
    }

    /// Plain-words description, for reports.
    pub fn description(self) -> &'static str {
        match self {
            ManoeuvreKind::T1 => "lateral shift down-right",
            ManoeuvreKind::T2 => "lateral shift down-left",
            ManoeuvreKind::T3 => "lateral shift up-left",
            ManoeuvreKind::T4 => "lateral shift up-right",
            ManoeuvreKind::T5 => "straight forward",
            ManoeuvreKind::T6 => "straight backward",
        }
    }
}

impl std::fmt::Display for ManoeuvreKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// One cell of the 3 x 3 grid: row and column in 1..=3, `P(3 (row-1) + col)`.
///
/// Serialised as its number 1..=9, so a file cannot name a cell outside the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub struct Region {
    row: u8,
    col: u8,
}

impl Region {
    /// `P5`, the centre: the ready-for-parking region.
    pub const READY: Region = Region { row: 2, col: 2 };

    /// The region at (row, col), both 1-based; `None` outside the grid.
    pub fn new(row: u8, col: u8) -> Option<Region> {
        ((1..=3).contains(&row) && (1..=3).contains(&col)).then_some(Region { row, col })
    }

    /// `P<number>` for number 1..=9, numbered row by row.
    ///
    /// ```
    /// use autopark::kernel::Region;
    /// let p8 = Region::from_number(8).unwrap();
    /// assert_eq!((p8.row(), p8.col()), (3, 2));
    /// assert!(Region::from_number(10).is_none());
    /// ```
    pub fn from_number(number: u8) -> Option<Region> {
        if (1..=9).contains(&number) {
            Region::new((number - 1) / 3 + 1, (number - 1) % 3 + 1)
        } else {
            None
        }
    }

    /// 1..=9.
    pub fn number(self) -> u8 {
        3 * (self.row - 1) + self.col
    }

    /// Row, 1 (top) to 3.
    pub fn row(self) -> u8 {
        self.row
    }

    /// Column, 1 to 3 toward +x.
    pub fn col(self) -> u8 {
        self.col
    }

    /// Where `kind` takes the car from here, `None` if it leaves the grid.
    pub fn step(self, kind: ManoeuvreKind) -> Option<Region> {
        let (dr, dc) = kind.delta();
        let row = i16::from(self.row) + i16::from(dr);
        let col = i16::from(self.col) + i16::from(dc);
        Region::new(u8::try_from(row).ok()?, u8::try_from(col).ok()?)
    }

    /// `"P1"` .. `"P9"`: the place id in the net.
    pub fn label(self) -> String {
        format!("P{}", self.number())
    }

    /// All nine regions, P1..P9.
    pub fn all() -> impl Iterator<Item = Region> {
        (1..=9).filter_map(Region::from_number)
    }
}

impl TryFrom<u8> for Region {
    type Error = String;
    fn try_from(number: u8) -> Result<Self, Self::Error> {
        Region::from_number(number)
            .ok_or_else(|| format!("region number {number} is outside P1..P9"))
    }
}

impl From<Region> for u8 {
    fn from(region: Region) -> u8 {
        region.number()
    }
}

impl std::fmt::Display for Region {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "P{}", self.number())
    }
}

/// One manoeuvre transition of the local net.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RegionMove {
    /// Its transition in [`LocalNet::net`].
    pub transition: TransitionId,
    /// Which of T1..T6.
    pub kind: ManoeuvreKind,
    /// Gear it is driven in.
    pub gear: Gear,
    /// Region the car leaves.
    pub from: Region,
    /// Region the car reaches.
    pub to: Region,
}

/// What a route should reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Goal {
    /// The car in this region.
    Region(Region),
    /// The car parked (`PG` marked): requires the space to be free.
    Parked,
}

/// A route through the local net: the moves in order, and whether it ends with
/// `park`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Route {
    /// Manoeuvres, in driving order.
    pub moves: Vec<RegionMove>,
    /// Regions visited, starting with the car's: one more than `moves`.
    pub regions: Vec<Region>,
    /// True when the route ends by firing `park` from `P5`.
    pub parks: bool,
}

impl Route {
    /// The manoeuvre kinds in order (the paper writes routes this way).
    pub fn kinds(&self) -> Vec<ManoeuvreKind> {
        self.moves.iter().map(|m| m.kind).collect()
    }

    /// N_g as docs/design.md §2 counts it (a term of Eq. 11): the number of maximal runs of one
    /// gear over the moves (T3 then T5 is reverse, forward: two).
    pub fn gear_runs(&self) -> usize {
        let changes = self
            .moves
            .windows(2)
            .filter(|w| matches!(w, [a, b] if a.gear != b.gear))
            .count();
        if self.moves.is_empty() {
            0
        } else {
            changes + 1
        }
    }

    /// The paper's notation, e.g. `P8 -T3-> P4 -T5-> P5` (` -park-> PG` when parking).
    pub fn describe(&self) -> String {
        let mut s = self
            .regions
            .first()
            .map(|r| r.to_string())
            .unwrap_or_default();
        for m in &self.moves {
            s.push_str(&format!(" -{}-> {}", m.kind, m.to));
        }
        if self.parks {
            s.push_str(" -park-> PG");
        }
        s
    }
}

/// The paper's W- / W+ restricted to one region, with the six kinds as columns
/// (the layout of the demonstrative case): `pre(p, Tk)` is 1 when `Tk` can leave
/// region `p = from`, `post(p, Tk)` is 1 when `Tk` from `from` ends in `p`, and
/// `firing_vector` is the paper's rho, the kinds applicable from `from`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct KindView {
    /// Rows P1..P9, columns T1..T6.
    pub pre: Matrix,
    /// Rows P1..P9, columns T1..T6.
    pub post: Matrix,
    /// rho: 1 for each kind that stays in the grid from the region.
    pub firing_vector: Vec<u32>,
}

/// The local 3 x 3 net around one space, built on the general [`petri::Net`].
///
/// ```
/// use autopark::kernel::{Goal, LocalNet, ManoeuvreKind::*, Region};
/// let local = LocalNet::new()?;
/// let p8 = Region::from_number(8).unwrap();
/// let m0 = local.marking(p8, true);
/// let routes = local.routes(&m0, Goal::Region(Region::READY), 2)?;
/// let kinds: Vec<_> = routes.iter().map(|r| r.kinds()).collect();
/// assert_eq!(kinds, [vec![T3, T5], vec![T4, T6], vec![T5, T3], vec![T6, T4]]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct LocalNet {
    net: Net,
    regions: Vec<PlaceId>,
    free: PlaceId,
    parked: PlaceId,
    park: TransitionId,
    moves: Vec<RegionMove>,
}

impl LocalNet {
    /// Build the net: places `P1..P9`, `Free`, `PG`; one transition per
    /// manoeuvre that stays in the grid, in order of leaving region then kind
    /// (ids `T3_P8_P4`, names `T3:P8->P4`); then `park`. M0 is empty: set the
    /// car with [`marking`](Self::marking).
    ///
    /// The ids are fixed, so this fails only if the engine's rules change.
    pub fn new() -> Result<LocalNet, NetError> {
        let mut net = Net::new();
        net.set_id("local_net");
        net.set_name(Some(
            "Local 3x3 region net (Lee, Lin & Shiu 2009, Fig. 11)".to_string(),
        ));
        let mut regions = Vec::with_capacity(9);
        for r in Region::all() {
            let p = net.add_place(&r.label(), 0)?;
            net.set_place_capacity(p, Some(1))?;
            regions.push(p);
        }
        let free = net.add_place("Free", 0)?;
        let parked = net.add_place("PG", 0)?;
        let mut moves = Vec::new();
        for from in Region::all() {
            for kind in ManoeuvreKind::ALL {
                let Some(to) = from.step(kind) else { continue };
                let t = net.add_transition(&format!("{kind}_{from}_{to}"))?;
                net.set_transition_name(t, format!("{kind}:{from}->{to}"))?;
                let (Some(&pf), Some(&pt)) = (
                    regions.get(usize::from(from.number() - 1)),
                    regions.get(usize::from(to.number() - 1)),
                ) else {
                    continue;
                };
                net.add_arc_in(pf, t, 1)?;
                net.add_arc_out(t, pt, 1)?;
                moves.push(RegionMove {
                    transition: t,
                    kind,
                    gear: kind.gear(),
                    from,
                    to,
                });
            }
        }
        let park = net.add_transition("park")?;
        if let Some(&p5) = regions.get(usize::from(Region::READY.number() - 1)) {
            net.add_arc_in(p5, park, 1)?;
        }
        net.add_arc_in(free, park, 1)?;
        net.add_arc_out(park, parked, 1)?;
        Ok(LocalNet {
            net,
            regions,
            free,
            parked,
            park,
            moves,
        })
    }

    /// The underlying place/transition net.
    pub fn net(&self) -> &Net {
        &self.net
    }

    /// The place of a region.
    pub fn region_place(&self, region: Region) -> Option<PlaceId> {
        self.regions.get(usize::from(region.number() - 1)).copied()
    }

    /// The `Free` resource place (one token while the space is free).
    pub fn free_place(&self) -> PlaceId {
        self.free
    }

    /// The `PG` (parked) place.
    pub fn parked_place(&self) -> PlaceId {
        self.parked
    }

    /// The `park` transition (`P5 + Free -> PG`).
    pub fn park_transition(&self) -> TransitionId {
        self.park
    }

    /// All manoeuvre transitions, in transition order.
    pub fn moves(&self) -> &[RegionMove] {
        &self.moves
    }

    /// The manoeuvre behind a transition (`None` for `park`).
    pub fn move_of(&self, transition: TransitionId) -> Option<&RegionMove> {
        self.moves.iter().find(|m| m.transition == transition)
    }

    /// The marking with the car in `car` and the space free or taken.
    pub fn marking(&self, car: Region, space_free: bool) -> Marking {
        let mut m = Marking::zeros(self.net.place_count());
        if let Some(p) = self.region_place(car) {
            let _ = m.set(p, 1);
        }
        let _ = m.set(self.free, u32::from(space_free));
        m
    }

    /// The region holding the car in `marking`, if it is in one.
    pub fn car_region(&self, marking: &Marking) -> Option<Region> {
        Region::all().find(|&r| self.region_place(r).is_some_and(|p| marking.tokens(p) > 0))
    }

    /// Every simple route of at most `max_len` firings from `m0` to `goal`,
    /// computed on the engine's reachability graph; sorted by length, then by
    /// transition order (so by leaving region and kind).
    pub fn routes(
        &self,
        m0: &Marking,
        goal: Goal,
        max_len: usize,
    ) -> Result<Vec<Route>, SearchError> {
        // The local state space is tiny (9 car positions x free/taken + parked).
        let graph = self.net.reachability(m0, 1024)?;
        let target = |m: &Marking| match goal {
            Goal::Region(r) => self.region_place(r).is_some_and(|p| m.tokens(p) > 0),
            Goal::Parked => m.tokens(self.parked) > 0,
        };
        let found = graph.simple_sequences(target, max_len);
        let start = self.car_region(m0);
        Ok(found
            .value
            .into_iter()
            .map(|seq| {
                let moves: Vec<RegionMove> = seq
                    .transitions
                    .iter()
                    .filter_map(|&t| self.move_of(t).copied())
                    .collect();
                let parks = seq.transitions.last() == Some(&self.park);
                let mut regions: Vec<Region> = start.into_iter().collect();
                regions.extend(moves.iter().map(|m| m.to));
                Route {
                    moves,
                    regions,
                    parks,
                }
            })
            .collect())
    }

    /// The paper's places x kinds view of W- and W+ for a car in `from`.
    pub fn kind_view(&self, from: Region) -> KindView {
        let rows: Vec<String> = Region::all().map(|r| r.label()).collect();
        let cols: Vec<String> = ManoeuvreKind::ALL
            .iter()
            .map(|k| k.label().to_string())
            .collect();
        let mut pre = Matrix::zeros(9, 6, rows.clone(), cols.clone());
        let mut post = Matrix::zeros(9, 6, rows, cols);
        let mut firing_vector = vec![0u32; 6];
        for (c, kind) in ManoeuvreKind::ALL.iter().enumerate() {
            if let Some(to) = from.step(*kind) {
                let _ = pre.set(usize::from(from.number() - 1), c, 1);
                let _ = post.set(usize::from(to.number() - 1), c, 1);
                if let Some(slot) = firing_vector.get_mut(c) {
                    *slot = 1;
                }
            }
        }
        KindView {
            pre,
            post,
            firing_vector,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ManoeuvreKind::*;
    use super::*;

    fn p(n: u8) -> Region {
        Region::from_number(n).unwrap()
    }

    #[test]
    fn geometry_of_the_kinds() {
        // P8 is row 3, column 2.
        assert_eq!((p(8).row(), p(8).col()), (3, 2));
        // up-left = row-1, col-1: P8 -> P4 (row 2, col 1).
        assert_eq!(p(8).step(T3), Some(p(4)));
        // up-right: P8 -> P6 (row 2, col 3).
        assert_eq!(p(8).step(T4), Some(p(6)));
        assert_eq!(p(8).step(T5), Some(p(9)));
        assert_eq!(p(8).step(T6), Some(p(7)));
        // down-right / down-left leave the grid from the bottom row.
        assert_eq!(p(8).step(T1), None);
        assert_eq!(p(8).step(T2), None);
        // down-right from P1 (row 1, col 1) is P5; down-left from P3 is P5.
        assert_eq!(p(1).step(T1), Some(p(5)));
        assert_eq!(p(3).step(T2), Some(p(5)));
        assert_eq!(T1.gear(), Gear::Forward);
        assert_eq!(T2.gear(), Gear::Reverse);
        assert_eq!(T3.gear(), Gear::Reverse);
        assert_eq!(T4.gear(), Gear::Forward);
        assert_eq!(T5.gear(), Gear::Forward);
        assert_eq!(T6.gear(), Gear::Reverse);
        for r in Region::all() {
            assert_eq!(Region::from_number(r.number()), Some(r));
            for k in ManoeuvreKind::ALL {
                if let Some(to) = r.step(k) {
                    assert_ne!(to.col(), r.col(), "no pure row change");
                }
            }
        }
    }

    #[test]
    fn region_serialises_as_its_number_and_rejects_others() {
        assert_eq!(serde_json::to_string(&p(8)).unwrap(), "8");
        assert_eq!(serde_json::from_str::<Region>("5").unwrap(), Region::READY);
        assert!(serde_json::from_str::<Region>("0").is_err());
        assert!(serde_json::from_str::<Region>("10").is_err());
    }

    #[test]
    fn net_has_one_transition_per_in_grid_manoeuvre() {
        // Hand count: T5 and T6 in each row from 2 of 3 columns: 6 each; each
        // lateral kind from 2 of 3 rows x 2 of 3 columns: 4 each. 6+6+4*4 = 28,
        // plus park = 29 transitions; 9 regions + Free + PG = 11 places.
        let local = LocalNet::new().unwrap();
        assert_eq!(local.moves().len(), 28);
        assert_eq!(local.net().transition_count(), 29);
        assert_eq!(local.net().place_count(), 11);
        let t = local.net().transition_id("T3_P8_P4").unwrap();
        assert_eq!(local.net().transition(t).unwrap().name(), Some("T3:P8->P4"));
        let mv = local.move_of(t).unwrap();
        assert_eq!(
            (mv.kind, mv.gear, mv.from, mv.to),
            (T3, Gear::Reverse, p(8), p(4))
        );
    }

    #[test]
    fn demonstrative_case_gives_the_papers_four_routes() {
        let local = LocalNet::new().unwrap();
        let m0 = local.marking(p(8), true);
        let routes = local.routes(&m0, Goal::Region(Region::READY), 2).unwrap();
        let described: Vec<String> = routes.iter().map(Route::describe).collect();
        assert_eq!(
            described,
            [
                "P8 -T3-> P4 -T5-> P5",
                "P8 -T4-> P6 -T6-> P5",
                "P8 -T5-> P9 -T3-> P5",
                "P8 -T6-> P7 -T4-> P5",
            ]
        );
        let kinds: Vec<Vec<ManoeuvreKind>> = routes.iter().map(Route::kinds).collect();
        assert_eq!(
            kinds,
            [vec![T3, T5], vec![T4, T6], vec![T5, T3], vec![T6, T4]]
        );
        // Each of the four reverses direction once: T3 (reverse) then T5 (forward), etc.,
        // two runs of one gear.
        assert!(routes.iter().all(|r| r.gear_runs() == 2));
        // No single manoeuvre reaches P5 from P8 (it would be a pure row change).
        assert!(local
            .routes(&m0, Goal::Region(Region::READY), 1)
            .unwrap()
            .is_empty());
    }

    #[test]
    fn parking_needs_the_space_free() {
        let local = LocalNet::new().unwrap();
        let free = local.marking(p(8), true);
        let parked = local.routes(&free, Goal::Parked, 3).unwrap();
        assert_eq!(parked.len(), 4);
        assert!(parked.iter().all(|r| r.parks && r.moves.len() == 2));
        assert_eq!(parked[0].describe(), "P8 -T3-> P4 -T5-> P5 -park-> PG");
        // Space taken: Free has no token, every route to PG is disabled, while the
        // routes to P5 remain.
        let taken = local.marking(p(8), false);
        assert!(local.routes(&taken, Goal::Parked, 6).unwrap().is_empty());
        assert_eq!(
            local
                .routes(&taken, Goal::Region(Region::READY), 2)
                .unwrap()
                .len(),
            4
        );
    }

    #[test]
    fn incidence_matrices_in_the_papers_layout() {
        let local = LocalNet::new().unwrap();
        let net = local.net();
        let pre = net.pre_matrix();
        let post = net.post_matrix();
        assert_eq!((pre.rows(), pre.cols()), (11, 29));
        // T3_P8_P4 takes the car from P8 and puts it in P4, nothing else.
        assert_eq!(pre.get_by_label("P8", "T3_P8_P4"), Some(1));
        assert_eq!(post.get_by_label("P4", "T3_P8_P4"), Some(1));
        assert_eq!(post.get_by_label("P8", "T3_P8_P4"), Some(0));
        assert_eq!(pre.get_by_label("P4", "T3_P8_P4"), Some(0));
        // park: P5 + Free -> PG.
        assert_eq!(pre.get_by_label("P5", "park"), Some(1));
        assert_eq!(pre.get_by_label("Free", "park"), Some(1));
        assert_eq!(post.get_by_label("PG", "park"), Some(1));
        // Each move column of W- and W+ holds exactly one 1.
        for c in 0..28 {
            let col_sum = |m: &Matrix| (0..11).filter_map(|r| m.get(r, c)).sum::<i64>();
            assert_eq!((col_sum(&pre), col_sum(&post)), (1, 1));
        }
        let text = pre.to_string();
        assert!(text.starts_with('*'));
        assert_eq!(text.lines().count(), 12);
        assert!(text.lines().nth(8).unwrap().starts_with("P8"));
    }

    #[test]
    fn kind_view_from_p8_is_the_papers_step_one() {
        let local = LocalNet::new().unwrap();
        let view = local.kind_view(p(8));
        // The paper's rho = [0 0 1 1 1 1]: T3..T6 apply from P8, T1 and T2 leave the grid.
        assert_eq!(view.firing_vector, vec![0, 0, 1, 1, 1, 1]);
        assert_eq!(view.pre.row(7).unwrap(), &[0, 0, 1, 1, 1, 1]);
        assert_eq!(view.post.get_by_label("P4", "T3"), Some(1));
        assert_eq!(view.post.get_by_label("P6", "T4"), Some(1));
        assert_eq!(view.post.get_by_label("P9", "T5"), Some(1));
        assert_eq!(view.post.get_by_label("P7", "T6"), Some(1));
        assert_eq!(view.post.get_by_label("P5", "T3"), Some(0));
        let text = view.post.to_string();
        assert_eq!(text.lines().next().unwrap(), "*  T1 T2 T3 T4 T5 T6");
        assert_eq!(text.lines().nth(4).unwrap(), "P4  0  0  1  0  0  0");
    }
}
