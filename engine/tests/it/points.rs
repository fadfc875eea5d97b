//! Point goals (issue 22, first part): "three metres east of the kitchen" is a point beyond the
//! landmark's wall on that side, in the area that holds it; the goal, the plan's end and the pose
//! stand there. The office's kitchen is the rectangle x 31-38, y 40-50 (centroid (34.5, 45)).

use beliefnav_engine::map::{area_at, geometry::P2};
use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::Query;

fn office() -> beliefnav_engine::Engine {
    crate::common::engine("maps/office.ron")
}

fn ground(e: &beliefnav_engine::Engine, phrase: &str) -> Grounding {
    e.ground(Query::new(phrase).from("lobby").plan(Default::default()))
        .unwrap_or_else(|err| panic!("{phrase}: {err}"))
}

fn point(g: &Grounding) -> [f64; 2] {
    g.goal.as_ref().expect("a goal").point
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6
}

#[test]
fn a_distance_is_measured_from_the_wall_on_the_side_named() {
    let e = office();
    let g = ground(&e, "three metres east of the kitchen");
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    let goal = g.goal.as_ref().unwrap();
    assert!(close(goal.point, [41.0, 45.0]), "{:?}", goal.point);
    let off = goal.offset.as_ref().expect("a point goal");
    assert_eq!(off.landmark, "kitchen");
    assert!(close(off.edge, [38.0, 45.0]), "{:?}", off.edge);
    assert_eq!(
        (off.metres, off.direction_deg, off.snapped),
        (3.0, 0.0, false)
    );
    // The goal area is the one holding the point.
    let at = area_at(&e.map, P2::new(41.0, 45.0)).unwrap();
    assert_eq!(goal.id, e.map.areas[at].id);
    assert!(
        g.chain.iter().any(|c| c.kind.name() == "offset"),
        "{:?}",
        g.chain
    );
}

#[test]
fn number_words_decimals_and_units_come_from_the_rule_file() {
    let e = office();
    for (phrase, want) in [
        ("1.5 m south of the kitchen", [34.5, 38.5]),
        ("half a metre west of the kitchen", [30.5, 45.0]),
        ("10 feet east of the kitchen", [41.05, 45.0]),
        ("two meters east of the kitchen", [40.0, 45.0]),
    ] {
        let g = ground(&e, phrase);
        assert!(close(point(&g), want), "{phrase}: {:?}", point(&g));
    }
}

#[test]
fn the_plan_and_the_pose_end_at_the_point() {
    let e = office();
    let g = ground(&e, "three metres east of the kitchen");
    let plan = g.plan.as_ref().expect("a plan from the lobby");
    assert_eq!(*plan.waypoints.last().unwrap(), [41.0, 45.0]);
    let legs: f64 = plan
        .waypoints
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum();
    assert!(
        (plan.length - legs).abs() < 0.01,
        "{} vs {legs}",
        plan.length
    );
    let frame = beliefnav_engine::pose::Frame::default();
    let pose = beliefnav_engine::pose::goal_pose(&e.map, &g, &frame).unwrap();
    assert_eq!(pose.map, [41.0, 45.0]);
}

#[test]
fn a_point_outside_every_area_is_moved_to_the_nearest_walkable_one_and_says_so() {
    let e = office();
    // North of the kitchen is outside the building.
    let g = ground(&e, "three metres north of the kitchen");
    let goal = g.goal.as_ref().unwrap();
    let off = goal.offset.as_ref().unwrap();
    assert!(off.snapped, "{goal:?}");
    let p = P2::new(goal.point[0], goal.point[1]);
    let at = area_at(&e.map, p).expect("the point is inside an area");
    assert_eq!(e.map.areas[at].id, goal.id);
    let step = g
        .trace
        .iter()
        .find(|t| t.chain.kind.name() == "offset")
        .unwrap();
    assert!(
        step.note
            .as_deref()
            .unwrap()
            .contains("moved to the nearest walkable point"),
        "{:?}",
        step.note
    );
}

#[test]
fn an_ambiguous_landmark_gives_a_question_not_a_point() {
    let e = office();
    let g = ground(&e, "2 m south of the phone room");
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
    assert!(g.question.is_some());
}

#[test]
fn an_area_goal_has_no_offset() {
    let e = office();
    let g = ground(&e, "the kitchen");
    assert!(g.goal.unwrap().offset.is_none());
}

