//! What a grounding returns: the decision *and* the reasons, serialisable as JSON.

use serde::Serialize;

/// Overall outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// One area stands out.
    Ok,
    /// Several areas are about as likely: ask the user (see `question`).
    Ambiguous,
    /// Nothing in the phrase matched the map.
    NoMatch,
    /// A best guess: part of the phrase was not understood (see `ignored`), so the goal may
    /// not be what was meant. A robot should confirm before it drives.
    Partial,
}

#[derive(Debug, Clone, Serialize)]
pub struct Ranked {
    pub id: String,
    pub label: String,
    pub p: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct Goal {
    pub id: String,
    pub label: String,
    pub p: f64,
    /// A point inside the goal polygon, in map metres; for a door ("the kitchen door"), the
    /// door the robot enters the area by (door.rs).
    pub point: [f64; 2],
    /// The phrase asked for the area's door: `point` is on its doorway.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub door: bool,
    /// The phrase asked for a point ("three metres east of the kitchen"): `point` is it, and
    /// this says how it was found.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset: Option<PointGoal>,
    /// The phrase asked for a part of the area ("the west end of the south corridor", "the
    /// south-west corner of the lobby"): `point` is inside it towards that side, at this angle
    /// (degrees counter-clockwise from east in the map's compass).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub towards: Option<f64>,
    /// The phrase asked for the point between two places ("halfway between the kitchen and
    /// 124"): `point` is the middle of the gap between these two areas.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub between: Option<[String; 2]>,
    /// The phrase asked for the middle of a place itself ("the middle of working area 303",
    /// "halfway up the west hallway"): `point` is the middle of the whole place (all of its
    /// pieces), in `id`, one of its own areas.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub middle: bool,
}

impl Goal {
    /// Whether the phrase asked for a point in the area (an offset, a part, a midpoint, a
    /// middle), so the plan ends at `point` rather than at the area's interior point.
    pub fn is_point(&self) -> bool {
        self.offset.is_some() || self.towards.is_some() || self.between.is_some() || self.middle
    }
}

/// How a point goal was measured: from which landmark area's wall, which way, how far.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointGoal {
    /// The landmark area the distance is measured from.
    pub landmark: String,
    /// Where the direction leaves the landmark (its wall on that side), map metres.
    pub edge: [f64; 2],
    /// The direction as said: degrees counter-clockwise from east in the map's compass (frame
    /// `map`), from the side the landmark faces (`landmark`: "a metre in front of the printer"),
    /// or from the robot's heading (`robot`: "two metres to your left", measured from its pose,
    /// `landmark` then being the area it is in), or along a way (`path`: "three metres past the
    /// kitchen along the corridor", the direction of travel along the corridor's axis, `edge`
    /// the landmark's far edge projected on it).
    pub direction_deg: f64,
    pub frame: String,
    pub metres: f64,
    /// How far off the distance may be (one standard deviation, metres) when it was said
    /// vaguely ("about three metres", "a bit north of X"): a goal tolerance; absent when exact.
    #[serde(skip_serializing_if = "crate::result::is_zero")]
    pub spread: f64,
    /// The point fell in no area (a wall, outside the building) and was moved to the nearest
    /// walkable point, inside `id`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub snapped: bool,
}

/// One modifier of the chain, in evaluation order (landmarks before what they locate).
#[derive(Debug, Clone, Serialize)]
pub struct ChainStep {
    pub text: String,
    pub span: [usize; 2],
    #[serde(rename = "type")]
    pub kind: StepKind,
    /// The RON rule that fired, e.g. `proximity["next to"]`.
    pub rule: String,
}

