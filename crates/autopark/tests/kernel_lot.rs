//! The lot net and the decision kernel on the shipped paper lot.

use autopark::collision::ValidityChecker;
use autopark::kernel::{
    Kernel, KernelError, LotNet, ManoeuvreKind, MoveKind, Node, RouteLimits, Shape,
};
use autopark::manoeuvre::quintic::Quintic;
use autopark::manoeuvre::regions::{world_for_space, Manoeuvre, StartRegion};
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;
use glam::DVec2;
use petri::Net;
use std::path::Path;
use std::sync::OnceLock;

fn scenario() -> &'static Scenario {
    static S: OnceLock<Scenario> = OnceLock::new();
    S.get_or_init(|| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-lot.toml");
        autopark::io::scenario_toml::parse(
            &std::fs::read_to_string(&p).expect("readable scenario file"),
            &p.display().to_string(),
        )
        .expect("shipped scenario loads")
    })
}

fn kernel() -> Kernel {
    static K: OnceLock<Kernel> = OnceLock::new();
    K.get_or_init(|| Kernel::new(scenario()).expect("paper lot builds"))
        .clone()
}

#[test]
fn paper_lot_grid_matches_a_hand_layout() {
    let k = kernel();
    let g = k.lot().grid().single().unwrap();
    // Aisle between the rows of spaces: y in [2.5, 8.5], x in [-8, 34] (the drivable area).
    assert!((g.width_m - 6.0).abs() < 1e-9 && (g.length_m - 42.0).abs() < 1e-9);
    // Rows a third of the aisle: 2 m. A 2 m shift within kappa_max = tan 45 deg / 2.755
    // needs at most sqrt(5.7735 * 2 * 2.755) = 5.64 m (the small-slope bound: the exact
    // curvature y'' / (1 + y'^2)^1.5 is smaller than y''), and more than 42 / 8 = 5.25 m
    // (checked below), so 42 m holds 7 columns, stretched to 6 m.
    assert!((g.row_width_m - 2.0).abs() < 1e-9);
    let min_col = Quintic::min_length_for_offset(2.0, scenario().vehicle.kappa_max());
    assert!(min_col > 5.25 && min_col < 5.64, "{min_col}");
    assert_eq!(g.cols, 7);
    assert!((g.col_length_m - 6.0).abs() < 1e-9);
    // Cell centres: x = -5, 1, 7, ..., 31; rows at y = 7.5, 5.5, 3.5. A car centred in
    // row 1 spans y in [6.59, 8.41], 0.09 m from the parked cars of S6 (x 6.5..13) and
    // S8 (x 19.5..26) at y >= 8.5: below their 0.1 m margin wherever the car's x span
    // (centre +- 2.41 m) overlaps them, i.e. columns 3..6. Row 3 likewise next to S1
    // (x 0..6.5) and S3 (x 13..19.5): columns 2..5.
    assert_eq!(
        g.blocked,
        vec![
            (1, 3),
            (1, 4),
            (1, 5),
            (1, 6),
            (3, 2),
            (3, 3),
            (3, 4),
            (3, 5)
        ]
    );
    assert_eq!(g.cells.len(), 21 - 8);
    let c = &g.cells[g.index_of(2, 4).unwrap()];
    assert!((c.centre - DVec2::new(13.0, 5.5)).length() < 1e-9);
    // The rear axle stands (L_wb + front - rear) / 2 = 1.3125 m behind the centre.
    assert!((c.pose.x - (13.0 - 1.3125)).abs() < 1e-9 && c.pose.theta == 0.0);
}

#[test]
fn locate_finds_the_cars_region() {
    let k = kernel();
    let g = k.lot().grid().single().unwrap();
    // The scenario's start (-4, 4): footprint centre (-2.69, 4), in row 3 (y 2.5..4.5),
    // column 1 (x -8..-2).
    let start = k.locate(scenario().start).unwrap();
    assert_eq!(g.cells[start].label(), "C3_1");
    assert_eq!(k.car_place(), "C3_1");
    // A car centred on the blocked cell C1_3 (7, 7.5) is placed in the nearest free
    // cell: C2_3 (7, 5.5) is 2 m away, C1_2 (1, 7.5) 6 m.
    let pose = g.pose_at_centre(DVec2::new(7.0, 7.5));
    assert_eq!(g.cells[k.locate(pose).unwrap()].label(), "C2_3");
    assert_eq!(k.locate(Pose::new(f64::NAN, 0.0, 0.0)), None);
}

