//! The native RON map loader on arbitrary text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    if let Ok(raw) = beliefnav_engine::map::parse_ron(text, "fuzz.ron") {
        beliefnav_fuzz::check_map(raw);
    }
});