/// The kind of update a chain step is. Written (`type` in the JSON, the trace, the SVG) by
/// [`StepKind::name`]: the relations of the registry by their own name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    Dummy,
    Precise,
    Proximity,
    Directional,
    Inside,
    Between,
    Across,
    /// "the room that opens onto X": shares a door with X.
    OpensOnto,
    /// "the office that backs onto X": shares a wall with X but no door.
    BacksOnto,
    /// "the room facing X": across the corridor its door opens onto from X.
    Faces,
    Containment,
    End,
    /// "in the middle of the hallway": around the middle of X (of the map with no X).
    Middle,
    /// "the office on the north corridor": what opens onto the corridor X.
    On,
    /// "not the one by the kitchen": the described place taken out of the candidates.
    Exclusion,
    /// "farthest from X": the candidates ranked by distance to X.
    Superlative,
    /// "the third room from X": the candidates counted from X.
    Order,
    /// "the middle one of the three": one picked out of the group of candidates.
    Group,
    /// The head's kind of place ("phone room") keeps only areas of that kind.
    Kind,
    /// "on level -1", "upstairs": only areas on that level.
    Level,
    /// A part of the phrase that was not understood; it changed nothing.
    Ignored,
    /// Several constraints on one head multiplied together.
    Combine,
    /// A relation of RON `vocabulary.relations`, as its file of `relations/` describes it.
    Relation(&'static RelationStep),
}

/// How the trace and `--explain` name the step of a relation of the registry.
#[derive(Debug, PartialEq, Eq)]
pub struct RelationStep {
    /// Its `type` in the trace and the JSON: "diagonal".
    pub name: &'static str,
    /// What `--explain` says it did, `{}` standing for its landmark: "put the belief
    /// diagonally across from {}".
    pub did: &'static str,
}

impl StepKind {
    /// The step's `type` as the JSON, the trace and the SVG write it.
    pub fn name(self) -> &'static str {
        match self {
            StepKind::Dummy => "dummy",
            StepKind::Precise => "precise",
            StepKind::Proximity => "proximity",
            StepKind::Directional => "directional",
            StepKind::Inside => "inside",
            StepKind::Between => "between",
            StepKind::Across => "across",
            StepKind::OpensOnto => "opens_onto",
            StepKind::BacksOnto => "backs_onto",
            StepKind::Faces => "faces",
            StepKind::Containment => "containment",
            StepKind::End => "end",
            StepKind::Middle => "middle",
            StepKind::On => "on",
            StepKind::Exclusion => "exclusion",
            StepKind::Superlative => "superlative",
            StepKind::Order => "order",
            StepKind::Group => "group",
            StepKind::Kind => "kind",
            StepKind::Level => "level",
            StepKind::Ignored => "ignored",
            StepKind::Combine => "combine",
            StepKind::Relation(r) => r.name,
        }
    }
}

impl Serialize for StepKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A part of the phrase the answer did not use, and why.
#[derive(Debug, Clone, Serialize)]
pub struct Ignored {
    pub text: String,
    pub span: [usize; 2],
    pub reason: String,
}

/// A part of the phrase the sentence model read as a kind of place, but not surely enough for
/// an answer resting on it to be `ok` (below the model's `kinds.ok_probability` or
/// `kinds.ok_similarity`): the reading is used, and the answer asks.
#[derive(Debug, Clone, Serialize)]
pub struct Unsure {
    pub text: String,
    pub span: [usize; 2],
    /// The kind it was read as.
    pub read_as: String,
    /// That kind's calibrated probability among the map's kinds.
    pub p: f64,
    /// The cosine of the phrase with that kind's description.
    pub cosine: f64,
}

/// One phrase-level kind match of a grounding, with every kind it was ranked against: what
/// `bench --kinds` writes for fitting the calibration (`bench/calibrate.py`). Not part of the
/// JSON answer.
#[derive(Debug, Clone, PartialEq)]
pub struct PhraseReading {
    pub text: String,
    pub span: [usize; 2],
    /// Whether the phrase is the head of the destination (or of an apposition of it), not of
    /// a landmark.
    pub destination: bool,
    /// `(kind, cosine)` of every kind it was ranked among, most probable first.
    pub ranked: Vec<(String, f64)>,
    pub decided: bool,
    pub sure: bool,
}

/// A word read as the vocabulary word it is one edit away from.
#[derive(Debug, Clone, Serialize)]
pub struct TypoFix {
    pub written: String,
    pub read_as: String,
    pub span: [usize; 2],
}

