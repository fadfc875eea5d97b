//! "the middle one of the three conference rooms on the south side": with no reference to count
//! from, an ordinal picks within the group of candidates along the group's own long axis (the
//! principal axis of their centres). Only the middle one is defined that way; "the first" or
//! "the last" of a group need a reference or an end to count from: "the last room at the east
//! end" counts from the east end (the candidates by their centres' projection on east, the
//! farthest first; `|n|` picks, so "first" and "last" both name the one at the end, and "the
//! next-to-last" the one before it). Without either they are reported as not understood. A
//! group size written in the phrase ("the two labs") is checked against the candidates.

use nalgebra::{Matrix2, Vector2};

use super::order::target_index;
use super::{Context, Outcome, Selector};
use crate::belief::Belief;

pub(crate) struct Group {
    pub n: i64,
    /// The direction of the end the phrase counts from ("at the east end"), degrees.
    pub end: Option<f64>,
}

impl Selector for Group {
    fn name(&self) -> &'static str {
        "group"
    }

    fn select(&self, cx: &Context, candidates: &Belief, _: Option<&Belief>) -> Outcome {
        let cands = cx.candidates(candidates);
        match (self.n, self.end) {
            (0, _) => {}
            (n, Some(angle)) => return self.counted_from_end(cx, candidates, &cands, n, angle),
            (_, None) => {
                return Outcome::Ignored(
                    "counted from where? say from which place or in which direction".into(),
                )
            }
        }
        if cands.len() < 3 {
            return Outcome::Ignored(format!(
                "the middle one of {} candidate(s) is not defined",
                cands.len()
            ));
        }
        let pts: Vec<Vector2<f64>> = cands
            .iter()
            .map(|&j| cx.map.areas[j].centroid.coords)
            .collect();
        let mean = pts.iter().sum::<Vector2<f64>>() / pts.len() as f64;
        let cov = pts
            .iter()
            .map(|p| (p - mean) * (p - mean).transpose())
            .fold(Matrix2::zeros(), |a, b| a + b);
        let eig = cov.symmetric_eigen();
        let k = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
            0
        } else {
            1
        };
        let axis = eig.eigenvectors.column(k).into_owned();
        let mut line: Vec<(f64, usize)> = cands
            .iter()
            .zip(&pts)
            .map(|(&j, p)| ((p - mean).dot(&axis), j))
            .collect();
        super::sort_line(&mut line);
        let ranked: Vec<usize> = line.iter().map(|x| x.1).collect();
        let target = match target_index(0, ranked.len()) {
            Ok(t) => t,
            Err(why) => return Outcome::Ignored(why),
        };
        match cx.reweight_ranked(candidates, &ranked, target) {
            Some(b) => Outcome::Applied(
                b,
                format!(
                    "the middle of {} candidates in a row: {}",
                    ranked.len(),
                    cx.label(ranked[target as usize])
                ),
            ),
            None => Outcome::Ignored("no candidate left".into()),
        }
    }
}

impl Group {
    fn counted_from_end(
        &self,
        cx: &Context,
        candidates: &Belief,
        cands: &[usize],
        n: i64,
        angle: f64,
    ) -> Outcome {
        let v = cx.map.direction(angle);
        let mut line: Vec<(f64, usize)> = cands
            .iter()
            .map(|&j| (-cx.map.areas[j].centroid.coords.dot(&v), j))
            .collect();
        super::sort_line(&mut line);
        let ranked: Vec<usize> = line.iter().map(|x| x.1).collect();
        let k = n.unsigned_abs() as usize;
        if k > ranked.len() {
            return Outcome::Ignored(format!(
                "counted from the end, there are only {} candidate(s)",
                ranked.len()
            ));
        }
        match cx.reweight_ranked(candidates, &ranked, (k - 1) as f64) {
            Some(b) => Outcome::Applied(
                b,
                format!(
                    "number {k} of {} candidates counted from that end: {}",
                    ranked.len(),
                    cx.label(ranked[k - 1])
                ),
            ),
            None => Outcome::Ignored("no candidate left".into()),
        }
    }
}

/// A note when the group size the phrase gives does not fit the candidates.
pub(crate) fn check_count(cx: &Context, b: &Belief, said: usize) -> Option<String> {
    let strong = (0..b.w.len())
        .filter(|&j| b.w[j] >= 0.5 * b.max())
        .count()
        .max(1);
    let all = cx.candidates(b).len();
    (said < strong || said > all).then(|| {
        format!("the phrase speaks of {said}, the map leaves {strong} to {all} candidates")
    })
}
