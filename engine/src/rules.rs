//! The rule file (`rules/*.ron`): vocabulary, synonyms and every numeric parameter.
//!
//! Loading indexes the file's vocabulary for the grammar's lexer (one word trie, no grammar
//! compilation), so a rule file that loads is a rule file that parses phrases. Errors point at
//! `line:col` in the file and say how to fix them.

use std::collections::BTreeMap;
use std::path::Path;

use beliefnav_grammar::{Grammar, GrammarError, Vocabulary};
use miette::{Diagnostic, NamedSource, SourceSpan};
use serde::Deserialize;
use thiserror::Error;

mod params;
pub(crate) mod spans;
mod values;
pub use params::*;
pub use values::MAX_EPSILON;

/// Everything in a rule file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleFile {
    pub vocabulary: Vocabulary,
    /// Groups of phrases naming the same kind of place.
    pub synonyms: Vec<Vec<String>>,
    /// Narrower meanings inside synonym groups (optional): "front door" is an exit, and most
    /// of all the main entrance. A phrase of a sense boosts the areas named with another of
    /// its phrases; it never narrows what the synonym group matches.
    #[serde(default)]
    pub senses: Vec<Vec<String>>,
    pub matching: MatchParams,
    pub updates: UpdateParams,
    pub result: ResultParams,
    pub map: MapParams,
    /// Bounds on the vocabulary (optional section; see [`Limits`]).
    #[serde(default)]
    pub limits: Limits,
    /// Descriptions of kinds of place for phrase-level matching (`kinds:`; optional, so rule
    /// files written before it still load).
    #[serde(default)]
    pub kinds: KindParams,
}

