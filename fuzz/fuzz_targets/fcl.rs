//! FCL reader on arbitrary text; an engine that loads is also evaluated once.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if deeply_nested(text) {
            return;
        }
        if let Ok(mut engine) = fuzzy::fcl::from_fcl(text) {
            let inputs: Vec<f64> = engine
                .inputs()
                .iter()
                .map(|v| 0.5 * (v.min + v.max))
                .collect();
            let _ = engine.evaluate(&inputs);
        }
    }
});

/// Known crash, reported: the rule parser recurses once per `(` and per `not`, so deep
/// nesting overflows the stack (tests/malformed/known-crashes/). Such inputs are skipped
/// so that fuzzing goes on finding other bugs; remove this once the parser limits depth.
fn deeply_nested(text: &str) -> bool {
    let (mut depth, mut deepest) = (0i64, 0i64);
    for c in text.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            '\n' => depth = 0,
            _ => {}
        }
        deepest = deepest.max(depth);
    }
    deepest > 1000 || text.to_ascii_lowercase().matches("not").count() > 1000
}
