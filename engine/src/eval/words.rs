//! The precise update (paper Eq. 7 and 9): what a noun phrase's words match on the map, their
//! weights, the adjectives that rank the candidates, and the step the trace shows for it.

use beliefnav_grammar::{Constraint, DirWord, NounPhrase, Span};

use super::{
    contents, listed, made_of, round3, shown_term, written, Eval, Node, Reads, Said, StepInfo,
};
use crate::belief::Belief;
use crate::relations;
use crate::result::*;
use crate::spatial::{projection, rank_by, rank_by_shape, Adjectives};

impl Eval<'_> {
    pub(super) fn is_generic(&self, word: &str) -> bool {
        listed(&self.e.rules.file.matching.generic_heads, word)
    }

    /// The group size said ("the western of the two labs") must fit the group the words
    /// and constraints leave, before the adjectives pick in it; otherwise the phrase was
    /// read differently from what was meant.
    pub(super) fn check_group(&mut self, np: &NounPhrase, record: bool, w: &[f64]) {
        if let (Some((tok, said)), true) = (&np.count, record) {
            let group = Belief::from_weights(w.to_vec());
            let cx = self.cx();
            if let Some(note) = group.and_then(|g| relations::group::check_count(&cx, &g, *said)) {
                self.ignore(tok.span, note);
            }
        }
    }

    /// The adjectives that say which areas the phrase speaks of ("the two long east-west
    /// corridors"), before a direction picks among them or their count is checked; whether any
    /// ranked.
    fn restrict(&self, np: &NounPhrase, w: &mut [f64], rules: &mut Vec<String>) -> bool {
        let u = &self.e.rules.file.updates;
        let shaped = rank_by_shape(&self.e.map, u, np, w, Adjectives::Restrictive);
        rules.extend_from_slice(&shaped);
        !shaped.is_empty()
    }

    /// "the two side-by-side offices": of the candidates (within `candidate_fraction` of the
    /// best), those that share a wall with no other candidate keep only `epsilon` of their
    /// weight; the group the count and adjectives then pick in is the ones side by side. With
    /// no two candidates side by side nothing changes, and the word is reported.
    pub(super) fn together(&mut self, np: &NounPhrase, w: &mut [f64], rules: &mut Vec<String>) {
        let Some(tok) = &np.together else { return };
        let map = &self.e.map;
        let u = &self.e.rules.file.updates;
        let top = w.iter().copied().fold(0.0, f64::max);
        let cand: Vec<bool> = w
            .iter()
            .map(|&x| x > 0.0 && x >= u.candidate_fraction * top)
            .collect();
        let paired: Vec<bool> = (0..w.len())
            .map(|j| cand[j] && map.touching[j].iter().any(|t| t.0 != j && cand[t.0]))
            .collect();
        if !paired.iter().any(|&p| p) {
            let reason = "no two candidates share a wall".to_string();
            self.ignore(tok.span, reason);
            return;
        }
        for (x, (&c, &p)) in w.iter_mut().zip(cand.iter().zip(&paired)) {
            if c && !p {
                *x *= u.epsilon;
            }
        }
        rules.push(format!("together[{:?}]", tok.text));
    }

    /// Paper Eq. 7: w(i) = gamma(i) * attention(i) * prior(i), normalised.
    pub(super) fn precise(
        &mut self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<Node>,
        record: bool,
    ) -> Option<Node> {
        self.precise_reading(np, regions, prior, record, Reads::default())
            .0
    }

    /// [`Eval::precise`] of a head, with what its clauses give it to read, and what it found
    /// of its words.
    pub(super) fn precise_reading(
        &mut self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<Node>,
        record: bool,
        reads: Reads,
    ) -> (Option<Node>, Said) {
        let mut words = self.match_words(np, record);
        self.fill_contents(np, &mut words, record, reads.contents);
        self.fill_head_contents(np, &mut words, record);
        self.fill_phrase(np, &mut words, record, &reads.relations);
        let matched_any = words.req_weight > 0.0 || words.opt_weight > 0.0;
        // "the top-left building" on a plan of separate buildings: one of them (eval/parts.rs).
        // "the west wing" where no area is a wing: one of the building's arms (map/wings.rs).
        let parts = (!matched_any)
            .then(|| {
                self.part_weights(np, regions, prior.as_ref())
                    .or_else(|| self.wing_weights(np, regions, prior.as_ref()))
            })
            .flatten();
        let mut rules: Vec<String> = vec![format!("precise[{}]", self.e.matcher.name())];
        let mut info = std::mem::replace(&mut words.info, StepInfo::note(None));
        let (w, ranked) = match &parts {
            Some(whole) => {
                rules.push(whole.rule.clone());
                (whole.w.clone(), true)
            }
            None => {
                let mut w = self.word_weights(&words, prior.as_ref());
                let ranked =
                    self.rank_adjectives(np, regions, record, &mut w, &mut rules, &mut info);
                (w, ranked)
            }
        };
        let span = np
            .span
            .into_iter()
            .chain(regions.iter().map(|r| r.0.span))
            .chain(contents::spans(&info.words))
            .reduce(|a, b| Span::new(a.start.min(b.start), a.end.max(b.end)))
            .unwrap_or(Span::new(0, 0));
        let inputs: Vec<usize> = prior.iter().map(|p| p.step).collect();
        let informative = matched_any || ranked || prior.as_ref().is_some_and(|p| p.b.informative);
        let b = if matched_any || ranked {
            Belief::from_weights(w)
        } else {
            prior.as_ref().map(|p| p.b.clone())
        };
        if let Some(whole) = &parts {
            info.note = Some(whole.note.clone());
        } else if !matched_any && !np.words.is_empty() {
            info.note = Some(if ranked {
                // "the east wing" where no area is a wing: read as the east part of the map.
                "no word of this phrase matched the map: only its adjectives rank".into()
            } else {
                "no word of this phrase matched the map: identity update".into()
            });
        }
        if matched_any && b.is_none() {
            info.note =
                Some("no area both matches these words and satisfies the constraints".into());
        }
        let group = !matched_any && made_of(np, &self.e.rules.file.matching.group_heads);
        let region = (!matched_any && ranked && !np.words.is_empty()) || group;
        // "the north side", only a direction: a part of the map too (one place, not a set of
        // alternatives), though no word of it went unmatched.
        let part = region || (ranked && !matched_any && np.words.is_empty());
        let axis = parts.as_ref().and_then(|p| p.axis);
        let b = b.map(|mut b| {
            b.informative = informative;
            b.region = part;
            b.group = group;
            b.axis = axis;
            b
        });
        if !record {
            let node = b.filter(|b| b.informative).map(|b| Node {
                b,
                step: usize::MAX,
            });
            return (node, Said::default());
        }
        let loose_group = group && ranked && prior.is_none() && !clear_band(&self.e.map, np);
        let wing = axis.is_some();
        if (region && (!group || loose_group) && parts.is_none()) || wing {
            // "the west wing" where no area is a wing is read as the west part of the map, or
            // as the arm of the building at that end (map/wings.rs): a guess either way, to be
            // confirmed before the robot drives to what it picks, as the floor's shape says
            // where a wing ends only roughly. So is a group placed only by its adjectives ("the
            // top row") when no band of areas lies clearly farthest that way (a building drawn
            // askew).
            let (first, last) = (&np.words[0], &np.words[np.words.len() - 1]);
            let what = Span::new(first.span.start, last.span.end);
            let reading = if wing {
                "the wing at that end of the building, from the floor's shape"
            } else {
                "the part of the map its adjectives name"
            };
            let reason = format!("no area is a `{}`: read as {reading}", self.text(what));
            self.ignore(what, reason);
        }
        // "along corridor w999999": a number or id no area has is a name the map lacks, and
        // what the other words pick without it is a guess.
        for &u in &words.unmatched_spans {
            let said = self.text(u);
            if said.chars().any(|c| c.is_ascii_digit()) {
                self.ignore(u, format!("no area is named `{said}`"));
            }
        }
        let said = Said {
            matched: words.req_weight > 0.0,
            unmatched: words.unmatched_spans,
            kinds: words.kinds,
        };
        let chain = self.chain_step(StepKind::Precise, span, rules.join(" + "));
        let step = self.push(chain, inputs, b.as_ref(), info);
        let node = match b {
            Some(b) if b.informative => Some(Node { b, step }),
            _ => prior,
        };
        (node, said)
    }

    /// Attention (paper Eq. 7): each area's weighted coverage by the phrase's required and
    /// optional words, with what each word matched for the trace.
    pub(super) fn match_words(&mut self, np: &NounPhrase, record: bool) -> Words {
        let e = self.e;
        let n = e.map.len();
        let (required, optional) = self.e.terms(np);
        let mut words = Words {
            req_score: vec![0.0; n],
            opt_score: vec![0.0; n],
            req_weight: 0.0,
            opt_weight: 0.0,
            unmatched_spans: Vec::new(),
            unmatched_terms: Vec::new(),
            kinds: Vec::new(),
            info: StepInfo::note(None),
        };
        for (term, is_opt) in required
            .iter()
            .map(|t| (t, false))
            .chain(optional.iter().map(|t| (t, true)))
        {
            let matches = e.similar(&term.text);
            if matches.is_empty() {
                if !is_opt {
                    words.unmatched_terms.push(term.text.clone());
                    words
                        .info
                        .unmatched
                        .push(written(self.rec.input(), &term.text, term.span));
                    words.unmatched_spans.push(term.span);
                }
                continue;
            }
            let (best_t, _) = matches
                .iter()
                .copied()
                .max_by(|a, b| {
                    a.1.total_cmp(&b.1)
                        .then(e.index.idf[a.0].total_cmp(&e.index.idf[b.0]))
                })
                .unwrap_or(matches[0]);
            if !is_opt
                && record
                && !self.is_generic(&term.text)
                && matches
                    .iter()
                    .any(|&(t, _)| !e.index.kind_postings[t].is_empty())
            {
                words.kinds.push(matches.clone());
            }
            let weight = e.index.idf[best_t];
            // Only the areas in the matched terms' postings: the cost follows the matches.
            let mut best_area: std::collections::HashMap<usize, f64> =
                std::collections::HashMap::new();
            for &(t, sim) in &matches {
                for &a in &e.index.postings[t] {
                    let b = best_area.entry(a).or_insert(0.0);
                    *b = b.max(sim);
                }
            }
            let (score, total) = if is_opt {
                (&mut words.opt_score, &mut words.opt_weight)
            } else {
                (&mut words.req_score, &mut words.req_weight)
            };
            *total += weight;
            for (a, b) in best_area {
                score[a] += weight * b;
            }
            let mut shown: Vec<(String, f64)> = matches
                .iter()
                .map(|&(t, s)| (shown_term(&e.index.terms[t]), round3(s)))
                .collect();
            shown.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            shown.truncate(4);
            words.info.words.push(WordMatch {
                word: written(self.rec.input(), &term.text, term.span),
                term: term.text.clone(),
                span: [term.span.start, term.span.end],
                weight: round3(weight),
                matched: shown,
                optional: is_opt,
            });
        }
        words
    }

    /// Phrase-level kind matching (engine/src/kinds.rs): head words that match nothing are
    /// read, with the description's unknown relations, as one phrase against the map's
    /// described kinds; a decided kind is one more required term and covers those words.
    pub(super) fn fill_phrase(
        &mut self,
        np: &NounPhrase,
        words: &mut Words,
        record: bool,
        relations: &[Span],
    ) {
        let (terms, spans) = (&words.unmatched_terms, &words.unmatched_spans);
        let Some(fill) = self
            .e
            .phrase_fill(self.rec.input(), np, relations, terms, spans)
        else {
            return;
        };
        if record {
            self.rec.read_phrase(&fill);
        }
        words.req_weight += fill.weight;
        for &(a, s) in &fill.areas {
            words.req_score[a] += fill.weight * s;
        }
        if fill.decided {
            words.info.unmatched.clear();
            words.unmatched_terms.clear();
            words.unmatched_spans.clear();
            if record {
                self.rec.forgive(&fill);
            }
        }
        words.info.note = Some(match words.info.note.take() {
            Some(n) => format!("{}; {n}", fill.note),
            None => fill.note.clone(),
        });
        words.info.words.push(fill.word);
    }

    /// The precise update's weights before adjectives: the prior (with its floor) times the
    /// softmax of the word coverage; the prior alone when no word matched.
    pub(super) fn word_weights(&self, words: &Words, prior: Option<&Node>) -> Vec<f64> {
        let e = self.e;
        let n = e.map.len();
        let m = &e.rules.file.matching;
        let (req_weight, opt_weight) = (words.req_weight, words.opt_weight);
        let mut w: Vec<f64> = match prior {
            Some(p) => {
                let floor = e.rules.file.updates.epsilon * p.b.max();
                p.b.w.iter().map(|x| x + floor).collect()
            }
            None => vec![1.0; n],
        };
        if req_weight <= 0.0 && opt_weight <= 0.0 {
            return w;
        }
        let bonus = if req_weight > 0.0 {
            m.adjective_word_bonus
        } else {
            1.0
        };
        // Required words decide; optional ones (a direction word that also names areas, the
        // "west" of "west wing") only boost areas the required words already cover.
        let s: Vec<f64> = if req_weight > 0.0 {
            (0..n)
                .map(|i| {
                    words.req_score[i] / req_weight
                        * (1.0 + bonus * words.opt_score[i] / opt_weight.max(1e-12))
                })
                .collect()
        } else {
            (0..n).map(|i| words.opt_score[i] / opt_weight).collect()
        };
        let best = s.iter().copied().fold(0.0, f64::max);
        for (x, si) in w.iter_mut().zip(&s) {
            *x *= if *si > 0.0 {
                ((si - best) / m.temperature).exp()
            } else {
                0.0
            };
        }
        w
    }

    /// Eq. 9: direction, size and shape adjectives and "nearest"/"farthest" rank what the
    /// words left. Returns whether anything ranked.
    pub(super) fn rank_adjectives(
        &mut self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        record: bool,
        w: &mut [f64],
        rules: &mut Vec<String>,
        info: &mut StepInfo,
    ) -> bool {
        let e = self.e;
        let u = &e.rules.file.updates;
        let mut ranked = false;
        let (region_dirs, dirs): (Vec<&DirWord>, Vec<&DirWord>) = (
            regions.iter().map(|r| r.1).collect(),
            np.directions.iter().collect(),
        );
        for (k, d) in region_dirs.iter().chain(&dirs).enumerate() {
            if k == region_dirs.len() {
                self.together(np, w, rules);
                self.restrict(np, w, rules);
                self.check_group(np, record, w);
            }
            ranked = true;
            let side = regions.get(k).is_some_and(|r| self.names_a_side(r.0));
            if let Some((kept, c)) = side.then(|| self.corridor_side(w, d.angle)).flatten() {
                w.copy_from_slice(&kept);
                rules.push(format!(
                    "directions[{:?}]: the row on that side of {}",
                    d.token.text, e.map.areas[c].id
                ));
                continue;
            }
            let v = e.map.direction(d.angle);
            rank_by(
                w,
                |j| projection(&e.map, j, &v),
                u.beta,
                u.candidate_fraction,
                Some(&e.map),
            );
            rules.push(format!("directions[{:?}]", d.token.text));
        }
        if dirs.is_empty() {
            self.together(np, w, rules);
            ranked |= self.restrict(np, w, rules);
            self.check_group(np, record, w);
        }
        let shaped = rank_by_shape(&e.map, u, np, w, Adjectives::Picking);
        ranked |= !shaped.is_empty();
        rules.extend(shaped);
        let Some(near) = &np.nearest else {
            return ranked;
        };
        let class = if np.farthest { "farthest" } else { "nearest" };
        match self.at.start {
            Some(start) => {
                // Walking distance through doors; areas no door path reaches rank last.
                let d = e.graph.distances(&e.map, start);
                let sign = if np.farthest { 1.0 } else { -1.0 };
                rank_by(
                    w,
                    |j| if d[j].is_finite() { sign * d[j] } else { -1e9 },
                    u.beta,
                    u.candidate_fraction,
                    Some(&e.map),
                );
                rules.push(format!(
                    "{class}[{:?}] from {}",
                    near.text, e.map.areas[start].id
                ));
                true
            }
            None => {
                info.note = Some(format!(
                    "`{}`: {class} to where? give --from (this map has no start area)",
                    near.text
                ));
                ranked
            }
        }
    }
}

