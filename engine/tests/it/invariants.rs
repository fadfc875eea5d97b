//! Invariants of grounding as property tests (bounded case counts, so the suite stays fast):
//! a dummy word changes nothing, turning a shipped map together with its north by any angle
//! changes no answer,
//! renaming an area changes only its id, and an area's id alone grounds to it.

use std::collections::BTreeSet;
use std::sync::OnceLock;

use beliefnav_engine::map::{load_raw_level, parse_ron, Map, RawMap};
use beliefnav_engine::result::Grounding;
use beliefnav_engine::Engine;
use proptest::prelude::*;

const OFFICE: &str = include_str!("../../../maps/office.ron");

fn office_raw() -> RawMap {
    parse_ron(OFFICE, "office.ron").expect("office parses")
}

fn engine_of(raw: RawMap) -> Engine {
    let rules = crate::common::rules();
    let map = Map::from_raw(raw, &rules.file.map).expect("loads");
    Engine::new(map, rules)
}

fn office() -> &'static Engine {
    static E: OnceLock<Engine> = OnceLock::new();
    E.get_or_init(|| engine_of(office_raw()))
}

/// Heads and landmarks that name things on the office map, and relations between them.
const HEADS: &[&str] = &[
    "meeting room",
    "kitchen",
    "printer",
    "phone room",
    "working area",
    "office",
    "exit",
    "room",
    "game room",
    "restroom",
];
const LANDMARKS: &[&str] = &[
    "lobby",
    "north exit",
    "kitchen",
    "yosemite",
    "golden gate",
    "hardware lab",
    "west exit",
    "game room",
];
const RELATIONS: &[&str] = &[
    "near",
    "next to",
    "north of",
    "south of",
    "east of",
    "west of",
    "across from",
    "on the left of",
];

fn phrase() -> impl Strategy<Value = String> {
    (
        0..HEADS.len(),
        proptest::option::of((0..RELATIONS.len(), 0..LANDMARKS.len())),
    )
        .prop_map(|(h, rel)| match rel {
            Some((r, l)) => format!("the {} {} the {}", HEADS[h], RELATIONS[r], LANDMARKS[l]),
            None => format!("the {}", HEADS[h]),
        })
}

/// The answer as compared across runs: status, goal, top ids with p (to 1e-6), steps.
fn answer(g: &Grounding) -> (String, Option<String>, Vec<(String, i64)>, usize) {
    (
        format!("{:?}", g.status),
        g.goal.as_ref().map(|x| x.id.clone()),
        g.top
            .iter()
            .map(|t| (t.id.clone(), (t.p * 1e6).round() as i64))
            .collect(),
        g.steps,
    )
}

/// Dummies that belong to no other class of the vocabulary (so inserting one adds nothing else).
fn plain_dummies() -> Vec<String> {
    let v = &office().rules.file.vocabulary;
    v.dummies
        .iter()
        .filter(|d| {
            !d.contains(' ')
                && !v.tighteners.contains_key(*d)
                && !v.ends.keys().any(|e| e.split(' ').any(|w| w == d.as_str()))
                && !v
                    .counts
                    .keys()
                    .any(|c| c.split(' ').any(|w| w == d.as_str()))
                && !v.direction_links.contains(d)
                && !v.conjunctions.contains(d)
        })
        .cloned()
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn a_dummy_word_changes_nothing(p in phrase(), k in 0usize..1000) {
        let dummies = plain_dummies();
        prop_assume!(!dummies.is_empty());
        let d = &dummies[k % dummies.len()];
        let e = office();
        let plain = e.ground(&p).expect("parses");
        let with = p.replacen("the ", &format!("the {d} "), 1);
        let g = e.ground(&with).expect("parses with a dummy");
        prop_assert_eq!(answer(&plain), answer(&g), "{:?} vs {:?}", p, with);
    }
}

/// `raw` turned by `deg` degrees about `(cx, cy)`, its north turned with it.
fn rotated(mut raw: RawMap, deg: f64, cx: f64, cy: f64) -> RawMap {
    let (s, c) = deg.to_radians().sin_cos();
    let turn = |(x, y): (f64, f64)| {
        let (dx, dy) = (x - cx, y - cy);
        (cx + c * dx - s * dy, cy + s * dx + c * dy)
    };
    for a in &mut raw.areas {
        for p in a
            .polygon
            .iter_mut()
            .chain(a.holes.iter_mut().flatten())
            .chain(a.parts.iter_mut().flatten())
        {
            *p = turn(*p);
        }
    }
    raw.north += deg;
    raw
}

