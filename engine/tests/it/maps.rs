#![allow(clippy::result_large_err)] // helpers return MapError, which carries the file text for miette
//! Map loading and validation: RON syntax errors with line:col, invalid polygons, ids and doors,
//! interior goal points, adjacency inferred from shared walls, GeoJSON dispatch by extension.

use beliefnav_engine::map::geometry::P2;
use beliefnav_engine::map::{parse_ron, Map, MapError, RawArea, RawMap};
use beliefnav_engine::rules::MapParams;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<(f64, f64)> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

fn raw(areas: Vec<RawArea>, doors: &[(&str, &str)]) -> RawMap {
    RawMap {
        robot_frame: None,
        name: "test".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas,
        doors: doors
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
    }
}

fn build(r: RawMap) -> Result<Map, MapError> {
    Map::from_raw(r, &MapParams::default())
}

fn one(polygon: Vec<(f64, f64)>) -> Result<Map, MapError> {
    build(raw(vec![RawArea::new("bad-room", "room", polygon)], &[]))
}

/// The message and help of an `Invalid` error, as a user reads them.
fn invalid(r: Result<Map, MapError>) -> String {
    match r {
        Err(MapError::Invalid { message, help }) => {
            let help = help.expect("an invalid map error comes with a help");
            format!("{message}\nhelp: {help}")
        }
        Err(e) => panic!("expected MapError::Invalid, got {e:?}"),
        Ok(m) => panic!("map with {} areas loaded but should not", m.len()),
    }
}

#[test]
fn office_map_loads() {
    let rules = crate::common::rules();
    let m = Map::load(format!("{ROOT}/maps/office.ron").as_ref(), &rules.file.map)
        .expect("office.ron loads");
    assert!(m.len() >= 70, "only {} areas", m.len());
    assert!(!m.doors_inferred, "office.ron lists its doors");
    assert_eq!(m.start.map(|s| m.areas[s].id.as_str()), Some("lobby"));
    for (i, a) in m.areas.iter().enumerate() {
        assert!(
            a.size > 0.0 && a.size.is_finite(),
            "{}: size {}",
            a.id,
            a.size
        );
        assert!(m.contains(i, &a.goal), "{}: goal point outside", a.id);
        assert!(
            m.doors.iter().any(|d| d.a == i || d.b == i),
            "{} has no door",
            a.id
        );
    }
    let i = m.index_of("124").unwrap();
    assert!(
        (m.areas[i].size - 60.0).abs() < 1e-9,
        "room 124 is 6 m x 10 m"
    );
    assert_eq!(m.areas[i].label(), "meeting room yosemite (124)");
}

