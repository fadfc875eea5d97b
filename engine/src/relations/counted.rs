//! "two doors east of X" (RON `counts`) and "the second office east of X" (the head's
//! `ordinals`, counting only areas like the head): the areas in line with X in the direction `e`
//! (their centres within X's half-width of the line through X's centre, `uncounted_categories`
//! such as corridors and exits passed over), ranked by distance along `e`; the `n`-th gets
//! `exp(-(rank - n)^2 / 0.5)`, its neighbours in the ranking a little. Only areas within
//! `3 sigma directional_spread (n + 1)` of X by polygon gap are looked at. With fewer than `n` in
//! line, the count goes along the corridors X opens onto (`corridor_categories`): the areas
//! bordering them, both sides, ahead of X's centre along `e` ("the second office east of the
//! lobby" when the lobby's own row has one office east of it). A landmark area with no `n`-th
//! area either way says nothing.

use nalgebra::Vector2;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::TIE_METRES;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["counts", "ordinals", "directions"],
    params: &[
        "rho",
        "sigma_min",
        "sigma_max",
        "directional_spread",
        "uncounted_categories",
        "corridor_categories",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Counted {
    /// Compass degrees counter-clockwise from east, north at 90.
    pub angle: f64,
    /// Which one in line, from 1.
    pub n: usize,
    /// Only areas it marks are counted ("the second *office* east of X").
    pub like: Option<Vec<bool>>,
}

impl Counted {
    /// The areas bordering the corridors area `i` borders (both sides), ahead of `i`'s centre
    /// along `e`, nearest first, as `(ahead, area)`.
    fn along_corridors(&self, cx: &Context, i: usize, e: &Vector2<f64>) -> Vec<(f64, usize)> {
        let ci = cx.map.areas[i].centroid;
        let mut seen = vec![false; cx.map.len()];
        let mut line = Vec::new();
        for &(k, _, _) in cx.map.touching[i].iter().filter(|t| cx.is_corridor(t.0)) {
            for &(j, _, _) in &cx.map.touching[k] {
                let unlike = self.like.as_ref().is_some_and(|l| !l[j]);
                if j == i || seen[j] || cx.uncounted(j) || unlike {
                    continue;
                }
                seen[j] = true;
                let ahead = (cx.map.areas[j].centroid - ci).dot(e);
                if ahead > TIE_METRES {
                    line.push((ahead, j));
                }
            }
        }
        super::sort_line(&mut line);
        line
    }
}

impl Spatial for Counted {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let n = self.n;
        let e = cx.map.direction(self.angle);
        let u = Vector2::new(-e.y, e.x);
        let mut out = vec![0.0; cx.map.len()];
        for (i, li) in cx.support(landmark) {
            let a = &cx.map.areas[i];
            let across = a
                .shapes
                .iter()
                .flat_map(|s| s.outer.iter())
                .map(|p| (p - a.centroid).dot(&u).abs())
                .fold(0.0, f64::max);
            let reach = 3.0 * cx.sigma(i, cx.p.directional_spread) * (n as f64 + 1.0);
            let mut line: Vec<(f64, usize)> = cx
                .map
                .around(i, reach)
                .into_iter()
                .filter(|&j| j != i && !cx.uncounted(j) && self.like.as_ref().is_none_or(|l| l[j]))
                // Within `reach` by polygon gap, whichever way the map is turned (`around` only
                // narrows the search by boxes).
                .filter(|&j| cx.map.gap_within(i, j, reach).is_some())
                .filter_map(|j| {
                    let d = cx.map.areas[j].centroid - a.centroid;
                    let (ahead, side) = (d.dot(&e), d.dot(&u).abs());
                    // A centre exactly level with X, or exactly on the edge of its line, is
                    // decided alike at any angle.
                    (ahead > TIE_METRES && side <= across + TIE_METRES).then_some((ahead, j))
                })
                .collect();
            super::sort_line(&mut line);
            if line.len() < n {
                line = self.along_corridors(cx, i, &e);
            }
            if line.len() < n {
                // No n-th area in line from this landmark: it says nothing here.
                continue;
            }
            for (rank, (_, j)) in line.iter().enumerate() {
                let off = rank as f64 + 1.0 - n as f64;
                out[*j] += li * (-(off * off) / 0.5).exp();
            }
        }
        Spread::of(out)
    }
}