/// A loaded rule file with its compiled grammar.
#[derive(Clone)]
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
        value: String,
        problem: String,
        help: String,
        #[source_code]
        src: Option<NamedSource<String>>,
        /// The key and its value in the file, when found.
        #[label("{problem}")]
        span: Option<SourceSpan>,
    },
    #[error(transparent)]
    #[diagnostic(transparent)]
    Limit(#[from] crate::limits::LimitError),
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
    /// Reads and compiles a rule file (at most [`crate::limits::DEFAULT_MAX_FILE_BYTES`]).
    pub fn load(path: &Path) -> Result<Rules, RulesError> {
        Rules::load_limited(path, crate::limits::DEFAULT_MAX_FILE_BYTES)
    }

    /// [`Rules::load`] for a file of at most `max_bytes`.
    pub fn load_limited(path: &Path, max_bytes: u64) -> Result<Rules, RulesError> {
        let text = Rules::read_text(path, max_bytes)?;
        Rules::from_str(&text, &path.display().to_string())
    }

    /// The text of a rule file of at most `max_bytes` (a regular file, read without blocking),
    /// for [`Rules::from_str`]; a caller that keeps compiled rules compares it to decide whether
    /// they are still current.
    pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, RulesError> {
        crate::limits::check_file(path, max_bytes, "rule file", "`--max-file-bytes`")?;
        crate::limits::read_regular_text(path, max_bytes).map_err(|source| RulesError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// The rule file shipped with this build (`rules/default.ron`).
    pub fn builtin() -> Rules {
        Rules::from_str(include_str!("../../rules/default.ron"), "rules/default.ron")
            .expect("the shipped rules/default.ron loads (tested)")
    }

    /// Parses and compiles rule-file text; `name` is used in messages.
    pub fn from_str(text: &str, name: &str) -> Result<Rules, RulesError> {
        let file: RuleFile = ron::from_str(text).map_err(|e| syntax_error(text, name, e))?;
        values::duplicate_keys(text, name)?;
        file.validate(name)
            .map_err(|e| locate_value(e, text, name))?;
        let grammar = Grammar::compile(file.vocabulary.clone())?;
        Ok(Rules { file, grammar })
    }
}

impl RuleFile {
    /// Refuses what serde accepts but the engine cannot use, one kind of value at a time, and
    /// stops at the first problem: this order decides which one a file with several reports.
    fn validate(&self, path: &str) -> Result<(), RulesError> {
        self.check_matcher(path)?;
        self.check_reals(path)?;
        self.check_counts(path)?;
        // Before any check of what a list holds: a list too long is refused as such.
        self.check_vocabulary_size(path)?;
        self.check_vocabulary_values(path)?;
        self.check_vocabulary_words(path)?;
        self.validate_values(path)
    }

    /// `matching.default_matcher` names one of [`MATCHERS`], or the error suggests the nearest.
    fn check_matcher(&self, path: &str) -> Result<(), RulesError> {
        let name = self.matching.default_matcher.as_str();
        if !MATCHERS.contains(&name) {
            let known = MATCHERS.join(", ");
            let best = MATCHERS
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
        Ok(())
    }

    /// The real-valued parameters: positive, fractions, non-negative, and `sigma_min <= sigma_max`.
    fn check_reals(&self, path: &str) -> Result<(), RulesError> {
        let bad = |name: &str, value: &dyn std::fmt::Display, problem: &str, help: String| {
            value_error(path, name, value, problem, help)
        };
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
            ("updates.egocentric_sigma", u.egocentric_sigma),
            ("updates.egocentric_far_sigma", u.egocentric_far_sigma),
            ("updates.landmark_frame_spread", u.landmark_frame_spread),
            ("updates.vertical_sigma", u.vertical_sigma),
            ("updates.outline_probe", u.outline_probe),
            ("updates.wall_sigma", u.wall_sigma),
            ("updates.passes_sigma", u.passes_sigma),
            ("updates.backs_min_wall", u.backs_min_wall),
            ("updates.past_metres", u.past_metres),
            ("matching.temperature", self.matching.temperature),
            (
                "matching.adjective_word_bonus",
                self.matching.adjective_word_bonus,
            ),
            ("map.adjacency_tolerance", self.map.adjacency_tolerance),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                let help = format!("set `{name}` to a value above 0");
                return Err(bad(name, &value, "must be a positive number", help));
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
            ("result.contradiction", self.result.contradiction),
            ("result.ok_min_probability", self.result.ok_min_probability),
        ];
        for (name, value) in fractions {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                let help = format!("set `{name}` to a fraction such as 0.5");
                return Err(bad(name, &value, "must be between 0 and 1", help));
            }
        }
        let non_negative = [
            ("updates.beta", u.beta),
            ("updates.size_beta", u.size_beta),
            ("updates.inside_beta", u.inside_beta),
            ("updates.end_neighbour_weight", u.end_neighbour_weight),
            ("updates.middle_spread", u.middle_spread),
            ("updates.on_wall_weight", u.on_wall_weight),
            ("updates.centroid_weight", u.centroid_weight),
            ("updates.directional_sharpness", u.directional_sharpness),
            ("updates.egocentric_sharpness", u.egocentric_sharpness),
            ("updates.egocentric_far_weight", u.egocentric_far_weight),
            ("updates.vertical_near_weight", u.vertical_near_weight),
            ("updates.vertical_level_weight", u.vertical_level_weight),
            ("map.adjacency_min_shared", self.map.adjacency_min_shared),
            // A negative cost makes every shortest path loop through the stairs forever.
            ("map.level_change_cost", self.map.level_change_cost),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                let help = format!("set `{name}` to 0 or more");
                return Err(bad(name, &value, "must be zero or positive", help));
            }
        }
        if u.sigma_max < u.sigma_min {
            let problem = format!("is below `updates.sigma_min` ({})", u.sigma_min);
            let help = "make sigma_max at least sigma_min".to_string();
            return Err(bad("updates.sigma_max", &u.sigma_max, &problem, help));
        }
        Ok(())
    }

    /// The whole-number parameters, each within its range.
    fn check_counts(&self, path: &str) -> Result<(), RulesError> {
        let bad = |name: &str, value: &dyn std::fmt::Display, problem: &str, help: String| {
            value_error(path, name, value, problem, help)
        };
        let u = &self.updates;
        let l = &self.limits;
        let counts: [(&str, u64, u64, u64); 10] = [
            ("updates.max_support", u.max_support as u64, 1, u64::MAX),
            ("result.top_k", self.result.top_k as u64, 1, u64::MAX),
            // A 1-letter word has no typo; 0 or 1 would let "k" match any short id.
            (
                "matching.typo_min_len",
                self.matching.typo_min_len as u64,
                2,
                1000,
            ),
            (
                "vocabulary.max_phrase_chars",
                self.vocabulary.max_phrase_chars as u64,
                1,
                10_000,
            ),
            (
                "vocabulary.max_parse_calls",
                self.vocabulary.max_parse_calls as u64,
                1_000,
                100_000_000,
            ),
            ("map.max_areas", self.map.max_areas as u64, 1, u64::MAX),
            (
                "map.max_vertices",
                self.map.max_vertices as u64,
                3,
                u64::MAX,
            ),
            ("map.max_file_bytes", self.map.max_file_bytes, 1, u64::MAX),
            (
                "limits.max_vocabulary_phrases",
                l.max_vocabulary_phrases as u64,
                1,
                100_000,
            ),
            (
                "limits.max_vocabulary_phrase_chars",
                l.max_vocabulary_phrase_chars as u64,
                1,
                1000,
            ),
        ];
        for (name, value, lo, hi) in counts {
            if !(lo..=hi).contains(&value) {
                let (problem, help) = range_text(lo, hi);
                return Err(bad(name, &value, &problem, help));
            }
        }
        Ok(())
    }

    /// The numbers vocabulary entries carry: spreads, tightening factors, angles, ranks, level
    /// steps and ordinals.
    fn check_vocabulary_values(&self, path: &str) -> Result<(), RulesError> {
        let bad = |name: &str, value: &dyn std::fmt::Display, problem: &str, help: String| {
            value_error(path, name, value, problem, help)
        };
        for (field, spread) in &self.vocabulary.proximity {
            if !(spread.is_finite() && *spread > 0.0) {
                let name = format!("vocabulary.proximity[{field:?}]");
                let help = "1.0 is the default width; smaller is tighter".to_string();
                return Err(bad(&name, spread, "must be a positive spread factor", help));
            }
        }
        for (field, factor) in &self.vocabulary.tighteners {
            if !(factor.is_finite() && *factor > 0.0 && *factor <= 1.0) {
                let name = format!("vocabulary.tighteners[{field:?}]");
                let help = "a tightener narrows the relation it precedes: use a factor above 0 and at most 1, e.g. 0.6".to_string();
                return Err(bad(&name, factor, "must be above 0 and at most 1", help));
            }
        }
        // A distance's numbers: a NaN or a negative length would put the point nowhere.
        let lengths = [
            ("amounts", &self.vocabulary.amounts),
            ("units", &self.vocabulary.units),
        ];
        for (class, map) in lengths {
            for (field, x) in map {
                if !(x.is_finite() && *x > 0.0) {
                    let name = format!("vocabulary.{class}[{field:?}]");
                    let help = match class {
                        "units" => "give the unit's length in metres, e.g. 0.3048 for a foot",
                        _ => "give the number the word says, e.g. 3.0 for \"three\"",
                    };
                    return Err(bad(&name, x, "must be a positive number", help.to_string()));
                }
            }
        }
        let fraction = |x: f64| x.is_finite() && (0.0..=1.0).contains(&x);
        for (field, x) in &self.vocabulary.approximations {
            if !fraction(*x) {
                let name = format!("vocabulary.approximations[{field:?}]");
                let help = "give the spread as a fraction of the distance, e.g. 0.25".to_string();
                return Err(bad(&name, x, "must be between 0 and 1", help));
            }
        }
        for (field, v) in &self.vocabulary.vague_distances {
            let name = format!("vocabulary.vague_distances[{field:?}]");
            if !(v.metres.is_finite() && v.metres > 0.0) {
                let help = "give the metres it stands for, e.g. (metres: 1.5, spread: 0.5)";
                return Err(bad(
                    &name,
                    &v.metres,
                    "must be a positive number of metres",
                    help.to_string(),
                ));
            }
            if !fraction(v.spread) {
                let help =
                    "give the spread as a fraction of the metres, e.g. (metres: 1.5, spread: 0.5)";
                return Err(bad(
                    &name,
                    &v.spread,
                    "has a spread that is not between 0 and 1",
                    help.to_string(),
                ));
            }
        }
        let angles = [
            ("directions", &self.vocabulary.directions),
            (
                "directional_prepositions",
                &self.vocabulary.directional_prepositions,
            ),
            ("landmark_frame", &self.vocabulary.landmark_frame),
        ];
        for (class, map) in angles {
            for (field, angle) in map {
                if !angle.is_finite() {
                    let name = format!("vocabulary.{class}[{field:?}]");
                    let help = "give the angle in degrees counter-clockwise from east, e.g. 90.0 for north".to_string();
                    return Err(bad(&name, angle, "is not a finite angle", help));
                }
            }
        }
        let ranks = [
            ("counts", &self.vocabulary.counts),
            ("group_counts", &self.vocabulary.group_counts),
        ];
        for (class, map) in ranks {
            for (field, rank) in map {
                if !(1..=MAX_RANK).contains(rank) {
                    let name = format!("vocabulary.{class}[{field:?}]");
                    let (problem, help) = range_text(1, MAX_RANK as u64);
                    return Err(bad(&name, rank, &problem, help));
                }
            }
        }
        // "above" reads as a floor only where the grammar reads it at all.
        for (field, step) in &self.vocabulary.vertical_prepositions {
            let name = format!("vocabulary.vertical_prepositions[{field:?}]");
            if !self.vocabulary.directional_prepositions.contains_key(field) {
                let help = format!("add `{field:?}` to `vocabulary.directional_prepositions` with its plan direction, or remove it here");
                return Err(bad(&name, step, "is not a directional preposition", help));
            }
            if *step == 0 || step.unsigned_abs() > MAX_RANK as u64 {
                let help = "give the levels up (1) or down (-1) it names".to_string();
                return Err(bad(&name, step, "is out of range", help));
            }
        }
        // Ordinals count from the reference (1, 2...), from the far end (-1 the last) or name
        // the middle one (0).
        for (field, rank) in &self.vocabulary.ordinals {
            if rank.unsigned_abs() > MAX_RANK as u64 {
                let name = format!("vocabulary.ordinals[{field:?}]");
                let help = format!(
                    "use 1 to {MAX_RANK} from the reference, -1 to -{MAX_RANK} from the far end, 0 for the middle one"
                );
                return Err(bad(&name, rank, "is out of range", help));
            }
        }
        Ok(())
    }

    /// Vocabulary lists that name words of another class, and words two classes must not share.
    fn check_vocabulary_words(&self, path: &str) -> Result<(), RulesError> {
        let bad = |name: &str, value: &dyn std::fmt::Display, problem: &str, help: String| {
            value_error(path, name, value, problem, help)
        };
        // Lists that name words of another class: each word must be in that class too.
        let v = &self.vocabulary;
        let subsets = [
            (
                "comparatives",
                &v.comparatives,
                "sizes",
                keys(&v.sizes),
                "size word",
            ),
            (
                "direction_picks",
                &v.direction_picks,
                "directions",
                keys(&v.directions),
                "direction word",
            ),
            (
                "size_superlatives",
                &v.size_superlatives,
                "sizes",
                keys(&v.sizes),
                "size word",
            ),
            (
                "beyond",
                &v.beyond,
                "proximity",
                keys(&v.proximity),
                "proximity phrase",
            ),
            (
                "end_nouns",
                &v.end_nouns,
                "direction_nouns",
                keys(&v.direction_nouns),
                "direction noun",
            ),
            // A contents clause is read from an unknown relation: an opener that is not one
            // never reaches the evaluator as a clause.
            (
                "kinds.clauses",
                &self.kinds.clauses,
                "unknown_relations",
                v.unknown_relations.clone(),
                "relation with no rule",
            ),
        ];
        for (field, words, class, known, what) in subsets {
            if let Some(w) = words.iter().find(|w| !known.contains(w)) {
                let help = format!("add `{w}` to `vocabulary.{class}` too, or remove it here");
                let problem = format!("names a word that is not a {what}");
                let field = match field.strip_prefix("kinds.") {
                    Some(_) => field.to_string(),
                    None => format!("vocabulary.{field}"),
                };
                return Err(bad(&field, &format!("`{w}`"), &problem, help));
            }
        }
        // "neighbouring X" is proximity: a noun-phrase word tried before the relations would
        // take it over ("the two neighbouring labs" is `together` only where it is not one).
        if let Some(w) = v.together.iter().find(|w| v.proximity.contains_key(*w)) {
            return Err(bad(
                "vocabulary.together",
                &format!("`{w}`"),
                "is also a proximity phrase, which it would hide (\"neighbouring X\")",
                format!("remove `{w}` from `vocabulary.together` or from `vocabulary.proximity`"),
            ));
        }
        Ok(())
    }

    /// Refuses vocabularies too large to compile quickly (see [`Limits`]), pointing at the list
    /// or the phrase in the file.
    fn check_vocabulary_size(&self, path: &str) -> Result<(), RulesError> {
        let l = &self.limits;
        let refuse = |name: String, value: String, problem: String, help: &str| RulesError::Value {
            path: path.into(),
            name,
            value,
            problem,
            help: help.into(),
            src: None,
            span: None,
        };
        let mut total = 0;
        for class in beliefnav_grammar::CLASSES {
            let (field, phrases) = (class.field, (class.phrases)(&self.vocabulary));
            total += phrases.len();
            if phrases.len() > l.max_class_phrases {
                return Err(refuse(
                    format!("vocabulary.{field}"),
                    format!("[{} phrases]", phrases.len()),
                    format!("is too long: at most {} phrases are accepted", l.max_class_phrases),
                    "every phrase becomes part of the grammar: keep the list to the phrases people say, put place names on the map (names, aliases), or raise `limits.max_class_phrases`",
                ));
            }
            if let Some(long) = phrases
                .iter()
                .find(|p| p.chars().count() > l.max_vocabulary_phrase_chars)
            {
                return Err(refuse(
                    format!("vocabulary.{field}[{long:?}]"),
                    format!("({} characters)", long.chars().count()),
                    format!(
                        "is too long: at most {} characters are accepted",
                        l.max_vocabulary_phrase_chars
                    ),
                    "vocabulary phrases are a few words (`next to`, `on the left of`); raise `limits.max_vocabulary_phrase_chars` if you need longer ones",
                ));
            }
        }
        if total > l.max_vocabulary_phrases {
            return Err(refuse(
                "vocabulary".into(),
                format!("[{total} phrases in all]"),
                format!(
                    "is too large: at most {} phrases are accepted",
                    l.max_vocabulary_phrases
                ),
                "every phrase becomes part of the grammar and slows loading: trim the lists, or raise `limits.max_vocabulary_phrases`",
            ));
        }
        Ok(())
    }
}

