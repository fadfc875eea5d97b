//! The rule file (`rules/*.ron`): vocabulary, synonyms and every numeric parameter.
//!
//! Loading compiles the grammar for the file's vocabulary, so a rule file that loads is a rule
//! file that parses phrases. Errors point at `line:col` in the file and say how to fix them.

use std::path::Path;

use beliefnav_grammar::{Grammar, GrammarError, Vocabulary};
use miette::{Diagnostic, NamedSource, SourceSpan};
use serde::Deserialize;
use thiserror::Error;

/// Everything in a rule file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleFile {
    pub vocabulary: Vocabulary,
    /// Groups of phrases naming the same kind of place.
    pub synonyms: Vec<Vec<String>>,
    pub matching: MatchParams,
    pub updates: UpdateParams,
    pub result: ResultParams,
    pub map: MapParams,
    /// Descriptions of kinds of place for phrase-level matching (`kinds:`; optional, so rule
    /// files written before it still load).
    #[serde(default)]
    pub kinds: crate::kinds::KindParams,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatchParams {
    pub default_matcher: String,
    pub lambda: f64,
    pub typo_similarity: f64,
    pub typo2_similarity: f64,
    pub typo_min_len: usize,
    pub temperature: f64,
    pub adjective_word_bonus: f64,
    /// Head words that name no kind ("area", "place"): a head made of them keeps any kind.
    #[serde(default)]
    pub generic_heads: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UpdateParams {
    pub rho: f64,
    pub sigma_min: f64,
    pub sigma_max: f64,
    pub centroid_weight: f64,
    pub directional_spread: f64,
    pub directional_sharpness: f64,
    pub beta: f64,
    pub size_beta: f64,
    pub inside_beta: f64,
    pub epsilon: f64,
    pub support_cutoff: f64,
    pub max_support: usize,
    pub candidate_fraction: f64,
    pub between_width: f64,
    pub between_sigma_min: f64,
    pub across_sigma_min: f64,
    pub corridor_categories: Vec<String>,
    pub uncounted_categories: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultParams {
    pub top_k: usize,
    pub ambiguity_ratio: f64,
    pub unique_landmark: f64,
}

/// Map-building parameters that belong to the rules (they are the same for every map).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapParams {
    pub adjacency_min_shared: f64,
    pub adjacency_tolerance: f64,
    /// Kinds of area that join levels where their footprints overlap (stairs, elevators).
    #[serde(default = "default_vertical")]
    pub vertical_categories: Vec<String>,
    /// Extra walking metres the planner charges for changing level.
    #[serde(default = "default_level_change")]
    pub level_change_cost: f64,
}

fn default_vertical() -> Vec<String> {
    ["stairs", "elevator", "escalator"]
        .map(String::from)
        .to_vec()
}

fn default_level_change() -> f64 {
    10.0
}

impl Default for MapParams {
    fn default() -> Self {
        MapParams {
            adjacency_min_shared: 0.5,
            adjacency_tolerance: 0.05,
            vertical_categories: default_vertical(),
            level_change_cost: default_level_change(),
        }
    }
}

/// A loaded rule file with its compiled grammar.
pub struct Rules {
    pub file: RuleFile,
    pub grammar: Grammar,
}

/// Why a rule file did not load.
#[derive(Debug, Error, Diagnostic)]
pub enum RulesError {
    #[error("cannot read rule file `{path}`: {source}")]
    #[diagnostic(
        code(beliefnav::rules::io),
        help("the first argument of `eval`/`parse` is the rule file, e.g. `rules/default.ron`")
    )]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("rule file `{path}` is invalid: {message}")]
    #[diagnostic(code(beliefnav::rules::syntax))]
    Syntax {
        path: String,
        message: String,
        #[source_code]
        src: NamedSource<String>,
        #[label("here")]
        span: SourceSpan,
        #[help]
        help: Option<String>,
    },
    #[error("rule file `{path}`: parameter `{name}` = {value} {problem}")]
    #[diagnostic(code(beliefnav::rules::value), help("{help}"))]
    Value {
        path: String,
        name: String,
        value: f64,
        problem: String,
        help: String,
    },
    #[error("rule file `{path}`: `matching.default_matcher` = {value:?} is not a matcher")]
    #[diagnostic(code(beliefnav::rules::matcher), help("{help}"))]
    Matcher {
        path: String,
        value: String,
        help: String,
    },
    #[error(transparent)]
    #[diagnostic(transparent)]
    Grammar(#[from] GrammarError),
}

