//! The numeric sections of a rule file (`matching`, `updates`, `result`, `map`, `limits`,
//! `kinds`) with the defaults a rule file that leaves a value out gets.

use std::collections::BTreeMap;

use serde::Deserialize;

/// Bounds on the rule file's vocabulary: every phrase becomes part of the grammar, and very
/// large vocabularies make loading (and parsing) slow, so they are refused with a clear error.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Phrases in all vocabulary classes together.
    pub max_vocabulary_phrases: usize,
    /// Phrases in any one class (`vocabulary.dummies`, ...).
    pub max_class_phrases: usize,
    /// Characters of one vocabulary phrase.
    pub max_vocabulary_phrase_chars: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_vocabulary_phrases: 1500,
            max_class_phrases: 300,
            max_vocabulary_phrase_chars: 60,
        }
    }
}

/// The rule file's `kinds:` section: phrase-level kind matching (see `kinds.rs`).
///
/// The six numbers at the top are the calibration of a model with no entry in `models`; an
/// entry (keyed by the model's name, see [`KindParams::calibration`]) gives that model its own,
/// since each sentence model has its own scale of cosines.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KindParams {
    /// Softmax temperature over the cosines of a phrase with each kind of the map.
    pub temperature: f64,
    /// Probability the first kind needs to be decided.
    pub min_probability: f64,
    /// Lead in probability over the runner-up the first kind needs to be decided.
    pub min_margin: f64,
    /// Cosine the first kind needs at least (phrases about no place at all stay unmatched).
    pub min_similarity: f64,
    /// Probability a decided kind needs for the answer to be `ok`; below it the answer is at
    /// most `partial` and asks (the reading is listed in `unsure`).
    pub ok_probability: f64,
    /// Cosine a decided kind needs for the answer to be `ok` (as `ok_probability`).
    pub ok_similarity: f64,
    /// Per-model calibration, by model name: the six numbers above for that model.
    pub models: BTreeMap<String, Calibration>,
    /// A decided phrase's term is held in full by its kind's areas and, by their probability
    /// relative to it, by those of the runner-up kinds down to this share of it: the other
    /// words of the phrase may still prefer a runner-up. 1 keeps the decided kind alone.
    pub runner_up_share: f64,
    /// Kind name -> a short description of that kind of place, in everyday words.
    pub glosses: BTreeMap<String, String>,
    /// The openers of a clause that says what a place holds or is for ("with", "full of",
    /// "where people", "for"): each one of `vocabulary.unknown_relations` (see
    /// `eval/contents.rs`).
    pub clauses: Vec<String>,
    /// Kind name -> what a place of that kind typically holds and what is done there, as
    /// everyday phrases ("microwave", "heat up"): matched against the words of a clause.
    pub contents: BTreeMap<String, Vec<String>>,
}

impl Default for KindParams {
    fn default() -> Self {
        let c = Calibration::default();
        KindParams {
            temperature: c.temperature,
            min_probability: c.min_probability,
            min_margin: c.min_margin,
            min_similarity: c.min_similarity,
            ok_probability: c.ok_probability,
            ok_similarity: c.ok_similarity,
            models: BTreeMap::new(),
            runner_up_share: 1.0,
            glosses: BTreeMap::new(),
            clauses: Vec::new(),
            contents: BTreeMap::new(),
        }
    }
}

/// How one model's cosines become a decision (`kinds.rs`): the softmax temperature, the gates
/// a kind passes to be used at all, and the gates it passes for the answer to be `ok`. An entry
/// of `kinds.models` gives all six (`bench/calibrate.py` fits and prints them).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub temperature: f64,
    pub min_probability: f64,
    pub min_margin: f64,
    pub min_similarity: f64,
    pub ok_probability: f64,
    pub ok_similarity: f64,
}

impl Default for Calibration {
    /// The values a rule file without a `kinds` section gets; `ok_*` at 1 mean that a learned
    /// reading never makes an answer `ok` unless the rule file says how sure is sure.
    fn default() -> Self {
        Calibration {
            temperature: 0.05,
            min_probability: 0.5,
            min_margin: 0.3,
            min_similarity: 0.3,
            ok_probability: 1.0,
            ok_similarity: 1.0,
        }
    }
}