#[test]
fn malformed_ron_is_a_syntax_error_with_line_and_column() {
    let text = "(\n    name: \"broken\",\n    areas: [\n        (id: \"a\" category: \"room\", polygon: []),\n    ],\n)\n";
    match parse_ron(text, "broken.ron") {
        Err(MapError::Syntax {
            message,
            format,
            help,
            span,
            ..
        }) => {
            assert_eq!(format, "RON");
            assert!(
                message.contains("(at 4:"),
                "no line:col of line 4 in {message:?}"
            );
            assert!(help.is_some());
            let at = span.expect("a span into the file").offset();
            let line = text[..at].matches('\n').count() + 1;
            assert_eq!(line, 4, "the span points at line {line}");
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn unknown_field_in_ron_is_a_syntax_error() {
    let text = "(name: \"x\", areas: [(id: \"a\", category: \"room\", polygn: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)])])";
    let e = parse_ron(text, "x.ron").expect_err("`polygn` is not a field");
    let shown = e.to_string();
    assert!(matches!(e, MapError::Syntax { .. }), "{e:?}");
    assert!(
        shown.contains("polygn") && shown.contains("(at 1:"),
        "{shown}"
    );
}

#[test]
fn unknown_extension_is_a_format_error() {
    let e = Map::load("maps/office.txt".as_ref(), &MapParams::default())
        .err()
        .expect("`.txt` is not a map format");
    assert!(matches!(e, MapError::Format { .. }), "{e:?}");
}

#[test]
fn missing_file_is_an_io_error() {
    let e = Map::load("/nonexistent/map.ron".as_ref(), &MapParams::default())
        .err()
        .expect("no such file");
    assert!(matches!(e, MapError::Io { .. }), "{e:?}");
    assert!(e.to_string().contains("/nonexistent/map.ron"), "{e}");
}

#[test]
fn bow_tie_polygon_is_rejected() {
    // Edges (0,0)-(4,4) and (4,0)-(0,2) cross; the signed area (-4) is not zero.
    let msg = invalid(one(vec![(0.0, 0.0), (4.0, 4.0), (4.0, 0.0), (0.0, 2.0)]));
    assert!(msg.contains("bad-room"), "{msg}");
    insta::assert_snapshot!("bow_tie", msg);
}

#[test]
fn too_few_points_are_rejected() {
    let msg = invalid(one(vec![(0.0, 0.0), (1.0, 0.0)]));
    assert!(msg.contains("bad-room") && msg.contains('2'), "{msg}");
    insta::assert_snapshot!("two_points", msg);
    // A closed ring of a triangle counts its repeated first point once: still a triangle.
    assert!(one(vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)]).is_ok());
    // A closed two-point "ring" is two points.
    invalid(one(vec![(0.0, 0.0), (1.0, 0.0), (0.0, 0.0)]));
}

#[test]
fn zero_area_polygon_is_rejected() {
    let msg = invalid(one(vec![(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]));
    assert!(msg.contains("bad-room"), "{msg}");
    insta::assert_snapshot!("zero_area", msg);
}

#[test]
fn nan_and_infinite_coordinates_are_rejected() {
    let msg = invalid(one(vec![(0.0, 0.0), (f64::NAN, 0.0), (1.0, 1.0)]));
    assert!(msg.contains("bad-room") && msg.contains("NaN"), "{msg}");
    insta::assert_snapshot!("nan_point", msg);
    invalid(one(vec![(0.0, 0.0), (f64::INFINITY, 0.0), (1.0, 1.0)]));
}

#[test]
fn empty_map_and_empty_id_are_rejected() {
    invalid(build(raw(vec![], &[])));
    invalid(build(raw(
        vec![RawArea::new(" ", "room", rect(0.0, 0.0, 1.0, 1.0))],
        &[],
    )));
}

#[test]
fn duplicate_ids_are_rejected() {
    let msg = invalid(build(raw(
        vec![
            RawArea::new("a", "room", rect(0.0, 0.0, 1.0, 1.0)),
            RawArea::new("a", "room", rect(1.0, 0.0, 2.0, 1.0)),
        ],
        &[],
    )));
    assert!(msg.contains("`a`"), "{msg}");
    insta::assert_snapshot!("duplicate_id", msg);
}

#[test]
fn door_to_unknown_id_suggests_the_closest_id() {
    let areas = vec![
        RawArea::new("kitchen", "room", rect(0.0, 0.0, 4.0, 4.0)),
        RawArea::new("lobby", "area", rect(4.0, 0.0, 8.0, 4.0)),
    ];
    let msg = invalid(build(raw(areas.clone(), &[("kitchen", "loby")])));
    assert!(
        msg.contains("loby") && msg.contains("did you mean `lobby`"),
        "{msg}"
    );
    insta::assert_snapshot!("door_unknown_id", msg);
    // Nothing close: no suggestion, but still a help.
    let msg = invalid(build(raw(areas.clone(), &[("kitchen", "server-room-9")])));
    assert!(!msg.contains("did you mean"), "{msg}");
    // A door from an area to itself.
    invalid(build(raw(areas.clone(), &[("lobby", "lobby")])));
    // An unknown start area.
    let mut r = raw(areas, &[]);
    r.start = Some("lobbby".into());
    assert!(invalid(build(r)).contains("did you mean `lobby`"));
}

#[test]
fn l_shaped_area_gets_an_interior_goal_point() {
    // Arms 10 m long and 1 m wide: the centroid (2.87, 2.87) is in the empty corner.
    let l = vec![
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 1.0),
        (1.0, 1.0),
        (1.0, 10.0),
        (0.0, 10.0),
    ];
    let m = build(raw(vec![RawArea::new("l", "area", l)], &[])).expect("an L-shaped area is valid");
    let a = &m.areas[0];
    assert!((a.size - 19.0).abs() < 1e-9, "size {}", a.size);
    assert!(
        !m.contains(0, &a.centroid),
        "the centroid {:?} should be outside the L",
        a.centroid
    );
    assert!(
        m.contains(0, &a.goal),
        "goal point {:?} is outside the L",
        a.goal
    );
    // Clockwise input is accepted too and gives the same area.
    let cw: Vec<(f64, f64)> = vec![
        (0.0, 10.0),
        (1.0, 10.0),
        (1.0, 1.0),
        (10.0, 1.0),
        (10.0, 0.0),
        (0.0, 0.0),
    ];
    let m2 = build(raw(vec![RawArea::new("l", "area", cw)], &[])).unwrap();
    assert!((m2.areas[0].size - 19.0).abs() < 1e-9);
    assert!(m2.contains(0, &m2.areas[0].goal));
}

#[test]
fn area_with_a_hole_keeps_its_goal_out_of_the_hole() {
    let mut a = RawArea::new("ring", "area", rect(0.0, 0.0, 10.0, 10.0));
    a.holes = vec![rect(2.0, 2.0, 8.0, 8.0)];
    let m = build(raw(vec![a], &[])).expect("a polygon with a hole is valid");
    assert!(
        (m.areas[0].size - 64.0).abs() < 1e-9,
        "size {}",
        m.areas[0].size
    );
    assert!(
        !m.contains(0, &P2::new(5.0, 5.0)),
        "the hole is not part of the area"
    );
    assert!(
        m.contains(0, &m.areas[0].goal),
        "goal {:?}",
        m.areas[0].goal
    );
}

/// Three rooms in a row over a corridor, plus a room touching the last one only at a corner.
fn row_map() -> Map {
    let areas = vec![
        RawArea::new("r1", "room", rect(0.0, 4.0, 4.0, 8.0)),
        RawArea::new("r2", "room", rect(4.0, 4.0, 8.0, 8.0)),
        RawArea::new("r3", "room", rect(8.0, 4.0, 12.0, 8.0)),
        RawArea::new("hall", "corridor", rect(0.0, 0.0, 12.0, 4.0)),
        RawArea::new("corner", "room", rect(12.0, 8.0, 16.0, 12.0)),
    ];
    build(raw(areas, &[])).expect("row map loads")
}

fn doors_of(m: &Map) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = m
        .doors
        .iter()
        .map(|d| {
            let (a, b) = (m.areas[d.a].id.clone(), m.areas[d.b].id.clone());
            if a < b {
                (a, b)
            } else {
                (b, a)
            }
        })
        .collect();
    v.sort();
    v
}

