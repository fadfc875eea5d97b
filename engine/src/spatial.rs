//! The spatial update functions: proximity (paper Eq. 12), directional (Eq. 13) and the
//! relations the paper lacks (between, across, containment). Each maps a landmark belief to a
//! new belief over areas.
//!
//! Every function spreads from the landmark's *support* (its few strongest areas), so a
//! multi-modal landmark ("the phone booth" with four candidates) spreads around each of its
//! areas, and only areas near the support are visited (via the map's BVH).
//! Distances are polygon gaps, not centroid distances: "next to" means sharing a wall, and the
//! Gaussian is evaluated per area rather than integrated, which would favour big areas.

use nalgebra::Vector2;

use crate::belief::Belief;
use crate::map::geometry::{self, P2};
use crate::map::Map;
use crate::rules::UpdateParams;

/// Shared context of the spatial updates.
pub struct Spatial<'a> {
    pub map: &'a Map,
    pub p: &'a UpdateParams,
}

impl Spatial<'_> {
    fn sigma(&self, i: usize, spread: f64) -> f64 {
        (self.p.rho * self.map.areas[i].size)
            .sqrt()
            .clamp(self.p.sigma_min, self.p.sigma_max)
            * spread
    }

    fn support(&self, b: &Belief) -> Vec<(usize, f64)> {
        b.support(self.p.support_cutoff, self.p.max_support)
    }

    /// Removes the landmark itself: "near X" is never X.
    fn exclude_support(&self, out: &mut [f64], landmark: &Belief) {
        let top = landmark.max();
        if top > 0.0 {
            for (o, l) in out.iter_mut().zip(&landmark.w) {
                *o *= (1.0 - l / top).max(0.0);
            }
        }
    }

    /// Distance from the centre of `j` to area `i`, which breaks ties between areas touching it.
    fn reach(&self, i: usize, j: usize) -> (f64, Vector2<f64>) {
        let c = self.map.areas[j].centroid;
        let q = self.map.closest_point(i, &c);
        ((c - q).norm(), c - q)
    }

    /// Eq. 12: a Gaussian around each support area, sigma^2 = rho |B| (clamped), times `spread`.
    pub fn proximity(&self, landmark: &Belief, spread: f64) -> Option<Belief> {
        let mut out = vec![0.0; self.map.len()];
        for (i, li) in self.support(landmark) {
            let sigma = self.sigma(i, spread);
            let radius = 4.0 * sigma;
            for j in self.map.around(i, radius) {
                if j == i {
                    continue;
                }
                let Some(g) = self.map.gap_within(i, j, radius) else {
                    continue;
                };
                let (r, _) = self.reach(i, j);
                let d2 = g * g + self.p.centroid_weight * r * r;
                out[j] += li * (-d2 / (2.0 * sigma * sigma)).exp();
            }
        }
        self.exclude_support(&mut out, landmark);
        Belief::from_weights(out)
    }

    /// Whether "on the west side of X" means inside X: X (its top area) contains other areas.
    pub fn is_container(&self, landmark: &Belief) -> bool {
        self.support(landmark)
            .first()
            .is_some_and(|&(i, _)| !self.map.inside(i).is_empty())
    }

    /// Eq. 13: the proximity Gaussian masked to the half-plane beyond the landmark in direction
    /// `angle`. The half-plane starts at the landmark's boundary (the direction is taken from the
    /// closest point of the landmark), so "north of the hallway" covers the whole north row and
    /// not only the rooms north of the hallway's centroid; cos^sharpness softens the mask edge.
    pub fn directional(&self, landmark: &Belief, angle: f64, tight: f64) -> Option<Belief> {
        let e = self.map.direction(angle);
        let mut out = vec![0.0; self.map.len()];
        for (i, li) in self.support(landmark) {
            let sigma = self.sigma(i, self.p.directional_spread * tight);
            let radius = 4.0 * sigma;
            for j in self.map.around(i, radius) {
                if j == i {
                    continue;
                }
                let (r, v) = self.reach(i, j);
                if r < 1e-6 {
                    continue;
                }
                let cos = v.dot(&e) / r;
                if cos <= 0.0 {
                    continue;
                }
                let Some(g) = self.map.gap_within(i, j, radius) else {
                    continue;
                };
                let d2 = g * g + self.p.centroid_weight * r * r;
                out[j] += li
                    * (-d2 / (2.0 * sigma * sigma)).exp()
                    * cos.powf(self.p.directional_sharpness);
            }
        }
        self.exclude_support(&mut out, landmark);
        Belief::from_weights(out)
    }

    /// "Two doors east of X": the areas in line with X in direction `angle` (their centres
    /// within X's half-width of the line, `uncounted_categories` such as corridors and exits
    /// excepted), ranked by distance; the `n`-th
    /// gets the mass, its neighbours in the ranking a little.
    /// With `like`, only areas it marks are counted ("the second *office* east of X").
    pub fn counted(
        &self,
        landmark: &Belief,
        angle: f64,
        n: usize,
        like: Option<&[bool]>,
    ) -> Option<Belief> {
        let e = self.map.direction(angle);
        let u = Vector2::new(-e.y, e.x);
        let mut out = vec![0.0; self.map.len()];
        for (i, li) in self.support(landmark) {
            let a = &self.map.areas[i];
            let across = a
                .shapes
                .iter()
                .flat_map(|s| s.outer.iter())
                .map(|p| (p - a.centroid).dot(&u).abs())
                .fold(0.0, f64::max);
            let reach = 3.0 * self.sigma(i, self.p.directional_spread) * (n as f64 + 1.0);
            let mut line: Vec<(f64, usize)> = self
                .map
                .around(i, reach)
                .into_iter()
                .filter(|&j| {
                    j != i
                        && !self.in_list(j, &self.p.uncounted_categories)
                        && like.is_none_or(|l| l[j])
                })
                .filter_map(|j| {
                    let d = self.map.areas[j].centroid - a.centroid;
                    let (ahead, side) = (d.dot(&e), d.dot(&u).abs());
                    (ahead > 0.0 && side <= across).then_some((ahead, j))
                })
                .collect();
            line.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            if line.len() < n {
                // No n-th area in line from this landmark: it says nothing here.
                continue;
            }
            for (rank, (_, j)) in line.iter().enumerate() {
                let off = rank as f64 + 1.0 - n as f64;
                out[*j] += li * (-(off * off) / 0.5).exp();
            }
        }
        Belief::from_weights(out)
    }

    fn is_corridor(&self, j: usize) -> bool {
        self.in_list(j, &self.p.corridor_categories)
    }

    /// Whether area `j`'s category or subcategory is in `list`.
    fn in_list(&self, j: usize, list: &[String]) -> bool {
        self.map.areas[j].is_any_of(list)
    }

    /// "At the north end of X": the areas inside X (or, for a spread-out X such as "the south
    /// side", X's own areas), ranked by how far they lie in direction `angle`.
    pub fn inside(&self, landmark: &Belief, angle: f64) -> Option<Belief> {
        let e = self.map.direction(angle);
        let mut base = vec![0.0; self.map.len()];
        let support = self.support(landmark);
        let mut contained = false;
        for &(i, li) in &support {
            for j in self.map.inside(i) {
                base[j] += li;
                contained = true;
            }
        }
        if !contained {
            for &(i, li) in &support {
                base[i] += li;
            }
        }
        rank_by(
            &mut base,
            |j| self.map.areas[j].centroid.coords.dot(&e),
            self.p.inside_beta,
            0.0,
            None,
        );
        Belief::from_weights(base)
    }

    /// "At the end of X": areas near the ends of X along its length (the principal axis of its
    /// support's outline, so a corridor drawn as several segments has the ends of the whole).
    /// With `away_from` ("the far end"), only the end farther from that point.
    pub fn end(&self, landmark: &Belief, away_from: Option<P2>) -> Option<Belief> {
        let support = self.support(landmark);
        let pts: Vec<P2> = support
            .iter()
            .flat_map(|&(i, _)| {
                self.map.areas[i]
                    .shapes
                    .iter()
                    .flat_map(|s| s.outer.iter().copied())
            })
            .collect();
        if pts.len() < 2 {
            return None;
        }
        let mean = pts.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / pts.len() as f64;
        let cov = pts.iter().fold(nalgebra::Matrix2::zeros(), |c, p| {
            let d = p.coords - mean;
            c + d * d.transpose()
        });
        let eig = cov.symmetric_eigen();
        let k = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
            0
        } else {
            1
        };
        let axis: Vector2<f64> = eig.eigenvectors.column(k).into_owned();
        let proj = |p: &P2| (p.coords - mean).dot(&axis);
        let lo = pts
            .iter()
            .copied()
            .min_by(|a, b| proj(a).total_cmp(&proj(b)))?;
        let hi = pts
            .iter()
            .copied()
            .max_by(|a, b| proj(a).total_cmp(&proj(b)))?;
        // The end point is the middle of the outline's extreme edge, not one corner of it.
        let width = (self.p.sigma_min).max(1.0);
        let end_at = |extreme: P2| {
            let near: Vec<&P2> = pts
                .iter()
                .filter(|p| (proj(p) - proj(&extreme)).abs() <= width)
                .collect();
            P2::from(near.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / near.len() as f64)
        };
        let mut ends = vec![end_at(lo), end_at(hi)];
        if let Some(from) = away_from {
            ends.sort_by(|a, b| (b - from).norm().total_cmp(&(a - from).norm()));
            ends.truncate(1);
        }
        let sigma = self.p.sigma_min;
        let mut out = vec![0.0; self.map.len()];
        for e in &ends {
            let level = self.map.areas[support[0].0].level.clone();
            for j in self.map.within_box(*e, *e, 3.0 * sigma) {
                if self.map.areas[j].level != level {
                    continue;
                }
                let d = (self.map.closest_point(j, e) - e).norm();
                out[j] += (-(d * d) / (2.0 * sigma * sigma)).exp();
            }
        }
        Belief::from_weights(out)
    }

    /// "In X": the areas inside X, and X itself.
    pub fn containment(&self, landmark: &Belief) -> Option<Belief> {
        let mut out = vec![0.0; self.map.len()];
        for (i, li) in self.support(landmark) {
            out[i] += li;
            for j in self.map.inside(i) {
                out[j] += li;
            }
        }
        Belief::from_weights(out)
    }

    /// "Between X and Y": for each pair of support areas, a band along the segment joining
    /// their centres (areas the segment crosses, centres near it, strictly between the ends).
    /// Each pair spreads its mass over its band, so a tight pair ("the office between 113 and
    /// 115") concentrates while a far pair spreads thin; closer pairs also weigh more.
    pub fn between(&self, first: &Belief, second: &Belief) -> Option<Belief> {
        let mut out = vec![0.0; self.map.len()];
        let (s1, s2) = (self.support(first), self.support(second));
        for &(i, li) in &s1 {
            for &(k, lk) in &s2 {
                if i == k || !self.map.same_level(i, k) {
                    continue;
                }
                let (a, b) = (self.map.areas[i].centroid, self.map.areas[k].centroid);
                let seg = b - a;
                let len = seg.norm();
                if len < 1e-6 {
                    continue;
                }
                let sigma = (self.p.between_width * len).max(self.p.between_sigma_min);
                let lo = a.inf(&b);
                let hi = a.sup(&b);
                let mut band: Vec<(usize, f64)> = Vec::new();
                for j in self.map.within_box(lo, hi, 2.0 * sigma) {
                    if j == i || j == k || !self.map.same_level(i, j) {
                        continue;
                    }
                    let c = self.map.areas[j].centroid;
                    let t = (c - a).dot(&seg) / (len * len);
                    if t <= 0.0 || t >= 1.0 {
                        continue;
                    }
                    let perp = ((c - a) - seg * t).norm();
                    let d = geometry::segment_gap(&a, &b, &self.map.areas[j].shapes);
                    let d2 = d * d + self.p.centroid_weight * perp * perp;
                    band.push((j, (-d2 / (2.0 * sigma * sigma)).exp()));
                }
                // An ambiguous landmark ("between 108 and the stairs") means the pair that is
                // closest together: weigh pairs by 1 / distance^2.
                let total: f64 = band.iter().map(|x| x.1).sum();
                let pair =
                    li * lk / (len * len + self.p.between_sigma_min * self.p.between_sigma_min);
                if total > 0.0 {
                    for (j, v) in band {
                        out[j] += pair * v / total;
                    }
                }
            }
        }
        Belief::from_weights(out)
    }

    /// "Across (the hall) from X": areas on the far side of a corridor X opens onto, facing X.
    /// The wall X shares with the corridor fixes the corridor's local axis, which handles bends.
    pub fn across(&self, landmark: &Belief) -> Option<Belief> {
        let mut out = vec![0.0; self.map.len()];
        let is_corridor = |j: usize| self.is_corridor(j);
        for (i, li) in self.support(landmark) {
            let ci = self.map.areas[i].centroid;
            let sigma = (self.map.areas[i].size.sqrt() / 2.0).max(self.p.across_sigma_min);
            for &(k, _, wall) in self.map.touching[i].iter().filter(|t| is_corridor(t.0)) {
                let n = wall - ci;
                if n.norm() < 1e-9 {
                    continue;
                }
                let n = n / n.norm();
                let u = Vector2::new(-n.y, n.x);
                for &(j, _, _) in &self.map.touching[k] {
                    if j == i || is_corridor(j) {
                        continue;
                    }
                    let cj = self.map.areas[j].centroid;
                    if (cj - wall).dot(&n) <= 0.0 {
                        continue;
                    }
                    let along = (cj - ci).dot(&u);
                    out[j] += li * (-(along * along) / (2.0 * sigma * sigma)).exp();
                }
            }
        }
        Belief::from_weights(out)
    }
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