#[test]
fn an_end_or_a_corner_of_a_place_is_a_point_inside_it_towards_that_side() {
    let e = office();
    // c-s-1 is x 0-16, y 10-12.5: its west end is 1 m inside its west wall, mid-width.
    let g = ground(&e, "the west end of the south corridor");
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(goal.id, "c-s-1");
    assert!(close(goal.point, [1.0, 11.25]), "{:?}", goal.point);
    assert_eq!(goal.towards, Some(180.0));
    assert_eq!(
        *g.plan.as_ref().unwrap().waypoints.last().unwrap(),
        goal.point
    );
    // A corner: nearer that corner of the lobby than its interior point, and inside it.
    let g = ground(&e, "the south-west corner of the lobby");
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(goal.id, "lobby");
    let lobby = e.map.index_of("lobby").unwrap();
    let corner = e.map.areas[lobby]
        .shapes
        .iter()
        .flat_map(|s| &s.outer)
        .min_by(|a, b| (a.x + a.y).total_cmp(&(b.x + b.y)))
        .copied()
        .unwrap();
    let p = P2::new(goal.point[0], goal.point[1]);
    let inner = e.map.areas[lobby].goal;
    assert!(
        (p - corner).norm() < (inner - corner).norm() / 2.0,
        "{p:?} {corner:?}"
    );
    assert!(e.map.contains(lobby, &p));
    // With a head of its own the goal is that area, at its own point.
    let g = ground(&e, "the office at the north end of the corridor");
    assert!(g.goal.unwrap().towards.is_none());
}

#[test]
fn halfway_between_two_places_is_the_middle_of_the_gap_between_them() {
    let e = office();
    // The kitchen's east wall is x = 38 and 124's west wall x = 42, both spanning y = 45.
    let g = ground(&e, "halfway between the kitchen and 124");
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    let goal = g.goal.as_ref().unwrap();
    assert!(close(goal.point, [40.0, 45.0]), "{:?}", goal.point);
    assert_eq!(
        goal.between
            .as_ref()
            .map(|b| [b[0].as_str(), b[1].as_str()]),
        Some(["kitchen", "124"])
    );
    let at = area_at(&e.map, P2::new(40.0, 45.0)).unwrap();
    assert_eq!(goal.id, e.map.areas[at].id);
    assert_eq!(
        *g.plan.as_ref().unwrap().waypoints.last().unwrap(),
        goal.point
    );
    // A place of its own between them keeps its own point.
    let g = ground(&e, "the room between the kitchen and 124");
    assert!(g.goal.unwrap().between.is_none());
    // "stop" opens a command, and "halfway along" stays the middle of the corridor.
    let g = ground(&e, "stop halfway along the north corridor");
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    assert!(g.goal.unwrap().id.starts_with("c-n-"));
}

#[test]
fn a_distance_in_the_robots_frame_is_measured_from_its_pose() {
    let e = office();
    // Facing east (heading 0) in the entrance hall: left is north.
    let pose = beliefnav_engine::Pose {
        x: 40.0,
        y: 44.5,
        heading_deg: 0.0,
    };
    let g = e
        .ground(Query::new("two metres to your left").at(pose))
        .unwrap();
    let goal = g.goal.as_ref().unwrap();
    assert!(close(goal.point, [40.0, 46.5]), "{:?}", goal.point);
    let off = goal.offset.as_ref().unwrap();
    assert_eq!((off.frame.as_str(), off.metres), ("robot", 2.0));
    // Without a pose there is no frame: reported, no point.
    let g = ground(&e, "two metres to your left");
    assert!(g.goal.is_none_or(|g| g.offset.is_none()));
    assert!(!g.ignored.is_empty());
}

#[test]
fn a_distance_in_the_landmarks_frame_is_measured_from_the_side_it_faces() {
    let e = office();
    // The kitchen opens onto the north corridor (c-n-3) to its south: in front of it is there.
    let g = ground(&e, "a metre in front of the kitchen");
    let goal = g.goal.as_ref().unwrap();
    let off = goal.offset.as_ref().unwrap();
    assert_eq!((off.frame.as_str(), off.metres), ("landmark", 1.0));
    assert!(
        off.edge[1] <= 40.0 + 1e-6,
        "on the kitchen's south wall: {:?}",
        off.edge
    );
    assert!(goal.point[1] < 40.0, "{:?}", goal.point);
    assert!(goal.id.starts_with("c-n-"), "{}", goal.id);
}

