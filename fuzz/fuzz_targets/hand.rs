//! Any text given as a hand spec either parses into a hand whose stratified system and
//! extension build, or is rejected with an error: never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(spec) = planner::hand::HandSpec::from_toml(text, "fuzz.toml") {
            if let Ok(sys) = spec.hand.system() {
                let _ = lie_core::stratified::StratifiedExtension::new(&sys, None);
            }
        }
    }
});
