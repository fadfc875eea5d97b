//! Frames of reference (engine/src/relations/): the robot's, measured from its point and
//! heading, and the landmark's own facing; every directional step names its frame.

use crate::common;
use beliefnav_engine::result::StepKind;
use beliefnav_engine::Pose;
use common::{engine, engine_of, goal, note, raw_map, rect};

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
            let g = e
                .ground(beliefnav_engine::Query::new("the room on your left").at_opt(at))
                .unwrap();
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
        .ground(
            beliefnav_engine::Query::new("the open workspace in front of you").at_opt(at(180.0)),
        )
        .unwrap();
    assert_eq!(goal(&ahead), "WW", "{:?}", ahead.top);
    let behind = e
        .ground(beliefnav_engine::Query::new("the open workspace behind you").at_opt(at(0.0)))
        .unwrap();
    assert_eq!(goal(&behind), "WW", "{:?}", behind.top);
    // A pose outside every area is reported, not guessed: with no start area given it cannot
    // be the start, and with one it is still no frame for "on your left".
    let lost = Pose {
        x: 500.0,
        y: 500.0,
        heading_deg: 0.0,
    };
    let err = e
        .ground(beliefnav_engine::Query::new("the room on your left").at(lost))
        .unwrap_err();
    assert!(
        matches!(err, beliefnav_engine::GroundError::Outside { .. }),
        "{err:?}"
    );
    let out = e
        .ground(
            beliefnav_engine::Query::new("the room on your left")
                .from("WW")
                .at(lost),
        )
        .unwrap();
    assert!(
        out.ignored
            .iter()
            .any(|i| i.reason.contains("outside every area")),
        "{:?}",
        out.ignored
    );
}

#[test]
fn left_and_right_of_a_landmark_are_as_you_face_its_door() {
    // Spine's print station 213 opens south onto the main hallway: facing it you look north, so
    // its left is the room west of it (212) and its right the room east of it (214).
    let e = engine("maps/spine.geojson");
    for (phrase, want) in [
        ("the room left of the printer as you face it", "212"),
        ("the room to the left of the print station", "212"),
        ("the room to the right of the print station", "214"),
        // Lab 112 is in the south row and opens north: facing it you look south.
        ("the room left of 112 as you face it", "113"),
        ("the room on the right side of 112", "111"),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        let n = note(&g, "landmark_frame");
        assert!(n.starts_with("frame: landmark"), "{phrase}: {n}");
        assert!(n.contains("opens onto hallway main hallway (H1)"), "{n}");
    }
    // The facing hint is read as part of the relation, not as a relation of its own.
    let g = e
        .ground("the room left of the printer as you face it")
        .unwrap();
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
    let rule = &g
        .trace
        .iter()
        .find(|t| t.chain.rule.starts_with("landmark_frame"))
        .unwrap()
        .chain
        .rule;
    assert!(rule.contains("facing_hints[\"as you face it\"]"), "{rule}");
}

#[test]
fn every_directional_step_names_its_frame() {
    let e = engine("maps/spine.geojson");
    let g = e.ground("the lab east of the lobby").unwrap();
    let step = g
        .trace
        .iter()
        .find(|t| t.chain.kind == StepKind::Directional)
        .unwrap();
    assert_eq!(step.note.as_deref(), Some("frame: map"), "{:?}", step);
}

/// A hall with a free-standing kiosk (no door, no shared wall) and a bench on each side of it.
fn kiosk_hall() -> beliefnav_engine::Engine {
    let rect = |id: &str, sub: &str, x0: f64, y0: f64, x1: f64, y1: f64| {
        let mut a = rect(id, "room", x0, y0, x1, y1);
        a.subcategory = Some(sub.into());
        a
    };
    engine_of(raw_map(
        "hall",
        vec![
            rect("hall", "hall", 0.0, 0.0, 20.0, 20.0),
            rect("kiosk", "kiosk", 9.0, 9.0, 11.0, 11.0),
            rect("bench-w", "bench", 5.0, 9.0, 6.0, 11.0),
            rect("bench-e", "bench", 14.0, 9.0, 15.0, 11.0),
        ],
    ))
}

#[test]
fn a_landmark_without_a_door_is_seen_from_the_robot_or_reported() {
    let e = kiosk_hall();
    let phrase = "the bench left of the kiosk";
    // No door and no pose: the frame is unknown, and the answer says so.
    let g = e.ground(phrase).unwrap();
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("frame: unknown") && i.reason.contains("--at")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, beliefnav_engine::result::Status::Ok);
    // Seen from the robot: from the south its left is west, from the north east.
    for (y, heading, want) in [(2.0, 90.0, "bench-w"), (18.0, 270.0, "bench-e")] {
        let at = Some(Pose {
            x: 10.0,
            y,
            heading_deg: heading,
        });
        let g = e
            .ground(beliefnav_engine::Query::new(phrase).at_opt(at))
            .unwrap();
        assert_eq!(goal(&g), want, "from y {y}: {:?}", g.top);
        assert!(
            note(&g, "landmark_frame").starts_with("frame: robot"),
            "{:?}",
            g.trace
        );
    }
}

#[test]
fn to_the_right_with_no_landmark_is_the_robots_right() {
    let e = engine("maps/spine.geojson");
    let h1 = e.map.index_of("H1").unwrap();
    let y = (e.map.areas[h1].lo.y + e.map.areas[h1].hi.y) / 2.0;
    // Facing east in the hallway: the right is the south row, the left the north row.
    let at = Some(Pose {
        x: -20.0,
        y,
        heading_deg: 0.0,
    });
    for (phrase, south) in [
        ("the room to the right", true),
        ("the office on the right", true),
        ("the room on the left", false),
        ("the office to the left", false),
    ] {
        let g = e
            .ground(beliefnav_engine::Query::new(phrase).at_opt(at))
            .unwrap();
        let id = goal(&g);
        let a = &e.map.areas[e.map.index_of(&id).unwrap()];
        assert_eq!(a.centroid.y < y, south, "{phrase}: {id}");
        assert!(
            note(&g, "egocentric").starts_with("frame: robot"),
            "{phrase}"
        );
    }
    // "to the right of X" is still X's own frame.
    let g = e
        .ground(
            beliefnav_engine::Query::new("the phone booth to the right of the kitchen").at_opt(at),
        )
        .unwrap();
    assert!(
        g.chain.iter().any(|c| c.rule.starts_with("landmark_frame")),
        "{:?}",
        g.chain
    );
    // Without the robot's pose the side is unknown: asked for, not guessed.
    let g = e.ground("the room to the right").unwrap();
    assert!(
        g.ignored.iter().any(|i| i.reason.contains("--at")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, beliefnav_engine::result::Status::Ok);
}