#[test]
fn the_far_end_of_a_corridor_is_a_point_at_that_end() {
    let e = office();
    // From the lobby (x 36-48, south) the far end of the north corridor (x 0-80) is its west
    // end: 1 m in from x = 0, in its first segment.
    let g = ground(&e, "the far end of the north corridor");
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(goal.id, "c-n-1");
    assert!(close(goal.point, [1.0, 38.75]), "{:?}", goal.point);
    assert_eq!(goal.towards, Some(180.0));
    assert_eq!(
        *g.plan.as_ref().unwrap().waypoints.last().unwrap(),
        goal.point
    );
}

#[test]
fn a_vague_distance_spreads_the_belief_along_the_way() {
    let e = office();
    // 10 m east of the kitchen's east wall is x = 48, the wall between 124 and 305.
    let exact = ground(&e, "10 m east of the kitchen");
    let vague = ground(&e, "roughly 10 m east of the kitchen");
    assert_eq!(exact.top.len(), 1, "{:?}", exact.top);
    let ids: Vec<&str> = vague.top.iter().map(|t| t.id.as_str()).collect();
    assert!(ids.contains(&"124") && ids.contains(&"305"), "{ids:?}");
    // The goal keeps the distance as said, in its area.
    assert!(close(point(&vague), [48.0, 45.0]), "{:?}", point(&vague));
    let step = vague
        .chain
        .iter()
        .find(|c| c.kind.name() == "offset")
        .unwrap();
    assert!(
        step.rule.starts_with("approximations[\"roughly\"]"),
        "{}",
        step.rule
    );
}

fn ground_from(e: &beliefnav_engine::Engine, phrase: &str, from: &str) -> Grounding {
    e.ground(Query::new(phrase).from(from).plan(Default::default()))
        .unwrap_or_else(|err| panic!("{phrase}: {err}"))
}

fn near(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() <= tol
}

#[test]
fn a_distance_past_a_place_is_along_the_corridor_beyond_it_as_the_robot_comes() {
    let e = office();
    // The north corridor is y 37.5-40 (axis y = 38.75), five pieces over x 0-80; the kitchen
    // above it spans x 31-38. Coming from the west (c-n-1) "past" is east of x = 38.
    let g = ground_from(
        &e,
        "go three metres past the kitchen along the north corridor",
        "c-n-1",
    );
    assert_eq!(g.status, Status::Ok, "{:?} {:?}", g.top, g.question);
    let goal = g.goal.as_ref().unwrap();
    assert!(close(goal.point, [41.0, 38.75]), "{:?}", goal.point);
    assert_eq!(goal.id, "c-n-3");
    let off = goal.offset.as_ref().expect("a point goal");
    assert_eq!(
        (off.frame.as_str(), off.landmark.as_str(), off.metres),
        ("path", "kitchen", 3.0)
    );
    assert!(close(off.edge, [38.0, 38.75]), "{:?}", off.edge);
    assert_eq!(off.direction_deg, 0.0);
    assert_eq!(
        *g.plan.as_ref().unwrap().waypoints.last().unwrap(),
        goal.point
    );
    // From the lobby (x 36-48 in the south: its middle is east of the kitchen's), past is west.
    let g = ground_from(
        &e,
        "stop 3 m past the kitchen in the north corridor",
        "lobby",
    );
    let goal = g.goal.as_ref().unwrap();
    assert!(close(goal.point, [28.0, 38.75]), "{:?}", goal.point);
    assert_eq!(goal.offset.as_ref().unwrap().direction_deg, 180.0);
    // The far end of the way is as far as the point goes.
    let g = ground_from(
        &e,
        "go 60 metres past the kitchen down the north corridor",
        "c-n-1",
    );
    let p = point(&g);
    assert!(p[0] <= 80.0 && p[0] > 79.0, "{p:?}");
}

#[test]
fn past_a_place_with_no_way_named_is_along_the_corridor_it_opens_onto() {
    let e = office();
    // The kitchen shares walls with the north corridor (below it) and the north entrance hall
    // (east of it); coming along the corridor from the west, the corridor is the way.
    let g = ground_from(&e, "a few metres past the kitchen", "c-n-1");
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    assert!(close(point(&g), [41.0, 38.75]), "{:?}", point(&g));
    // With no distance the rule file's `past_metres` (2 m) times the tightener ("just": 0.6).
    let g = ground_from(&e, "just past the kitchen down the north corridor", "c-n-1");
    assert!(close(point(&g), [39.2, 38.75]), "{:?}", point(&g));
    assert_eq!(
        g.goal.as_ref().unwrap().offset.as_ref().unwrap().metres,
        1.2
    );
}

