//! Lengths from rsplan, an independent Python implementation that writes the 48 words
//! out as 12 formulas, for 200 seeded queries (`rs_queries -- 200 3`, then
//! `scripts/rs_crosscheck.py --write-fixture`; see docs/dev-reeds-shepp.md). Keeps the
//! cross-check in `cargo test` without Python.

use reeds_shepp::shortest_path;

const FIXTURE: &str = include_str!("data/rsplan_lengths.csv");

#[test]
fn lengths_match_rsplan_on_200_queries() {
    let mut checked = 0;
    for line in FIXTURE.lines().skip(1) {
        let v: Vec<f64> = line.split(',').filter_map(|f| f.parse().ok()).collect();
        let [x0, y0, th0, x1, y1, th1, r, theirs] = v[..] else {
            panic!("malformed fixture line: {line}");
        };
        let ours = shortest_path((x0, y0, th0), (x1, y1, th1), r).map_or(f64::NAN, |p| p.length);
        assert!(
            (ours - theirs).abs() <= 1e-9 * theirs.max(1e-3),
            "{line}: ours {ours}"
        );
        checked += 1;
    }
    assert_eq!(checked, 200);
}
