//! What every map fuzz target checks once a loader produced a raw map: loading never panics,
//! `check` agrees with the loader, and a loaded map's derived geometry is sound. Also run by
//! `engine/tests/it/fuzz_corpus.rs`, which replays the corpora in `cargo test`.

use beliefnav_engine::check::{check_raw_map, known_categories};
use beliefnav_engine::map::{Map, RawMap};
use beliefnav_engine::rules::MapParams;

/// Loads `raw` and checks it; panics (a fuzz finding) when an invariant fails.
pub fn check_map(raw: RawMap) {
    let params = MapParams::default();
    let report = check_raw_map(&raw, &params, &known_categories(None));
    let loaded = Map::from_raw(raw, &params);
    assert_eq!(
        loaded.is_ok(),
        !report.has_errors(),
        "load and check disagree: load {:?}, check {}",
        loaded.as_ref().err(),
        report.summary()
    );
    let Ok(map) = loaded else { return };
    for (i, a) in map.areas.iter().enumerate() {
        assert!(
            a.size.is_finite() && a.size > 0.0,
            "{}: size {}",
            a.id,
            a.size
        );
        assert!(a.centroid.x.is_finite() && a.centroid.y.is_finite());
        assert!(
            map.contains(i, &a.goal),
            "{}: goal {:?} is outside the area",
            a.id,
            a.goal
        );
    }
    for d in &map.doors {
        assert!(d.a < map.len() && d.b < map.len() && d.a != d.b);
        assert!(d.point.x.is_finite() && d.point.y.is_finite());
        assert!(d.cost.is_finite() && d.cost >= 0.0);
    }
}