#[test]
fn routes_exist_to_every_free_space_and_fire_in_the_engine() {
    let k = kernel();
    let set = k.routes().unwrap();
    let mut spaces: Vec<&str> = set.spaces.iter().map(|s| s.space.as_str()).collect();
    spaces.sort_unstable();
    assert_eq!(spaces, ["S2", "S4", "S5", "S7"]);
    assert!(set.unreachable.is_empty() && set.graph_complete);
    // One car token: it is in one of the 13 cells or the RFP places of the 4 free
    // spaces (approaches to taken spaces are not built), or parked in one of them
    // (parking consumes the Free token, so nothing follows).
    assert_eq!(set.markings, 13 + 4 + 4);
    assert_eq!(set.from, "C3_1");
    // Nearest first: S5 is a lateral shift up-right and a straight forward move away,
    // then park. (Its region 1 lies east of S5's own 6.5 m: the arcs manoeuvre does not
    // back out of the space's west end, so the car must pass the space first.)
    assert_eq!(set.spaces[0].space, "S5");
    assert_eq!(set.spaces[0].shortest_len, 3);
    let best = set.best().unwrap();
    assert_eq!(
        best.transitions,
        ["T4_C3_1_C2_2", "T5_C2_2_RFP_S5", "park_S5"]
    );
    assert_eq!(best.places, ["C3_1", "C2_2", "RFP_S5", "PG_S5"]);
    // Two forward moves, then park in reverse: two runs of one gear.
    assert_eq!(best.gear_changes, 2);
    // Routes are sorted by length and each one fires, in the engine, from the kernel's
    // marking to a marking with the car parked in its space and that space's Free gone.
    let net = k.lot().net();
    for s in &set.spaces {
        assert!(!s.routes.is_empty());
        assert_eq!(s.routes[0].len(), s.shortest_len);
        assert!(s.routes.windows(2).all(|w| w[0].len() <= w[1].len()));
        assert!(s.routes.len() <= k.limits().max_routes);
        assert_eq!(s.cut_by_count, s.found > s.routes.len());
        for r in &s.routes {
            let mut m = k.marking().clone();
            for t in &r.transitions {
                m = net.fire(&m, net.transition_id(t).unwrap()).unwrap();
            }
            let pg = net.place_id(&format!("PG_{}", s.space)).unwrap();
            let free = net.place_id(&format!("Free_{}", s.space)).unwrap();
            assert_eq!((m.tokens(pg), m.tokens(free)), (1, 0));
            assert_eq!(r.places.len(), r.transitions.len() + 1);
            assert_eq!(r.waypoints.len(), r.transitions.len() + 1);
            assert_eq!(r.transitions.last().unwrap(), &format!("park_{}", s.space));
            let changes = r.gears.windows(2).filter(|w| w[0] != w[1]).count();
            assert_eq!(r.gear_changes, changes + 1);
            assert_eq!(r.gear_runs.len(), changes + 1);
            let goal = scenario()
                .space(&s.space)
                .unwrap()
                .goal_pose(&scenario().vehicle);
            assert_eq!(*r.waypoints.last().unwrap(), goal);
        }
    }
}

#[test]
fn occupying_the_target_moves_the_token_to_another_space() {
    let mut k = kernel();
    let target = k.routes().unwrap().spaces[0].space.clone();
    assert_eq!(target, "S5");
    k.occupy(&target).unwrap();
    let set = k.routes().unwrap();
    assert!(set.for_space("S5").is_none());
    assert!(!set.unreachable.contains(&"S5".to_string()));
    assert!(set
        .all_routes()
        .iter()
        .all(|r| !r.transitions.iter().any(|t| t == "park_S5")));
    // The next nearest is S2: up-right, two straight moves, approach, park.
    assert_eq!(set.spaces[0].space, "S2");
    assert_eq!(set.spaces[0].shortest_len, 4);
    // Reachable markings lose the one with the car parked in S5 (RFP_S5 stays).
    assert_eq!(set.markings, 13 + 4 + 3);
    assert!(matches!(
        k.occupy("S99"),
        Err(KernelError::UnknownSpace { .. })
    ));
}

#[test]
fn every_space_taken_gives_no_free_space_reachable() {
    let mut k = kernel();
    for s in ["S2", "S4", "S5", "S7"] {
        k.occupy(s).unwrap();
    }
    assert!(k.free_spaces().is_empty());
    match k.routes() {
        Err(KernelError::NoFreeSpaceReachable { from, free }) => {
            assert_eq!(from, "C3_1");
            assert!(free.is_empty());
        }
        other => panic!("expected NoFreeSpaceReachable, got {other:?}"),
    }
}

