//! `Engine::ground` on the shipped office map: never a panic, a NaN, a probability outside
//! [0, 1], a belief that does not sum to 1, or a goal off its area (inside it, or on its
//! boundary for a door).
#![no_main]

use std::sync::OnceLock;

use beliefnav_engine::map::geometry::P2;
use beliefnav_engine::map::Map;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::Engine;
use libfuzzer_sys::fuzz_target;

fn office() -> &'static Engine {
    static E: OnceLock<Engine> = OnceLock::new();
    E.get_or_init(|| {
        let rules = Rules::builtin();
        let text = include_str!("../../maps/office.ron");
        let raw = beliefnav_engine::map::parse_ron(text, "office.ron").expect("office parses");
        let map = Map::from_raw(raw, &rules.file.map).expect("office loads");
        Engine::new(map, rules)
    })
}

fuzz_target!(|phrase: &str| {
    let e = office();
    let Ok(g) = e.ground(phrase) else { return };
    for t in &g.top {
        assert!(t.p.is_finite() && (0.0..=1.0 + 1e-9).contains(&t.p), "p = {}", t.p);
    }
    assert!(g.margin.is_finite());
    if !g.belief.is_empty() {
        let sum: f64 = g.belief.iter().map(|(_, p)| p).sum();
        assert!(g.belief.iter().all(|(_, p)| p.is_finite() && *p >= 0.0));
        assert!((sum - 1.0).abs() < 1e-6, "belief sums to {sum}");
    }
    if let Some(goal) = &g.goal {
        let i = e.map.index_of(&goal.id).expect("goal is an area");
        let at = P2::new(goal.point[0], goal.point[1]);
        // A door asked for ("two doors down from ...") is on the area's boundary (as the
        // robust.rs property says), else inside it.
        let on_it = if goal.door {
            (e.map.closest_point(i, &at) - at).norm() < 1e-3
        } else {
            e.map.contains(i, &at)
        };
        assert!(on_it, "goal point off {}", goal.id);
    }
    // Every number the JSON output carries is finite (serde would write NaN as `null`).
    let finite = |x: f64| assert!(x.is_finite(), "a non-finite number in the answer");
    g.trace.iter().flat_map(|s| &s.top).for_each(|t| finite(t.p));
    for w in g.trace.iter().flat_map(|s| &s.words) {
        finite(w.weight);
        w.matched.iter().for_each(|(_, sim)| finite(*sim));
    }
    g.goal.iter().flat_map(|x| x.point).for_each(finite);
});
