//! Beliefs: a probability per area.
//!
//! The paper rasterises beliefs; here each area carries its mass directly. Masses are what
//! ranking needs, a heatmap is each polygon filled with its mass, and the cost of an update
//! grows with the areas it touches (the spatial updates only visit areas near the support)
//! instead of with map extent times resolution squared. A uniform prior over *areas* (not
//! cells) also removes the raster method's bias towards big areas.

/// A normalised weight per area, plus whether anything has restricted it yet.
#[derive(Debug, Clone, PartialEq)]
pub struct Belief {
    pub w: Vec<f64>,
    /// False for the uniform prior and for updates that found nothing to restrict by.
    pub informative: bool,
    /// A part of the map named only by adjectives ("the east wing" where no area is a wing):
    /// a side of it is within it.
    pub region: bool,
    /// A group the rest of the phrase described, named by a group word ("the row on the south
    /// side of F10"): its ends are its own areas, not what borders it.
    pub group: bool,
    /// The direction the place runs in (a unit vector), when it is one straight arm of a
    /// building ("the west wing"): a side of it lies across that direction, not at its end.
    pub axis: Option<[f64; 2]>,
}

impl Belief {
    /// `(area index, p)` of every area with mass.
    pub fn with_mass(&self) -> Vec<(usize, f64)> {
        self.w
            .iter()
            .copied()
            .enumerate()
            .filter(|x| x.1 > 0.0)
            .collect()
    }

    /// The paper's dummy prior b0: every area equally likely.
    pub fn uniform(n: usize) -> Self {
        Belief {
            w: vec![1.0 / n.max(1) as f64; n],
            informative: false,
            region: false,
            group: false,
            axis: None,
        }
    }

    /// Normalises raw non-negative weights; `None` when they sum to zero (or are not finite).
    pub fn from_weights(mut w: Vec<f64>) -> Option<Self> {
        for x in w.iter_mut() {
            if !x.is_finite() || *x < 0.0 {
                *x = 0.0;
            }
        }
        let sum: f64 = w.iter().sum();
        if !(sum.is_finite() && sum > 0.0) {
            return None;
        }
        w.iter_mut().for_each(|x| *x /= sum);
        Some(Belief {
            w,
            informative: true,
            region: false,
            group: false,
            axis: None,
        })
    }

    pub fn max(&self) -> f64 {
        self.w.iter().copied().fold(0.0, f64::max)
    }

    /// The areas holding the belief: weight at least `cutoff` x the top, at most `k` of them,
    /// renormalised. Spatial updates spread from these.
    /// Areas as likely as the `k`-th (to 1e-9 of the top, as in [`Belief::ranked`]) are kept
    /// too, up to `4 k` in all: of a region of fourteen equally likely rooms, twelve chosen by
    /// rounding would be another twelve when the map is turned.
    pub fn support(&self, cutoff: f64, k: usize) -> Vec<(usize, f64)> {
        let top = self.max();
        let mut s: Vec<(usize, f64)> = self
            .w
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, x)| x > 0.0 && x >= cutoff * top)
            .collect();
        s.sort_by(self.order());
        if k > 0 && s.len() > k {
            let key = self.key();
            let last = key(s[k - 1].1);
            let tied = s[k..].iter().take_while(|x| key(x.1) == last).count();
            s.truncate(k + tied.min(3 * k));
        } else {
            s.truncate(k);
        }
        let sum: f64 = s.iter().map(|x| x.1).sum();
        if sum > 0.0 {
            s.iter_mut().for_each(|x| x.1 /= sum);
        }
        s
    }

    /// Areas by decreasing weight (ties by index, for determinism). Weights equal to 1e-9 of the
    /// top are ties: rounding must not decide between two equally likely areas (the same map
    /// turned a quarter would otherwise answer with the other one).
    pub fn ranked(&self, k: usize) -> Vec<(usize, f64)> {
        let order = self.order();
        let mut r: Vec<(usize, f64)> = self
            .w
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, x)| x > 0.0)
            .collect();
        // Select the top k first: sorting every area of a 10,000-area map for a top 3 dominated.
        if k > 0 && r.len() > k {
            r.select_nth_unstable_by(k - 1, order);
            r.truncate(k);
        }
        r.sort_by(order);
        r.truncate(k);
        r
    }

    /// A weight in units of 1e-9 of the top: equal keys are equally likely.
    fn key(&self) -> impl Fn(f64) -> f64 + Copy {
        let quantum = self.max() * 1e-9;
        move |x: f64| {
            if quantum > 0.0 {
                (x / quantum).round()
            } else {
                x
            }
        }
    }

    /// Decreasing weight, weights within 1e-9 of the top of each other tied, ties by index.
    fn order(&self) -> impl Fn(&(usize, f64), &(usize, f64)) -> std::cmp::Ordering + Copy {
        let key = self.key();
        move |a: &(usize, f64), b: &(usize, f64)| key(b.1).total_cmp(&key(a.1)).then(a.0.cmp(&b.0))
    }

    /// Areas outside `kind` keep `eps` of their weight, when some area of the kind has any;
    /// else the belief is unchanged.
    pub fn keep_kind(self, kind: &[bool], eps: f64) -> Belief {
        if !self.w.iter().zip(kind).any(|(x, &k)| k && *x > 0.0) {
            return self;
        }
        let w = self
            .w
            .iter()
            .zip(kind)
            .map(|(x, &k)| if k { *x } else { x * eps })
            .collect();
        Belief::from_weights(w).unwrap_or(self)
    }

    /// Product of several beliefs (constraints on one head), each floored at `eps` x its top
    /// so that one unmet constraint lowers a candidate instead of vetoing it.
    pub fn product(parts: &[Belief], eps: f64) -> Option<Belief> {
        let n = parts.first()?.w.len();
        let mut w = vec![1.0; n];
        for p in parts {
            let top = p.max();
            if top <= 0.0 {
                continue;
            }
            for (x, y) in w.iter_mut().zip(&p.w) {
                *x *= y / top + eps;
            }
        }
        Belief::from_weights(w)
    }
}
