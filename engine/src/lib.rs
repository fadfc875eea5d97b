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
mod ctx;
mod decide;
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
pub mod query;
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
pub mod world;

use std::path::PathBuf;

use beliefnav_grammar::{Command, ParseError};

use map::Map;
use matcher::{Lexical, Matcher};
use plan::Planner;
use result::*;
use rules::Rules;

pub use query::{GroundError, Query};
pub use world::{Pose, World};

/// Which [`Matcher`] [`Engine::build`] sets up.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MatcherChoice {
    /// Exact words, synonyms and typos: no files needed.
    Lexical,
    /// The minilm matcher when its model folder is there and complete, else the lexical one
    /// ([`Engine::matcher_note`] then says why and how to install the model).
    Auto {
        /// As for [`MatcherChoice::MiniLm`].
        model_dir: Option<PathBuf>,
        /// As for [`MatcherChoice::MiniLm`].
        cache_dir: Option<PathBuf>,
    },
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
            "auto" => Some(MatcherChoice::Auto {
                model_dir: None,
                cache_dir: None,
            }),
            "minilm" => Some(MatcherChoice::MiniLm {
                model_dir: None,
                cache_dir: None,
            }),
            _ => None,
        }
    }

    /// `Auto` decided: minilm when its model folder opens (the one given, else the default
    /// one), else lexical with the reason and how to install the model. Other choices stay.
    fn resolved(self) -> (MatcherChoice, Option<String>) {
        let MatcherChoice::Auto {
            model_dir,
            cache_dir,
        } = self
        else {
            return (self, None);
        };
        #[cfg(feature = "minilm")]
        {
            let found = match &model_dir {
                Some(d) => beliefnav_embed::ModelDir::open(d),
                None => beliefnav_embed::ModelDir::locate(),
            };
            match found {
                Ok(_) => (
                    MatcherChoice::MiniLm {
                        model_dir,
                        cache_dir,
                    },
                    None,
                ),
                Err(e) => (
                    MatcherChoice::Lexical,
                    // The error names the folder and the fetch command.
                    Some(format!(
                        "matching words lexically, as the learned matcher's model is not \
                         installed: {e}; or pass `--embedder lexical` to say so"
                    )),
                ),
            }
        }
        #[cfg(not(feature = "minilm"))]
        {
            let _ = (model_dir, cache_dir);
            (
                MatcherChoice::Lexical,
                Some("matching words lexically: this build has no learned matcher".into()),
            )
        }
    }

    /// The same choice with the model folder `dir` (for minilm, and for auto's look for it).
    pub fn with_model_dir(self, dir: Option<PathBuf>) -> MatcherChoice {
        match self {
            MatcherChoice::MiniLm { cache_dir, .. } => MatcherChoice::MiniLm {
                model_dir: dir,
                cache_dir,
            },
            MatcherChoice::Auto { cache_dir, .. } => MatcherChoice::Auto {
                model_dir: dir,
                cache_dir,
            },
            MatcherChoice::Lexical => MatcherChoice::Lexical,
        }
    }

    /// The rule file's `matching.default_matcher` (validated when the rules were loaded).
    pub fn from_rules(rules: &Rules) -> MatcherChoice {
        MatcherChoice::named(&rules.file.matching.default_matcher).unwrap_or(MatcherChoice::Lexical)
    }
}

pub use result::StepBelief;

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
///
/// The engine is its [`World`] (the map and what is derived from it, shared behind an `Arc`),
/// its rules (shared too: one compiled rule set serves every engine built from it) and its
/// matcher; it derefs to the world, so `engine.map` reads the map.
pub struct Engine {
    pub rules: std::sync::Arc<Rules>,
    pub world: std::sync::Arc<World>,
    pub matcher: Box<dyn Matcher>,
    /// Why [`MatcherChoice::Auto`] matched lexically (no model installed), with how to
    /// install it; `None` for any other choice and when the model was found.
    pub matcher_note: Option<String>,
}

impl std::ops::Deref for Engine {
    type Target = World;

