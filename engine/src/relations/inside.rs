//! "at the north end of the west wing", "in the south part of X", and "on the west side of X"
//! when X contains areas (RON `direction_prefixes` / `direction_nouns`: `Inside`, or `Auto` with
//! a container): the areas inside X (or, for a spread-out X such as "the south side", X's own
//! support) ranked by how far they lie in the direction `e`, Eq. 9's
//! `gamma(j) = exp(inside_beta (t(j) - 1))` with `t` the normalised projection `c_j . e`.
//!
//! A landmark with nothing inside it also has what borders it at that end: "the exit at the
//! bottom of the lobby" is outside the lobby, against its south wall; "the meeting room at the
//! west end of the middle corridor" opens onto the corridor near its west end. Each area `j`
//! sharing a wall with a support area `i` (and not itself in the support) gets, on top,
//! `end_neighbour_weight * max(base) * max_i L(i) exp(inside_beta (t(j) - 1))`, with `t` the
//! projection on `e` of the middle of the wall it shares with `i`, normalised over the whole
//! support's outline (0 at its back, 1 at its end in `e`). The landmark itself stays first for
//! a phrase with no head of another kind ("the north end of the west wing"). A corridor is read
//! so even when its polygon holds areas (real maps draw rooms over the walkway): those areas,
//! its own and what borders it are all in play.
//!
//! A side ("on the north-east side of the foyer"; `Auto` phrases, `beside`) has what borders the
//! landmark there even when the landmark holds areas: the restrooms off the foyer's north-east
//! side are on that side of it, though the foyer holds an information desk.
//!
//! Each place of the support is ranked on its own (the pieces one name joins are one place; a
//! group or a part of the map named by its adjectives is one place): the support of "the bottom
//! corridor" holds the readings of that phrase, and the west end of it is the west end of the
//! likeliest reading, not the reading that lies farthest west.
//!
//! When the destination is a point of X itself ("the north-west corner of the game room",
//! `Constraint::point`), only X's own areas are ranked: a phone room set into that corner of the
//! game room is not the corner of the game room.

use nalgebra::Vector2;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::TIE_METRES;
use crate::result::StepKind;
use crate::spatial::rank_by;

pub(crate) const RON: Declared = Declared {
    phrases: &["directions", "direction_prefixes", "direction_nouns"],
    params: &[
        "inside_beta",
        "corridor_categories",
        "end_neighbour_weight",
        "sigma_min",
        "support_cutoff",
        "max_support",
    ],
};

/// A side is across an arm when its direction is within 45 degrees of square to the arm.
const ACROSS_COS: f64 = std::f64::consts::FRAC_1_SQRT_2;
/// How soft the step across an arm's centre line is, as a share of the arm's width.
const SIDE_SOFTNESS: f64 = 0.1;

pub(crate) struct Inside {
    /// Compass degrees counter-clockwise from east, north at 90.
    pub angle: f64,
    /// The destination is a point of the landmark itself (a corner, an end).
    pub point: bool,
    /// A side ("on the north-east side of the foyer"), not an end or a part: what borders the
    /// landmark there is in play even when the landmark holds areas of its own.
    pub beside: bool,
}

/// Whether "on the west side of X" means inside X: X (its top area) contains other areas.
pub(crate) fn is_container(cx: &Context, landmark: &Belief) -> bool {
    cx.support(landmark)
        .first()
        .is_some_and(|&(i, _)| !cx.map.inside(i).is_empty())
}

impl Spatial for Inside {
    fn kind(&self) -> StepKind {
        StepKind::Inside
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        self.along(cx, landmark, &cx.map.direction(self.angle))
    }
}

impl Inside {
    /// The areas of `landmark` (or bordering it) that lie farthest along the unit vector `e`,
    /// in map coordinates: the side, end or part of it that way.
    pub(crate) fn along(
        &self,
        cx: &Context,
        landmark: &Belief,
        e: &Vector2<f64>,
    ) -> Result<Spread, String> {
        let support = cx.support(landmark);
        // Each place of the support is ranked on its own: "the west end of the bottom corridor"
        // is the west end of whichever corridor is the bottom one, not the corridor farthest
        // west among the readings of "the bottom corridor". A group or a region is one place.
        let places = if landmark.group || landmark.region {
            vec![support.clone()]
        } else {
            places(cx, &support)
        };
        let mut base = vec![0.0; cx.map.len()];
        for place in &places {
            for (b, x) in base.iter_mut().zip(self.end_of(cx, landmark, place, e)) {
                *b += x;
            }
        }
        Spread::of(base)
    }

