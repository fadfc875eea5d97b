//! "along the south wall", "the office on the outside wall", "on the outside wall of the west
//! wing": areas on the building's outline (outline.rs), on its side facing the direction named
//! (outline pieces whose outward normal is within 45 degrees of it), near the landmark if the
//! phrase names one.
//!
//! `w(j) = max_e exp(-g(j,e)^2 / (2 sigma^2)) * near(j)` over the outline pieces `e` facing
//! that way, `g` the gap from `j` to the piece (0 for a wall of `j` itself), `sigma =
//! wall_sigma * tight`. For a landmark `L`, `near(j) = sum_i L(i) k(i,j) (1 - L(j) / max L)`
//! with `k = 1` for `j` inside `i`, else `exp(-(g(i,j)^2 + cw r(i,j)^2) / (2 sigma^2))` as in
//! Eq. 12 (without one, `near = 1`): "the outside wall of the west wing" is what lies in the
//! wing or by it on the building's outline, not the wing itself.

use super::outline::outline;
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) struct Wall {
    /// The side of the outline (compass angle as the directions of the RON); any when `None`.
    pub angle: Option<f64>,
    pub tight: f64,
}

pub(crate) const RON: Declared = Declared {
    phrases: &["wall_prepositions", "walls", "outer_walls"],
    params: &[
        "wall_sigma",
        "outline_probe",
        "centroid_weight",
        "support_cutoff",
        "max_support",
    ],
};

impl Spatial for Wall {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let map = cx.map;
        let support = landmarks
            .first()
            .map(|l| l.support(cx.p.support_cutoff, cx.p.max_support))
            .unwrap_or_default();
        let on: Vec<usize> = support.iter().map(|s| s.0).collect();
        let facing = self.angle.map(|a| map.direction(a));
        let pieces: Vec<_> = outline(cx, &on)
            .into_iter()
            .filter(|p| facing.is_none_or(|e| p.out.dot(&e) >= std::f64::consts::FRAC_1_SQRT_2))
            .collect();
        let side = match self.angle {
            Some(a) => format!("side facing {a:.0} deg"),
            None => "outline".to_string(),
        };
        if pieces.is_empty() {
            return Err(format!(
                "frame: map; the building has no {side} with nothing mapped beyond it"
            ));
        }
        let sigma = cx.p.wall_sigma * self.tight;
        let mut w = vec![0.0; map.len()];
        for piece in &pieces {
            w[piece.area] = 1.0;
            let m = piece.mid();
            for j in map.within_box(m, m, 3.0 * sigma) {
                if !map.same_level(j, piece.area) {
                    continue;
                }
                let g = (map.closest_point(j, &m) - m).norm();
                let x = (-g * g / (2.0 * sigma * sigma)).exp();
                w[j] = f64::max(w[j], x);
            }
        }
        if let Some(l) = landmarks.first().filter(|_| !support.is_empty()) {
            let inside: Vec<Vec<usize>> = support.iter().map(|s| map.inside(s.0)).collect();
            let top = l.max();
            for (j, x) in w.iter_mut().enumerate() {
                if *x > 0.0 {
                    let near: f64 = support
                        .iter()
                        .zip(&inside)
                        .map(|(&(i, li), within)| {
                            if within.contains(&j) {
                                return li;
                            }
                            let g = map.gap(i, j);
                            let c = map.areas[j].centroid;
                            let r = (c - map.closest_point(i, &c)).norm();
                            let d2 = g * g + cx.p.centroid_weight * r * r;
                            li * (-d2 / (2.0 * sigma * sigma)).exp()
                        })
                        .sum();
                    // The landmark is not on its own wall: what is on it is inside or by it.
                    *x *= near * (1.0 - l.w[j] / top).max(0.0);
                }
            }
        }
        let on_it = pieces
            .iter()
            .map(|p| p.area)
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        match Belief::from_weights(w) {
            Some(b) => Spread::with(b,
                format!(
                    "frame: map; the building's {side}: walls of {on_it} areas with nothing mapped beyond them{}",
                    if support.is_empty() { "" } else { ", near the landmark" }
                ),
            ),
            None => Err(format!(
                "frame: map; no area of the landmark lies on the building's {side}"
            )),
        }
    }
}
