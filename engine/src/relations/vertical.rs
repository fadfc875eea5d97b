//! "the restroom above the lobby", "the room below X", "directly above X": the floor `step`
//! levels up (down) over the landmark's footprint. Levels are the map's (IMDF level labels,
//! OSM `level`, RON `level`), ordered by `map::levels`; the target level of a support area `i`
//! is the `|step|`-th level above (below) its own among the levels of areas whose footprint
//! overlaps `i`'s, so a campus of several buildings keeps to `i`'s building.
//!
//! On the target level each area `j` gets
//! `sum_i L(i) (ov(i,j) + vertical_near_weight exp(-g(i,j)^2 / (2 sigma^2)) + vertical_level_weight)`,
//! with `ov` the share of the smaller footprint inside the other (sampled on a grid), `g` the
//! plan gap between the two polygons and `sigma = vertical_sigma * tight` (RON `updates`). The
//! level term keeps that floor in play for a head of a kind that is not right overhead.
//!
//! With no level there (a single-floor plan, or the top floor), "above" and "below" are read on
//! the plan, as the directions of `directional_prepositions` (north and south), and the trace
//! says so.

use super::Directional;
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::{self, geometry, Map};
use crate::result::StepKind;

pub(crate) struct Vertical {
    /// Levels up (negative: down).
    pub step: i64,
    /// The plan direction of the same word, for maps without a level there.
    pub angle: f64,
    pub tight: f64,
}

/// Indexes into `levels` of the levels area `j` is on.
fn ranks(levels: &[(f64, String)], map: &Map, j: usize) -> Vec<usize> {
    let a = &map.areas[j];
    (0..levels.len())
        .filter(|&k| map::on_level(a, &levels[k].1))
        .collect()
}

/// The share of the smaller of two footprints that lies inside the other, from a grid of
/// sample points over the smaller one's box.
pub(crate) fn overlap(map: &Map, a: usize, b: usize) -> f64 {
    const N: usize = 12;
    let (small, big) = if map.areas[a].size <= map.areas[b].size {
        (a, b)
    } else {
        (b, a)
    };
    let s = &map.areas[small];
    let t = &map.areas[big];
    if s.hi.x < t.lo.x || t.hi.x < s.lo.x || s.hi.y < t.lo.y || t.hi.y < s.lo.y {
        return 0.0;
    }
    let (mut inside, mut all) = (0usize, 0usize);
    for u in 0..N {
        for v in 0..N {
            let p = geometry::P2::new(
                s.lo.x + (u as f64 + 0.5) / N as f64 * (s.hi.x - s.lo.x),
                s.lo.y + (v as f64 + 0.5) / N as f64 * (s.hi.y - s.lo.y),
            );
            if s.shapes.iter().any(|sh| sh.contains(&p)) {
                all += 1;
                inside += usize::from(t.shapes.iter().any(|sh| sh.contains(&p)));
            }
        }
    }
    if all == 0 {
        0.0
    } else {
        inside as f64 / all as f64
    }
}

pub(crate) const RON: Declared = Declared {
    phrases: &["vertical_prepositions"],
    params: &[
        "vertical_sigma",
        "vertical_near_weight",
        "vertical_level_weight",
        "support_cutoff",
        "max_support",
    ],
};

