//! "three metres past the kitchen along the north corridor", "a few metres past X", "just past X
//! down the hallway" (grammar `past`; RON `beyond`, `past_ways`, `amounts`, `units`,
//! `updates.past_metres`): a point on a way, that far beyond the landmark as the robot comes.
//!
//! The way is the place named after the way word, each place of its support (pieces.rs: a
//! corridor drawn in pieces, even interrupted by the corridor crossing it, is one way), weighted
//! by its belief and by `exp(-gap^2 / (2 sigma^2))` of its gap to the landmark area (Eq. 12's
//! sigma): the corridor the landmark is on, of several that fit the words. With no way named it
//! is the corridor (`corridor_categories`, its whole name) the landmark area shares a wall with
//! that runs most nearly along the robot's approach. Along the way's long axis (pieces.rs
//! [`Axis`]) the landmark area `i` covers `[l0, l1]` and the robot (the phrase's origin, else its
//! pose, else its area `--from` or the map's start: where "past X" is seen from, beyond.rs)
//! stands at `r`; the point is at `l1 + d` when `r < (l0 + l1) / 2`, else at `l0 - d`, clamped
//! to the way's extent, on the axis, and in one of the way's own areas (offset.rs
//! [`Placed::within`]). A vague distance ("about three metres past") spreads the points as an
//! offset's do. With no distance said, `d = past_metres * tight` when the destination is that
//! point; with a head of its own ("the office just past the kitchen down the hallway") the
//! phrase is the beyond relation on the landmark times the on relation on the way (what is past
//! X and opens onto the hallway).

use super::pieces::{self, Axis, BESIDE};
use super::{first, Beyond, Context, Declared, On, Placed, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::{RelationStep, StepKind};

/// How far beyond the landmark's reach and the distance (metres) the arm of a way it is measured
/// on runs: a corridor's width, so the arm's axis is the corridor's and not the room's wall.
const ARM_MARGIN: f64 = 3.0;

pub(crate) static STEP: RelationStep = RelationStep {
    name: "past",
    did: "put the point that far past {} along the way",
};

pub(crate) struct Past {
    /// The distance said; `None` for "just past X down the hallway".
    pub metres: Option<f64>,
    /// "about three metres past": the distance's spread, a fraction of it.
    pub spread: f64,
    /// The tighteners' factor ("just past").
    pub tight: f64,
    /// The destination is the point (`Constraint::point`).
    pub point: bool,
    /// Where the robot is, map metres.
    pub from: Option<P2>,
}

/// One way a point may lie on: a place, its axis and its weight.
struct Way {
    areas: Vec<usize>,
    axis: Axis,
    weight: f64,
}

impl Spatial for Past {
    fn kind(&self) -> StepKind {
        StepKind::Relation(&STEP)
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &["beyond", "past_ways", "amounts", "units"],
            params: &[
                "past_metres",
                "corridor_categories",
                "epsilon",
                "support_cutoff",
                "max_support",
            ],
        }
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let from = self
            .from
            .ok_or("past it coming from where? give --from or the robot's pose")?;
        let metres = match (self.metres, self.point) {
            (Some(m), _) => m,
            (None, true) => cx.p.past_metres * self.tight,
            (None, false) => return self.beyond_on(cx, landmarks, from),
        };
        let landmark = first(landmarks)?;
        let named = landmarks.get(1).map(|w| named_ways(cx, w));
        let mut w = vec![0.0; cx.map.len()];
        let mut placed = Vec::new();
        for (i, li) in cx.support(landmark) {
            let own;
            let ways = match &named {
                Some(ways) => near(cx, i, ways),
                None => {
                    own = beside(cx, i, &from);
                    own.iter().map(|w| (w, 1.0)).collect()
                }
            };
            for (way, wl) in ways {
                let (axis, arms) = arm(cx, i, way, metres);
                for p in self.points(cx, i, li * wl, (&way.areas, &axis), &from, metres) {
                    w[p.area] += p.weight;
                    placed.push((p, arms));
                }
            }
        }
        let best = placed
            .iter()
            .max_by(|a, b| a.0.weight.total_cmp(&b.0.weight))
            .cloned()
            .ok_or_else(|| {
                let way = if named.is_some() {
                    "the way named"
                } else {
                    "a corridor it opens onto"
                };
                format!("no point lies past the landmark along {way} as the robot comes")
            })?;
        let (best, arms) = best;
        let moved = best.moved("off the way's axis: moved into it");
        let note = format!(
            "frame: robot approach; {metres:.1} m past {}'s far edge at ({:.2}, {:.2}) as seen from ({:.1}, {:.1}), along the way: the point ({:.2}, {:.2}) in {}{moved}",
            cx.label(best.landmark),
            best.edge.x,
            best.edge.y,
            from.x,
            from.y,
            best.point.x,
            best.point.y,
            cx.label(best.area),
        );
        let mut s = Spread::noted(w, note)?;
        s.points = placed.into_iter().map(|(p, _)| p).collect();
        if arms {
            s.doubt = Some(format!(
                "the way past {} has arms (a hall drawn as one H- or L-shaped area): along which of them is a guess",
                cx.label(best.landmark)
            ));
        }
        Ok(s)
    }
}

