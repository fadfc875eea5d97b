//! The vocabulary half of the rule file: every word list the grammar and the evaluator read.
//!
//! Which list feeds which grammar terminal, and what else its words are used for, is the class
//! table (`classes.rs`); the lexer (`lexer.rs`) matches the phrases in an input.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::ast::{Adjacency, DepthOrder, DirMode, Extreme, PlaceRelation, ShapeOrder, SizeOrder};
use crate::classes::{Class, Roles, CLASSES};

/// Every word list the grammar needs, as written under `vocabulary:` in the rule file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vocabulary {
    /// Politeness before a command verb: "could you", "please".
    pub politeness: Vec<String>,
    /// Command verbs that open a command: "go", "head", "take", "where is".
    pub verbs: Vec<String>,
    /// Objects after the verb: "this", "it", "me".
    pub objects: Vec<String>,
    /// Particles after the verb: "to", "over", "off", "in".
    pub particles: Vec<String>,
    /// Words ignored anywhere in a noun phrase: "please", "thanks".
    pub fillers: Vec<String>,
    /// Two words that, written with a hyphen, are one word of a place though the second is a
    /// relation word: "cut-through", "check-in" (optional).
    #[serde(default)]
    pub compounds: Vec<String>,
    pub articles: Vec<String>,
    /// "that", "those": the article of a noun phrase they begin ("west of that lonely room");
    /// after a head word "that" is a clause opener.
    #[serde(default)]
    pub demonstratives: Vec<String>,
    /// "the second office down from Elbe": a particle ending a counted head is the way the
    /// count goes along the row from its reference (compass degrees, north 90; a plan's up is
    /// north). Read by the engine, not the grammar.
    #[serde(default)]
    pub count_directions: BTreeMap<String, f64>,
    /// Identity modifiers (the paper's dummy update): "right", "just", "one", "that sits".
    pub dummies: Vec<String>,
    /// Relative-clause openers; what follows them attaches to the head: "that", "which".
    pub clause_openers: Vec<String>,
    /// Conjunctions linking constraints on one head, and the "and" of "between X and Y".
    pub conjunctions: Vec<String>,
    /// Proximity phrases with a spread factor (1.0 = the default Gaussian width).
    pub proximity: BTreeMap<String, f64>,
    pub across: Vec<String>,
    /// Walls between an area and its landmark: "opens onto" (a door), "backs onto" (a wall, no
    /// door), "faces" (across the corridor its door opens onto).
    #[serde(default)]
    pub adjacency: BTreeMap<String, Adjacency>,
    pub between: Vec<String>,
    pub containment: Vec<String>,
    /// Direction words with their angle in degrees counter-clockwise from east.
    pub directions: BTreeMap<String, f64>,
    /// Prepositions before a direction ("to", "on", "at") and how they relate to the landmark.
    pub direction_prefixes: BTreeMap<String, DirMode>,
    /// Nouns after a direction ("side", "end", "corner"); they override the prefix's mode.
    pub direction_nouns: BTreeMap<String, DirMode>,
    /// Words joining a direction to its landmark: "of", "from".
    pub direction_links: Vec<String>,
    /// One-word directional prepositions with their angle: "above" 90, "below" 270.
    pub directional_prepositions: BTreeMap<String, f64>,
    /// Those of `directional_prepositions` that, on a map with levels, mean the floor `n` levels
    /// up (negative: down) over the landmark's footprint: "above" 1, "below" -1.
    #[serde(default)]
    pub vertical_prepositions: BTreeMap<String, i64>,
    pub sizes: BTreeMap<String, SizeOrder>,
    /// Size words that compare two ("the smaller auditorium east of X"): they pick between the
    /// two best candidates, not over every area the rest of the phrase lets in. Each must also
    /// be in `sizes`.
    #[serde(default)]
    pub comparatives: Vec<String>,
    /// Direction words that, followed by "of", pick one of what follows ("the northernmost of
    /// the corridors", like "the northernmost corridor") instead of naming a side of it ("north
    /// of the kitchen"). Each must also be in `directions`.
    #[serde(default)]
    pub direction_picks: Vec<String>,
    /// Size words that pick the extreme of a set ("the biggest classroom west of the lift"):
    /// the rest of the phrase delimits the set, and how well each member fits it no longer
    /// ranks them. Each must also be in `sizes`.
    #[serde(default)]
    pub size_superlatives: Vec<String>,
    /// Orientation adjectives with the axis they name, degrees ("east west" 0, "north south" 90):
    /// "the east-west corridor" ranks areas by how long they are along that axis.
    #[serde(default)]
    pub orientations: BTreeMap<String, f64>,
    /// Shape adjectives: "long" ranks elongated areas first, "square" compact ones.
    #[serde(default)]
    pub shapes: BTreeMap<String, ShapeOrder>,
    /// Depth adjectives: "inner" ranks the areas farthest from the building's outline first,
    /// "outermost" the nearest.
    #[serde(default)]
    pub depths: BTreeMap<String, DepthOrder>,
    /// Counted steps before a direction ("two doors east of X") and the rank they name.
    #[serde(default)]
    pub counts: BTreeMap<String, usize>,
    /// Number words of a distance ("three metres east of X", "half a metre north of X") and the
    /// number they say; digits ("1.5 m") need no entry.
    #[serde(default)]
    pub amounts: BTreeMap<String, f64>,
    /// Units of a distance and their length in metres: "metres" 1.0, "feet" 0.3048.
    #[serde(default)]
    pub units: BTreeMap<String, f64>,
    /// Words that make a distance vague ("about three metres") and its spread, as a fraction of
    /// the distance: the point's belief spreads along the way that far.
    #[serde(default)]
    pub approximations: BTreeMap<String, f64>,
    /// Distances said without a number ("a bit north of the kitchen", "slightly west of the
    /// printer"): the metres each stands for and its spread, a fraction of them. Alone in the
    /// destination the phrase is a point that far beyond the landmark; with a place of its own
    /// ("the office a bit north of X") it is the direction only.
    #[serde(default)]
    pub vague_distances: BTreeMap<String, VagueDistance>,
    /// Words that, first in a noun phrase, mean nearest to the robot ("the nearest restroom").
    #[serde(default)]
    pub nearest: Vec<String>,
    /// ...and farthest from it ("the farthest meeting room").
    #[serde(default)]
    pub farthest: Vec<String>,
    /// Ordinals in a noun phrase ("the second office east of X") and the rank they name:
    /// 1, 2, ... counted from the reference; -1 the last, -2 the one before it; 0 the middle one.
    #[serde(default)]
    pub ordinals: BTreeMap<String, i64>,
    /// Numbers that size a group in a noun phrase ("the western of the two labs"): the group is
    /// checked against them.
    #[serde(default)]
    pub group_counts: BTreeMap<String, usize>,
    /// Exclusion: "not", "except", "other than": the place is not the one described after it.
    #[serde(default)]
    pub negations: Vec<String>,
    /// Superlatives relative to a landmark ("farthest from X", "closest to X"): the candidate
    /// with the least (`Nearest`) or greatest (`Farthest`) distance to it.
    #[serde(default)]
    pub superlatives: BTreeMap<String, Extreme>,
    /// Order from a reference ("the third room from the west exit", "counting from X"): the
    /// head's ordinal counts candidates by distance from the reference.
    #[serde(default)]
    pub orders: Vec<String>,
    /// Directions relative to the robot's heading, degrees counter-clockwise from straight
    /// ahead ("on your left" 90, "behind you" 180): they need the robot's pose (`--at`).
    #[serde(default)]
    pub egocentric: BTreeMap<String, f64>,
    /// Direction nouns that name an end to count from: "the last room at the east end".
    /// Each must also be in `direction_nouns`.
    #[serde(default)]
    pub end_nouns: Vec<String>,
    /// Proximity phrases that, where the robot's position is known, mean the far side of the
    /// landmark from it: "the first room past the kitchen". Each must also be in `proximity`.
    #[serde(default)]
    pub beyond: Vec<String>,
    /// "three metres past the kitchen along the north corridor", "just past X down the hallway":
    /// after a `beyond` phrase and its landmark, the word that names the way the point lies on.
    #[serde(default)]
    pub past_ways: Vec<String>,
    /// Words standing for a place of its own ("the one between A and B", "the ones by the
    /// kitchen"): a destination with no head but one of them asks for an area, not for the point
    /// its one relation names ("the spot between A and B", "the middle of the lobby").
    #[serde(default)]
    pub place_pronouns: Vec<String>,
    /// "the other phone room": the one of the kind that is not the place already in play (the
    /// last answer in a dialogue, else the robot's own area).
    #[serde(default)]
    pub others: Vec<String>,
    /// Landmarks that name the whole map ("the south side of the building", "in the building")
    /// where no area is named so: a side within it is a region of the map, being in it is
    /// identity (engine/src/eval/whole.rs).
    #[serde(default)]
    pub whole_map: Vec<String>,
    /// Nouns of a side named by a place: "on the hallway side" keeps the candidates closest to
    /// the hallway.
    #[serde(default)]
    pub place_sides: Vec<String>,
    /// "across the main corridor from the kitchen": what links the corridor crossed to the
    /// landmark (the corridor named is the one crossed).
    #[serde(default)]
    pub across_links: Vec<String>,
    /// Words of a destination that is a door ("the kitchen door"): the goal point is the door
    /// the robot enters the area by (engine door.rs). Read from the head's words and dummies.
    #[serde(default)]
    pub door_words: Vec<String>,
    /// "the office on the north corridor", "off the hallway": what opens onto a corridor.
    #[serde(default)]
    pub on_corridor: Vec<String>,
    /// "in the middle of the hallway", "halfway down X": the middle of a landmark.
    #[serde(default)]
    pub middles: Vec<String>,
    /// "the corridor in the middle": the middle of the whole map, with no landmark.
    #[serde(default)]
    pub middles_alone: Vec<String>,
    /// A direction of travel follows these: "the next-to-last room on the north side as you go
    /// east" counts from the end one starts at (the west) to the end one walks to.
    #[serde(default)]
    pub travel: Vec<String>,
    /// "the last room before you reach the lobby": the near side of a landmark from the robot.
    #[serde(default)]
    pub before: Vec<String>,
    /// "coming from the west wing": where the robot comes from, in place of its position, for
    /// the relations measured from it ("before", "past", "the far end").
    #[serde(default)]
    pub origins: Vec<String>,
    /// "the two side-by-side offices", "the rooms next to each other": the group is the
    /// candidates that share a wall with another candidate.
    #[serde(default)]
    pub together: Vec<String>,
    /// Verbs that carry something somewhere ("take", "bring"): in "take the spare cables to the
    /// team room" the words up to a `carry_particles` word are the thing carried, not a place.
    #[serde(default)]
    pub carry_verbs: Vec<String>,
    /// What ends the thing carried and opens the destination ("to", "into", "over to").
    #[serde(default)]
    pub carry_particles: Vec<String>,
    /// Directions in a landmark's own frame ("left of the printer", "in front of X", "behind X"),
    /// degrees counter-clockwise from the side the landmark opens onto, as seen by someone
    /// facing it: "in front of" 0, "right of" 90, "behind" 180, "left of" 270.
    #[serde(default)]
    pub landmark_frame: BTreeMap<String, f64>,
    /// Hints after such a landmark that name its frame ("as you face it"): read, and shown.
    #[serde(default)]
    pub facing_hints: Vec<String>,
    /// Prepositions before a wall: "along the south wall", "against the outside wall".
    #[serde(default)]
    pub wall_prepositions: Vec<String>,
    /// Plain wall words ("wall"): with a direction, the building's outline on that side.
    #[serde(default)]
    pub walls: Vec<String>,
    /// Outer wall words ("outside wall", "facade"): the building's outline, also of a part of
    /// it ("on the outside wall of the west wing").
    #[serde(default)]
    pub outer_walls: Vec<String>,
    /// "right outside X": the area X's door opens onto, outside X.
    #[serde(default)]
    pub outside: Vec<String>,
    /// "the hallway that runs past A and B": a corridor next to each landmark.
    #[serde(default)]
    pub passes: Vec<String>,
    /// "the corridor that runs north-south", "the corridors running east-west": before an
    /// orientation or a direction, the axis the head runs along, as "the north-south corridor"
    /// says it.
    #[serde(default)]
    pub runs: Vec<String>,
    /// After such a way, what the head runs past: "the corridor that runs east past the pantry
    /// and the print room" is also a corridor next to each (as `passes`).
    #[serde(default)]
    pub runs_past: Vec<String>,
    /// "the hallway leading up to the north exit", "the passage connecting the west corridor to
    /// the west exit": a corridor next to each landmark (as `passes`), the second after one of
    /// `connects_to`. Not typo targets: "leading" is one letter from "loading".
    #[serde(default)]
    pub connects: Vec<String>,
    #[serde(default)]
    pub connects_to: Vec<String>,
    /// Relations to one landmark, each evaluated by one file of `engine/src/relations/`:
    /// `"diagonally across from": Diagonal`. The value is the relation (a
    /// [`PlaceRelation`], with its parameters when it has any); the grammar reads every phrase
    /// here as "PHRASE LANDMARK", so a new relation of that shape needs no grammar rule.
    #[serde(default)]
    pub relations: BTreeMap<String, PlaceRelation>,
    /// Named floors ("the ground floor", "the basement") and the level label each stands for.
    #[serde(default)]
    pub floors: BTreeMap<String, String>,
    /// Words before a level label: "on level -1" keeps the areas on level `-1`.
    #[serde(default)]
    pub level_prefixes: Vec<String>,
    /// Floors relative to the robot's ("upstairs" 1, "downstairs" -1): levels up from it.
    #[serde(default)]
    pub level_steps: BTreeMap<String, i64>,
    /// Prepositions that open a relation the rules do not define ("with", "before"): what they
    /// introduce is reported as not understood, instead of being matched as place words.
    #[serde(default)]
    pub unknown_relations: Vec<String>,
    /// Words before a relation that tighten it ("just east of X"), with their spread factor.
    #[serde(default)]
    pub tighteners: BTreeMap<String, f64>,
    /// "at the end of X" phrases; `true` for the far end ("at the far end of").
    #[serde(default)]
    pub ends: BTreeMap<String, bool>,
    /// Longest phrase accepted, in characters.
    #[serde(default = "default_max_chars")]
    pub max_phrase_chars: usize,
    /// Most relation words one phrase may hold: nested relations cost the parser more than
    /// linear time, and no destination needs dozens.
    #[serde(default = "default_max_relations")]
    pub max_relations: usize,
    /// Most rule calls one parse may make. Some tangles of short words ("to to kin to...")
    /// make a PEG try reading after reading; every phrase of the differential record
    /// (grammar/tests/fixtures) parses within 20,000.
    #[serde(default = "default_max_parse_calls")]
    pub max_parse_calls: usize,
    #[serde(skip)]
    cache: WordCache,
}