#[test]
fn routes_from_another_pose_start_there() {
    let mut k = kernel();
    let pose = k
        .lot()
        .grid()
        .single()
        .unwrap()
        .pose_at_centre(DVec2::new(31.0, 5.5));
    let set = k.routes_from(pose).unwrap();
    assert_eq!(set.from, "C2_7");
    assert!(set.spaces.iter().all(|s| s.routes[0].places[0] == "C2_7"));
}

#[test]
fn bounds_are_reported_when_they_cut() {
    let k = kernel().with_limits(RouteLimits {
        max_routes: 1,
        max_enumerated: 1,
        ..RouteLimits::default()
    });
    let set = k.routes().unwrap();
    // S5: a cap of one candidate still lets the enumeration run at the shortest length.
    let s5 = set.for_space("S5").unwrap();
    assert_eq!((s5.routes.len(), s5.max_len), (1, 3));
    assert!(s5.cut_by_enumeration);
    // Every space still has its shortest route.
    assert!(set
        .spaces
        .iter()
        .all(|s| s.routes.len() == 1 && s.routes[0].len() == s.shortest_len));
    let unbounded = kernel().routes().unwrap();
    let s2 = unbounded.for_space("S2").unwrap();
    assert!(!s2.cut_by_enumeration && !s2.cut_by_length);
    // S4 is 6 firings away: a length bound of 7 keeps only one extra firing.
    let short = kernel()
        .with_limits(RouteLimits {
            max_len: 7,
            ..RouteLimits::default()
        })
        .routes()
        .unwrap();
    let s4 = short.for_space("S4").unwrap();
    assert_eq!((s4.shortest_len, s4.max_len), (6, 7));
    assert!(s4.cut_by_length);
    assert!(s4.routes.iter().all(|r| r.len() <= 7));
    assert_eq!(s2.max_len, s2.shortest_len + 2);
}

#[test]
fn every_move_and_approach_rechecks_collision_free() {
    let sc = scenario();
    let k = kernel();
    let lot = k.lot();
    let world = sc.world();
    let kappa_max = sc.vehicle.kappa_max();
    let cells = &lot.grid().single().unwrap().cells;
    let (moves, approaches, parks) = lot.transition_counts();
    assert!(moves > 0 && approaches > 0);
    assert_eq!(parks, 8);
    // Spaces taken when the net is built get no approach, and say why.
    for s in lot.spaces() {
        let taken = sc.space(&s.id).unwrap().occupied;
        assert_eq!(s.skipped.is_some(), taken, "{}", s.id);
        let into = lot.transitions().iter().filter(|t| t.to == s.ready).count();
        assert_eq!(into == 0, taken, "{}", s.id);
    }
    for t in lot.transitions() {
        let step = &t.step;
        let Some(seg) = step.segment(0.02) else {
            assert_eq!(step.kind, MoveKind::Park);
            continue;
        };
        // The rebuilt piece starts at the cell's centre pose and ends at the waypoint.
        let (a, b) = (seg.start().unwrap(), seg.end().unwrap());
        let Node::Cell(from) = step.from else {
            panic!("{} leaves a non-cell", t.id)
        };
        assert!((a.position() - cells[from].pose.position()).length() < 1e-9);
        assert!(
            (b.position() - step.end.position()).length() < 1e-9,
            "{}",
            t.id
        );
        assert!(b.theta.abs() < 1e-9 && a.theta.abs() < 1e-9);
        assert_eq!(seg.gear, step.gear);
        assert!(seg.max_abs_kappa() <= kappa_max + 1e-9, "{}", t.id);
        // Re-checked at a finer sampling than it was built with.
        ValidityChecker::new(&sc.vehicle, &world, sc.margins)
            .check_segment(&seg, 0)
            .unwrap_or_else(|c| panic!("{} touches at {:?}", t.id, c.pose));
        let (MoveKind::Move(kind) | MoveKind::Approach(kind)) = step.kind else {
            unreachable!()
        };
        assert_eq!(step.gear, kind.gear());
        match (kind.delta().0, step.shape) {
            (0, Shape::Line { .. }) | (_, Shape::Quintic(_)) => {}
            other => panic!("{}: shape {other:?}", t.id),
        }
        match step.to {
            Node::Cell(to) => {
                let (f, g) = (&cells[from], &cells[to]);
                let (dr, dc) = kind.delta();
                assert_eq!(i16::from(g.row) - i16::from(f.row), i16::from(dr));
                assert_eq!(g.col as i64 - f.col as i64, i64::from(dc));
                assert_eq!(step.end, g.pose);
            }
            Node::Ready(s) => {
                // The waypoint is in region 1 of the space, in the aisle.
                let space = &sc.spaces[s];
                let w = world_for_space(sc, space);
                let m = Manoeuvre::new(&sc.vehicle, &sc.margins, &w, space, sc.planner.family);
                let local = space.world_to_local(&sc.vehicle, step.end);
                assert_eq!(
                    m.classify(DVec2::new(local.x, local.y)),
                    StartRegion::Feasible,
                    "{}",
                    t.id
                );
                assert!(lot.grid().single().unwrap().holds(step.end));
            }
            Node::Parked(_) => panic!("{} parks without park", t.id),
            Node::Off => panic!("{}: the built net has no Off place", t.id),
        }
    }
    // The paper's neighbourhood around the ready-for-parking region: the moves of
    // all six kinds appear in the lot.
    for kind in ManoeuvreKind::ALL {
        assert!(
            lot.transitions()
                .iter()
                .any(|t| t.step.kind == MoveKind::Move(kind)),
            "{kind}"
        );
    }
}

