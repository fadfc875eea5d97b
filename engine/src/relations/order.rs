//! "the third room from the west exit", "the second office from the east end", "counting from
//! the west wing": the candidates (rooms only: `uncounted_categories` are passed over unless
//! the head asks for them) sorted by distance from the reference; the n-th gets
//! `exp(-(rank - n)^2 / 0.5)`. Negative ordinals count from the far end (-1 the last), 0 is
//! the middle one.

use super::{Context, Outcome, Selector};
use crate::belief::Belief;

pub(crate) struct Order {
    /// The head's ordinal (1 when the phrase gave none: "the room from X" is the first).
    pub n: i64,
    /// The reference is a side ("from the west"), a spread region whose areas may be counted.
    pub side: bool,
    /// The reference is only a direction ("from the east end", "counting from the north"): the
    /// candidates are counted from their own end on that side, by how far they lie that way
    /// (compass degrees, north 90), not from the areas at that edge of the whole map.
    pub end: Option<f64>,
}

/// The 0-based index an ordinal names among `len` ranked areas.
pub(crate) fn target_index(n: i64, len: usize) -> Result<f64, String> {
    let len_i = len as i64;
    match n {
        0 if len % 2 == 1 => Ok((len / 2) as f64),
        0 => Err(format!("{len} candidates have no single middle one")),
        n if n > 0 && n <= len_i => Ok((n - 1) as f64),
        n if n < 0 && -n <= len_i => Ok((len_i + n) as f64),
        n => Err(format!(
            "the phrase counts to {} but only {len} candidates are in line",
            n.abs()
        )),
    }
}

impl Selector for Order {
    fn name(&self) -> &'static str {
        "order"
    }

    fn select(&self, cx: &Context, candidates: &Belief, landmark: Option<&Belief>) -> Outcome {
        if let Some(angle) = self.end {
            let e = cx.map.direction(angle);
            let all = cx.candidates(candidates);
            let counted: Vec<usize> = all.iter().copied().filter(|&j| !cx.uncounted(j)).collect();
            let far = |j: usize| {
                let c = cx.map.areas[j].centroid;
                -(c.x * e.x + c.y * e.y)
            };
            let line: Vec<(f64, usize)> = if counted.is_empty() { all } else { counted }
                .into_iter()
                .map(|j| (far(j), j))
                .collect();
            // Shifted so the first lies at 0: ties are measured in metres along the way.
            let first = line.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
            let line = line.into_iter().map(|(d, j)| (d - first, j)).collect();
            return self.count(cx, candidates, line);
        }
        let Some(l) = landmark else {
            return Outcome::Ignored("counted from where? the reference matched nothing".into());
        };
        // "from X" never counts X itself, when X is one place (not a side such as "the west",
        // whose areas are the first counted).
        let all: Vec<usize> = cx
            .candidates(candidates)
            .into_iter()
            .filter(|&j| self.side || l.w[j] < 0.5)
            .collect();
        let counted: Vec<usize> = all.iter().copied().filter(|&j| !cx.uncounted(j)).collect();
        let line: Vec<(f64, usize)> = if counted.is_empty() { all } else { counted }
            .into_iter()
            .map(|j| (cx.distance(l, j), j))
            .filter(|x| x.0.is_finite())
            .collect();
        self.count(cx, candidates, line)
    }
}

impl Order {
    /// The n-th of `line` (distance from where the count starts, area), reweighted.
    fn count(&self, cx: &Context, candidates: &Belief, mut line: Vec<(f64, usize)>) -> Outcome {
        super::sort_line(&mut line);
        let ranked: Vec<usize> = line.iter().map(|x| x.1).collect();
        let target = match target_index(self.n, ranked.len()) {
            Ok(t) => t,
            Err(why) => return Outcome::Ignored(why),
        };
        let pick = ranked[target as usize];
        // Candidates as far from the reference as each other share their ranks: the count
        // cannot tell them apart, and says so.
        let positions = super::tied_positions(&line);
        let tied: Vec<String> = ranked
            .iter()
            .zip(&positions)
            .filter(|&(&j, &p)| j != pick && (p - positions[target as usize]).abs() < 1e-9)
            .map(|(&j, _)| cx.label(j))
            .collect();
        let tie = if tied.is_empty() {
            String::new()
        } else {
            format!(", as far as {}", tied.join(", "))
        };
        match cx.reweight_at(candidates, &ranked, &positions, target) {
            Some(b) => Outcome::Applied(
                b,
                format!(
                    "counted {} candidates from the reference: number {} is {}{tie}",
                    ranked.len(),
                    target as usize + 1,
                    cx.label(pick)
                ),
            ),
            None => Outcome::Ignored("no candidate left to count".into()),
        }
    }
}