impl Past {
    /// The points `metres` (spread as said) past landmark area `i` along the way (its areas and
    /// the axis by `i`), away from `from`; none when the robot is level with the landmark.
    fn points(
        &self,
        cx: &Context,
        i: usize,
        weight: f64,
        (areas, a): (&[usize], &Axis),
        from: &P2,
        metres: f64,
    ) -> Vec<Placed> {
        let (l0, l1) = a.extent_of(cx.map, i);
        let r = a.t(from);
        let mid = (l0 + l1) / 2.0;
        if (r - mid).abs() < 1e-6 {
            return Vec::new();
        }
        let (start, sign) = if r < mid { (l1, 1.0) } else { (l0, -1.0) };
        let edge = a.at(start.clamp(a.lo, a.hi));
        let s = self.spread * metres;
        let samples: &[f64] = if s > 0.0 {
            &[0.0, -1.0, 1.0, -2.0, 2.0]
        } else {
            &[0.0]
        };
        samples
            .iter()
            .filter_map(|&k| {
                let along = (metres + k * s).max(0.0);
                let t = (start + sign * along).clamp(a.lo, a.hi);
                let wk = weight * (-(k * k) / 2.0).exp();
                Placed::within(cx, areas, a.at(t), (i, edge, wk))
            })
            .collect()
    }

    /// "the office just past the kitchen down the hallway": beyond the landmark from the
    /// robot (beyond.rs), times on the way when one is named (on.rs).
    fn beyond_on(&self, cx: &Context, landmarks: &[&Belief], from: P2) -> Result<Spread, String> {
        let beyond = Beyond {
            from,
            tight: self.tight,
        }
        .apply(cx, &landmarks[..landmarks.len().min(1)])?;
        let Some(way) = landmarks.get(1) else {
            return Ok(beyond);
        };
        let on = On {
            tight: self.tight,
            side: false,
        }
        .apply(cx, &[way])?;
        let b = Belief::product(&[beyond.b, on.b], cx.p.epsilon).ok_or(super::NO_AREA)?;
        let notes: Vec<String> = [beyond.note, on.note].into_iter().flatten().collect();
        Spread::with(
            b,
            format!("no distance: past it and on the way; {}", notes.join("; ")),
        )
    }
}

/// The axis the point past landmark area `i` is measured on, and whether it is a guess. A way
/// with arms (a hall drawn as one H- or L-shaped area) is measured along the arm by the landmark:
/// the part of the way within the landmark's reach, the distance and [`ARM_MARGIN`] of its
/// centre. That is a guess only when the part has arms itself (the landmark by a junction).
fn arm(cx: &Context, i: usize, way: &Way, metres: f64) -> (Axis, bool) {
    if way.axis.straight(cx.map, &way.areas) {
        return (way.axis, false);
    }
    let area = &cx.map.areas[i];
    let reach = pieces::corners(cx.map, &[i])
        .iter()
        .map(|p| (p - area.centroid).norm())
        .fold(0.0, f64::max);
    // The arm is of the way's areas the landmark borders: a side corridor joined to the hall by
    // the landmark would bend the arm's axis.
    let by: Vec<usize> = way
        .areas
        .iter()
        .copied()
        .filter(|&j| cx.map.gap(i, j) <= BESIDE)
        .collect();
    let areas = if by.is_empty() { &way.areas } else { &by };
    match Axis::local(cx.map, areas, area.centroid, reach + metres + ARM_MARGIN) {
        Some((local, straight)) => (local, !straight),
        None => (way.axis, true),
    }
}

/// The places of the way's support, each with its belief.
fn named_ways(cx: &Context, way: &Belief) -> Vec<Way> {
    pieces::parts(cx, &cx.support(way))
        .into_iter()
        .filter_map(|part| {
            let areas: Vec<usize> = part.iter().map(|s| s.0).collect();
            let axis = Axis::of(cx.map, &areas)?;
            let weight = part.iter().map(|s| s.1).fold(0.0, f64::max);
            Some(Way {
                areas,
                axis,
                weight,
            })
        })
        .collect()
}

/// The named ways on landmark area `i`'s level, each weighted by how near it lies to `i`.
fn near<'w>(cx: &Context, i: usize, ways: &'w [Way]) -> Vec<(&'w Way, f64)> {
    let sigma = cx.sigma(i, 1.0);
    ways.iter()
        .filter_map(|way| {
            let gap = way
                .areas
                .iter()
                .map(|&j| cx.map.gap(i, j))
                .fold(f64::INFINITY, f64::min);
            gap.is_finite()
                .then(|| (way, way.weight * (-gap * gap / (2.0 * sigma * sigma)).exp()))
        })
        .collect()
}

/// With no way named: the corridors within [`BESIDE`] of area `i` (sharing a wall with it,
/// holding it as a walkway holds the rooms drawn over it, or across a wall's thickness), each
/// its whole name, those whose axis runs most nearly along the approach from `from`.
fn beside(cx: &Context, i: usize, from: &P2) -> Vec<Way> {
    let map = cx.map;
    let approach = (map.areas[i].centroid - from).try_normalize(1e-9);
    let mut ways: Vec<(Way, f64)> = Vec::new();
    for j in map.around(i, BESIDE) {
        let taken = ways.iter().any(|(w, _)| w.areas.contains(&j));
        if j == i || taken || !cx.is_corridor(j) || map.gap_within(i, j, BESIDE).is_none() {
            continue;
        }
        let areas = pieces::whole(map, j);
        let Some(axis) = Axis::of(map, &areas) else {
            continue;
        };
        let along = approach.map_or(1.0, |d| axis.u.dot(&d).abs());
        ways.push((
            Way {
                areas,
                axis,
                weight: 1.0,
            },
            along,
        ));
    }
    let best = ways.iter().map(|w| w.1).fold(0.0, f64::max);
    ways.retain(|w| w.1 >= best - 1e-6);
    ways.into_iter().map(|(w, _)| w).collect()
}
