//! "the middle one of the three conference rooms on the south side": with no reference to count
//! from, an ordinal picks within the group of candidates along the group's own long axis (the
//! principal axis of their centres). Only the middle one is defined that way; "the first" or
//! "the last" of a group need a reference or a direction, so they are reported as not
//! understood. A group size written in the phrase ("the two labs") is checked against the
//! candidates.

use nalgebra::{Matrix2, Vector2};

use super::order::target_index;
use super::{Context, Outcome, Selector};
use crate::belief::Belief;

pub(crate) struct Group {
    pub n: i64,
}

impl Selector for Group {
    fn name(&self) -> &'static str {
        "group"
    }

    fn select(&self, cx: &Context, candidates: &Belief, _: Option<&Belief>) -> Outcome {
        if self.n != 0 {
            return Outcome::Ignored(
                "counted from where? say from which place or in which direction".into(),
            );
        }
        let cands = cx.candidates(candidates);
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
