//! FLL reader on arbitrary text; an engine that loads is also evaluated once, since a
//! file can build an engine whose evaluation breaks.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(mut engine) = fuzzy::fll::from_fll(text) {
            let inputs: Vec<f64> = engine
                .inputs()
                .iter()
                .map(|v| 0.5 * (v.min + v.max))
                .collect();
            let _ = engine.evaluate(&inputs);
        }
    }
});
