//! "the fourth room on the south side of corridor F10", "the rooms on the east side of the
//! hallway": a side of a corridor is the row that lines it on that side. The side's directional
//! belief ([`Directional`], the half-plane beyond the corridor) is kept to what borders the
//! corridor ([`On`]: a door onto it, or a shared wall); areas on that side that do not line it
//! (behind the row, or past the corridor's end) keep a small share, `LINING_FLOOR`, so a place
//! that only lies that way is still found when nothing lines the corridor there.

use nalgebra::Vector2;

use super::pieces::{Axis, BESIDE};
use super::{Context, Declared, Directional, On, Spatial, Spread};
use crate::belief::Belief;
use crate::map::Map;
use crate::result::StepKind;

/// The weight, relative to the row, of what lies on the side without lining the corridor: below
/// `support_cutoff` (0.02), so no later step spreads from it or counts it ("the last room at the
/// east end of the row on the south side of F10"), and above 0, to answer when no row exists.
pub(crate) const LINING_FLOOR: f64 = 0.01;

/// The radius (metres) of the part of a corridor with arms whose axis sides an area by it.
const LOCAL_REACH: f64 = 8.0;

/// The cosine between the direction named and a corridor's side under which the direction runs
/// along the corridor (more than 60 degrees off its sides): "the east side" of a corridor running
/// east is not one of its sides.
pub(crate) const ACROSS: f64 = 0.5;

pub(crate) struct Lining {
    /// Compass degrees counter-clockwise from east, north at 90.
    pub angle: f64,
    /// The tighteners' factor.
    pub tight: f64,
}

impl Spatial for Lining {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        super::directional::RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let side = Directional {
            angle: self.angle,
            tight: self.tight,
        }
        .apply(cx, landmarks)?;
        let on = On {
            tight: self.tight,
            side: false,
        }
        .apply(cx, landmarks)?;
        let top = on.b.max();
        if top <= 0.0 {
            return Ok(side);
        }
        let sides = self.sides(cx, super::first(landmarks)?, &on.b);
        let s_top = side.b.max();
        let w: Vec<f64> = side
            .b
            .w
            .iter()
            .zip(&on.b.w)
            .zip(&sides)
            .map(|((&s, &o), crisp)| match crisp {
                // Lining the corridor where its sides run across the direction named: on that
                // side of its axis or not, wherever the half-plane beyond the corridor falls.
                Some(c) if o > 0.0 => {
                    s_top * o / top * (LINING_FLOOR * LINING_FLOOR + (1.0 - LINING_FLOOR) * c)
                }
                _ => s * (LINING_FLOOR + (1.0 - LINING_FLOOR) * o / top),
            })
            .collect();
        let mut out = Spread::of(w)?;
        let note = side.note.map_or_else(String::new, |n| format!("{n}; "));
        let by_axis = if sides.iter().any(Option::is_some) {
            ", on that side of its axis"
        } else {
            ""
        };
        out.note = Some(format!(
            "{note}kept to the row that lines the corridor{by_axis}"
        ));
        Ok(out)
    }
}

impl Lining {
    /// For each area lining a corridor of the landmark's support, the share of those corridors'
    /// weight on whose named side it lies, by the corridor's own axis there: a corridor drawn
    /// askew has its rooms on the north side partly south of those on the south side. `None`
    /// for an area no corridor sides: not lining one, past its ends, or where the direction
    /// named runs along the corridor (more than [`ACROSS`] off its sides). By a junction of a
    /// corridor drawn with arms, where no one arm's axis holds, the walls the area turns to the
    /// corridor side it ([`contact_side`]).
    fn sides(&self, cx: &Context, landmark: &Belief, on: &Belief) -> Vec<Option<f64>> {
        let map = cx.map;
        let e = map.direction(self.angle);
        let mut on_side = vec![0.0; map.len()];
        let mut lined = vec![0.0; map.len()];
        for (j, lj) in cx.support(landmark) {
            if !cx.is_corridor(j) {
                continue;
            }
            let Some(whole) = Axis::of(map, &[j]) else {
                continue;
            };
            // A corridor drawn with arms is sided along the arm by each area (`Axis::local`).
            let straight = whole.straight(map, &[j]);
            for i in (0..map.len()).filter(|&i| i != j && on.w[i] > 0.0) {
                if map.gap_within(i, j, BESIDE).is_none() {
                    continue;
                }
                if let Some(s) = side_of(map, j, &whole, straight, i, &e, 0.0) {
                    lined[i] += lj;
                    on_side[i] += lj * s;
                }
            }
        }
        lined
            .iter()
            .zip(&on_side)
            .map(|(&l, &s)| (l > 0.0).then(|| s / l))
            .collect()
    }
}