    fn deref(&self) -> &World {
        &self.world
    }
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
        let world = World::new(map, &rules).into();
        Engine {
            rules,
            world,
            matcher,
            matcher_note: None,
        }
    }

    /// An engine with the chosen matcher. The minilm matcher embeds the map's words here (or
    /// finds them in its disk cache), so this fails when the model folder is missing.
    pub fn build(
        map: Map,
        rules: impl Into<std::sync::Arc<Rules>>,
        choice: MatcherChoice,
    ) -> Result<Self, EngineError> {
        let rules = rules.into();
        let world = std::sync::Arc::new(World::new(map, &rules));
        Engine::on(world, rules, choice)
    }

    /// An engine on an already built world (shared with other engines: another matcher, a
    /// reload of the rules that kept the map).
    pub fn on(
        world: std::sync::Arc<World>,
        rules: impl Into<std::sync::Arc<Rules>>,
        choice: MatcherChoice,
    ) -> Result<Self, EngineError> {
        let rules = rules.into();
        let (choice, matcher_note) = choice.resolved();
        let matcher: Box<dyn Matcher> = match choice {
            // (`resolved` never leaves `Auto`.)
            MatcherChoice::Lexical | MatcherChoice::Auto { .. } => {
                Box::new(Lexical::new(&rules.file.matching))
            }
            #[cfg(feature = "minilm")]
            MatcherChoice::MiniLm {
                model_dir,
                cache_dir,
            } => Box::new(matcher::MiniLmMatcher::open(
                &rules.file.matching,
                &world.index,
                model_dir.as_deref(),
                cache_dir.as_deref(),
            )?),
            #[cfg(not(feature = "minilm"))]
            MatcherChoice::MiniLm { .. } => return Err(EngineError::MatcherDisabled),
        };
        Ok(Engine {
            rules,
            world,
            matcher,
            matcher_note,
        })
    }

    /// What the layers below read: the rules, the world and the matcher, borrowed.
    pub(crate) fn ctx(&self) -> ctx::Ctx<'_> {
        ctx::Ctx {
            rules: &self.rules,
            world: &self.world,
            matcher: &*self.matcher,
        }
    }

    /// Grounds a phrase, or a [`Query`]: the phrase with where the robot is, what was said
    /// before, how many areas to rank and whether to plan.
    ///
    /// The start (from `from`, else the pose's area, else the map's start) is resolved once
    /// ([`Query::start`]) and used for "the nearest", "upstairs", a door goal and the plan alike.
    pub fn ground<'q>(&self, query: impl Into<Query<'q>>) -> Result<Grounding, GroundError> {
        let q = query.into();
        let parsed;
        let cmd = match q.said {
            query::Said::Text(text) => {
                parsed = self.parse(text)?;
                &parsed
            }
            query::Said::Parsed(cmd) => cmd,
        };
        let start = q.start(&self.map)?;
        let previous = match q.previous {
            Some(id) => Some(self.map.require(id, "the previous answer")?),
            None => None,
        };
        let k = q.top.unwrap_or(self.rules.file.result.top_k).max(1);
        let situation = eval::Situation {
            start,
            pose: q.at,
            in_play: previous,
            keep_steps: q.keep_steps,
        };
        let evaluated = eval::evaluate(self.ctx(), cmd, situation);
        let mut g = decide::decide(&self.ctx(), cmd, evaluated, k, start);
        if let Some(planner) = q.planner {
            g.plan = self.plan_from(&g, start, planner);
        }
        Ok(g)
    }

    /// Parses a phrase with this map's words, and those its kinds' contents lists hold,
    /// protected from typo correction of relation words ("hood" is a room here, not "hold").
    pub fn parse(&self, phrase: &str) -> Result<Command, ParseError> {
        let known = |w: &str| {
            let w = text::normalize_word(w);
            let content = &self.kinds.content_words;
            self.index.get(&w).is_some()
                || content.contains(&w)
                || content.contains(&text::stem(&w))
        };
        self.rules.grammar.parse_with(phrase, &known)
    }

    /// Plans from `from` (an area id; the map's start when `None`) to the grounding's goal:
    /// the plan stage alone. Front ends ask [`Query::plan`] instead, so that the plan starts
    /// where grounding counted from.
    pub fn plan(
        &self,
        g: &Grounding,
        from: Option<&str>,
        planner: Planner,
    ) -> Result<Option<Plan>, map::MapError> {
        // Query::start's rule with no pose: `from`, else the map's start.
        let from = query::given(&self.map, from)?.or(self.map.start);
        if let Some(goal) = &g.goal {
            self.map.require(&goal.id, "goal")?;
        }
        Ok(self.plan_from(g, from, planner))
    }

    /// Plans from area `from` to the grounding's goal (to its door when the goal is one).
    fn plan_from(&self, g: &Grounding, from: Option<usize>, planner: Planner) -> Option<Plan> {
        let goal = g.goal.as_ref()?;
        let to = self.map.index_of(&goal.id)?;
        let plan = self.plan_between(from?, to, planner);
        if goal.door {
            plan.map(door::end_at_door)
        } else if goal.is_point() {
            plan.map(|p| door::end_at_point(p, goal.point))
        } else {
            plan
        }
    }
}

pub use decide::MAX_OPTIONS;
