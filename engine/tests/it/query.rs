//! `Engine::ground(Query)`: one start for grounding and plan, the pose as the frame of "on your
//! left", the previous answer in play, the number ranked and the kept step beliefs.

use crate::common;

use beliefnav_engine::plan::Planner;
use beliefnav_engine::pose::area_at;
use beliefnav_engine::{GroundError, Pose, Query};
use common::engine;

const WEST: Pose = Pose {
    x: 8.0,
    y: 1.5,
    heading_deg: -180.0,
};

#[test]
fn the_pose_area_is_the_start_of_grounding_and_plan() {
    let e = engine("maps/spine.geojson");
    let here = area_at(&e.map, WEST.point()).expect("the pose is on the map");
    let g = e
        .ground(
            Query::new("the conference room on your left")
                .at(WEST)
                .plan(Planner::Shortest),
        )
        .unwrap();
    let plan = g.plan.as_ref().expect("a plan from the pose's area");
    assert_eq!(plan.areas[0], e.map.areas[here].id, "{plan:?}");
    assert_eq!(
        plan.areas.last(),
        g.goal.as_ref().map(|goal| &goal.id),
        "{plan:?}"
    );
    // The same start, named: the same answer and plan.
    let named = e
        .ground(
            Query::new("the conference room on your left")
                .at(WEST)
                .from(&e.map.areas[here].id)
                .plan(Planner::Shortest),
        )
        .unwrap();
    assert_eq!(
        serde_json::to_value(&g).unwrap(),
        serde_json::to_value(&named).unwrap()
    );
}

#[test]
fn standing_without_a_heading_is_the_start_and_no_frame() {
    let e = engine("maps/spine.geojson");
    let here = area_at(&e.map, WEST.point()).expect("the pose is on the map");
    let q = Query::new("the nearest phone booth")
        .standing(WEST.x, WEST.y)
        .plan(Planner::Shortest);
    assert_eq!(q.start(&e.map).unwrap(), Some(here));
    let g = e.ground(q).unwrap();
    assert_eq!(
        g.plan.as_ref().expect("a plan").areas[0],
        e.map.areas[here].id
    );
    // No heading, no frame: "on your left" still asks for the pose.
    let g = e
        .ground(Query::new("the room on your left").standing(WEST.x, WEST.y))
        .unwrap();
    assert!(
        g.ignored.iter().any(|i| i.reason.contains("facing")),
        "{:?}",
        g.ignored
    );
    // Off the map it is an error, as for a pose.
    assert!(e
        .ground(Query::new("the kitchen").standing(5000.0, 0.0))
        .is_err());
}

#[test]
fn from_wins_over_the_pose_area_and_the_pose_stays_the_frame() {
    let e = engine("maps/spine.geojson");
    let here = area_at(&e.map, WEST.point()).unwrap();
    let other = (0..e.map.areas.len())
        .find(|&i| i != here && e.plan_between(i, here, Planner::Shortest).is_some())
        .expect("an area joined to the pose's");
    let from = e.map.areas[other].id.as_str();
    let g = e
        .ground(
            Query::new("the conference room on your left")
                .at(WEST)
                .from(from)
                .plan(Planner::Shortest),
        )
        .unwrap();
    assert_eq!(g.plan.as_ref().unwrap().areas[0], from);
    let east = Pose {
        heading_deg: 0.0,
        ..WEST
    };
    let turned = e
        .ground(
            Query::new("the conference room on your left")
                .at(east)
                .from(from),
        )
        .unwrap();
    assert_ne!(
        g.goal.as_ref().map(|g| &g.id),
        turned.goal.as_ref().map(|g| &g.id),
        "turning round changes which room is on the left"
    );
}

#[test]
fn a_start_off_the_map_is_an_error_not_a_guess() {
    let e = engine("maps/spine.geojson");
    let lost = Pose {
        x: -1e4,
        y: 1e4,
        heading_deg: 0.0,
    };
    let err = e.ground(Query::new("the kitchen").at(lost)).unwrap_err();
    assert!(matches!(err, GroundError::Outside { .. }), "{err:?}");
    assert!(err.to_string().contains("no area of the map"), "{err}");
    let err = e
        .ground(Query::new("the kitchen").from("no-such-area"))
        .unwrap_err();
    assert!(matches!(err, GroundError::Start(_)), "{err:?}");
    let err = e
        .ground(Query::new("the other kitchen").previous(Some("no-such-area")))
        .unwrap_err();
    assert!(matches!(err, GroundError::Start(_)), "{err:?}");
    // A phrase that cannot be read is still a parse error, with its span.
    let err = e.ground(Query::new("")).unwrap_err();
    assert!(err.as_parse().is_some(), "{err:?}");
}

#[test]
fn steps_are_kept_only_when_asked_and_top_ranks_that_many() {
    let e = engine("maps/office.ron");
    let plain = e.ground("the meeting room near the north exit").unwrap();
    assert!(plain.step_beliefs.is_empty());
    let kept = e
        .ground(
            Query::new("the meeting room near the north exit")
                .keep_steps()
                .top(2),
        )
        .unwrap();
    assert_eq!(kept.step_beliefs.len(), kept.trace.len());
    assert_eq!(kept.top.len(), 2);
    assert_eq!(kept.goal.as_ref().unwrap().id, plain.goal.unwrap().id);
    // A parsed command grounds like its text.
    let cmd = e.parse("the meeting room near the north exit").unwrap();
    let parsed = e.ground(&cmd).unwrap();
    assert_eq!(
        serde_json::to_value(&parsed).unwrap(),
        serde_json::to_value(e.ground("the meeting room near the north exit").unwrap()).unwrap()
    );
}

#[test]
fn previous_answer_is_in_play() {
    let e = engine("maps/office.ron");
    let first = e.ground("the phone room").unwrap();
    let Some(options) = (!first.options.is_empty()).then_some(first.options) else {
        panic!("the office has several phone rooms: {:?}", first.top);
    };
    let previous = options[0].as_str();
    let other = e
        .ground(Query::new("the other phone room").previous(Some(previous)))
        .unwrap();
    assert_ne!(other.goal.map(|g| g.id).as_deref(), Some(previous));
}