/// A query word and what it matched on the map.
#[derive(Debug, Clone, Serialize)]
pub struct WordMatch {
    /// The word as the person wrote it (a synonym or a whole name: the words it stands for).
    pub word: String,
    /// The index's term for it (`@cafe`, `=north exit`, a normalised word): for the engine's
    /// own reading of the trace, never shown.
    #[serde(skip)]
    pub term: String,
    pub span: [usize; 2],
    /// IDF weight of the word on this map: specific words weigh more.
    pub weight: f64,
    /// `(area word, similarity)`, best first.
    pub matched: Vec<(String, f64)>,
    /// Direction/size words only count when some area is named with them.
    pub optional: bool,
}

/// One step of the trace: the chain step, what it used, and the top areas after it.
#[derive(Debug, Clone, Serialize)]
pub struct TraceStep {
    pub step: usize,
    #[serde(flatten)]
    pub chain: ChainStep,
    /// Steps whose beliefs this one started from.
    pub inputs: Vec<usize>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub words: Vec<WordMatch>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unmatched: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    pub top: Vec<Ranked>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Plan {
    pub planner: String,
    pub from: String,
    /// Area ids from start to goal.
    pub areas: Vec<String>,
    /// Points to drive through: start, each door, goal.
    pub waypoints: Vec<[f64; 2]>,
    /// Walking length of the waypoints in metres.
    pub length: f64,
}

/// One trace step's full belief, `(area index, p)` for every area with mass, or `None` for a
/// step that produced no belief (an ignored part). Indexed like [`Grounding::trace`].
pub type StepBelief = Option<Vec<(usize, f64)>>;

/// The full answer to one phrase.
#[derive(Debug, Clone, Serialize)]
pub struct Grounding {
    pub input: String,
    pub status: Status,
    pub goal: Option<Goal>,
    pub top: Vec<Ranked>,
    /// p(top-1) - p(top-2).
    pub margin: f64,
    /// "did you mean A or B?" when ambiguous; what found nothing when no match.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub question: Option<String>,
    /// The ids the question offers, in its order (when ambiguous): answer with one of them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub options: Vec<String>,
    pub unmatched: Vec<String>,
    /// Parts of the phrase that changed nothing: unknown relations, landmarks that matched
    /// nothing, constraints no area satisfies. An answer that ignored any is not `ok`.
    pub ignored: Vec<Ignored>,
    /// Parts read by the sentence model as a kind, not surely enough for `ok` (`partial` or
    /// `ambiguous` then, with a question).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unsure: Vec<Unsure>,
    /// Relation and filler words read through a typo ("betwen" as "between").
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub typos: Vec<TypoFix>,
    /// Number of non-dummy modifiers (the paper's "# steps").
    pub steps: usize,
    pub matcher: String,
    pub chain: Vec<ChainStep>,
    pub trace: Vec<TraceStep>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plan: Option<Plan>,
    /// Why there is no plan to the goal (no start area, no door path there), when there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_plan: Option<String>,
    /// The final belief, `(area index, p)` for every area with mass: for heatmaps.
    #[serde(skip)]
    pub belief: Vec<(usize, f64)>,
    /// Each trace step's full belief (indexed like `trace`), kept only when the query asked
    /// ([`crate::Query::keep_steps`]): for pictures of every update and explanations.
    #[serde(skip)]
    pub step_beliefs: Vec<StepBelief>,
    /// Every phrase-level kind match, for calibration (`bench --kinds`).
    #[serde(skip)]
    pub readings: Vec<PhraseReading>,
}

/// The version of `schema/grounding.v1.json` that `eval --format json`, `POST /v1/ground` and the
/// Python package follow. Bump it (and add `schema/grounding.vN.json`) when a field changes
/// meaning or goes away.
pub const SCHEMA_VERSION: u32 = 1;

/// Probabilities as answers carry them: rounded to six decimals.
pub(crate) fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}
