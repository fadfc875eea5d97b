//! Comparatives: "the smaller auditorium just east of 109" is the smaller of the two areas that
//! fit the rest of the phrase best. A comparative compares two; ranking every area the rest lets
//! in, as a superlative does, would let a small area far from the constraint win.
//!
//! With `w` the belief and `s(j)` the score (log-size, signed), the pair `P` is the two
//! highest-weight candidates. The better of the pair keeps its weight, and every other area is
//! scaled by the loser's factor `exp(beta (s(loser) - s(winner)))`: near-equal sizes barely
//! change the order, as with the superlative's ratio ranking, and the areas outside the pair
//! drop with the loser. When the second and third candidates
//! tie there is no pair to compare (three equal restrooms): the comparative then ranks every
//! candidate like the superlative.

/// Re-weights `w` by the comparative; `None` when there is no pair (tied or a single candidate).
pub(crate) fn rank_pair(
    w: &mut [f64],
    score: impl Fn(usize) -> f64,
    beta: f64,
    fraction: f64,
) -> Option<()> {
    let top = w.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 {
        return None;
    }
    let mut c: Vec<usize> = (0..w.len())
        .filter(|&j| w[j] > 0.0 && w[j] >= fraction * top)
        .collect();
    c.sort_by(|&x, &y| w[y].total_cmp(&w[x]).then(x.cmp(&y)));
    if c.len() < 2 || (c.len() > 2 && w[c[2]] >= w[c[1]] * (1.0 - 1e-9)) {
        return None;
    }
    let (a, b) = (c[0], c[1]);
    let (winner, loser) = if score(b) > score(a) { (b, a) } else { (a, b) };
    let factor = (beta * (score(loser) - score(winner))).exp();
    if !factor.is_finite() {
        return None;
    }
    for (j, x) in w.iter_mut().enumerate() {
        if j != winner {
            *x *= factor;
        }
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::rank_pair;

    #[test]
    fn the_better_of_the_two_best_wins_not_the_best_of_all() {
        // Weights from a constraint; scores: area 2 is the best of all but only third in weight.
        let mut w = vec![0.4, 0.35, 0.2, 0.05];
        let score = |j: usize| [1.0, 2.0, 5.0, 0.0][j];
        rank_pair(&mut w, score, 3.0, 0.1).expect("a pair");
        assert!(w[1] > w[0] && w[1] > w[2], "{w:?}");
        // The loser and every area outside the pair are scaled alike.
        assert!((w[2] / w[0] - 0.2 / 0.4).abs() < 1e-12, "{w:?}");
    }

    #[test]
    fn no_pair_when_second_and_third_tie_or_one_candidate() {
        let mut w = vec![0.5, 0.25, 0.25];
        assert!(rank_pair(&mut w, |j| j as f64, 3.0, 0.1).is_none());
        assert_eq!(w, [0.5, 0.25, 0.25]);
        let mut w = vec![1.0, 0.01];
        assert!(rank_pair(&mut w, |j| j as f64, 3.0, 0.1).is_none());
    }
}
