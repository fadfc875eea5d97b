//! Ranking by a score among the candidates (paper Eq. 9, generalised): what direction, size,
//! shape and orientation adjectives, superlatives and "inside" use. The spatial relations
//! themselves (proximity, directional, between, ...) live in `relations/`, one file each.

use beliefnav_grammar::{NounPhrase, ShapeOrder, SizeOrder};
use nalgebra::Vector2;

use crate::map::geometry::P2;
use crate::map::Map;
use crate::rules::UpdateParams;

/// What a superlative's set is: the areas whose weight is within this fraction of the best.
const SET_FRACTION: f64 = 0.01;

/// The share of its hull an outline leaves empty that reads as a clear notch (a U, an L).
const NOTCH: f64 = 0.25;

/// Which of a noun phrase's size, orientation and shape adjectives [`rank_by_shape`] applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Adjectives {
    /// Those that say which areas the phrase speaks of ("the two long east-west corridors"):
    /// plain sizes, orientations and shapes. They go before a direction picks among the areas
    /// ("the lower of ...") and before a group's count is checked.
    Restrictive,
    /// Those that pick among them: comparatives and superlatives of size.
    Picking,
}

/// Ranks `w` by the size, orientation and shape adjectives of `np` of the one sort (`which`),
/// in that order; the rule of each one applied, for the chain.
///
/// Sizes are already scale-free: `(size / best size)^size_beta` among the candidates, so
/// near-equal areas stay near-equal instead of being stretched to [0, 1]. Shape and orientation
/// come from each area's principal axes: elongation `el = 1 - l2/l1` of its outline's second
/// moments, alignment `|cos(axis - angle)|`.
pub(crate) fn rank_by_shape(
    map: &Map,
    u: &UpdateParams,
    np: &NounPhrase,
    w: &mut [f64],
    which: Adjectives,
) -> Vec<String> {
    let mut rules = Vec::new();
    let picking = which == Adjectives::Picking;
    let sizes = np
        .sizes
        .iter()
        .filter(|s| (s.compares || s.extreme) == picking);
    for s in sizes {
        let size = |j: usize| match s.order {
            SizeOrder::Larger => map.areas[j].size.ln(),
            SizeOrder::Smaller => -map.areas[j].size.ln(),
            SizeOrder::Shorter => -length(map, j).ln(),
        };
        // A comparative compares two (relations/comparative.rs); with no pair it ranks all.
        let comparative = s.compares
            && crate::relations::comparative::rank_pair(w, size, u.size_beta, u.candidate_fraction)
                .is_some();
        if comparative {
            rules.push(format!("comparatives[{:?}] of the best two", s.token.text));
        } else {
            if s.extreme {
                // The set the rest of the phrase lets in, every member alike: a directional's
                // falling weight away from its landmark must not hide the biggest one.
                let top = w.iter().copied().fold(0.0, f64::max);
                for x in w.iter_mut().filter(|x| **x >= SET_FRACTION * top) {
                    *x = top;
                }
            }
            rank_by_ratio(w, size, u.size_beta, u.candidate_fraction);
            rules.push(format!("sizes[{:?}]", s.token.text));
        }
    }
    if picking {
        return rules;
    }
    for o in &np.orientations {
        let v = map.direction(o.angle);
        let along = |j: usize| {
            let (axis, el) = map.principal_axis(j);
            el * axis.dot(&v).abs()
        };
        rank_by(w, along, u.beta, u.candidate_fraction, None);
        rules.push(format!("orientations[{:?}]", o.token.text));
    }
    // "long" ranks over the candidates (the longest of them first, as a person picks the
    // long one among rooms); the others on an absolute scale (the ratio form): "the square
    // room" must not turn a room a little less square than its neighbour into the wrong one,
    // and a corner count or a notch is there or not.
    for (t, order) in &np.shapes {
        use crate::map::outline_shape::{corners, notch};
        let outline = |j: usize| &map.areas[j].shapes;
        let (beta, fraction) = (u.beta, u.candidate_fraction);
        match *order {
            ShapeOrder::Elongated => rank_by(w, |j| map.principal_axis(j).1, beta, fraction, None),
            // Minus the log of the aspect ratio (sqrt of the axes' second moments): a room a
            // tenth longer than wide costs a factor 0.6, one twice as long 0.03.
            ShapeOrder::Compact => rank_by_ratio(
                w,
                |j| 0.5 * (1.0 - map.principal_axis(j).1).max(1e-3).ln(),
                beta,
                fraction,
            ),
            // One corner off costs exp(-beta / 2).
            ShapeOrder::Sides(n) => rank_by_ratio(
                w,
                |j| -0.5 * (corners(outline(j)) as f64 - f64::from(n)).abs(),
                beta,
                fraction,
            ),
            // A notch of a quarter of the hull is a clear U or L.
            ShapeOrder::Notched => {
                rank_by_ratio(w, |j| (notch(outline(j)) / NOTCH).min(1.0), beta, fraction)
            }
        }
        rules.push(format!("shapes[{:?}]", t.text));
    }
    rules
}

