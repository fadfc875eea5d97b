//! Point goals: where in the answer area the goal stands when the phrase asks for a point
//! rather than an area. The point relations of the evaluator (offset.rs, between.rs, end.rs)
//! recorded the points they put in each area; the goal takes the best one in the answer area,
//! or, for a part of a place, the point of the area towards that side (`spatial::towards`).
//!
//! | the destination | the point | goal field |
//! |---|---|---|
//! | "three metres east of the kitchen", "two metres to your left", "a metre in front of X" | the offset's | `offset` |
//! | "three metres past the kitchen along the north corridor" | on the corridor's axis (past.rs) | `offset` (frame `path`) |
//! | "halfway between A and B" (no head, one between, nothing more) | the middle of the gap | `between` |
//! | "the middle of working area 303", "halfway up the west hallway" (the point itself) | the middle of the whole place (middle.rs) | `middle` |
//! | "the far end of the north corridor" (no head, one end) | 1 m inside that end | `towards` |
//! | "the west end of the south corridor" (no head, one direction within) | inside, towards that side | `towards` |

use beliefnav_grammar::{Command, Constraint, DirMode, PlaceRelation, Relation, Span};

use crate::ctx::Ctx;
use crate::map::geometry::P2;
use crate::plan::round;
use crate::relations::Placed;
use crate::result::{round6, Goal, PointGoal, Ranked};

/// The goal at the point the destination asks for in area `i` (the table above); `None` when it
/// asks for none there.
pub(super) fn goal(
    e: &Ctx,
    cmd: &Command,
    t: &Ranked,
    i: usize,
    points: &[(Span, Vec<Placed>)],
) -> Option<Goal> {
    offset(e, cmd, t, i, points)
        .or_else(|| midpoint(e, cmd, t, i, points))
        .or_else(|| middle(cmd, t, i, points))
        .or_else(|| end(e, cmd, t, i, points))
        .or_else(|| part(e, cmd, t, i))
}

/// The goal for the area of `t` at `p`, asking for nothing more.
pub(super) fn at(t: &Ranked, p: P2) -> Goal {
    Goal {
        id: t.id.clone(),
        label: t.label.clone(),
        p: t.p,
        point: rounded(p),
        door: false,
        offset: None,
        towards: None,
        between: None,
        middle: false,
    }
}

fn rounded(p: P2) -> [f64; 2] {
    [round(p.x), round(p.y)]
}

/// `p`, rounded to the centimetre, kept in area `i`: a point on or just inside its wall ("the
/// end of" a printer nook 2 m wide) can round onto the wall or past it; then the nearest
/// centimetre step that is inside.
pub(super) fn inside(map: &crate::map::Map, i: usize, p: [f64; 2]) -> [f64; 2] {
    let at = |q: [f64; 2]| map.contains(i, &P2::new(q[0], q[1]));
    if at(p) {
        return p;
    }
    let steps = [0.0, -0.01, 0.01];
    let mut near: Vec<[f64; 2]> = steps
        .iter()
        .flat_map(|dx| {
            steps
                .iter()
                .map(move |dy| [round(p[0] + dx), round(p[1] + dy)])
        })
        .collect();
    near.sort_by(|a, b| {
        let d = |q: &[f64; 2]| (q[0] - p[0]).abs() + (q[1] - p[1]).abs();
        d(a).total_cmp(&d(b))
    });
    near.into_iter().find(|q| at(*q)).unwrap_or(p)
}

/// The points constraint `c` recorded in area `i`.
fn placed_in<'p>(
    points: &'p [(Span, Vec<Placed>)],
    c: &Constraint,
    i: usize,
) -> impl Iterator<Item = &'p Placed> {
    let recorded = points.iter().find(|(span, _)| *span == c.span);
    recorded
        .into_iter()
        .flat_map(|(_, placed)| placed)
        .filter(move |p| p.area == i)
}

/// The heaviest of `placed`.
fn heaviest<'p>(placed: impl Iterator<Item = &'p Placed>) -> Option<&'p Placed> {
    placed.max_by(|a, b| a.weight.total_cmp(&b.weight))
}

/// The destination's one constraint, when it is all the destination says: no head of its own
/// and no door asked for ("the door at the far west end of the building" asks for a door,
/// door.rs, not a point).
fn sole(cmd: &Command) -> Option<&Constraint> {
    let d = &cmd.destination;
    match d.constraints.as_slice() {
        [c] if d.head.is_empty() && !cmd.door => Some(c),
        _ => None,
    }
}