/// The normalised words of the vocabulary's relation phrases (not its fillers, articles, verbs
/// or adjectives), for the engine's term matching: such a word is matched to map terms only
/// exactly.
pub(crate) fn relation_words(v: &Vocabulary) -> std::collections::HashSet<String> {
    beliefnav_grammar::CLASSES
        .iter()
        .filter(|c| c.roles.has(beliefnav_grammar::Roles::EXACT))
        .flat_map(|c| (c.phrases)(v))
        .flat_map(crate::text::words)
        .collect()
}

/// Largest ordinal or count a vocabulary word may name ("the 1000th office" is no description).
pub const MAX_RANK: usize = 1000;

/// A [`RulesError::Value`] for parameter `name` (its span is added by [`locate_value`]).
pub(crate) fn value_error(
    path: &str,
    name: &str,
    value: &dyn std::fmt::Display,
    problem: &str,
    help: String,
) -> RulesError {
    RulesError::Value {
        path: path.into(),
        name: name.into(),
        value: crate::limits::clip(&value.to_string(), 80).into_owned(),
        problem: problem.into(),
        help,
        src: None,
        span: None,
    }
}

fn range_text(lo: u64, hi: u64) -> (String, String) {
    if hi == u64::MAX {
        (
            format!("must be at least {lo}"),
            format!("use a whole number of {lo} or more"),
        )
    } else {
        (
            format!("must be between {lo} and {hi}"),
            format!("use a whole number from {lo} to {hi}"),
        )
    }
}