impl Rules {
    /// Reads and compiles a rule file.
    pub fn load(path: &Path) -> Result<Rules, RulesError> {
        let text = std::fs::read_to_string(path).map_err(|source| RulesError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Rules::from_str(&text, &path.display().to_string())
    }

    /// The rule file shipped with this build (`rules/default.ron`).
    pub fn builtin() -> Rules {
        Rules::from_str(include_str!("../../rules/default.ron"), "rules/default.ron")
            .expect("the shipped rules/default.ron loads (tested)")
    }

    /// Parses and compiles rule-file text; `name` is used in messages.
    pub fn from_str(text: &str, name: &str) -> Result<Rules, RulesError> {
        let file: RuleFile = ron::from_str(text).map_err(|e| syntax_error(text, name, e))?;
        file.validate(name)?;
        let grammar = Grammar::compile(file.vocabulary.clone())?;
        Ok(Rules { file, grammar })
    }
}

impl RuleFile {
    fn validate(&self, path: &str) -> Result<(), RulesError> {
        let name = self.matching.default_matcher.as_str();
        if !crate::matcher::MATCHERS.contains(&name) {
            let known = crate::matcher::MATCHERS.join(", ");
            let best = crate::matcher::MATCHERS
                .iter()
                .map(|c| (strsim::levenshtein(c, &name.to_lowercase()), *c))
                .min()
                .filter(|(d, _)| *d <= 3);
            return Err(RulesError::Matcher {
                path: path.into(),
                value: name.into(),
                help: match best {
                    Some((_, c)) => format!("did you mean `{c}`? the matchers are: {known}"),
                    None => format!("the matchers are: {known}"),
                },
            });
        }
        let u = &self.updates;
        let positive = [
            ("updates.rho", u.rho),
            ("updates.sigma_min", u.sigma_min),
            ("updates.sigma_max", u.sigma_max),
            ("updates.directional_spread", u.directional_spread),
            ("updates.epsilon", u.epsilon),
            ("updates.between_width", u.between_width),
            ("updates.between_sigma_min", u.between_sigma_min),
            ("updates.across_sigma_min", u.across_sigma_min),
            ("matching.temperature", self.matching.temperature),
            (
                "matching.adjective_word_bonus",
                self.matching.adjective_word_bonus,
            ),
            ("map.adjacency_tolerance", self.map.adjacency_tolerance),
            ("kinds.temperature", self.kinds.temperature),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(RulesError::Value {
                    path: path.into(),
                    name: name.into(),
                    value,
                    problem: "must be a positive number".into(),
                    help: format!("set `{name}` to a value above 0"),
                });
            }
        }
        let fractions = [
            ("matching.lambda", self.matching.lambda),
            ("matching.typo_similarity", self.matching.typo_similarity),
            ("matching.typo2_similarity", self.matching.typo2_similarity),
            ("updates.support_cutoff", u.support_cutoff),
            ("updates.candidate_fraction", u.candidate_fraction),
            ("result.ambiguity_ratio", self.result.ambiguity_ratio),
            ("result.unique_landmark", self.result.unique_landmark),
            ("kinds.min_probability", self.kinds.min_probability),
            ("kinds.min_margin", self.kinds.min_margin),
        ];
        for (name, value) in fractions {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                return Err(RulesError::Value {
                    path: path.into(),
                    name: name.into(),
                    value,
                    problem: "must be between 0 and 1".into(),
                    help: format!("set `{name}` to a fraction such as 0.5"),
                });
            }
        }
        let non_negative = [
            ("updates.beta", u.beta),
            ("updates.size_beta", u.size_beta),
            ("updates.inside_beta", u.inside_beta),
            ("updates.centroid_weight", u.centroid_weight),
            ("updates.directional_sharpness", u.directional_sharpness),
            ("map.adjacency_min_shared", self.map.adjacency_min_shared),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(RulesError::Value {
                    path: path.into(),
                    name: name.into(),
                    value,
                    problem: "must be zero or positive".into(),
                    help: format!("set `{name}` to 0 or more"),
                });
            }
        }
        if u.sigma_max < u.sigma_min {
            return Err(RulesError::Value {
                path: path.into(),
                name: "updates.sigma_max".into(),
                value: u.sigma_max,
                problem: format!("is below `updates.sigma_min` ({})", u.sigma_min),
                help: "make sigma_max at least sigma_min".into(),
            });
        }
        if u.max_support == 0 || self.result.top_k == 0 {
            return Err(RulesError::Value {
                path: path.into(),
                name: if u.max_support == 0 {
                    "updates.max_support".into()
                } else {
                    "result.top_k".into()
                },
                value: 0.0,
                problem: "must be at least 1".into(),
                help: "use a positive count".into(),
            });
        }
        for (field, spread) in &self.vocabulary.proximity {
            if !(spread.is_finite() && *spread > 0.0) {
                return Err(RulesError::Value {
                    path: path.into(),
                    name: format!("vocabulary.proximity[{field:?}]"),
                    value: *spread,
                    problem: "must be a positive spread factor".into(),
                    help: "1.0 is the default width; smaller is tighter".into(),
                });
            }
        }
        Ok(())
    }
}

/// Turns a RON error into a diagnostic with a span and, for unknown fields, a suggestion.
fn syntax_error(text: &str, name: &str, e: ron::error::SpannedError) -> RulesError {
    let offset = offset_of(text, e.span.start.line, e.span.start.col);
    let message = e.code.to_string();
    let help = match &e.code {
        ron::Error::NoSuchStructField {
            expected, found, ..
        } => {
            let best = expected
                .iter()
                .map(|c| (strsim::levenshtein(c, found), *c))
                .min()
                .filter(|(d, _)| *d <= 3)
                .map(|(_, c)| c);
            Some(match best {
                Some(c) => format!(
                    "did you mean `{c}`? expected one of: {}",
                    expected.join(", ")
                ),
                None => format!("expected one of: {}", expected.join(", ")),
            })
        }
        ron::Error::MissingStructField { field, .. } => Some(format!(
            "add `{field}: ...` (see rules/default.ron for its meaning)"
        )),
        _ => Some("compare with rules/default.ron, which documents every field".into()),
    };
    RulesError::Syntax {
        path: name.into(),
        message: format!("{message} (at {}:{})", e.span.start.line, e.span.start.col),
        src: NamedSource::new(name, text.to_string()),
        span: (offset, 1).into(),
        help,
    }
}

/// Byte offset of a 1-based line and column (columns count characters).
pub(crate) fn offset_of(text: &str, line: usize, col: usize) -> usize {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            let within: usize = l
                .chars()
                .take(col.saturating_sub(1))
                .map(char::len_utf8)
                .sum();
            return (offset + within).min(text.len().saturating_sub(1));
        }
        offset += l.len();
    }
    text.len().saturating_sub(1)
}
