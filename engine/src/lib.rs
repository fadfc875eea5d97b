//! beliefnav's engine: grounds a destination phrase on a map of named polygon areas by
//! recursive belief update, and plans an area-level path there.
//!
//! Pipeline: [`rules::Rules`] (RON vocabulary + parameters, grammar compiled at load) ->
//! parse ([`beliefnav_grammar`]) -> [`Engine::ground`] (one update per modifier, see
//! ARCHITECTURE.md) -> [`result::Grounding`] (ranked areas, goal point, chain, trace, plan).
//!
//! ```
//! use beliefnav_engine::{Engine, map::Map, rules::Rules};
//! let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
//! let rules = Rules::load(format!("{root}/rules/default.ron").as_ref()).unwrap();
//! let map = Map::load(format!("{root}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
//! let engine = Engine::new(map, rules);
//! let g = engine.ground("go to room 124").unwrap();
//! assert_eq!(g.goal.unwrap().id, "124");
//! ```

// Errors carry the user's text so miette can point into it; they are built once per failed
// load or parse, never on a hot path, so their size does not matter.
#![allow(clippy::result_large_err)]

pub mod belief;
pub mod check;
mod door;
mod eval;
pub mod explain;
pub mod gen;
pub mod index;
pub mod kinds;
pub mod limits;
pub mod map;
pub mod matcher;
pub mod plan;
pub mod pose;
mod question;
mod relations;
pub mod render;
pub mod result;
pub mod rng;
pub mod rules;
pub mod spatial;
pub mod synth;
mod terms;
pub mod text;

use std::path::PathBuf;

use beliefnav_grammar::{Command, ParseError};

use belief::Belief;
use index::TermIndex;
use map::Map;
use matcher::{Lexical, Matcher};
use plan::{DoorGraph, Planner};
use result::*;
use rules::Rules;
use text::Concepts;

/// Where the robot is and where it faces, in map metres and degrees counter-clockwise from the
/// map's +x axis: the frame of "on your left" and "in front of you".
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub heading_deg: f64,
}

impl Pose {
    pub fn point(&self) -> map::geometry::P2 {
        map::geometry::P2::new(self.x, self.y)
    }
}

/// Which [`Matcher`] [`Engine::build`] sets up.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MatcherChoice {
    /// Exact words, synonyms and typos: no files needed.
    Lexical,
    /// all-MiniLM-L6-v2 word embeddings on top of the lexical matcher.
    MiniLm {
        /// The folder `scripts/fetch-model.sh` filled; default
        /// `${BELIEFNAV_MODEL_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/beliefnav/minilm}`.
        model_dir: Option<PathBuf>,
        /// Where map embeddings are cached; default
        /// `${XDG_CACHE_HOME:-$HOME/.cache}/beliefnav/embeddings`.
        cache_dir: Option<PathBuf>,
    },
}

impl MatcherChoice {
    /// The choice named `name` (one of [`matcher::MATCHERS`]), with default folders.
    pub fn named(name: &str) -> Option<MatcherChoice> {
        match name {
            "lexical" => Some(MatcherChoice::Lexical),
            "minilm" => Some(MatcherChoice::MiniLm {
                model_dir: None,
                cache_dir: None,
            }),
            _ => None,
        }
    }

    /// The rule file's `matching.default_matcher` (validated when the rules were loaded).
    pub fn from_rules(rules: &Rules) -> MatcherChoice {
        MatcherChoice::named(&rules.file.matching.default_matcher).unwrap_or(MatcherChoice::Lexical)
    }
}

/// One trace step's full belief, `(area index, p)` for every area with mass, or `None` for a
/// step that produced no belief (an ignored part). Indexed like [`Grounding::trace`].
pub type StepBelief = Option<Vec<(usize, f64)>>;

/// Why [`Engine::build`] failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum EngineError {
    /// The embedding model could not be found, opened or run.
    #[cfg(feature = "minilm")]
    #[error(transparent)]
    #[diagnostic(transparent)]
    Embed(#[from] beliefnav_embed::EmbedError),
    /// The minilm matcher was asked for in a build without it.
    #[error("the `minilm` matcher is not part of this build")]
    #[diagnostic(code(beliefnav::matcher::disabled), help("build beliefnav-engine with its `minilm` feature (on by default), or use `--embedder lexical`"))]
    MatcherDisabled,
}

