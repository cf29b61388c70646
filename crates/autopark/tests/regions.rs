//! Ready-for-parking regions of the shipped scenarios.

use autopark::manoeuvre::regions::{region_map, Grid, StartRegion};
use autopark::model::scenario::Scenario;
use autopark::model::settings::Family;

fn load(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .unwrap()
}

fn coarse() -> Grid {
    Grid {
        step_m: 0.25,
        ..Grid::default()
    }
}

#[test]
fn arcs_region_one_is_not_empty_between_parked_cars() {
    let sc = load("paper-single-space.toml");
    let space = sc.space("S2").unwrap();
    let map = region_map(&sc, space, Family::Arcs, &coarse());
    let c = map.counts();
    println!("arcs counts {c:?}");
    assert!(c[1] > 0, "region 1 must not be empty: {c:?}");
    // Every feasible cell is in the aisle, above the space.
    for cell in map
        .cells
        .iter()
        .filter(|c| c.region == StartRegion::Feasible)
    {
        assert!(cell.local.y > 0.9);
    }
}

#[test]
fn quintic_between_parked_cars_and_without_neighbours() {
    let sc = load("paper-single-space.toml");
    let map = region_map(&sc, sc.space("S2").unwrap(), Family::Quintic, &coarse());
    let between = map.counts();
    let sc2 = load("single-space-no-neighbours.toml");
    let map2 = region_map(&sc2, sc2.space("S1").unwrap(), Family::Quintic, &coarse());
    let free = map2.counts();
    println!("quintic between {between:?} free {free:?}");
    // With no neighbours the paper's single reverse quintic has room.
    assert!(free[1] > 0);
    // Between parked cars in a 6.5 m space it has none (docs/design.md §4.3: about 7.5-8 m is needed).
    assert_eq!(between[1], 0);
    // Curvature rules out the starts close behind the goal in both.
    assert!(between[3] > 0 && free[3] > 0);
}