/// What a phrase's words matched ([`Eval::match_words`]): per-area weighted coverage by
/// required and optional words, their total weights, and the words that matched nothing.
pub(super) struct Words {
    pub(super) req_score: Vec<f64>,
    pub(super) opt_score: Vec<f64>,
    pub(super) req_weight: f64,
    pub(super) opt_weight: f64,
    pub(super) unmatched_spans: Vec<Span>,
    /// The index's own terms (`@cafe`), for the phrase-level kind match; `info.unmatched`
    /// holds what the person wrote, for questions and the trace.
    pub(super) unmatched_terms: Vec<String>,
    /// Kind terms of the required words, one list of (term, similarity) per word (recorded
    /// updates only): the kind of place the head names.
    pub(super) kinds: Vec<Vec<(usize, f64)>>,
    pub(super) info: StepInfo,
}

/// Least gap (metres) between a band of areas and the rest for the band to stand apart.
const BAND_GAP: f64 = 1.0;

/// Whether the areas farthest along the phrase's direction adjectives ("top", "bottom left")
/// form a band that stands apart: three or more areas (a row, not a corner) whose centres lie
/// closer together that way than the gap to the next area (and at least [`BAND_GAP`]). On a
/// plan drawn square the top row is such a band; on a building drawn askew the areas step down
/// evenly and none is.
fn clear_band(map: &crate::map::Map, np: &NounPhrase) -> bool {
    let v: nalgebra::Vector2<f64> = np.directions.iter().map(|d| map.direction(d.angle)).sum();
    if v.norm() < 1e-9 || map.len() < 3 {
        return false;
    }
    let v = v.normalize();
    let mut p: Vec<f64> = (0..map.len()).map(|j| projection(map, j, &v)).collect();
    p.sort_by(|a, b| b.total_cmp(a));
    (3..p.len()).any(|k| {
        let (spread, gap) = (p[0] - p[k - 1], p[k - 1] - p[k]);
        gap >= BAND_GAP && gap > spread
    })
}