/// A map and a rule set, ready to ground phrases. Build once, ground many.
pub struct Engine {
    pub map: Map,
    /// Shared: one compiled rule set serves every engine built from it (reloads of the map,
    /// tests, several maps).
    pub rules: std::sync::Arc<Rules>,
    pub index: TermIndex,
    pub concepts: Concepts,
    pub matcher: Box<dyn Matcher>,
    /// The map's kinds of place, described for phrase-level matching.
    pub kinds: kinds::MapKinds,
    pub(crate) graph: DoorGraph,
    /// The building's outline (relations/outline.rs), found the first time a phrase needs it.
    pub(crate) outline: std::sync::OnceLock<Vec<relations::outline::Piece>>,
    /// The words of the rules' relation phrases ("halfway", "between"): a word the rules know
    /// as such is no misspelling of a map term ("halfway" is not "hallway").
    pub(crate) relation_words: std::collections::HashSet<String>,
}

impl Engine {
    /// An engine with the lexical matcher.
    pub fn new(map: Map, rules: impl Into<std::sync::Arc<Rules>>) -> Self {
        let rules = rules.into();
        let lexical = Box::new(Lexical::new(&rules.file.matching));
        Engine::with_matcher(map, rules, lexical)
    }

    pub fn with_matcher(
        map: Map,
        rules: impl Into<std::sync::Arc<Rules>>,
        matcher: Box<dyn Matcher>,
    ) -> Self {
        let rules = rules.into();
        let concepts = Concepts::new(&rules.file.synonyms);
        let index = TermIndex::build(&map, &concepts);
        Engine::assemble(map, rules, concepts, index, matcher)
    }

    /// An engine with the chosen matcher. The minilm matcher embeds the map's words here (or
    /// finds them in its disk cache), so this fails when the model folder is missing.
    pub fn build(
        map: Map,
        rules: impl Into<std::sync::Arc<Rules>>,
        choice: MatcherChoice,
    ) -> Result<Self, EngineError> {
        let rules = rules.into();
        let concepts = Concepts::new(&rules.file.synonyms);
        let index = TermIndex::build(&map, &concepts);
        let matcher: Box<dyn Matcher> = match choice {
            MatcherChoice::Lexical => Box::new(Lexical::new(&rules.file.matching)),
            #[cfg(feature = "minilm")]
            MatcherChoice::MiniLm {
                model_dir,
                cache_dir,
            } => Box::new(matcher::MiniLmMatcher::open(
                &rules.file.matching,
                &index,
                model_dir.as_deref(),
                cache_dir.as_deref(),
            )?),
            #[cfg(not(feature = "minilm"))]
            MatcherChoice::MiniLm { .. } => return Err(EngineError::MatcherDisabled),
        };
        Ok(Engine::assemble(map, rules, concepts, index, matcher))
    }

    fn assemble(
        map: Map,
        rules: std::sync::Arc<Rules>,
        concepts: Concepts,
        index: TermIndex,
        matcher: Box<dyn Matcher>,
    ) -> Self {
        let graph = DoorGraph::new(&map);
        let kinds =
            kinds::MapKinds::build(&map, &rules.file.kinds, &rules.file.synonyms, &concepts);
        let relation_words = rules::relation_words(&rules.file.vocabulary);
        Engine {
            map,
            rules,
            index,
            concepts,
            matcher,
            kinds,
            graph,
            outline: std::sync::OnceLock::new(),
            relation_words,
        }
    }

    /// Parses and grounds a phrase.
    pub fn ground(&self, phrase: &str) -> Result<Grounding, ParseError> {
        let cmd = self.parse(phrase)?;
        Ok(self.ground_command(&cmd))
    }

    /// Like [`Engine::ground`], ranking the top `k` areas instead of `result.top_k`.
    pub fn ground_top(&self, phrase: &str, k: usize) -> Result<Grounding, ParseError> {
        let cmd = self.parse(phrase)?;
        Ok(self.ground_command_top(&cmd, k, None))
    }