impl Spatial for Vertical {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let Some(l) = landmarks.first() else {
            return Err("no landmark".into());
        };
        let (map, p) = (cx.map, cx.p);
        let levels = map::levels(map);
        let sigma = p.vertical_sigma * self.tight;
        let up = self.step > 0;
        let mut out = vec![0.0; map.len()];
        let mut notes: Vec<String> = Vec::new();
        for (i, li) in l.support(p.support_cutoff, p.max_support) {
            let own = ranks(&levels, map, i);
            let Some(&base) = (if up {
                own.iter().max()
            } else {
                own.iter().min()
            }) else {
                continue;
            };
            let a = &map.areas[i];
            let near = map.within_box(a.lo, a.hi, 3.0 * sigma);
            // The levels over (under) this footprint, nearest first.
            let mut over: Vec<usize> = near
                .iter()
                .filter(|&&j| j != i && overlap(map, i, j) > 0.0)
                .flat_map(|&j| ranks(&levels, map, j))
                .filter(|&r| if up { r > base } else { r < base })
                .collect();
            over.sort_unstable();
            over.dedup();
            if !up {
                over.reverse();
            }
            let Some(&target) = over.get(self.step.unsigned_abs() as usize - 1) else {
                continue;
            };
            let label = &levels[target].1;
            for (j, b) in map.areas.iter().enumerate() {
                if j != i && map::on_level(b, label) {
                    out[j] += li * p.vertical_level_weight;
                }
            }
            for &j in &near {
                if j == i || !map::on_level(&map.areas[j], label) {
                    continue;
                }
                let g = geometry::gap(&a.shapes, &map.areas[j].shapes);
                let s = overlap(map, i, j)
                    + p.vertical_near_weight * (-g * g / (2.0 * sigma * sigma)).exp();
                out[j] += li * s;
            }
            if notes.len() < 2 {
                notes.push(format!(
                    "frame: levels; {} is on level `{}`, the level {} its footprint is `{label}`",
                    cx.label(i),
                    levels[base].1,
                    if up { "over" } else { "under" }
                ));
            }
        }
        if let (false, Some(b)) = (notes.is_empty(), Belief::from_weights(out)) {
            return Spread::with(b, notes.join(", and "));
        }
        // No level there: the word's plan direction, like any directional preposition.
        let plan = Directional {
            angle: self.angle,
            tight: self.tight,
        };
        let why = if levels.len() < 2 {
            "this map has one level".to_string()
        } else {
            format!(
                "no level {} the landmark",
                if up { "above" } else { "below" }
            )
        };
        match plan.apply(cx, &[l]).ok().map(|s| s.b) {
            Some(b) => Spread::with(
                b,
                format!(
                    "frame: map; {why}, so it reads as a side on the plan ({:.0} deg)",
                    self.angle
                ),
            ),
            None => Err(format!(
                "{why}, and no area lies on that side of it on the plan"
            )),
        }
    }
}

/// "on the floor above the lobby", "two floors down from X": every area of the level `step`
/// levels from each support area's own (in `map::levels` order), weighted `L(i)`. Unlike
/// [`Vertical`] the footprint does not matter: the floor is meant, not what is over the lobby.
pub(crate) struct Floor {
    /// Levels up (negative: down).
    pub step: i64,
}

pub(crate) const FLOOR_RON: Declared = Declared {
    phrases: &["level_steps"],
    params: &["support_cutoff", "max_support"],
};

impl Spatial for Floor {
    fn kind(&self) -> StepKind {
        StepKind::Level
    }

    fn declared(&self) -> Declared {
        FLOOR_RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let l = super::first(landmarks)?;
        let map = cx.map;
        let levels = map::levels(map);
        let mut out = vec![0.0; map.len()];
        let mut notes: Vec<String> = Vec::new();
        for (i, li) in l.support(cx.p.support_cutoff, cx.p.max_support) {
            let own = ranks(&levels, map, i);
            // An area on two levels (stairs tagged "0;1") counts from its top going up, its
            // bottom going down.
            let base = if self.step > 0 {
                own.iter().max()
            } else {
                own.iter().min()
            };
            let Some(target) = base
                .and_then(|&b| usize::try_from(b as i64 + self.step).ok())
                .and_then(|t| levels.get(t))
            else {
                continue;
            };
            let label = &target.1;
            for (j, a) in map.areas.iter().enumerate() {
                if map::on_level(a, label) {
                    out[j] += li;
                }
            }
            if notes.len() < 2 {
                notes.push(format!(
                    "frame: levels; {} is on level `{}`: {} floor(s) {} is `{label}`",
                    cx.label(i),
                    map.areas[i].level.as_deref().unwrap_or("?"),
                    self.step.unsigned_abs(),
                    if self.step > 0 { "up" } else { "down" },
                ));
            }
        }
        if notes.is_empty() {
            let known: Vec<String> = levels.iter().map(|l| format!("`{}`", l.1)).collect();
            return Err(if known.len() < 2 {
                "this map has one level".to_string()
            } else {
                format!(
                    "no level {} {} the landmark's; the map has {}",
                    self.step.unsigned_abs(),
                    if self.step > 0 { "above" } else { "below" },
                    known.join(", ")
                )
            });
        }
        Spread::noted(out, notes.join(", and "))
    }
}