#[test]
fn past_a_place_with_a_head_of_its_own_is_an_area_on_the_way() {
    let e = office();
    // "the office just past the kitchen down the north corridor": an office, east of the
    // kitchen coming from the west, on the corridor; no point.
    let g = ground_from(
        &e,
        "the office just past the kitchen down the north corridor",
        "c-n-1",
    );
    let goal = g.goal.as_ref().expect("a goal");
    assert!(goal.offset.is_none(), "{goal:?}");
    let area = &e.map.areas[e.map.index_of(&goal.id).unwrap()];
    assert_eq!(area.subcategory.as_deref(), Some("office"), "{:?}", g.top);
    assert!(area.centroid.x > 38.0, "{}", goal.id);
    // "just past elbert" with no way stays the area beyond the landmark (proximity).
    let parsed = e.rules.grammar.parse("just past the kitchen").unwrap();
    assert_eq!(
        parsed.destination.constraints[0].relation.name(),
        "proximity"
    );
}

#[test]
fn past_a_place_needs_to_know_where_the_robot_comes_from() {
    // The spine map names no start area: with neither --from nor a pose there is no far side.
    let e = crate::common::engine("maps/spine.geojson");
    let g = e
        .ground(Query::new(
            "three metres past the kitchen along the hallway",
        ))
        .unwrap();
    assert_ne!(g.status, Status::Ok);
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("coming from where")),
        "{:?}",
        g.ignored
    );
    let g = e
        .ground(Query::new("three metres past the kitchen along the hallway").from("201"))
        .unwrap();
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    assert_eq!(g.goal.unwrap().offset.unwrap().frame, "path");
}

#[test]
fn the_point_between_two_places_is_the_middle_of_the_stretch_where_they_face() {
    let e = office();
    // The library (x 36.5-52.5, y 12.5-18) faces the lobby (x 38-46, y 0-10) across the south
    // corridor over x 38-46: the middle of the gap is (42, 11.25), not nearer either centre.
    let g = ground(&e, "go to the spot between the library and the lobby");
    assert_eq!(g.status, Status::Ok, "{:?} {:?}", g.top, g.question);
    let goal = g.goal.as_ref().unwrap();
    assert!(close(goal.point, [42.0, 11.25]), "{:?}", goal.point);
    assert_eq!(goal.id, "c-s-3");
    // The corridor and the rooms beside the gap share the band between the centres, but the
    // point is in one area: no question.
    let g = ground(&e, "stop between the women's room and joshua tree");
    assert_eq!(g.status, Status::Ok, "{:?} {:?}", g.top, g.question);
    let p = point(&g);
    let at = area_at(&e.map, P2::new(p[0], p[1])).unwrap();
    assert_eq!(g.goal.as_ref().unwrap().id, e.map.areas[at].id);
    // "the one between A and B" is a place there, at its own point: no midpoint.
    let g = ground(&e, "the one between the kitchen and 124");
    let goal = g.goal.unwrap();
    assert!(goal.between.is_none(), "{goal:?}");
    let i = e.map.index_of(&goal.id).unwrap();
    assert_eq!(goal.point, [e.map.areas[i].goal.x, e.map.areas[i].goal.y]);
}

#[test]
fn the_middle_or_a_corner_of_a_place_with_a_nook_is_in_the_place_itself() {
    let e = office();
    // Working area 303 (x 55-67, y 31.5-37.5) has printer p-2 set into its north wall (x 59-61,
    // y 35.5-37.5); the game room 250 has phone room 252 set into its north side.
    let g = ground(&e, "the middle of working area 303");
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(goal.id, "303");
    let i = e.map.index_of("303").unwrap();
    assert!(e.map.contains(i, &P2::new(goal.point[0], goal.point[1])));
    assert!(goal.middle, "{goal:?}");
    let g = ground(&e, "go to the north-west corner of the game room");
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(
        (g.status, goal.id.as_str()),
        (Status::Ok, "250"),
        "{:?}",
        g.top
    );
    let i = e.map.index_of("250").unwrap();
    let p = P2::new(goal.point[0], goal.point[1]);
    assert!(e.map.contains(i, &p) && p.x < 57.0 && p.y > 22.0, "{p:?}");
    // A place with a head of its own still finds what is in the middle.
    let g = ground(&e, "the printer in the middle of working area 303");
    assert_eq!(g.goal.unwrap().id, "p-2");
}