/// Multiplies `w` by the paper's directional scaling (Eq. 9) generalised to any score:
/// gamma = exp(beta (t - 1)), with t the score normalised over the current candidates (areas
/// within `fraction` of the best weight; 0 means every area with weight). Normalising over the
/// candidates is what makes "the north exit" the northernmost *exit* whatever the map's size.
/// With `map`, the normalising range is at least the candidates' mean width, so two rooms of
/// one row a few centimetres apart are not stretched into "north" and "south".
pub fn rank_by(
    w: &mut [f64],
    score: impl Fn(usize) -> f64,
    beta: f64,
    fraction: f64,
    map: Option<&Map>,
) {
    let Some((cands, lo, hi)) = candidates(w, &score, fraction) else {
        return;
    };
    let width = map
        .map(|m| cands.iter().map(|&j| m.areas[j].size.sqrt()).sum::<f64>() / cands.len() as f64)
        .unwrap_or(0.0);
    let range = (hi - lo).max(width);
    if range.is_nan() || range <= 1e-9 {
        return;
    }
    // Measured down from the best candidate, so the best always has t = 1 (gamma = 1) even when
    // the range is floored by the candidates' width.
    for (j, x) in w.iter_mut().enumerate() {
        if *x > 0.0 {
            let t = (1.0 - (hi - score(j)) / range).clamp(0.0, 1.0);
            *x *= (beta * (t - 1.0)).exp();
        }
    }
}

/// The extent of area `j` along its long axis, metres (its floor area's square root when it
/// has no axis), at least a centimetre.
fn length(map: &Map, j: usize) -> f64 {
    crate::relations::pieces::Axis::of(map, &[j])
        .map_or(map.areas[j].size.sqrt(), |a| a.hi - a.lo)
        .max(0.01)
}

/// Multiplies `w` by exp(beta (score - best score)) over the candidates: for log-sizes this is
/// (size / best size)^beta.
pub fn rank_by_ratio(w: &mut [f64], score: impl Fn(usize) -> f64, beta: f64, fraction: f64) {
    let Some((_, _, hi)) = candidates(w, &score, fraction) else {
        return;
    };
    for (j, x) in w.iter_mut().enumerate() {
        if *x > 0.0 {
            *x *= (beta * (score(j) - hi).min(0.0)).exp();
        }
    }
}

/// The candidates (weight within `fraction` of the best) and the range of their scores.
fn candidates(
    w: &[f64],
    score: &impl Fn(usize) -> f64,
    fraction: f64,
) -> Option<(Vec<usize>, f64, f64)> {
    let top = w.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 {
        return None;
    }
    let cands: Vec<usize> = (0..w.len())
        .filter(|&j| w[j] > 0.0 && w[j] >= fraction * top)
        .collect();
    let lo = cands
        .iter()
        .map(|&j| score(j))
        .fold(f64::INFINITY, f64::min);
    let hi = cands
        .iter()
        .map(|&j| score(j))
        .fold(f64::NEG_INFINITY, f64::max);
    Some((cands, lo, hi))
}

/// Centroid projection helper for adjective ranking.
pub fn projection(map: &Map, j: usize, e: &Vector2<f64>) -> f64 {
    let c: P2 = map.areas[j].centroid;
    c.coords.dot(e)
}

/// How far inside an area its point towards a side stands from the wall there, at most (metres);
/// less in a small area (a quarter of the way from its centre).
const PART_INSIDE: f64 = 1.0;

/// The point of area `j` towards the direction `angle` (compass degrees): its outline's vertices
/// farthest that way (within a fifth of its depth that way of the farthest, 0.5 to 1.5 m: a
/// whole wall for a side, one vertex for a corner), their mean, moved towards the centroid by [`PART_INSIDE`] or a quarter of the way;
/// when that is not inside `j` (a notch at the corner), the farthest of those vertices moved so.
/// `None` when none is inside (a ring shape, a very concave area).
pub fn towards(map: &Map, j: usize, angle: f64) -> Option<P2> {
    let d = map.direction(angle);
    let a = &map.areas[j];
    let vertices: Vec<P2> = a
        .shapes
        .iter()
        .flat_map(|s| s.outer.iter().copied())
        .collect();
    let (near, far) = vertices
        .iter()
        .map(|p| p.coords.dot(&d))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    // A wall drawn a little askew is still the wall at that end: the band scales with the
    // area (a fifth of its depth that way, 0.5 to 1.5 m), so a small room's corner stays one
    // vertex.
    let band = (0.2 * (far - near)).clamp(0.5, 1.5);
    let tied: Vec<&P2> = vertices
        .iter()
        .filter(|p| p.coords.dot(&d) >= far - band)
        .collect();
    if tied.is_empty() {
        return None;
    }
    let mean = tied.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / tied.len() as f64;
    let inward = |c: Vector2<f64>| {
        let to_centre = a.centroid.coords - c;
        let step = (to_centre.norm() / 4.0).min(PART_INSIDE);
        Some(P2::from(c + to_centre.try_normalize(1e-12)? * step))
    };
    // The mean of a notched corner's vertices can fall in the notch, outside the area: then
    // the vertex farthest that way whose inward point is inside stands for the corner.
    let mut tied = tied;
    tied.sort_by(|p, q| q.coords.dot(&d).total_cmp(&p.coords.dot(&d)));
    std::iter::once(mean)
        .chain(tied.iter().map(|p| p.coords))
        .filter_map(inward)
        .find(|p| map.contains(j, p))
}