    /// The areas of one place of the landmark's support (its areas, what is inside them, what
    /// borders them), ranked by how far they lie along `e`.
    fn end_of(
        &self,
        cx: &Context,
        landmark: &Belief,
        support: &[(usize, f64)],
        e: &Vector2<f64>,
    ) -> Vec<f64> {
        let mut base = vec![0.0; cx.map.len()];
        let mut contained = false;
        for &(i, li) in support.iter().filter(|_| !self.point) {
            for j in cx.map.inside(i) {
                base[j] += li;
                contained = true;
            }
        }
        // A corridor is read as its own areas and what borders it, with whatever its polygon
        // holds (real maps draw rooms over the walkway): "the classroom at the east end of the
        // corridor" may open onto its east end.
        // A group ("the row on the south side of F10") has its ends within it: what borders
        // it is not at its end.
        let open = !landmark.group
            && (!contained || support.first().is_some_and(|&(i, _)| cx.is_corridor(i)));
        // An arm of the building ("the west wing") is its own areas, whatever some of them
        // hold.
        if open || landmark.group || landmark.axis.is_some() {
            for &(i, li) in support {
                base[i] += li;
            }
        }
        // A side across a straight arm ("the west side of the west wing", the wing running
        // north-south) is the half of it on that side of its centre line, along its whole
        // length: measured square to the arm, not along `e`, so a wing drawn askew does not
        // end up as its one corner farthest west.
        let across = landmark
            .axis
            .map(|a| Vector2::new(-a[1], a[0]))
            .filter(|n| self.beside && !self.point && n.dot(e).abs() >= ACROSS_COS)
            .map(|n| n * n.dot(e).signum());
        if let Some(n) = across {
            half_across(cx, &mut base, &n);
            return base;
        }
        rank_by(
            &mut base,
            |j| cx.map.areas[j].centroid.coords.dot(e),
            cx.p.inside_beta,
            0.0,
            None,
        );
        if (open || self.beside) && !self.point {
            let top = base.iter().copied().fold(0.0, f64::max);
            let beside = bordering(cx, support, e);
            for (b, x) in base.iter_mut().zip(beside) {
                *b += top * cx.p.end_neighbour_weight * x;
            }
        }
        base
    }
}

/// The half of an arm on the side `n` (a unit vector square to it) of its centre line, as a
/// soft step: an area on the line keeps half its weight, one a tenth of the arm's width
/// beyond it nearly all, one as far short of it nearly none. The centre line is taken near
/// each area (the arm's areas within its width along it), so an arm that bends a little, or
/// whose direction is a few degrees off, keeps both its sides along its whole length.
fn half_across(cx: &Context, base: &mut [f64], n: &Vector2<f64>) {
    let a = Vector2::new(n[1], -n[0]);
    let held: Vec<usize> = (0..base.len()).filter(|&j| base[j] > 0.0).collect();
    let c = |j: usize| cx.map.areas[j].centroid.coords;
    let (lo, hi) = held
        .iter()
        .map(|&j| c(j).dot(n))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x), h.max(x))
        });
    if held.is_empty() || hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return;
    }
    let width = hi - lo;
    let soft = (SIDE_SOFTNESS * width).max(TIE_METRES);
    let weight = |k: usize| base[k] * cx.map.areas[k].size;
    let step: Vec<(usize, f64)> = held
        .iter()
        .map(|&j| {
            let near: Vec<usize> = held
                .iter()
                .copied()
                .filter(|&k| (c(k) - c(j)).dot(&a).abs() <= width / 2.0)
                .collect();
            let total: f64 = near.iter().map(|&k| weight(k)).sum();
            let mid = near.iter().map(|&k| weight(k) * c(k).dot(n)).sum::<f64>()
                / total.max(f64::MIN_POSITIVE);
            (j, 1.0 / (1.0 + (-(c(j).dot(n) - mid) / soft).exp()))
        })
        .collect();
    for (j, x) in step {
        base[j] *= x;
    }
}

/// The support split into places: the areas one name joins (the pieces of one corridor,
/// [`super::pieces::whole`]) are one place, each other area its own.
fn places(cx: &Context, support: &[(usize, f64)]) -> Vec<Vec<(usize, f64)>> {
    let mut place_of: Vec<Option<usize>> = vec![None; support.len()];
    let mut out: Vec<Vec<(usize, f64)>> = Vec::new();
    for k in 0..support.len() {
        if place_of[k].is_some() {
            continue;
        }
        let whole = super::pieces::whole(cx.map, support[k].0);
        let id = out.len();
        let mut members = Vec::new();
        for m in k..support.len() {
            if place_of[m].is_none() && whole.contains(&support[m].0) {
                place_of[m] = Some(id);
                members.push(support[m]);
            }
        }
        out.push(members);
    }
    out
}

/// For each area sharing a wall with the support (not in it), `max_i L(i)/max L exp(inside_beta
/// (t - 1))` with `t` the normalised position of that wall's middle along `e` over the support's
/// outline; 0 for the others.
fn bordering(cx: &Context, support: &[(usize, f64)], e: &Vector2<f64>) -> Vec<f64> {
    let along = support
        .iter()
        .flat_map(|&(i, _)| cx.map.areas[i].shapes.iter())
        .flat_map(|s| s.outer.iter())
        .map(|p| p.coords.dot(e));
    let (lo, hi) = along.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    let span = hi - lo;
    if !span.is_finite() || span <= TIE_METRES {
        return vec![0.0; cx.map.len()];
    }
    cx.bordering(support, |_, wall| {
        let t = ((wall.coords.dot(e) - lo) / span).clamp(0.0, 1.0);
        (cx.p.inside_beta * (t - 1.0)).exp()
    })
}