#[test]
fn the_middle_of_a_place_is_its_centre_where_the_robot_fits() {
    use crate::common::{engine_of, raw_map, rect};
    use beliefnav_engine::map::RawArea;
    // A corridor 1.6 m wide, widening to 3 m over its last 4 m: its centre (11.2, 1.0) is in
    // the narrow part, 0.58 m from the wall; the interior point it is sent to as an area is in
    // the wide part, where there is most room.
    let hall = RawArea::new(
        "hall",
        "corridor",
        vec![
            (0.0, 0.0),
            (20.0, 0.0),
            (20.0, 3.0),
            (16.0, 3.0),
            (16.0, 1.6),
            (0.0, 1.6),
        ],
    );
    let e = engine_of(raw_map(
        "widening hall",
        vec![hall, rect("r1", "office", 0.0, 1.6, 8.0, 6.0)],
    ));
    let g = e.ground("the middle of the corridor").unwrap();
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    let c = e.map.areas[e.map.index_of("hall").unwrap()].centroid;
    assert!(
        near(point(&g), [c.x, c.y], 0.01),
        "{:?} vs {c:?}",
        point(&g)
    );
    assert!(c.x < 16.0, "{c:?}");
}

#[test]
fn the_end_of_a_hall_with_a_wall_drawn_askew_is_the_middle_of_that_wall() {
    use crate::common::{engine_of, raw_map};
    use beliefnav_engine::map::RawArea;
    // The west wall runs from (0, 0) to (0.8, 10): 0.8 m askew over 10 m. Its end is the
    // middle of that wall, not the corner that happens to lie farthest west.
    let hall = RawArea::new(
        "hall",
        "hall",
        vec![(0.0, 0.0), (20.0, 0.0), (20.0, 10.0), (0.8, 10.0)],
    );
    let e = engine_of(raw_map("askew hall", vec![hall]));
    let g = e.ground("the west end of the hall").unwrap();
    let p = point(&g);
    assert!(near(p, [1.4, 5.0], 1.0), "{p:?}");
}

#[test]
fn halfway_along_a_corridor_of_several_pieces_is_halfway_along_the_whole() {
    let e = office();
    // The west hallway is two pieces, y 12.5-23.5 and 26-37.5 (x 25-27.5), either side of the
    // middle corridor: halfway (y 25) falls between them, and the point is moved into the
    // nearer piece, c-w-2.
    let g = ground(&e, "halfway up the west hallway");
    assert_eq!(g.status, Status::Ok, "{:?} {:?}", g.top, g.question);
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(goal.id, "c-w-2");
    assert!(near(goal.point, [26.25, 26.0], 0.5), "{:?}", goal.point);
    assert!(goal.middle);
    // The middle corridor's five pieces run x 1-79: halfway is x 40, not the middle of a piece.
    let g = ground(&e, "stop halfway along the middle corridor");
    assert!(close(point(&g), [40.0, 24.75]), "{:?}", point(&g));
    assert_eq!(
        *g.plan.as_ref().unwrap().waypoints.last().unwrap(),
        point(&g)
    );
}

#[test]
fn the_corner_of_a_notched_room_is_by_its_corner_not_its_centre() {
    use crate::common::{engine_of, raw_map};
    use beliefnav_engine::map::RawArea;
    // A 10 m room with a 3 m notch at its south-east corner: the mean of the corner's
    // vertices, (8.5, 1.5), falls in the notch, outside the room.
    let room = RawArea::new(
        "lab",
        "lab",
        vec![
            (0.0, 0.0),
            (7.0, 0.0),
            (7.0, 3.0),
            (10.0, 3.0),
            (10.0, 10.0),
            (0.0, 10.0),
        ],
    );
    let e = engine_of(raw_map("notched", vec![room]));
    let g = e.ground("the south east corner of the lab").unwrap();
    let p = point(&g);
    let by = |c: [f64; 2]| (p[0] - c[0]).hypot(p[1] - c[1]) < 1.6;
    assert!(
        by([7.0, 0.0]) || by([10.0, 3.0]),
        "{p:?} is not by the corner: {:?}",
        g.trace.iter().map(|t| &t.note).collect::<Vec<_>>()
    );
}