impl KindParams {
    /// The calibration of the model named `model` (a matcher's [`crate::matcher::Matcher::model`]):
    /// its entry in `models`, looked up by the whole name and then by the name without a
    /// parenthesised note (`"all-MiniLM-L6-v2 (int8)"` -> `"all-MiniLM-L6-v2"`); the section's
    /// own numbers for a model without an entry.
    pub fn calibration(&self, model: Option<&str>) -> Calibration {
        let entry = model.and_then(|m| {
            self.models.get(m.trim()).or_else(|| {
                let bare = m.split(" (").next().unwrap_or(m).trim();
                self.models.get(bare)
            })
        });
        entry.copied().unwrap_or(Calibration {
            temperature: self.temperature,
            min_probability: self.min_probability,
            min_margin: self.min_margin,
            min_similarity: self.min_similarity,
            ok_probability: self.ok_probability,
            ok_similarity: self.ok_similarity,
        })
    }
}

/// The matcher names `matching.default_matcher` and `--embedder` accept (the matchers
/// themselves live above the lexicon, in the engine's `matcher` module).
pub const MATCHERS: [&str; 3] = ["auto", "lexical", "minilm"];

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
    /// Head words that name a group of the places already described ("the row on the south
    /// side of F10", "that block"): a head made only of them is those places, a part of the map
    /// whose ends are its own (no area bordering it is at its end).
    #[serde(default)]
    pub group_heads: Vec<String>,
    /// Head words for one of a plan's separate parts ("the top-left building", "the
    /// southernmost block") when the plan has several (eval/parts.rs).
    #[serde(default)]
    pub part_heads: Vec<String>,
    /// Head words for one wing of a building ("the west wing"), the straight arms its floor's
    /// shape gives (map/wings.rs), when no area bears the word.
    #[serde(default)]
    pub wing_heads: Vec<String>,
    /// Words that make a side written after a comma a side of the landmark just named, not of
    /// the head ("the restroom next to E001, on its west side": west of E001).
    #[serde(default)]
    pub landmark_pronouns: Vec<String>,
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
    /// Frames and floors (engine/src/relations/): the robot's frame, measured from its point.
    #[serde(default = "default_egocentric_sigma")]
    pub egocentric_sigma: f64,
    #[serde(default = "default_two")]
    pub egocentric_sharpness: f64,
    #[serde(default = "default_egocentric_far_sigma")]
    pub egocentric_far_sigma: f64,
    #[serde(default = "default_egocentric_far_weight")]
    pub egocentric_far_weight: f64,
    /// "left of X as you face it": the directional Gaussian's width, times this.
    #[serde(default = "default_landmark_frame_spread")]
    pub landmark_frame_spread: f64,
    /// "the restroom above the lobby": footprint overlap on the next level, a Gaussian of this
    /// sigma (metres) on the plan gap weighted `vertical_near_weight`, and the whole level.
    #[serde(default = "default_vertical_sigma")]
    pub vertical_sigma: f64,
    #[serde(default = "default_vertical_near_weight")]
    pub vertical_near_weight: f64,
    #[serde(default = "default_vertical_level_weight")]
    pub vertical_level_weight: f64,
    /// The building's outline: a wall with no area within this many metres beyond it.
    #[serde(default = "default_outline_probe")]
    pub outline_probe: f64,
    /// "along the south wall": a Gaussian of this sigma (metres) on the gap to that wall.
    #[serde(default = "default_wall_sigma")]
    pub wall_sigma: f64,
    /// "the exit at the bottom of the lobby": what borders that end of a landmark with nothing
    /// inside, at this fraction of the landmark's own weight (relations/inside.rs, middle.rs).
    #[serde(default = "default_end_neighbour_weight")]
    pub end_neighbour_weight: f64,
    /// "the office on the north corridor": an area sharing only a wall with the corridor, at
    /// this fraction of one with a door onto it (relations/on.rs).
    #[serde(default = "default_on_wall_weight")]
    pub on_wall_weight: f64,
    /// "in the middle of X": the Gaussian's width as a fraction of half of X's length
    /// (relations/middle.rs).
    #[serde(default = "default_middle_spread")]
    pub middle_spread: f64,
    /// "just past the kitchen down the hallway": how far past (metres) with no distance said,
    /// times the tighteners' factor (relations/past.rs).
    #[serde(default = "default_past_metres")]
    pub past_metres: f64,
    /// "the office farthest from the entrance": rank by walking distance through doors (else by
    /// the plan's polygon gaps), relations/superlative.rs.
    #[serde(default = "default_true")]
    pub superlative_walking: bool,
    /// "the hallway that runs past A and B": a Gaussian of this sigma on each landmark's gap.
    #[serde(default = "default_passes_sigma")]
    pub passes_sigma: f64,
    pub corridor_categories: Vec<String>,
    pub uncounted_categories: Vec<String>,
    /// Kinds that are thresholds, not containers: "inside the exit" is the area it opens into.
    #[serde(default)]
    pub threshold_categories: Vec<String>,
    /// Kinds of space a door opens onto and one faces across ("the room facing the kitchen").
    #[serde(default)]
    pub facing_categories: Vec<String>,
    /// Shortest shared wall, metres, that "backs onto" counts.
    #[serde(default = "default_backs_min_wall")]
    pub backs_min_wall: f64,
}

