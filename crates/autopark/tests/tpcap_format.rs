//! Malformed TPCAP files: each error names the file, the position (token and line) and
//! the rule. Files are written to a temporary directory and read back, so the file name
//! in the message is the one on disk.

use autopark::sim::tpcap::tpcap_vehicle;

/// Reads a case file as the CLI does: the text, then the parser, named by its path.
fn read(path: &std::path::Path) -> Result<TpcapCase, TpcapError> {
    let text = std::fs::read_to_string(path).expect("the test wrote this file");
    autopark::io::tpcap_csv::parse(&path.display().to_string(), &text)
}
use autopark::io::tpcap_csv::{Position, TpcapCase, TpcapError, TpcapErrorKind};
use std::path::PathBuf;

fn write(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("autopark-tpcap-format-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

/// A valid one-obstacle case, split over lines with CRLF.
const GOOD: &str = "0,0,0,\r\n10,2,0.1,\r\n1,4,\r\n5,5,6,5,6,6,5,6\r\n";

#[test]
fn a_valid_multi_line_file_reads() {
    let c = read(&write("good.csv", GOOD)).expect("valid");
    assert_eq!(
        c.obstacles,
        vec![vec![[5.0, 5.0], [6.0, 5.0], [6.0, 6.0], [5.0, 6.0]]]
    );
}

fn kind_and_message(name: &str, text: &str) -> (TpcapErrorKind, String) {
    let path = write(name, text);
    match read(&path) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with(&path.display().to_string()),
                "message does not name the file: {msg}"
            );
            (e.kind, msg)
        }
        Ok(c) => panic!("{name} parsed: {c:?}"),
    }
}

#[test]
fn a_word_is_named_with_its_token_and_line() {
    let (k, msg) = kind_and_message("word.csv", "0,0,0,\r\n10,2,zero,\r\n1,4\r\n");
    assert_eq!(
        k,
        TpcapErrorKind::NotANumber {
            at: Position { token: 6, line: 2 },
            text: "zero".into()
        }
    );
    assert!(msg.contains("token 6 (line 2)"), "{msg}");
}

#[test]
fn nan_and_infinity_are_refused() {
    let (k, _) = kind_and_message("nan.csv", "0,0,0,10,2,0.1,1,4,5,5,6,5,NaN,6,5,6");
    assert!(matches!(
        k,
        TpcapErrorKind::NonFinite {
            at: Position { token: 13, line: 1 },
            ..
        }
    ));
    let (k, _) = kind_and_message("inf.csv", "0,0,inf,10,2,0.1,0");
    assert!(matches!(
        k,
        TpcapErrorKind::NonFinite {
            at: Position { token: 3, .. },
            ..
        }
    ));
}

#[test]
fn counts_must_be_whole_non_negative_and_capped() {
    let (k, msg) = kind_and_message("neg.csv", "0,0,0,10,2,0.1,-2");
    assert!(matches!(
        k,
        TpcapErrorKind::BadCount {
            at: Position { token: 7, .. },
            ..
        }
    ));
    assert!(msg.contains("at least 0"), "{msg}");
    let (k, msg) = kind_and_message("huge.csv", "0,0,0,10,2,0.1,1e300");
    assert!(matches!(k, TpcapErrorKind::BadCount { .. }));
    assert!(msg.contains("at most 10000"), "{msg}");
    let (k, msg) = kind_and_message("frac.csv", "0,0,0,10,2,0.1,1,3.5");
    assert!(matches!(
        k,
        TpcapErrorKind::BadCount {
            at: Position { token: 8, .. },
            ..
        }
    ));
    assert!(msg.contains("whole number"), "{msg}");
    let (k, _) = kind_and_message("two.csv", "0,0,0,10,2,0.1,1,2,0,0,1,1");
    assert!(matches!(
        k,
        TpcapErrorKind::BadCount {
            at: Position { token: 8, .. },
            ..
        }
    ));
    // A vertex count of a million is refused before anything is allocated for it.
    let (k, _) = kind_and_message("verts.csv", "0,0,0,10,2,0.1,1,1000000");
    assert!(matches!(k, TpcapErrorKind::BadCount { .. }));
}

#[test]
fn too_few_numbers_say_how_many_were_needed() {
    // 2 obstacles announced, one count given.
    let (k, msg) = kind_and_message("short.csv", "0,0,0,10,2,0.1,2,4\r\n");
    assert_eq!(
        k,
        TpcapErrorKind::TooFewNumbers {
            at: Position { token: 9, line: 1 },
            got: 8,
            needed: 9,
            what: "2 vertex counts".into()
        }
    );
    assert!(msg.contains("needed"), "{msg}");
    let (k, _) = kind_and_message("empty.csv", "");
    assert!(matches!(
        k,
        TpcapErrorKind::TooFewNumbers {
            got: 0,
            needed: 7,
            ..
        }
    ));
}

#[test]
fn trailing_junk_and_holes_are_refused() {
    let (k, _) = kind_and_message("junk.csv", &format!("{GOOD}7,8\r\n"));
    assert_eq!(
        k,
        TpcapErrorKind::TrailingJunk {
            at: Position { token: 17, line: 5 },
            extra: 2
        }
    );
    let (k, _) = kind_and_message("hole.csv", "0,0,0,10,,2,0.1,0");
    assert_eq!(
        k,
        TpcapErrorKind::EmptyField {
            at: Position { token: 5, line: 1 }
        }
    );
}

#[test]
fn mixed_winding_repeats_and_slivers_are_handled() {
    // Obstacle 1 clockwise with a repeated vertex, obstacle 2 counter-clockwise, obstacle
    // 3 a sliver of 1e-4 m^2 (kept as it is), obstacle 4 collinear (kept as a 1 cm strip).
    let text = "0,0,0, 20,0,0, 4, 5,4,3,3, \
                5,5, 5,6, 6,6, 6,6, 6,5, \
                8,5, 9,5, 9,6, 8,6, \
                10,5, 11,5, 10.5,5.0002, \
                12,5, 13,5, 14,5";
    let c = read(&write("mixed.csv", text)).expect("valid");
    let l = c.local(&tpcap_vehicle(), 2.0).expect("local");
    let obs = &l.world.obstacles;
    assert_eq!(obs.len(), 4);
    assert_eq!(obs[0].polygon.vertices().len(), 4);
    assert!((obs[0].polygon.area() - 1.0).abs() < 1e-12);
    assert!((obs[1].polygon.area() - 1.0).abs() < 1e-12);
    assert!((obs[2].polygon.area() - 0.5 * 1.0 * 0.0002).abs() < 1e-9);
    assert_eq!(l.thickened.len(), 1);
    assert_eq!(l.thickened[0].index, 3);
    // The strip spans the segment from (12, 5) to (14, 5), goal-relative (-8..-6, 5),
    // grown by half the strip width.
    let p = &obs[3].polygon;
    assert!((p.aabb_min().x + 8.005).abs() < 1e-9 && (p.aabb_max().x + 5.995).abs() < 1e-9);
}