#[test]
fn adjacency_is_inferred_from_shared_walls_without_doors() {
    let m = row_map();
    assert!(m.doors_inferred);
    let expected: Vec<(String, String)> = [
        ("hall", "r1"),
        ("hall", "r2"),
        ("hall", "r3"),
        ("r1", "r2"),
        ("r2", "r3"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(
        doors_of(&m),
        expected,
        "r1-r3 share no wall; `corner` touches r3 at a point only"
    );
    // The shared wall of r1 and r2 is x = 4, y 4..8: 4 m long, door in its middle.
    let (r1, r2) = (m.index_of("r1").unwrap(), m.index_of("r2").unwrap());
    let t = m.touching[r1]
        .iter()
        .find(|t| t.0 == r2)
        .expect("r1 touches r2");
    assert!((t.1 - 4.0).abs() < 1e-6, "shared length {}", t.1);
    let d = m
        .doors
        .iter()
        .find(|d| (d.a, d.b) == (r1, r2) || (d.a, d.b) == (r2, r1))
        .unwrap();
    assert!(
        (d.point.x - 4.0).abs() < 1e-6 && (d.point.y - 6.0).abs() < 1e-6,
        "door at {:?}",
        d.point
    );
    // The hall shares 12 m with the row but only 4 m with each room.
    let hall = m.index_of("hall").unwrap();
    for r in [r1, r2] {
        let t = m.touching[hall].iter().find(|t| t.0 == r).unwrap();
        assert!((t.1 - 4.0).abs() < 1e-6, "hall-{}: {}", m.areas[r].id, t.1);
    }
    assert_eq!(m.gap(r1, r2), 0.0);
    assert!((m.gap(r1, m.index_of("r3").unwrap()) - 4.0).abs() < 1e-6);
}

#[test]
fn short_shared_walls_are_not_doors() {
    let params = MapParams {
        adjacency_min_shared: 5.0,
        ..MapParams::default()
    };
    let areas = vec![
        RawArea::new("a", "room", rect(0.0, 0.0, 4.0, 4.0)),
        RawArea::new("b", "room", rect(4.0, 0.0, 8.0, 4.0)),
        RawArea::new("hall", "corridor", rect(0.0, 4.0, 8.0, 6.0)),
    ];
    let m = Map::from_raw(raw(areas, &[]), &params).unwrap();
    // a-b and each room with the hall share 4 m only, under the 5 m minimum.
    assert!(m.doors.is_empty(), "{:?}", doors_of(&m));
    assert_eq!(m.touching[0].len(), 2, "touching is still recorded");
}

#[test]
fn listed_doors_replace_inferred_adjacency() {
    let areas = vec![
        RawArea::new("r1", "room", rect(0.0, 4.0, 4.0, 8.0)),
        RawArea::new("r2", "room", rect(4.0, 4.0, 8.0, 8.0)),
        RawArea::new("hall", "corridor", rect(0.0, 0.0, 8.0, 4.0)),
    ];
    let m = build(raw(areas, &[("r1", "hall")])).unwrap();
    assert!(!m.doors_inferred);
    assert_eq!(doors_of(&m), vec![("hall".to_string(), "r1".to_string())]);
}

#[test]
fn geojson_map_loads_through_the_extension_dispatch() {
    let path = format!("{ROOT}/maps/spine.geojson");
    let m = Map::load(path.as_ref(), &MapParams::default()).expect("spine.geojson loads");
    assert_eq!(m.len(), 33);
    let mut ids: Vec<&str> = m.areas.iter().map(|a| a.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 33, "ids are unique");
    for (i, a) in m.areas.iter().enumerate() {
        assert!(
            a.size > 1.0 && a.size < 1e5,
            "{}: {} m² is not a room-sized area in metres",
            a.id,
            a.size
        );
        assert!(m.contains(i, &a.goal), "{}: goal point outside", a.id);
    }
    assert!(!m.doors.is_empty(), "spine.geojson has connections");
}

#[test]

fn labels_do_not_repeat_the_kind_as_the_name() {
    let rules = crate::common::rules();
    let m = Map::load(format!("{ROOT}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    for a in &m.areas {
        let kind = a.subcategory.as_deref().unwrap_or(&a.category);
        let label = a.label();
        assert!(
            !label.starts_with(&format!("{kind} {kind}")),
            "{}: {label:?}",
            a.id
        );
        assert!(label.contains(&a.id), "{}: {label:?}", a.id);
    }
}