    /// Grounds a phrase for a robot standing in area `from` (an id; the map's start when
    /// `None`): "the nearest restroom" is then nearest by walking distance from there.
    pub fn ground_from(&self, phrase: &str, from: Option<&str>) -> Result<Grounding, ParseError> {
        let cmd = self.parse(phrase)?;
        let from = from.and_then(|id| self.map.index_of(id));
        Ok(self.ground_command_top(&cmd, self.rules.file.result.top_k, from))
    }

    /// [`Engine::ground_from`] ranking the top `k` areas instead of `result.top_k`.
    pub fn ground_from_top(
        &self,
        phrase: &str,
        from: Option<&str>,
        k: usize,
    ) -> Result<Grounding, ParseError> {
        let cmd = self.parse(phrase)?;
        let from = from.and_then(|id| self.map.index_of(id));
        Ok(self.ground_command_top(&cmd, k, from))
    }

    /// [`Engine::ground_from`] that also keeps each trace step's full belief (the trace itself
    /// keeps only the top 3), for pictures of every update such as [`render::svg_steps`].
    pub fn ground_traced(
        &self,
        phrase: &str,
        from: Option<&str>,
    ) -> Result<(Grounding, Vec<StepBelief>), ParseError> {
        let cmd = self.parse(phrase)?;
        let from = from.and_then(|id| self.map.index_of(id));
        Ok(self.ground_inner(&cmd, self.rules.file.result.top_k, from, true))
    }

    /// Parses a phrase with this map's words protected from typo correction of relation
    /// words ("hood" is a room here, not "hold").
    pub fn parse(&self, phrase: &str) -> Result<Command, ParseError> {
        let known = |w: &str| self.index.get(&text::normalize_word(w)).is_some();
        self.rules.grammar.parse_with(phrase, &known)
    }

    /// Grounds an already parsed command.
    pub fn ground_command(&self, cmd: &Command) -> Grounding {
        self.ground_command_top(cmd, self.rules.file.result.top_k, None)
    }

    fn ground_command_top(&self, cmd: &Command, k: usize, from: Option<usize>) -> Grounding {
        self.ground_inner(cmd, k, from, false).0
    }

    /// Grounds a phrase for a robot at `pose` (its area is where "the nearest" and "upstairs"
    /// count from, unless `from` names one): "the room on your left" is then on its left.
    pub fn ground_at(
        &self,
        phrase: &str,
        from: Option<&str>,
        pose: Option<Pose>,
    ) -> Result<Grounding, ParseError> {
        self.ground_at_top(phrase, from, pose, self.rules.file.result.top_k)
    }

    /// [`Engine::ground_at`] ranking the top `k` areas instead of `result.top_k`.
    pub fn ground_at_top(
        &self,
        phrase: &str,
        from: Option<&str>,
        pose: Option<Pose>,
        k: usize,
    ) -> Result<Grounding, ParseError> {
        let cmd = self.parse(phrase)?;
        let here = pose.and_then(|p| pose::area_at(&self.map, p.point()));
        let from = from.and_then(|id| self.map.index_of(id)).or(here);
        Ok(self.ground_inner_at(&cmd, k, from, false, pose, None).0)
    }

    fn ground_inner(
        &self,
        cmd: &Command,
        k: usize,
        from: Option<usize>,
        keep_steps: bool,
    ) -> (Grounding, Vec<StepBelief>) {
        self.ground_inner_at(cmd, k, from, keep_steps, None, None)
    }

    /// Grounds the next phrase of a dialogue: `previous` (an area id, the last answer) is the
    /// place in play, so "the other phone room" is not it.
    pub fn ground_after(
        &self,
        phrase: &str,
        from: Option<&str>,
        previous: Option<&str>,
    ) -> Result<Grounding, ParseError> {
        let cmd = self.parse(phrase)?;
        let from = from.and_then(|id| self.map.index_of(id));
        let previous = previous.and_then(|id| self.map.index_of(id));
        let k = self.rules.file.result.top_k;
        Ok(self.ground_inner_at(&cmd, k, from, false, None, previous).0)
    }

