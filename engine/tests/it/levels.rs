//! Multi-level maps: stairs and elevators whose footprints overlap join their levels.

use beliefnav_engine::{map::Map, plan::Planner, Engine};

#[test]
fn plans_cross_levels_through_stairs_on_the_real_imdf_venue() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = crate::common::rules();
    let map = Map::load(
        format!("{root}/maps/polymap-imdf").as_ref(),
        &rules.file.map,
    )
    .unwrap();
    let links = map
        .doors
        .iter()
        .filter(|d| map.areas[d.a].level != map.areas[d.b].level)
        .count();
    assert!(links > 0, "no door joins two levels");
    assert!(map
        .doors
        .iter()
        .filter(|d| d.cost > 0.0)
        .all(|d| map.areas[d.a].level != map.areas[d.b].level));
    let engine = Engine::new(map, rules);
    let level = |id: &str| {
        engine.map.areas[engine.map.index_of(id).unwrap()]
            .level
            .clone()
            .unwrap()
    };
    // Room 101 on the first floor of building 3; "room 205" is on another floor.
    let start = engine
        .map
        .areas
        .iter()
        .find(|a| {
            a.aliases.iter().any(|x| x == "101")
                && a.level.as_deref() == Some("Academic building №3:1")
        })
        .unwrap()
        .id
        .clone();
    let g = engine
        .ground(beliefnav_engine::Query::new("room 205").from(&start))
        .unwrap();
    let goal = g.goal.clone().unwrap().id;
    assert_ne!(
        level(&goal),
        level(&start),
        "the goal should be on another floor"
    );
    let plan = engine
        .plan(&g, Some(&start), Planner::Shortest)
        .unwrap()
        .expect("a path through the stairs");
    let levels: std::collections::BTreeSet<String> = plan.areas.iter().map(|a| level(a)).collect();
    assert!(
        levels.len() >= 2,
        "the plan stays on one level: {:?}",
        plan.areas
    );
    assert!(plan.length.is_finite() && plan.length > 0.0);
}