/// Adds the position of the offending key to a [`RulesError::Value`].
fn locate_value(mut e: RulesError, text: &str, name: &str) -> RulesError {
    if let RulesError::Value {
        name: key,
        src,
        span,
        ..
    } = &mut e
    {
        *span = spans::value_span(text, key);
        *src = span.map(|_| NamedSource::new(name, text.to_string()));
    }
    e
}

/// Turns a RON error into a diagnostic with a span and, for unknown fields, a suggestion.
fn syntax_error(text: &str, name: &str, e: ron::error::SpannedError) -> RulesError {
    let offset = offset_of(text, e.span.start.line, e.span.start.col);
    let message = e.code.to_string();
    let suggest = |expected: &[&str], found: &str| {
        let best = expected
            .iter()
            .map(|c| (strsim::levenshtein(c, found), *c))
            .min()
            .filter(|(d, _)| *d <= 3)
            .map(|(_, c)| c);
        match best {
            Some(c) => format!(
                "did you mean `{c}`? expected one of: {}",
                expected.join(", ")
            ),
            None => format!("expected one of: {}", expected.join(", ")),
        }
    };
    let help = match &e.code {
        ron::Error::NoSuchStructField {
            expected, found, ..
        } => Some(suggest(expected, found)),
        // A relation of `vocabulary.relations` (or any other enum value) misspelt.
        ron::Error::NoSuchEnumVariant {
            expected, found, ..
        } => Some(suggest(expected, found)),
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

/// The keys of a vocabulary class.
fn keys<T>(m: &BTreeMap<String, T>) -> Vec<String> {
    m.keys().cloned().collect()
}

#[cfg(test)]
mod tests {
    use super::{Calibration, KindParams};

    fn entry(t: f64) -> Calibration {
        Calibration {
            temperature: t,
            ..Calibration::default()
        }
    }

    #[test]
    fn a_model_finds_its_calibration_by_name_with_or_without_its_note() {
        let mut k = KindParams::default();
        k.models.insert("all-MiniLM-L6-v2".into(), entry(0.09));
        k.models.insert("e5-small (int8)".into(), entry(0.02));
        let t = |m: Option<&str>| k.calibration(m).temperature;
        assert_eq!(t(Some("all-MiniLM-L6-v2")), 0.09);
        assert_eq!(t(Some("all-MiniLM-L6-v2 (int8)")), 0.09);
        // A whole name is matched first: the entry may carry the note too.
        assert_eq!(t(Some("e5-small (int8)")), 0.02);
        // Any other model, or none, gets the section's numbers.
        assert_eq!(t(Some("paraphrase-MiniLM-L3-v2 (fp32)")), k.temperature);
        assert_eq!(t(None), k.temperature);
        assert_eq!(k.calibration(Some("other")).ok_similarity, k.ok_similarity);
    }

    #[test]
    fn without_calibration_a_reading_is_never_sure() {
        // A rule file with no `kinds` section, or a model with no entry and the section's
        // `ok_*` left out: no cosine reaches 1 and no probability exceeds it in practice.
        let c = KindParams::default().calibration(Some("anything"));
        assert_eq!((c.ok_probability, c.ok_similarity), (1.0, 1.0));
    }
}