    fn ground_inner_at(
        &self,
        cmd: &Command,
        k: usize,
        from: Option<usize>,
        keep_steps: bool,
        pose: Option<Pose>,
        in_play: Option<usize>,
    ) -> (Grounding, Vec<StepBelief>) {
        let mut ev = eval::Eval::new(self, &cmd.input, from.or(self.map.start));
        if let Some(rest) = &cmd.unread {
            ev.ignored.push(result::Ignored {
                text: rest.text.clone(),
                span: [rest.span.start, rest.span.end],
                reason: "the phrase could not be read on from here".into(),
            });
        }
        ev.pose = pose;
        ev.in_play = in_play;
        ev.step_beliefs = keep_steps.then(Vec::new);
        let belief = ev.run(cmd).filter(|b| b.informative);
        let step_beliefs: Vec<StepBelief> = ev
            .step_beliefs
            .take()
            .unwrap_or_default()
            .into_iter()
            .map(|b| b.map(|b| with_mass(&b)))
            .collect();
        let steps = ev
            .chain
            .iter()
            .filter(|c| {
                !matches!(
                    c.kind,
                    StepKind::Dummy | StepKind::Combine | StepKind::Kind | StepKind::Ignored
                )
            })
            .count();
        let mut unmatched = ev.unmatched.clone();
        unmatched.dedup();
        let r = &self.rules.file.result;
        // The kind of place asked for is unknown on this map ("the stairs in the west wing" on a
        // floor without stairs): grounding the constraints alone would be a confident wrong answer.
        // Appositions describe the same place ("west wing, the classroom ..."): one known head
        // among them is enough.
        // The precise steps of those heads already matched their words: reuse what they found.
        let head_unknown = !ev.heads.matched && !ev.heads.unmatched.is_empty();
        let mut options: Vec<String> = Vec::new();
        let (status, top, question) = match &belief {
            Some(b) if head_unknown => {
                let words: Vec<String> = ev
                    .heads
                    .unmatched
                    .iter()
                    .map(|span| format!("`{}`", span.text(&cmd.input)))
                    .collect();
                let near: Vec<String> = self.ranked(b, 3).into_iter().map(|t| t.label).collect();
                let q = format!(
                    "no area matches {}; the rest of the phrase points near {}",
                    words.join(", "),
                    near.join(", ")
                );
                (Status::NoMatch, self.ranked(b, k.max(1)), Some(q))
            }
            None => {
                let q = if unmatched.is_empty() {
                    "nothing in the phrase names a place on this map".to_string()
                } else {
                    format!(
                        "no area matches {}",
                        unmatched
                            .iter()
                            .map(|w| format!("`{w}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                (Status::NoMatch, Vec::new(), Some(q))
            }
            Some(b)
                if hopeless(
                    &ev.heads.unmatched,
                    &cmd.input,
                    close_count(b, r.ambiguity_ratio),
                ) =>
            {
                // "room 999" on a map without it: the head's other words ("room") fit many
                // areas about equally, and asking which of them is not an answer to the
                // question that was asked.
                let words: Vec<String> = ev
                    .heads
                    .unmatched
                    .iter()
                    .map(|span| format!("`{}`", span.text(&cmd.input)))
                    .collect();
                let n = close_count(b, r.ambiguity_ratio);
                let shown: Vec<String> = self
                    .ranked(b, n.min(MAX_OPTIONS))
                    .into_iter()
                    .map(|t| t.label)
                    .collect();
                let rest = if n > shown.len() {
                    format!(" and {} more", n - shown.len())
                } else {
                    String::new()
                };
                let q = format!(
                    "no area matches {}; without it the phrase fits {n} areas about equally ({}{rest})",
                    words.join(", "),
                    shown.join(", ")
                );
                (Status::NoMatch, self.ranked(b, k.max(1)), Some(q))
            }
            Some(b) => {
                let top = self.ranked(b, k.max(1));
                // The options come from the whole belief, not from the top `k`: a tie wider
                // than `k` must not leave out the area meant. A question names at most
                // MAX_OPTIONS of them and says how many more there are.
                let n_close = close_count(b, r.ambiguity_ratio);
                let offered = self.ranked(b, n_close.clamp(1, MAX_OPTIONS));
                let close: Vec<&Ranked> = offered.iter().collect();
                let contradicted = |i: &Ignored| {
                    ev.contradicted
                        .iter()
                        .find(|(s, _)| [s.start, s.end] == i.span)
                };
                let parts: Vec<String> = ev
                    .ignored
                    .iter()
                    .filter(|i| contradicted(i).is_none())
                    .map(|i| format!("`{}`", i.text))
                    .collect();
                let mut not_understood = String::new();
                if !parts.is_empty() {
                    not_understood = format!("I did not understand {}; ", parts.join(", "));
                }
                for i in &ev.ignored {
                    if let Some((_, head)) = contradicted(i) {
                        not_understood += &format!("no `{head}` is `{}`; ", i.text);
                    }
                }
                if close.len() > 1 {
                    let ids: Vec<usize> = close
                        .iter()
                        .filter_map(|t| self.map.index_of(&t.id))
                        .collect();
                    let corridors = &self.rules.file.updates.corridor_categories;
                    let hints = question::hints(&self.map, &ids, corridors);
                    let names: Vec<String> = close
                        .iter()
                        .zip(&hints)
                        .map(|(t, h)| match h {
                            Some(h) => format!("{}, {h}", t.label),
                            None => t.label.clone(),
                        })
                        .collect();
                    options = close.iter().map(|t| t.id.clone()).collect();
                    let q = if n_close > close.len() {
                        let mut names = names;
                        names.push(match n_close - close.len() {
                            1 => "the one other".to_string(),
                            rest => format!("one of the {rest} others"),
                        });
                        format!(
                            "{not_understood}did you mean {}? ({n_close} areas fit about equally)",
                            or_list(&names)
                        )
                    } else {
                        format!("{not_understood}did you mean {}?", or_list(&names))
                    };
                    (Status::Ambiguous, top.clone(), Some(q))
                } else if !ev.ignored.is_empty() {
                    let q = format!("{not_understood}is it {}?", top[0].label);
                    (Status::Partial, top, Some(q))
                } else {
                    (Status::Ok, top, None)
                }
            }
        };
        // A phrase that named no kind clearly: say which kinds it came closest to.
        let question = match (question, ev.nearest_kinds.is_empty()) {
            (Some(q), false) if status != Status::Ok => {
                let near: Vec<String> = ev.nearest_kinds.iter().map(|k| format!("`{k}`")).collect();
                Some(format!(
                    "{q} (closest kinds of place here: {})",
                    near.join(", ")
                ))
            }
            (q, _) => q,
        };
        let asks_door = self.asks_for_door(cmd);
        let goal = top.first().filter(|_| status != Status::NoMatch).map(|t| {
            let i = self.map.index_of(&t.id).expect("ranked ids exist");
            let door = asks_door
                .then(|| self.entry_door(from.or(self.map.start), i))
                .flatten();
            let at = door.unwrap_or(self.map.areas[i].goal);
            Goal {
                id: t.id.clone(),
                label: t.label.clone(),
                p: t.p,
                point: [plan::round(at.x), plan::round(at.y)],
                door: door.is_some(),
            }
        });
        let no_plan = goal
            .as_ref()
            .and_then(|g| self.no_plan_reason(from.or(self.map.start), &g.id));
        let margin = match top.as_slice() {
            [a, b, ..] => a.p - b.p,
            [a] => a.p,
            [] => 0.0,
        };
        let g = Grounding {
            input: cmd.input.clone(),
            status,
            goal,
            top,
            margin: round6(margin),
            question,
            unmatched,
            ignored: ev.ignored,
            options,
            typos: cmd
                .corrections
                .iter()
                .map(|c| TypoFix {
                    written: c.written.clone(),
                    read_as: c.read_as.clone(),
                    span: [c.span.start, c.span.end],
                })
                .collect(),
            steps,
            matcher: self.matcher.name().to_string(),
            chain: ev.chain,
            trace: ev.trace,
            plan: None,
            no_plan,
            belief: belief.map(|b| with_mass(&b)).unwrap_or_default(),
        };
        (g, step_beliefs)
    }

    /// Plans from `from` (an area id; the map's start when `None`) to the grounding's goal.
    pub fn plan(
        &self,
        g: &Grounding,
        from: Option<&str>,
        planner: Planner,
    ) -> Result<Option<Plan>, map::MapError> {
        let Some(goal) = &g.goal else { return Ok(None) };
        let from = match from {
            Some(id) => self.map.require(id, "--from")?,
            None => match self.map.start {
                Some(s) => s,
                None => return Ok(None),
            },
        };
        let to = self.map.require(&goal.id, "goal")?;
        let plan = self.plan_between(from, to, planner);
        Ok(if goal.door {
            plan.map(door::end_at_door)
        } else {
            plan
        })
    }

    /// Why no plan can reach the goal `to` (an id) from `from`, or `None` when one can: no
    /// start area is known, or no door path joins them (another level with no stairs or
    /// elevator linked, an area drawn with no door). An `ok` answer without a plan says why.
    pub fn no_plan_reason(&self, from: Option<usize>, to: &str) -> Option<String> {
        let to_i = self.map.index_of(to)?;
        let Some(from) = from else {
            return Some(
                "no plan: the map names no start area; give the robot's area (--from AREA, or `from`)"
                    .into(),
            );
        };
        if self.graph.joined(from, to_i) {
            return None;
        }
        let (a, b) = (&self.map.areas[from], &self.map.areas[to_i]);
        let levels = match (&a.level, &b.level) {
            (Some(x), Some(y)) if x != y => format!(
                " (`{}` is on level `{x}`, `{}` on level `{y}`, and no stairs or elevator joins them)",
                a.id, b.id
            ),
            _ => String::new(),
        };
        Some(format!(
            "no plan: no door path leads from `{}` to `{}`{levels}",
            a.id, b.id
        ))
    }

    /// Plans between two area indices; `None` when no door path joins them.
    pub fn plan_between(&self, from: usize, to: usize, planner: Planner) -> Option<Plan> {
        self.graph.plan(&self.map, from, to, planner)
    }

    pub(crate) fn similar(&self, word: &str) -> Vec<(usize, f64)> {
        if word.starts_with('@') || word.starts_with(crate::index::NAME_PREFIX) {
            return self
                .index
                .get(word)
                .map(|t| vec![(t, 1.0)])
                .unwrap_or_default();
        }
        if self.relation_words.contains(word) {
            // Only the exact term: a relation word that also names an area still does.
            return self
                .index
                .get(word)
                .map(|t| vec![(t, 1.0)])
                .unwrap_or_default();
        }
        self.matcher.similar(word, &self.index)
    }

    pub(crate) fn ranked(&self, b: &Belief, k: usize) -> Vec<Ranked> {
        b.ranked(k)
            .into_iter()
            .map(|(i, p)| Ranked {
                id: self.map.areas[i].id.clone(),
                label: self.map.areas[i].label(),
                p: round6(p),
            })
            .collect()
    }
}

/// The most options a question names: more than a person can take in is no question.
pub const MAX_OPTIONS: usize = 5;

/// How many areas hold at least `ratio` of the top probability: the options of a question.
fn close_count(b: &Belief, ratio: f64) -> usize {
    let top = b.max();
    b.w.iter().filter(|&&x| x > 0.0 && x >= ratio * top).count()
}

/// Whether the destination's head left a word unmatched that nothing else can stand in for:
/// a number or id ("room 999": only that room would do), or any word when the rest of the
/// phrase fits more areas than a question can offer.
fn hopeless(unmatched: &[beliefnav_grammar::Span], input: &str, close: usize) -> bool {
    if unmatched.is_empty() || close < 2 {
        return false;
    }
    let numbered = unmatched
        .iter()
        .any(|s| s.text(input).chars().any(|c| c.is_ascii_digit()));
    numbered || close > MAX_OPTIONS
}

/// "A or B", "A, by K, or B": when any option carries a hint, commas close every option.
fn or_list(names: &[String]) -> String {
    let sep = if names.iter().any(|n| n.contains(", ")) {
        ", or "
    } else {
        " or "
    };
    names.join(sep)
}

/// `(area index, p)` of every area with mass.
fn with_mass(b: &Belief) -> Vec<(usize, f64)> {
    b.w.iter()
        .copied()
        .enumerate()
        .filter(|x| x.1 > 0.0)
        .collect()
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}