/// "three metres east of the kitchen", "three metres past the kitchen along the corridor": the
/// offset of the destination itself (or of an apposition of it), at its heaviest point in area
/// `i`. Along a way the direction is the one of travel, from the landmark's far edge to the
/// point.
fn offset(
    e: &Ctx,
    cmd: &Command,
    t: &Ranked,
    i: usize,
    points: &[(Span, Vec<Placed>)],
) -> Option<Goal> {
    let own = std::iter::once(&cmd.destination).chain(&cmd.destination.appositions);
    let past_metres = e.rules.file.updates.past_metres;
    let (c, metres, spread, angle, frame) =
        own.flat_map(|d| &d.constraints)
            .find_map(|c| match c.relation {
                Relation::Offset {
                    metres,
                    spread,
                    angle,
                    framed,
                    ..
                } => Some((
                    c,
                    metres,
                    spread,
                    Some(angle),
                    if framed { "landmark" } else { "map" },
                )),
                Relation::Egocentric {
                    angle,
                    metres: Some(metres),
                } => Some((c, metres, 0.0, Some(angle), "robot")),
                Relation::Place {
                    relation: PlaceRelation::Past { metres, spread },
                    ..
                } => Some((
                    c,
                    metres.unwrap_or(past_metres * c.tight),
                    spread,
                    None,
                    "path",
                )),
                _ => None,
            })?;
    let best = heaviest(placed_in(points, c, i))?;
    let angle = angle.unwrap_or_else(|| {
        let v = best.point - best.edge;
        let map_deg = v.y.atan2(v.x).to_degrees();
        round6(crate::relations::compass(&e.map, map_deg).rem_euclid(360.0))
    });
    Some(Goal {
        offset: Some(PointGoal {
            landmark: e.map.areas[best.landmark].id.clone(),
            edge: rounded(best.edge),
            direction_deg: angle,
            frame: frame.to_string(),
            metres: round6(metres),
            spread: round6(spread * metres),
            snapped: best.snapped,
        }),
        ..at(t, best.point)
    })
}

/// "halfway between the kitchen and 124": the middle of the gap between the pair, when it is in
/// area `i` and the destination is that point (not "the one between A and B", a room there).
fn midpoint(
    e: &Ctx,
    cmd: &Command,
    t: &Ranked,
    i: usize,
    points: &[(Span, Vec<Placed>)],
) -> Option<Goal> {
    let c = sole(cmd).filter(|c| c.point && matches!(c.relation, Relation::Between { .. }))?;
    let best = heaviest(placed_in(points, c, i))?;
    let second = best.second?;
    let id = |j: usize| e.map.areas[j].id.clone();
    Some(Goal {
        between: Some([id(best.landmark), id(second)]),
        ..at(t, best.point)
    })
}

/// "the middle of working area 303", "halfway up the west hallway": the middle of the place
/// itself, when it is in area `i` (middle.rs put it in one of the place's own areas).
fn middle(cmd: &Command, t: &Ranked, i: usize, points: &[(Span, Vec<Placed>)]) -> Option<Goal> {
    let c = sole(cmd).filter(|c| {
        c.point
            && matches!(
                c.relation,
                Relation::Place {
                    relation: PlaceRelation::Middle,
                    ..
                }
            )
    })?;
    let best = heaviest(placed_in(points, c, i))?;
    Some(Goal {
        middle: true,
        ..at(t, best.point)
    })
}

/// "the far end of the north corridor": the end's point in area `i` (the one nearest its
/// interior point); `towards` is the compass direction from the place's middle to that end.
fn end(
    e: &Ctx,
    cmd: &Command,
    t: &Ranked,
    i: usize,
    points: &[(Span, Vec<Placed>)],
) -> Option<Goal> {
    let c = sole(cmd).filter(|c| matches!(c.relation, Relation::End { .. }))?;
    let to = |p: &Placed| (p.point - e.map.areas[i].goal).norm();
    let best = placed_in(points, c, i).min_by(|a, b| to(a).total_cmp(&to(b)))?;
    let out = best.edge - best.point;
    let angle = crate::relations::compass(&e.map, out.y.atan2(out.x).to_degrees());
    Some(Goal {
        towards: Some(round6(angle.rem_euclid(360.0))),
        ..at(t, best.point)
    })
}

/// "the west end of the south corridor", "the south-west corner of the lobby": one direction
/// within its landmark, the goal inside area `i` towards that side.
fn part(e: &Ctx, cmd: &Command, t: &Ranked, i: usize) -> Option<Goal> {
    let Relation::Directional {
        angle,
        mode: DirMode::Inside,
        count: None,
        end,
        ..
    } = sole(cmd)?.relation
    else {
        return None;
    };
    let along = end
        .then(|| crate::relations::pieces::Axis::end_towards(&e.map, i, angle))
        .flatten();
    let p = crate::spatial::towards(&e.map, i, along.unwrap_or(angle))?;
    Some(Goal {
        towards: Some(angle),
        ..at(t, p)
    })
}