fn default_backs_min_wall() -> f64 {
    1.0
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultParams {
    pub top_k: usize,
    pub ambiguity_ratio: f64,
    pub unique_landmark: f64,
    /// A constraint that the best area the head names fits with less than this fraction of the
    /// weight it gives its own best area is reported as contradicted (see `Eval::contradictions`).
    #[serde(default = "default_contradiction")]
    pub contradiction: f64,
    /// An answer is `ok` only when its best area holds at least this share of the belief;
    /// below, it is a best guess to confirm (`partial`). 0 (older rule files) never applies it.
    #[serde(default)]
    pub ok_min_probability: f64,
}

fn default_contradiction() -> f64 {
    1e-6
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
    /// Most areas a map may have.
    #[serde(default = "default_max_areas")]
    pub max_areas: usize,
    /// Most corners one area may have, all its rings together.
    #[serde(default = "default_max_vertices")]
    pub max_vertices: usize,
    /// Largest map file (each file of an IMDF folder), in bytes.
    #[serde(default = "default_max_file_bytes")]
    pub max_file_bytes: u64,
}

fn default_egocentric_sigma() -> f64 {
    4.0
}

fn default_egocentric_far_sigma() -> f64 {
    20.0
}

fn default_egocentric_far_weight() -> f64 {
    0.05
}

fn default_landmark_frame_spread() -> f64 {
    0.5
}

fn default_vertical_sigma() -> f64 {
    3.0
}

fn default_vertical_near_weight() -> f64 {
    0.3
}

fn default_vertical_level_weight() -> f64 {
    0.02
}

fn default_outline_probe() -> f64 {
    1.0
}

fn default_wall_sigma() -> f64 {
    1.5
}

fn default_passes_sigma() -> f64 {
    2.0
}

fn default_true() -> bool {
    true
}

fn default_end_neighbour_weight() -> f64 {
    0.3
}

fn default_on_wall_weight() -> f64 {
    0.5
}

fn default_middle_spread() -> f64 {
    0.25
}

fn default_past_metres() -> f64 {
    2.0
}

fn default_two() -> f64 {
    2.0
}

fn default_max_areas() -> usize {
    500_000
}

fn default_max_vertices() -> usize {
    20_000
}

fn default_max_file_bytes() -> u64 {
    crate::limits::DEFAULT_MAX_FILE_BYTES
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
            max_areas: default_max_areas(),
            max_vertices: default_max_vertices(),
            max_file_bytes: default_max_file_bytes(),
        }
    }
}
