//! Frames of reference (engine/src/relations/): the robot's, measured from its point and
//! heading, and the landmark's own facing; every directional step names its frame.

use beliefnav_engine::result::{Grounding, StepKind};
use beliefnav_engine::{map::Map, rules::Rules, Engine, Pose};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine(map: &str) -> Engine {
    let rules = Rules::load(format!("{ROOT}/rules/default.ron").as_ref()).unwrap();
    let map = Map::load(format!("{ROOT}/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn goal(g: &Grounding) -> String {
    g.goal.as_ref().map(|g| g.id.clone()).unwrap_or_default()
}

fn note(g: &Grounding, rule: &str) -> String {
    g.trace
        .iter()
        .find(|t| t.chain.rule.starts_with(rule))
        .and_then(|t| t.note.clone())
        .unwrap_or_default()
}

#[test]
fn on_your_left_is_the_room_beside_the_robot_in_a_long_corridor() {
    // Spine's main hallway H1 runs 80 m east-west with a row of rooms on each side.
    let e = engine("maps/spine.geojson");
    let h1 = e.map.index_of("H1").unwrap();
    let y = (e.map.areas[h1].lo.y + e.map.areas[h1].hi.y) / 2.0;
    for (heading, north_row) in [(0.0, true), (180.0, false)] {
        for x in [-31.0, -20.0, 20.0] {
            let at = Some(Pose {
                x,
                y,
                heading_deg: heading,
            });
            let g = e.ground_at("the room on your left", None, at).unwrap();
            let id = goal(&g);
            let a = &e.map.areas[e.map.index_of(&id).unwrap()];
            assert!(
                a.lo.x <= x && x <= a.hi.x,
                "at x {x} facing {heading}: {id} spans {:.1}..{:.1}, not beside the robot",
                a.lo.x,
                a.hi.x
            );
            assert_eq!(
                a.centroid.y > y,
                north_row,
                "at x {x} facing {heading}: {id}"
            );
            let n = note(&g, "egocentric");
            assert!(n.starts_with("frame: robot, in H1"), "{n}");
            assert!(n.contains("robot's position"), "{n}");
        }
    }
}

#[test]
fn behind_you_and_in_front_of_you_follow_the_heading() {
    let e = engine("maps/spine.geojson");
    // Standing in H1 near its west end, facing west: the west wing is ahead, not behind.
    let at = |heading_deg| {
        Some(Pose {
            x: -38.0,
            y: 1.5,
            heading_deg,
        })
    };
    let ahead = e
        .ground_at("the open workspace in front of you", None, at(180.0))
        .unwrap();
    assert_eq!(goal(&ahead), "WW", "{:?}", ahead.top);
    let behind = e
        .ground_at("the open workspace behind you", None, at(0.0))
        .unwrap();
    assert_eq!(goal(&behind), "WW", "{:?}", behind.top);
    // A pose outside every area is reported, not guessed.
    let out = e
        .ground_at(
            "the room on your left",
            None,
            Some(Pose {
                x: 500.0,
                y: 500.0,
                heading_deg: 0.0,
            }),
        )
        .unwrap();
    assert!(
        out.ignored
            .iter()
            .any(|i| i.reason.contains("outside every area")),
        "{:?}",
        out.ignored
    );
    let _ = StepKind::Directional;
}
