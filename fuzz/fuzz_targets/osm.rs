//! The OSM XML loader on arbitrary text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    if let Ok(raw) = beliefnav_engine::map::osm::parse_osm(text, "fuzz.osm") {
        beliefnav_fuzz::check_map(raw);
    }
});
