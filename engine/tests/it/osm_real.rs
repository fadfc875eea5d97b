//! Real OpenStreetMap indoor maps as mapped in the wild (maps/berlin-hbf.osm, a railway station;
//! maps/tud-apb.osm, a university building): tag kinds, levels, entrances, doors, and commands
//! their visitors would give.

use beliefnav_engine::map::osm::load_osm_with_warnings;
use beliefnav_engine::map::Map;
use beliefnav_engine::plan::Planner;
use beliefnav_engine::result::Status;
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine(map: &str) -> Engine {
    let rules = crate::common::rules();
    let map = Map::load(format!("{ROOT}/maps/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn goal(e: &Engine, phrase: &str) -> String {
    let g = e.ground(phrase).unwrap();
    g.goal.map(|g| g.id).unwrap_or_default()
}

fn area<'a>(e: &'a Engine, id: &str) -> &'a beliefnav_engine::map::Area {
    &e.map.areas[e.map.require(id, "test").unwrap()]
}

#[test]
fn berlin_hbf_shops_are_kinds_people_name() {
    let e = engine("berlin-hbf.osm");
    let rossmann = area(&e, "Rossmann");
    assert_eq!(rossmann.subcategory.as_deref(), Some("drugstore"));
    assert_eq!(rossmann.level.as_deref(), Some("-1"));
    assert!(rossmann.aliases.iter().any(|a| a == "chemist"));
    let europcar = area(&e, "Europcar");
    assert!(
        europcar.aliases.iter().any(|a| a == "car hire"),
        "{europcar:?}"
    );
    // The second "Kamps" is on level -1: same name, its own id.
    assert_eq!(area(&e, "Kamps@-1").level.as_deref(), Some("-1"));
    // The pharmacy (`indoor=yes`, loaded since issue 25) is a "drugstore" too in the tag
    // table's words: the answer asks between the two rather than pick one.
    let g = e.ground("the drugstore").unwrap();
    assert_eq!(g.status, Status::Ambiguous);
    assert!(g.options.iter().any(|o| o == "Rossmann"), "{:?}", g.options);
    for (phrase, want) in [
        ("the optician", "KRASS Optik"),
        ("the toilets", "rail&fresh"),
        ("the Europaplatz entrance", "Eingang Europaplatz"),
        ("the bakery next to Starbucks", "Le Crobag"),
        ("the car rental between Europcar and Hertz", "SIXT"),
        ("the kebab shop", "Fatih Servet Döner"),
    ] {
        assert_eq!(goal(&e, phrase), want, "{phrase}");
    }
}

#[test]
fn berlin_hbf_entrances_are_landmarks_with_doors() {
    let e = engine("berlin-hbf.osm");
    let g = e.ground("the main entrance").unwrap();
    // Three main entrances (two named): the answer is one of them, and says it is unsure.
    assert_eq!(g.status, Status::Ambiguous);
    let main = |id: &str| area(&e, id).subcategory.as_deref() == Some("main entrance");
    assert!(g.top.iter().take(3).all(|t| main(&t.id)), "{:?}", g.top);
    let i = e.map.require("Eingang Washingtonplatz", "test").unwrap();
    let a = &e.map.areas[i];
    assert_eq!(
        (
            a.category.as_str(),
            a.subcategory.as_deref(),
            a.level.as_deref()
        ),
        ("exit", Some("main entrance"), Some("0"))
    );
    assert!(
        a.size < 5.0,
        "an entrance is a small area, not {} m²",
        a.size
    );
    assert!(e.map.doors.iter().any(|d| d.a == i || d.b == i));
}

