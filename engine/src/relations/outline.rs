//! The building's outline: the pieces of area walls with nothing mapped beyond them, which the
//! relations about the outside of a building read ("the inner of the two stairs", "the
//! outermost office", "along the south wall").
//!
//! Every wall segment of every area on the levels asked for is cut into pieces of at most
//! `PIECE` metres; a piece is on the outline when no other area on its level contains either of
//! the two points `outline_probe / 2` and `outline_probe` metres beyond its middle (RON
//! `updates`; real maps leave gaps for the walls between units, so one probe at the wall itself
//! would call every wall an outside one). A courtyard's walls are outline too.

use beliefnav_grammar::DepthOrder;
use nalgebra::Vector2;

use super::{Context, Outcome, Selector};
use crate::belief::Belief;
pub(crate) use crate::map::outline::Piece;
use crate::map::outline::{whole, PIECE};
use crate::spatial::rank_by;

/// The outline pieces of the areas on the levels of `areas` (all areas' levels when empty):
/// the map's whole outline is found once per engine (`cx.outline`) and filtered here, since
/// finding it costs a point-in-polygon test per metre of wall.
pub(crate) fn outline(cx: &Context, areas: &[usize]) -> Vec<Piece> {
    let map = cx.map;
    let all = cx.outline.get_or_init(|| whole(map, cx.p.outline_probe));
    let levels: Vec<&Option<String>> = areas.iter().map(|&j| &map.areas[j].level).collect();
    all.iter()
        .filter(|p| levels.is_empty() || levels.contains(&&map.areas[p.area].level))
        .cloned()
        .collect()
}

/// How deep area `j` lies in the building: its gap to the nearest outline piece on its level
/// (0 when a wall of its own is outline) plus `centroid_weight` times its centre's distance to
/// it, as landmark distances are measured. `None` when its level has no outline.
pub(crate) fn depth(cx: &Context, pieces: &[Piece], j: usize) -> Option<f64> {
    let a = &cx.map.areas[j];
    let mine: Vec<&Piece> = pieces
        .iter()
        .filter(|p| cx.map.areas[p.area].level == a.level)
        .collect();
    if mine.is_empty() {
        return None;
    }
    let gap = if mine.iter().any(|p| p.area == j) {
        0.0
    } else {
        // The distance from `j`'s box to a piece is never more than from `j` itself: the exact
        // distance (a walk over `j`'s edges) is only taken for pieces that could still beat the
        // best so far, which keeps this linear in the pieces rather than pieces x edges.
        let mut best = f64::INFINITY;
        for p in &mine {
            let m = p.mid();
            let dx = (a.lo.x - m.x).max(m.x - a.hi.x).max(0.0);
            let dy = (a.lo.y - m.y).max(m.y - a.hi.y).max(0.0);
            if (dx * dx + dy * dy).sqrt() - PIECE / 2.0 >= best {
                continue;
            }
            let d = ((cx.map.closest_point(j, &m) - m).norm() - PIECE / 2.0).max(0.0);
            best = best.min(d);
        }
        best
    };
    let centre = mine
        .iter()
        .map(|p| p.distance(&a.centroid))
        .fold(f64::INFINITY, f64::min);
    Some(gap + cx.p.centroid_weight * centre)
}

/// "the inner of the two stairs", "the outermost office": the candidates ranked by their depth
/// in the building, Eq. 9's `exp(beta (t - 1))` with `t` the normalised depth (inner) or minus
/// it (outer).
///
/// "the corner room" ranks by corner-ness instead: the widest angle between the outward normals
/// of the candidate's own outline pieces (90 degrees for a room with outside walls on two sides
/// that meet, 0 for one outside wall, none for an inner room).
pub(crate) struct Depth {
    pub order: DepthOrder,
}

/// The widest angle, degrees, between the outward normals of area `j`'s outline pieces.
fn corner_angle(pieces: &[Piece], j: usize) -> f64 {
    let normals: Vec<Vector2<f64>> = pieces
        .iter()
        .filter(|p| p.area == j)
        .map(|p| p.out)
        .collect();
    let mut widest: f64 = 0.0;
    for (k, a) in normals.iter().enumerate() {
        for b in &normals[k + 1..] {
            widest = widest.max(a.dot(b).clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    widest
}

impl Selector for Depth {
    fn name(&self) -> &'static str {
        "depth"
    }

    fn select(&self, cx: &Context, candidates: &Belief, _: Option<&Belief>) -> Outcome {
        let cands = cx.candidates(candidates);
        if cands.len() < 2 {
            return Outcome::Ignored(format!(
                "only {} candidate(s): nothing to rank by depth",
                cands.len()
            ));
        }
        let pieces = outline(cx, &cands);
        if self.order == DepthOrder::Corner {
            return corner(cx, candidates, &cands, &pieces);
        }
        let inner = self.order == DepthOrder::Inner;
        let d: Vec<(usize, f64)> = cands
            .iter()
            .filter_map(|&j| depth(cx, &pieces, j).map(|x| (j, x)))
            .collect();
        if d.len() < 2 {
            return Outcome::Ignored("the map has no outline around the candidates".into());
        }
        let sign = if inner { 1.0 } else { -1.0 };
        let score = |j: usize| d.iter().find(|x| x.0 == j).map_or(-1e9, |x| sign * x.1);
        let mut w = candidates.w.clone();
        rank_by(
            &mut w,
            score,
            cx.p.beta,
            cx.p.candidate_fraction,
            Some(cx.map),
        );
        let best = d
            .iter()
            .copied()
            .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)).then(b.0.cmp(&a.0)))
            .expect("two or more");
        match Belief::from_weights(w) {
            Some(b) => Outcome::Applied(
                b,
                format!(
                    "{} of {} candidates by depth from the building's outline: {} at {:.1} m",
                    if inner { "innermost" } else { "outermost" },
                    d.len(),
                    cx.label(best.0),
                    best.1
                ),
            ),
            None => Outcome::Ignored("no candidate left to rank".into()),
        }
    }
}

/// "the corner room": the candidates ranked by [`corner_angle`] (Eq. 9 over the candidates); a
/// corner needs two outside walls at least 45 degrees apart, and none among them is reported.
fn corner(cx: &Context, candidates: &Belief, cands: &[usize], pieces: &[Piece]) -> Outcome {
    let angles: Vec<(usize, f64)> = cands
        .iter()
        .map(|&j| (j, corner_angle(pieces, j)))
        .collect();
    let Some(best) = angles
        .iter()
        .copied()
        .filter(|a| a.1 >= 45.0)
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
    else {
        return Outcome::Ignored("no candidate has outside walls on two sides".into());
    };
    let mut w = candidates.w.clone();
    let score = |j: usize| {
        angles
            .iter()
            .find(|a| a.0 == j)
            .map_or(0.0, |a| a.1.min(90.0))
    };
    rank_by(&mut w, score, cx.p.beta, cx.p.candidate_fraction, None);
    match Belief::from_weights(w) {
        Some(b) => Outcome::Applied(
            b,
            format!(
                "corner of {} candidates: {} has outside walls {:.0} deg apart",
                cands.len(),
                cx.label(best.0),
                best.1
            ),
        ),
        None => Outcome::Ignored("no candidate left to rank".into()),
    }
}
