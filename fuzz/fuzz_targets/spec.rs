//! Any text given as a system spec either parses or is rejected with an error: never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = lie_core::system::System::from_toml(text, "fuzz.toml");
    }
});