#[test]
fn berlin_hbf_areas_on_several_levels_are_placed_on_each() {
    let (raw, _) = load_osm_with_warnings(format!("{ROOT}/maps/berlin-hbf.osm").as_ref()).unwrap();
    let levels: std::collections::BTreeSet<&str> = raw
        .areas
        .iter()
        .filter_map(|a| a.level.as_deref())
        .collect();
    for l in ["-1", "0", "1"] {
        assert!(levels.contains(l), "no level {l}: {levels:?}");
    }
    assert!(
        raw.areas
            .iter()
            .all(|a| a.level.as_deref().is_none_or(|l| !l.contains(';'))),
        "every area is on one level"
    );
    let e = engine("berlin-hbf.osm");
    // Shops are planned to from Rossmann. This used to check only that planning returned
    // without an error, which a missing path passes: in fact the station's data joins
    // Rossmann's level to few others (32 of 45 shops are cut off, before issue 25 too). So:
    // every plan found is sound, and every shop without one is an answer that says why.
    let from = e.map.require("Rossmann", "test").unwrap();
    let shops: Vec<usize> = (0..e.map.len())
        .filter(|&i| e.map.areas[i].category == "shop")
        .collect();
    let mut cut_off = Vec::new();
    for &to in &shops {
        let id = &e.map.areas[to].id;
        match e.plan_between(from, to, Planner::Shortest) {
            Some(plan) => {
                assert_eq!(plan.areas.last(), Some(id));
                assert!(
                    plan.length.is_finite() && plan.length >= 0.0,
                    "{id}: {}",
                    plan.length
                );
                assert!(e.no_plan_reason(Some(from), id).is_none(), "{id}");
            }
            None => {
                let why = e.no_plan_reason(Some(from), id);
                assert!(why.is_some_and(|w| w.contains("no door path")), "{id}");
                cut_off.push(id.clone());
            }
        }
    }
    assert!(
        shops.len() > 20 && shops.len() - cut_off.len() >= 10,
        "{} of {} shops cut off: {cut_off:?}",
        cut_off.len(),
        shops.len()
    );
}

#[test]
fn apb_stairs_and_lifts_span_their_level_ranges_and_join_them() {
    let e = engine("tud-apb.osm");
    // `level=-1-3`: one area per level, -1 to 3.
    for l in ["-1", "0", "1", "2", "3"] {
        let s = area(&e, &format!("TR01@{l}"));
        assert_eq!(
            (s.category.as_str(), s.level.as_deref()),
            ("stairs", Some(l))
        );
    }
    let cross = e
        .map
        .doors
        .iter()
        .filter(|d| e.map.areas[d.a].level != e.map.areas[d.b].level)
        .count();
    assert!(cross >= 4, "stairs copies join the levels ({cross} links)");
    // Door nodes shared by a room and a corridor join them.
    let doors = e.map.doors.iter().filter(|d| d.cost == 0.0).count();
    assert!(doors > 300, "{doors} doors from 502 door nodes");
    let ladies = area(&e, "3058");
    assert_eq!(ladies.subcategory.as_deref(), Some("restroom"));
    assert!(ladies.aliases.iter().any(|a| a == "ladies"));
}

#[test]
fn apb_plans_between_floors() {
    let e = engine("tud-apb.osm");
    let g = e
        .ground(beliefnav_engine::Query::new("room 3058").from("E004"))
        .unwrap();
    assert_eq!(g.goal.as_ref().map(|g| g.id.as_str()), Some("3058"));
    let plan = e
        .plan(&g, Some("E004"), Planner::Shortest)
        .unwrap()
        .expect("a path up the stairs");
    let levels: std::collections::BTreeSet<_> = plan
        .areas
        .iter()
        .map(|id| area(&e, id).level.clone())
        .collect();
    assert!(levels.len() >= 2, "{:?}", plan.areas);
}

/// Entrance squares sit just outside the outline they open into: `check` finds no overlap
/// between an exit and its room on either real map.
#[test]
fn entrance_areas_do_not_overlap_what_they_open_into() {
    use beliefnav_engine::check::{check_map_file, known_categories};
    use beliefnav_engine::rules::MapParams;
    for map in ["maps/berlin-hbf.osm", "maps/tud-apb.osm"] {
        let report = check_map_file(
            format!("{ROOT}/{map}").as_ref(),
            None,
            &MapParams::default(),
            &known_categories(None),
        );
        let overlaps: Vec<&str> = report
            .findings
            .iter()
            .filter(|f| f.code.ends_with("overlap"))
            .map(|f| f.message.as_str())
            .collect();
        assert!(overlaps.is_empty(), "{map}: {overlaps:?}");
        assert!(!report.has_errors(), "{map}");
    }
}
