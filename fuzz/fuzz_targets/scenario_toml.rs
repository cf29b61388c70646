//! Scenario TOML reader on arbitrary text: must return Ok or a typed error, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = autopark::io::scenario_toml::parse(text, "fuzz.toml");
    }
});