/// How much of area `i`, which lines corridor `j` (whose whole axis is `whole`, `straight` or
/// drawn with arms), lies on the side of `j` that `e` points to: 1 or 0 by the corridor's axis
/// where `i` is (its centre more than `margin` metres off it), a share by the walls `i` turns to
/// the corridor by a junction ([`contact_side`]). `None` where no axis sides it: past the
/// corridor's ends, on its axis, or where `e` runs along the corridor there (more than
/// [`ACROSS`] off its sides).
pub(crate) fn side_of(
    map: &Map,
    j: usize,
    whole: &Axis,
    straight: bool,
    i: usize,
    e: &Vector2<f64>,
    margin: f64,
) -> Option<f64> {
    let c = map.areas[i].centroid;
    let axis = if straight {
        *whole
    } else {
        match Axis::local(map, &[j], c, LOCAL_REACH) {
            Some((a, true)) => a,
            // By a junction the part has arms too, and no one arm's axis sides the room: the
            // way from where it meets the corridor into the room does.
            _ => return contact_side(map, i, j, e),
        }
    };
    let t = axis.t(&c);
    if t < axis.lo || t > axis.hi {
        return None;
    }
    let cos = axis.across().dot(e);
    if cos.abs() < ACROSS {
        return None;
    }
    let off = axis.off(&c) * cos.signum();
    if off.abs() < margin {
        return None;
    }
    Some(if off > 0.0 { 1.0 } else { 0.0 })
}

/// Points sampled along each of a room's walls to tell how much of the wall faces the corridor.
const WALL_SAMPLES: u32 = 5;

/// Which side of corridor `j` area `i` lies on, by the walls where they meet: a wall of `i` with
/// the corridor beyond it faces the corridor (weighted by its length and how much of it does),
/// and the way into the room across that wall is the side. The share of those walls whose way points
/// where `e` points, counting only walls whose way runs across `e`'s sides; `None` when none
/// does (a room at the end of an arm, or in a corner between two arms that both run along `e`).
fn contact_side(map: &Map, i: usize, j: usize, e: &Vector2<f64>) -> Option<f64> {
    let (mut toward, mut across) = (0.0, 0.0);
    for seg in map.areas[i].shapes.iter().flat_map(|s| s.segments()) {
        // Into the room across the wall.
        let Some(n) = map.outward_normal(i, seg.a, seg.b).map(|n| -n) else {
            continue;
        };
        let (d, len) = (seg.b - seg.a, (seg.b - seg.a).norm());
        // A wall faces the corridor where the corridor lies just beyond it: a wall's thickness
        // out, and half a metre into the corridor. A room's side walls end at the corridor but
        // have the next room beyond them.
        let near = (0..WALL_SAMPLES)
            .map(|k| seg.a + d * ((f64::from(k) + 0.5) / f64::from(WALL_SAMPLES)))
            .filter(|p| map.contains(j, &(p - n * (BESIDE + 0.5))))
            .count();
        if near == 0 {
            continue;
        }
        let cos = n.dot(e);
        if cos.abs() < ACROSS {
            continue;
        }
        let w = len * near as f64;
        across += w;
        if cos > 0.0 {
            toward += w;
        }
    }
    (across > 0.0).then(|| toward / across)
}