fn default_max_relations() -> usize {
    12
}

fn default_max_parse_calls() -> usize {
    200_000
}

/// A distance said without a number: what it stands for.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VagueDistance {
    pub metres: f64,
    /// A fraction of `metres`, as for `approximations`.
    pub spread: f64,
}

/// Word sets derived from the phrases once, on first use.
#[derive(Debug, Clone, Default)]
struct WordCache {
    words: std::sync::OnceLock<std::collections::HashSet<String>>,
    typo_targets: std::sync::OnceLock<Vec<String>>,
    relation_starts: std::sync::OnceLock<std::collections::HashSet<String>>,
    opener_words: std::sync::OnceLock<std::collections::HashSet<String>>,
}

fn default_max_chars() -> usize {
    500
}

/// Lower-case, fold hyphens to spaces and collapse runs of spaces: the key used to look a
/// matched phrase up in its class.
pub fn phrase_key(text: &str) -> String {
    text.to_lowercase()
        .replace(['-', '\t', '\n', '\r'], " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

impl Vocabulary {
    /// Phrases claimed by two classes that can stand in the same position, so one of them can
    /// never fire there. Returned as `(phrase, field, field)`.
    pub fn conflicts(&self) -> Vec<(String, &'static str, &'static str)> {
        // Direction prefixes are in no slot: "in" before a direction ("in the south part of")
        // and "in" before a place ("in the west wing") are told apart by what follows.
        let mut out = Vec::new();
        for slot in [Roles::NP_SLOT, Roles::RELATION_SLOT] {
            let members: Vec<(&Class, Vec<&str>)> = CLASSES
                .iter()
                .filter(|c| c.roles.has(slot))
                .map(|c| (c, (c.phrases)(self)))
                .collect();
            for (i, (a, pa)) in members.iter().enumerate() {
                for (b, pb) in &members[i + 1..] {
                    for p in pa {
                        let key = phrase_key(p);
                        if pb.iter().any(|q| phrase_key(q) == key) {
                            out.push((key, a.field, b.field));
                        }
                    }
                }
            }
        }
        out
    }

    /// The words of the phrases of every class with `roles`, normalised by [`phrase_key`].
    pub fn words_of(&self, roles: Roles) -> impl Iterator<Item = String> + '_ {
        self.class_words(move |c| c.roles.has(roles))
    }

    fn class_words<'a>(
        &'a self,
        keep: impl Fn(&Class) -> bool + 'a,
    ) -> impl Iterator<Item = String> + 'a {
        CLASSES
            .iter()
            .filter(move |c| keep(c))
            .flat_map(|c| (c.phrases)(self))
            .flat_map(|p| {
                phrase_key(p)
                    .split(' ')
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
    }

    /// Whether `word` is a word of some phrase the grammar reads.
    pub fn is_word(&self, word: &str) -> bool {
        self.words().contains(word)
    }

    /// Whether `word` only opens or joins a sentence (a word of `politeness`, `verbs`,
    /// `objects`, `particles`, `fillers`, `articles`, `clause_openers` or `conjunctions`): a
    /// reading made of such words alone names no place.
    pub fn is_opener_word(&self, word: &str) -> bool {
        const OPENING: &[&str] = &[
            "politeness",
            "verbs",
            "objects",
            "particles",
            "fillers",
            "articles",
            "clause_openers",
            "conjunctions",
        ];
        self.cache
            .opener_words
            .get_or_init(|| self.class_words(|c| OPENING.contains(&c.field)).collect())
            .contains(word)
    }

    fn words(&self) -> &std::collections::HashSet<String> {
        self.cache
            .words
            .get_or_init(|| self.class_words(|c| c.rule.is_some()).collect())
    }

    /// The first words of relation phrases ("between", "next", "across"...).
    pub(crate) fn relation_starts(&self) -> &std::collections::HashSet<String> {
        self.cache.relation_starts.get_or_init(|| {
            CLASSES
                .iter()
                .filter(|c| c.roles.has(Roles::RELATION_START))
                .flat_map(|c| (c.phrases)(self))
                .filter_map(|p| phrase_key(p).split(' ').next().map(str::to_string))
                // "the end of" starts with an article, which is no relation on its own.
                .filter(|w| !self.articles.iter().chain(&self.dummies).any(|a| a == w))
                .collect()
        })
    }

    /// The single words of relation, direction and filler phrases that a typo may stand for.
    pub(crate) fn typo_targets(&self) -> &[String] {
        self.cache.typo_targets.get_or_init(|| {
            let mut out: Vec<String> = self
                .words_of(Roles::TYPO_TARGET)
                .filter(|w| w.chars().all(char::is_alphabetic))
                .collect();
            out.sort();
            out.dedup();
            out
        })
    }
}

pub(crate) fn is_phrase_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, ' ' | '\'' | '.' | '&' | '#' | '/')
}