/// A shipped map with the commands written for it (its dev set), and its engine.
struct Shipped {
    raw: RawMap,
    engine: Engine,
    phrases: Vec<String>,
}

/// The office with the generated phrases (and the relations the dev sets lack), the spine
/// office and the PolyMap IMDF level with their dev sets.
fn shipped() -> &'static [Shipped] {
    static S: OnceLock<Vec<Shipped>> = OnceLock::new();
    S.get_or_init(|| {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
        let lines = |files: &[&str]| -> Vec<String> {
            files
                .iter()
                .flat_map(|f| {
                    let text = std::fs::read_to_string(format!("{root}/bench/{f}")).unwrap();
                    text.lines()
                        .filter(|l| !l.trim().is_empty())
                        .map(|l| {
                            let v: serde_json::Value = serde_json::from_str(l).unwrap();
                            v["text"].as_str().unwrap().to_string()
                        })
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        let mut office: Vec<String> = Vec::new();
        for h in HEADS {
            office.push(format!("the {h}"));
            for r in RELATIONS.iter().chain(MORE_RELATIONS) {
                for l in LANDMARKS {
                    office.push(format!("the {h} {r} the {l}"));
                }
            }
        }
        let load = |path: &str, level: Option<&str>| {
            load_raw_level(format!("{root}/{path}").as_ref(), level).expect("shipped map loads")
        };
        let spine = [
            "spine.queries.jsonl",
            "spine-hard.queries.jsonl",
            "spine-para.queries.jsonl",
        ];
        [
            (office_raw(), office),
            (load("maps/spine.geojson", None), lines(&spine)),
            (
                load("maps/polymap-imdf", Some("Academic building №3:1")),
                lines(&["polymap-b3-1.queries.jsonl"]),
            ),
        ]
        .into_iter()
        .map(|(raw, phrases)| Shipped {
            engine: engine_of(raw.clone()),
            raw,
            phrases,
        })
        .collect()
    })
}

/// Relations the rotation property adds to [`RELATIONS`]: the ones that cut by distance.
const MORE_RELATIONS: &[&str] = &[
    "between the kitchen and",
    "at the end of",
    "in",
    "two doors east of",
    "farthest from",
    "just inside",
    "that opens onto",
    "that backs onto",
    "facing",
];

proptest! {
    // Each case loads three maps: few cases.
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    // Any angle: the spatial relations cut by distances (polygon gaps, a radius around a
    // point, the gap to a segment), never by axis-aligned boxes, and take directions relative
    // to the map's north. Boxes only narrow the search; cutoffs met exactly, closest points
    // tied between two corners and equally likely areas are decided the same way at any angle.
    #[test]
    fn turning_a_map_with_its_north_changes_no_answer(
        deg in 0.0f64..360.0,
        cx in -100.0f64..100.0,
        cy in -100.0f64..100.0,
        picks in proptest::collection::vec(0usize..100_000, 8),
    ) {
        for m in shipped() {
            let turned = engine_of(rotated(m.raw.clone(), deg, cx, cy));
            for k in &picks {
                let p = &m.phrases[k % m.phrases.len()];
                let a = m.engine.ground(p).expect("parses");
                let b = turned.ground(p).expect("parses");
                let (sa, ga, ta, na) = answer(&a);
                let (sb, gb, tb, nb) = answer(&b);
                prop_assert_eq!((sa, ga, na), (sb, gb, nb), "{:?} turned {}", p, deg);
                prop_assert_eq!(ta.len(), tb.len(), "{:?} turned {}", p, deg);
                // Probabilities agree to rounding, and the ids with them, but for areas as
                // likely as each other.
                for (k, ((ia, pa), (ib, pb))) in ta.iter().zip(&tb).enumerate() {
                    prop_assert!((pa - pb).abs() <= 20, "{:?}: {} {} vs {} {}", p, ia, pa, ib, pb);
                    let tied = |id: &String| {
                        ta.iter().any(|(i, q)| i == id && (q - pa).abs() <= 20)
                    };
                    prop_assert!(ia == ib || tied(ib), "{:?} turned {}: #{} {} vs {}", p, deg, k, ia, ib);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn renaming_an_area_changes_only_its_id(i in 0usize..1000, phrases in proptest::collection::vec(phrase(), 6)) {
        // Ids with a digit are room numbers: no phrase word here matches them.
        let raw = office_raw();
        let numbered: Vec<usize> = (0..raw.areas.len())
            .filter(|&k| raw.areas[k].id.chars().any(|c| c.is_ascii_digit()))
            .collect();
        let k = numbered[i % numbered.len()];
        let old = raw.areas[k].id.clone();
        let new = format!("{old}7");
        prop_assume!(raw.areas.iter().all(|a| a.id != new));
        let mut renamed = raw;
        renamed.areas[k].id = new.clone();
        for d in &mut renamed.doors {
            for end in [&mut d.0, &mut d.1] {
                if *end == old {
                    *end = new.clone();
                }
            }
        }
        if renamed.start.as_deref() == Some(old.as_str()) {
            renamed.start = Some(new.clone());
        }
        let e = engine_of(renamed);
        for p in &phrases {
            let before = serde_json::to_value(office().ground(p).expect("parses")).unwrap();
            let after = serde_json::to_value(e.ground(p).expect("parses")).unwrap();
            prop_assert_eq!(rename_in(&before, &old, &new), after, "{:?}: {} -> {}", p, old, new);
        }
    }
}

/// `v` with every word `old` (alone, or in brackets as labels write it) replaced by `new`.
fn rename_in(v: &serde_json::Value, old: &str, new: &str) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::String(s) => Value::String({
            let words: Vec<&str> = s.split(' ').collect();
            words
                .iter()
                .enumerate()
                .map(|(k, w)| {
                    let core = w.trim_matches(|c: char| "(),?".contains(c));
                    // "this side is 205 deg": a number of degrees, not room 205.
                    let angle = words.get(k + 1).is_some_and(|n| n.starts_with("deg"));
                    if core == old && !angle {
                        w.replacen(old, new, 1)
                    } else {
                        w.to_string()
                    }
                })
                .collect::<Vec<_>>()
                .join(" ")
        }),
        Value::Array(xs) => Value::Array(xs.iter().map(|x| rename_in(x, old, new)).collect()),
        Value::Object(o) => Value::Object(
            o.iter()
                .map(|(k, x)| (k.clone(), rename_in(x, old, new)))
                .collect(),
        ),
        other => other.clone(),
    }
}

#[test]
fn an_area_id_alone_grounds_to_that_area() {
    let e = office();
    let mut wrong = BTreeSet::new();
    for a in &e.map.areas {
        match e.ground(&a.id) {
            Ok(g) if g.goal.as_ref().is_some_and(|x| x.id == a.id) => {}
            Ok(g) => {
                wrong.insert(format!("{} -> {:?}", a.id, g.goal.map(|x| x.id)));
            }
            Err(err) => {
                wrong.insert(format!("{}: {err}", a.id));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// Turns the property above once found an answer to change at, one per kind of tie, each with
/// what the unturned map answers (the property only says the two agree).
#[test]
fn ties_are_decided_alike_at_any_angle() {
    let [office, spine, _] = shipped() else {
        panic!("three shipped maps")
    };
    let cases: &[(&Shipped, f64, &str, &str)] = &[
        // 221 lies straight north of the game room's notch, equidistant from its two corners:
        // not east of it (turned 45 degrees, the nearer corner was the east one: 221).
        (
            office,
            45.0,
            "the meeting room east of the game room",
            "Ok 232",
        ),
        // Nothing lies north of the kitchen; rooms exactly beside it (cos 1e-16) are not north.
        (
            office,
            45.0,
            "the meeting room north of the kitchen",
            "Ambiguous 112",
        ),
        // 303 is exactly 3 sigma_min from the game room's end.
        (
            office,
            33.3,
            "the working area at the end of the game room",
            "Ok 312",
        ),
        // Fourteen equally likely rooms of the south side, cut at twelve.
        (
            spine,
            200.0,
            "the conference room at the west end of the south side, right by the west wing",
            "Ok 101",
        ),
        // The north row is equally far north of the hallway, and "first" says no end to count
        // along it from: a question, whose best guess is the same at any angle.
        (
            spine,
            200.0,
            "first room on the north side of the hall",
            "Ambiguous 201",
        ),
        // The main entrance's centre is level with the lobby's: not between it and a lab.
        (
            spine,
            0.0,
            "the lab on the south side of the hallway, between the lobby and the electronics lab",
            "Ok 111",
        ),
    ];
    for &(m, deg, phrase, want) in cases {
        let a = m.engine.ground(phrase).expect("parses");
        let (status, goal, ..) = answer(&a);
        assert_eq!(
            format!("{status} {}", goal.unwrap_or_default()),
            want,
            "{phrase}"
        );
        let turned = engine_of(rotated(m.raw.clone(), deg, 12.3, -4.5));
        let b = turned.ground(phrase).expect("parses");
        assert_eq!(answer(&a), answer(&b), "{phrase:?} turned {deg}");
    }
}

/// A north written as a negative angle (-270) is the same north as 90: found by the rotation
/// property above, whose negative quarter turns once gave "north of the kitchen" another answer.
#[test]
fn a_negative_north_is_the_same_north() {
    let mut raw = office_raw();
    raw.north = -270.0;
    let turned = engine_of(raw);
    for p in [
        "the meeting room north of the kitchen",
        "north of the kitchen",
        "the north exit",
    ] {
        let a = office().ground(p).unwrap();
        let b = turned.ground(p).unwrap();
        assert_eq!(answer(&a), answer(&b), "{p}");
    }
}

/// An L-shaped room (the centroid close to the inner corner, so the goal comes from the scan
/// lines) with a notch that makes it asymmetric, turned by `deg` about the origin.
fn l_room(deg: f64, long: f64) -> Vec<beliefnav_engine::map::geometry::P2> {
    use beliefnav_engine::map::geometry::P2;
    let (s, c) = deg.to_radians().sin_cos();
    [
        (0.0, 0.0),
        (long, 0.0),
        (long, 2.0),
        (2.5, 2.0),
        (2.5, 7.0),
        (1.0, 7.0),
        (1.0, 6.0),
        (0.0, 6.0),
    ]
    .iter()
    .map(|&(x, y)| P2::new(c * x - s * y, s * x + c * y))
    .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Goal points turn with the map: the scan lines are the shape's own principal axes.
    #[test]
    fn goal_points_turn_with_the_map(deg in 0.0f64..360.0, long in 6.0f64..14.0, which in 0usize..3) {
        use beliefnav_engine::map::geometry::{interior_point, Shape, P2};
        let turn = |deg: f64, p: &P2| {
            let (s, c) = deg.to_radians().sin_cos();
            P2::new(c * p.x - s * p.y, s * p.x + c * p.y)
        };
        // An asymmetric L, a symmetric U (centroid in its notch) and a 2 m corridor (centroid
        // exactly as clear as the cutoff): the last two have no lopsided end.
        let outer: Vec<P2> = match which {
            0 => l_room(0.0, long),
            1 => [(0.0, 0.0), (long, 0.0), (long, 6.0), (long - 2.0, 6.0), (long - 2.0, 2.0),
                  (2.0, 2.0), (2.0, 6.0), (0.0, 6.0)]
                .iter().map(|&(x, y)| P2::new(x, y)).collect(),
            _ => [(0.0, 0.0), (4.0 * long, 0.0), (4.0 * long, 2.0), (0.0, 2.0)]
                .iter().map(|&(x, y)| P2::new(x, y)).collect(),
        };
        let shape = |deg: f64| vec![Shape { outer: outer.iter().map(|p| turn(deg, p)).collect(), holes: vec![] }];
        let centroid = |sh: &[Shape]| sh[0].centroid().unwrap().1;
        let north = |deg: f64| turn(deg, &P2::new(0.0, 1.0)).coords;
        let flat = shape(0.0);
        let turned = shape(deg);
        let g0 = interior_point(&flat, &centroid(&flat), &north(0.0)).unwrap();
        let g1 = interior_point(&turned, &centroid(&turned), &north(deg)).unwrap();
        let want = turn(deg, &g0);
        prop_assert!((g1 - want).norm() < 1e-6, "{which} at {deg} deg, long {long}: {g1} vs {want} (flat {g0})");
        prop_assert!(turned[0].contains(&g1));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]
    /// Goal points and door points of the shipped maps turn with them: walking distances (and
    /// so superlatives) are measured between them.
    #[test]
    fn goal_and_door_points_of_the_shipped_maps_turn_with_them(
        deg in 0.0f64..360.0,
        cx in -100.0f64..100.0,
        cy in -100.0f64..100.0,
    ) {
        let (s, c) = deg.to_radians().sin_cos();
        let turn = |p: &beliefnav_engine::map::geometry::P2| {
            let (dx, dy) = (p.x - cx, p.y - cy);
            beliefnav_engine::map::geometry::P2::new(cx + c * dx - s * dy, cy + s * dx + c * dy)
        };
        for m in shipped() {
            let a = &m.engine.map;
            let b = Map::from_raw(rotated(m.raw.clone(), deg, cx, cy), &crate::common::rules().file.map).unwrap();
            for (x, y) in a.areas.iter().zip(&b.areas) {
                prop_assert!((turn(&x.goal) - y.goal).norm() < 1e-6, "goal of {} at {deg}", x.id);
            }
            prop_assert_eq!(a.doors.len(), b.doors.len());
            for (x, y) in a.doors.iter().zip(&b.doors) {
                prop_assert!((turn(&x.point) - y.point).norm() < 1e-6,
                    "door {}-{} at {deg}", a.areas[x.a].id, a.areas[x.b].id);
            }
        }
    }
}