#[test]
fn past_a_place_along_a_hall_with_arms_is_along_its_arm_and_a_guess_by_the_bend() {
    use crate::common::{engine_of, raw_map, rect};
    use beliefnav_engine::map::RawArea;
    // An L-shaped hall drawn as one area, whose one long axis (its diagonal) is no arm's: past
    // a room on one arm is along that arm; past the room in the bend, along which arm is a
    // guess to confirm.
    let hall = || {
        RawArea::new(
            "hall",
            "corridor",
            vec![
                (0.0, 0.0),
                (30.0, 0.0),
                (30.0, 3.0),
                (3.0, 3.0),
                (3.0, 30.0),
                (0.0, 30.0),
            ],
        )
    };
    let map = vec![
        rect("r1", "office", 10.0, 3.0, 15.0, 8.0),
        rect("a", "office", 25.0, 3.0, 30.0, 8.0),
        rect("c", "office", 3.0, 3.0, 8.0, 8.0),
        hall(),
    ];
    let e = engine_of(raw_map("bent", map));
    let g = e
        .ground(Query::new("2 m past r1 along the hall").from("a"))
        .unwrap();
    assert_eq!(g.status, Status::Ok, "{:?}", g.ignored);
    let p = point(&g);
    assert!(near(p, [8.0, 1.5], 1.0), "{p:?}");
    let g = e
        .ground(Query::new("2 m past c along the hall").from("a"))
        .unwrap();
    assert_eq!(g.status, Status::Partial, "{:?}", g.top);
    assert!(
        g.ignored.iter().any(|i| i.reason.contains("has arms")),
        "{:?}",
        g.ignored
    );
}

#[test]
fn the_end_of_a_corridor_drawn_askew_is_the_middle_of_its_end_wall() {
    use crate::common::{engine_of, raw_map};
    use beliefnav_engine::map::RawArea;
    // A hall running north-east, 20 m by 3 m: its east end is the end wall at the top of its
    // axis, not the one corner of that wall that lies farthest east.
    let (c, s) = (45f64.to_radians().cos(), 45f64.to_radians().sin());
    let at = |t: f64, a: f64| (t * c - a * s, t * s + a * c);
    let hall = RawArea::new(
        "hall",
        "corridor",
        vec![at(0.0, -1.5), at(20.0, -1.5), at(20.0, 1.5), at(0.0, 1.5)],
    );
    let e = engine_of(raw_map("askew", vec![hall]));
    let g = e.ground("the east end of the hall").unwrap();
    let p = point(&g);
    let across = -p[0] * s + p[1] * c;
    let along = p[0] * c + p[1] * s;
    assert!(across.abs() < 0.5, "{p:?}: {across} m off the axis");
    assert!(along > 17.0, "{p:?}: {along} m along");
}

#[test]
fn a_distance_without_a_number_is_a_spread_point_alone_and_a_direction_with_a_head() {
    let e = office();
    let v = &e.rules.file.vocabulary.vague_distances["a little"];
    // 212's south wall is y = 31.5 at x = 15.
    let g = ground(&e, "a little south of room 212");
    let goal = g.goal.as_ref().expect("a goal");
    let off = goal.offset.as_ref().expect("a point goal");
    assert_eq!(off.landmark, "212");
    assert!(close(off.edge, [15.0, 31.5]), "{:?}", off.edge);
    assert!(
        close(goal.point, [15.0, 31.5 - v.metres]),
        "{:?}",
        goal.point
    );
    assert!((off.spread - v.spread * v.metres).abs() < 1e-6, "{off:?}");
    let at = area_at(&e.map, P2::new(15.0, 31.5 - v.metres)).unwrap();
    assert_eq!(goal.id, e.map.areas[at].id);
    // With a place of its own it is the direction only: an office south of 212, no point.
    let g = ground(&e, "the office a little south of room 212");
    let goal = g.goal.as_ref().expect("a goal");
    assert!(goal.offset.is_none(), "{goal:?}");
    assert!(goal.label.starts_with("office"), "{goal:?}");
    let step = g
        .chain
        .iter()
        .find(|c| c.rule.contains("vague_distances"))
        .expect("the step names the rule");
    assert_eq!(step.kind.name(), "directional", "{step:?}");
    // Beyond the building's outline the point is moved back inside, and says so.
    let g = ground(&e, "go a bit north of the kitchen");
    let goal = g.goal.as_ref().expect("a goal");
    assert_eq!(goal.id, "kitchen");
    assert!(goal.offset.as_ref().unwrap().snapped, "{goal:?}");
}
