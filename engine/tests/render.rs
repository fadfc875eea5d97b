//! The SVG heatmap: one shape per area of the goal's level, the goal marked, the plan drawn,
//! and the strongest fill on the goal.

use beliefnav_engine::{map::Map, plan::Planner, render, rules::Rules, Engine};

#[test]
fn svg_shows_every_area_the_goal_and_the_plan() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = Rules::load(format!("{root}/rules/default.ron").as_ref()).unwrap();
    let map = Map::load(format!("{root}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    let engine = Engine::new(map, rules);
    let mut g = engine
        .ground("the printer to the west of the golden gate meeting room")
        .unwrap();
    g.plan = engine.plan(&g, Some("lobby"), Planner::Shortest).unwrap();
    let svg = render::svg(&engine.map, Some(&g), 800.0);
    assert!(svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<path ").count(), engine.map.len());
    assert_eq!(svg.matches("<polyline ").count(), 1);
    assert!(
        svg.contains("<title>goal printer p-1</title>"),
        "goal marker"
    );
    // The goal holds the most mass, so it has the reddest fill.
    let goal_line = svg
        .lines()
        .find(|l| l.contains("<title>printer p-1 p="))
        .unwrap();
    assert!(goal_line.contains("fill=\"rgb(255,55,40)\""), "{goal_line}");
    let bare = render::svg(&engine.map, None, 800.0);
    assert_eq!(bare.matches("<polyline ").count(), 0);
    assert!(!bare.contains("<circle"));
}