#[test]
fn pnml_round_trip_keeps_the_state_space() {
    let k = kernel();
    let net = k.lot().net();
    let back = Net::from_pnml(&net.to_pnml()).unwrap();
    assert_eq!(back.place_count(), net.place_count());
    assert_eq!(back.transition_count(), net.transition_count());
    let g1 = net.reachability(&net.initial_marking(), 10_000).unwrap();
    let g2 = back.reachability(&back.initial_marking(), 10_000).unwrap();
    assert_eq!(g1.len(), g2.len());
    assert_eq!(g1.edges().len(), g2.edges().len());
}

#[test]
fn lot_net_without_the_kernel() {
    let lot = LotNet::build(scenario()).unwrap();
    // M0: the car in C3_1, Free tokens in S2, S4, S5, S7.
    assert_eq!(
        lot.net().describe_marking(&lot.net().initial_marking()),
        "C3_1=1 Free_S2=1 Free_S4=1 Free_S5=1 Free_S7=1"
    );
}

/// The paper lot turned by `deg` about the origin: every point, heading and the
/// start. Nothing in the lot net may depend on the aisle running along x.
fn rotated_paper_lot(deg: f64) -> Scenario {
    use autopark::io::scenario_toml::ScenarioFile;
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-lot.toml");
    let text = std::fs::read_to_string(p).unwrap();
    let mut raw: ScenarioFile = toml::from_str(&text).unwrap();
    let (s, c) = deg.to_radians().sin_cos();
    let turn = |q: [f64; 2]| [c * q[0] - s * q[1], s * q[0] + c * q[1]];
    raw.drivable = raw.drivable.iter().map(|&q| turn(q)).collect();
    for o in &mut raw.obstacles {
        o.polygon = o.polygon.iter().map(|&q| turn(q)).collect();
    }
    for sp in &mut raw.spaces {
        sp.center = turn(sp.center);
        sp.heading_deg += deg;
    }
    let [x, y] = turn([raw.start.x, raw.start.y]);
    raw.start.x = x;
    raw.start.y = y;
    raw.start.theta_deg += deg;
    autopark::io::scenario_toml::check(raw, "paper-lot turned").unwrap()
}

#[test]
fn a_turned_lot_gives_the_same_net() {
    let base = kernel();
    for deg in [90.0, 37.0] {
        let turned = Kernel::new(&rotated_paper_lot(deg)).unwrap();
        let (a, b) = (base.lot(), turned.lot());
        assert_eq!(
            a.grid().single().unwrap().cols,
            b.grid().single().unwrap().cols
        );
        assert_eq!(
            a.grid().single().unwrap().blocked,
            b.grid().single().unwrap().blocked
        );
        let ids = |k: &Kernel| -> Vec<String> {
            k.lot().transitions().iter().map(|t| t.id.clone()).collect()
        };
        assert_eq!(ids(&base), ids(&turned));
        // Waypoints turn with the lot.
        for (ta, tb) in a.transitions().iter().zip(b.transitions()) {
            let e = ta.step.end;
            let (sn, cs) = f64::to_radians(deg).sin_cos();
            let expect = DVec2::new(cs * e.x - sn * e.y, sn * e.x + cs * e.y);
            assert!(
                (tb.step.end.position() - expect).length() < 1e-6,
                "{}",
                ta.id
            );
        }
        let (ra, rb) = (base.routes().unwrap(), turned.routes().unwrap());
        assert_eq!(ra.markings, rb.markings);
        let names = |r: &autopark::kernel::RouteSet| -> Vec<Vec<String>> {
            r.all_routes()
                .iter()
                .map(|x| x.transitions.clone())
                .collect()
        };
        assert_eq!(names(&ra), names(&rb));
    }
}
