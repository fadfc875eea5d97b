//! The paper's single-update benchmark: every generated modifier gets its update type, and the
//! generator is deterministic. (Accuracy figures live in `beliefnav bench synth`, not here.)

use beliefnav_engine::{map::Map, synth, Engine};

fn office() -> Engine {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = crate::common::rules();
    let map = Map::load(format!("{root}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

#[test]
fn every_modifier_gets_its_update_type() {
    let e = office();
    let r = synth::run(&e, 1, 7);
    for t in ["dummy", "proximity", "directional", "precise"] {
        let s = &r.by_type[t];
        assert!(s.samples > 0, "{t} has samples");
        assert_eq!(s.type_correct, s.samples, "{t}: {:?}", r.failures);
    }
    let d = &r.by_type["directional"];
    assert_eq!(
        d.direction_within_pi_8, d.direction_samples,
        "{:?}",
        r.failures
    );
    // One sample per key area for each of dummy, proximity and directional.
    assert_eq!(r.by_type["proximity"].samples, e.map.len());
}

#[test]
fn same_seed_same_set() {
    let e = office();
    let (a, b) = (synth::run(&e, 1, 3), synth::run(&e, 1, 3));
    assert_eq!(a.failures, b.failures);
    assert_eq!(
        a.by_type["precise"].area_correct,
        b.by_type["precise"].area_correct
    );
    assert_eq!(a.skipped, b.skipped);
}
