//! Goal poses (engine/src/pose.rs): heading from the plan's last door, the fallbacks without a
//! plan or a door, the map-to-robot transform, and lon/lat on georeferenced maps.

use beliefnav_engine::map::{Map, RawArea, RawMap};
use beliefnav_engine::plan::Planner;
use beliefnav_engine::pose::{self, Frame, Heading, Transform};
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rect(id: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> RawArea {
    RawArea::new(id, "room", vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

/// A corridor along y = 0..2 and a room north of its east end, joined by one door; a lone room
/// far away with no door.
fn map(georef: Option<(f64, f64)>) -> Map {
    let raw = RawMap {
        robot_frame: None,
        name: "t".into(),
        north: 90.0,
        georef,
        start: Some("c".into()),
        areas: vec![
            rect("c", 0.0, 0.0, 20.0, 2.0),
            rect("r", 14.0, 2.0, 20.0, 8.0),
            rect("lone", 50.0, 50.0, 54.0, 54.0),
        ],
        doors: vec![("c".into(), "r".into())],
    };
    Map::from_raw(raw, &crate::common::rules().file.map).expect("valid map")
}

fn yaw(p: &pose::Pose) -> f64 {
    2.0 * p.orientation.z.atan2(p.orientation.w)
}

#[test]
fn faces_from_the_plan_door_to_the_goal() {
    let m = map(None);
    let engine = Engine::new(m, crate::common::rules());
    let (c, r) = (
        engine.map.index_of("c").unwrap(),
        engine.map.index_of("r").unwrap(),
    );
    let plan = engine
        .plan_between(c, r, Planner::Shortest)
        .expect("a path");
    let p = pose::area_pose(&engine.map, r, Some(&plan), &Frame::default());
    assert_eq!(p.heading, Heading::PlanDoor);
    let door = plan.waypoints[plan.waypoints.len() - 2];
    let want = (p.map[1] - door[1]).atan2(p.map[0] - door[0]);
    assert!(
        (yaw(&p.pose) - want).abs() < 1e-6,
        "{} vs {want}",
        yaw(&p.pose)
    );
    assert!(
        want > 0.0,
        "the room is north of the corridor: the robot faces north-ish"
    );
    assert_eq!(p.waypoints.len(), plan.waypoints.len());
    assert_eq!(
        p.waypoints.last().unwrap().pose,
        p.pose,
        "the last waypoint is the goal"
    );
    assert!(p.wgs84.is_none());
}

#[test]
fn without_a_plan_the_nearest_door_then_plus_x() {
    let m = map(None);
    let r = m.index_of("r").unwrap();
    let p = pose::area_pose(&m, r, None, &Frame::default());
    assert_eq!(p.heading, Heading::NearestDoor);
    assert!(p.waypoints.is_empty());
    let lone = m.index_of("lone").unwrap();
    let frame = Frame {
        frame_id: "odom".into(),
        transform: Transform::parse("0,0,30").unwrap(),
    };
    let p = pose::area_pose(&m, lone, None, &frame);
    assert_eq!(p.heading, Heading::None);
    assert!(yaw(&p.pose).abs() < 1e-9, "faces the robot frame's +x");
    assert_eq!(p.pose.frame_id, "odom");
}

#[test]
fn transform_moves_position_and_turns_yaw() {
    let m = map(None);
    let r = m.index_of("r").unwrap();
    let plain = pose::area_pose(&m, r, None, &Frame::default());
    let t = Transform::parse("100,-50,90,2").unwrap();
    let frame = Frame {
        frame_id: "map".into(),
        transform: t,
    };
    let moved = pose::area_pose(&m, r, None, &frame);
    let (x, y) = (plain.map[0], plain.map[1]);
    assert!((moved.pose.position.x - (100.0 - 2.0 * y)).abs() < 1e-3);
    assert!((moved.pose.position.y - (-50.0 + 2.0 * x)).abs() < 1e-3);
    let turned = yaw(&moved.pose) - yaw(&plain.pose);
    let turned = turned.sin().atan2(turned.cos());
    assert!(
        (turned - std::f64::consts::FRAC_PI_2).abs() < 1e-6,
        "{turned}"
    );
    assert!((moved.yaw_deg - yaw(&moved.pose).to_degrees()).abs() < 1e-2);
}

#[test]
fn georeferenced_maps_give_lon_lat() {
    let m = map(Some((-71.09, 42.36)));
    let r = m.index_of("r").unwrap();
    let p = pose::area_pose(&m, r, None, &Frame::default());
    let [lon, lat] = p.wgs84.expect("lon/lat");
    // ~17 m east and ~5 m north of the origin.
    assert!(lon > -71.09 && lon < -71.0897, "{lon}");
    assert!(lat > 42.36 && lat < 42.36006, "{lat}");
    let spine = Map::load(
        format!("{ROOT}/maps/spine.geojson").as_ref(),
        &crate::common::rules().file.map,
    )
    .expect("spine loads");
    let geo = spine.georef.expect("GeoJSON maps are georeferenced");
    let (lon, lat) = geo.unproject(spine.areas[0].centroid.x, spine.areas[0].centroid.y);
    assert!(
        (lon + 71.09).abs() < 0.01 && (lat - 42.36).abs() < 0.01,
        "{lon}, {lat}"
    );
}

#[test]
fn transform_files_load_and_point_at_errors() {
    let dir = tempfile::tempdir().unwrap();
    let ron = dir.path().join("t.ron");
    std::fs::write(&ron, "(translation: (1.5, -2.0), rotation_deg: 90.0)").unwrap();
    let t = Transform::load(&ron).expect("RON loads");
    assert_eq!(
        (t.translation, t.rotation_deg, t.scale),
        ((1.5, -2.0), 90.0, 1.0)
    );
    let json = dir.path().join("t.json");
    std::fs::write(&json, r#"{"translation": [3, 4], "scale": 0.5}"#).unwrap();
    let t = Transform::load(&json).expect("JSON loads");
    assert_eq!((t.translation, t.scale), ((3.0, 4.0), 0.5));
    std::fs::write(&ron, "(translation: (1.5, -2.0),\n rotaton_deg: 90.0)").unwrap();
    let e = format!("{:?}", Transform::load(&ron).expect_err("typo"));
    assert!(e.contains("rotaton_deg") && e.contains("2:"), "{e}");
    std::fs::write(&json, r#"{"scale": -1}"#).unwrap();
    let e = Transform::load(&json)
        .expect_err("negative scale")
        .to_string();
    assert!(e.contains("greater than 0"), "{e}");
}

#[test]
fn a_geojson_map_carries_its_robot_frame_as_a_foreign_member() {
    let rules = crate::common::rules();
    let text = std::fs::read_to_string(format!("{ROOT}/maps/spine.geojson")).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("spine.geojson");
    doc["robot_frame"] = serde_json::json!({"translation": [3.0, -2.0], "rotation_deg": 180.0});
    std::fs::write(&path, doc.to_string()).unwrap();
    let map = Map::load(&path, &rules.file.map).unwrap();
    let t = map.robot_frame.expect("a robot frame");
    assert_eq!(
        (t.translation, t.rotation_deg, t.scale),
        ((3.0, -2.0), 180.0, 1.0)
    );
    doc["robot_frame"] = serde_json::json!({"translation": [3.0, -2.0], "rotate": 1.0});
    std::fs::write(&path, doc.to_string()).unwrap();
    let err = Map::load(&path, &rules.file.map)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("robot_frame") && err.contains("rotate"),
        "{err}"
    );
}

#[test]
fn a_door_asked_for_is_the_goal_and_the_robot_faces_into_the_area() {
    let engine = Engine::new(map(None), crate::common::rules());
    let (c, r) = (
        engine.map.index_of("c").unwrap(),
        engine.map.index_of("r").unwrap(),
    );
    let full = engine.plan_between(c, r, Planner::Shortest).unwrap();
    let door = full.waypoints[full.waypoints.len() - 2];
    let mut g = engine.ground("the door of r").unwrap();
    let goal = g.goal.clone().unwrap();
    assert_eq!(goal.id, "r");
    assert!(goal.door);
    assert_eq!(goal.point, door, "the goal point is the door into r");
    g.plan = engine.plan(&g, None, Planner::Shortest).unwrap();
    let plan = g.plan.clone().unwrap();
    assert_eq!(
        plan.waypoints.last(),
        Some(&door),
        "the plan ends at the door"
    );
    assert!(plan.length < full.length);
    let p = pose::goal_pose(&engine.map, &g, &Frame::default()).unwrap();
    assert_eq!(p.heading, Heading::IntoArea);
    assert_eq!(p.map, door);
    // r lies north of the door: the robot faces north into it.
    assert!(
        (yaw(&p.pose) - std::f64::consts::FRAC_PI_2).abs() < 0.3,
        "{}",
        yaw(&p.pose)
    );
    // The area itself keeps its interior point.
    let g = engine.ground("r").unwrap();
    assert!(!g.goal.as_ref().unwrap().door);
    assert_ne!(g.goal.unwrap().point, door);
    // An area with no door: its interior point, and no door claimed.
    let g = engine.ground("the door of lone").unwrap();
    assert!(!g.goal.unwrap().door);
}
