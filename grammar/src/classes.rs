//! The one table of vocabulary classes: every phrase list of the rule file's `vocabulary:`, the
//! grammar terminal it feeds (if any) and the roles its words play elsewhere.
//!
//! Everything that needs "the classes" reads this table: the lexer (`lexer.rs`), the conflict
//! check, the words that count as relations, the typo targets, and the size limits of the rule
//! file (engine `rules.rs`). A new class is one row here, one field of [`Vocabulary`] and, if the
//! grammar reads it, one `K_*` name in `phrase.pest`; `tests/it/classes.rs` checks the three agree.

use std::collections::BTreeMap;

use crate::vocabulary::Vocabulary;

/// What a class's words are used for besides matching its grammar terminal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roles(u8);

impl Roles {
    pub const NONE: Roles = Roles(0);
    /// Competes for a noun-phrase slot: a phrase in two such classes can fire as only one.
    pub const NP_SLOT: Roles = Roles(1);
    /// Competes for the slot that opens a relation.
    pub const RELATION_SLOT: Roles = Roles(1 << 1);
    /// Its first words count toward `vocabulary.max_relations`.
    pub const RELATION_START: Roles = Roles(1 << 2);
    /// A word one edit away from one of its words is read as that word ("betwen").
    pub const TYPO_TARGET: Roles = Roles(1 << 3);
    /// Its words are matched to the map's words only exactly ("halfway" is no "hallway").
    pub const EXACT: Roles = Roles(1 << 4);

    pub const fn and(self, other: Roles) -> Roles {
        Roles(self.0 | other.0)
    }

    pub const fn has(self, other: Roles) -> bool {
        self.0 & other.0 == other.0 && other.0 != 0
    }
}

/// One phrase list of the vocabulary.
pub struct Class {
    /// The field under `vocabulary:` in the rule file.
    pub field: &'static str,
    /// The grammar terminal (`K_*` in `phrase.pest`) its phrases match, if the grammar reads
    /// the class; lists that only qualify another class (`comparatives` of `sizes`) have none.
    pub rule: Option<&'static str>,
    pub roles: Roles,
    /// The phrases as written in the rule file.
    pub phrases: fn(&Vocabulary) -> Vec<&str>,
}

fn list(x: &[String]) -> Vec<&str> {
    x.iter().map(String::as_str).collect()
}

fn keys<T>(x: &BTreeMap<String, T>) -> Vec<&str> {
    x.keys().map(String::as_str).collect()
}

const NP: Roles = Roles::NP_SLOT;
const REL: Roles = Roles::RELATION_SLOT;
const START: Roles = Roles::RELATION_START;
const TYPO: Roles = Roles::TYPO_TARGET;
const EXACT: Roles = Roles::EXACT;
const NONE: Roles = Roles::NONE;

macro_rules! class {
    ($field:ident, $rule:expr, $roles:expr, list) => {
        Class {
            field: stringify!($field),
            rule: $rule,
            roles: $roles,
            phrases: |v| list(&v.$field),
        }
    };
    ($field:ident, $rule:expr, $roles:expr, keys) => {
        Class {
            field: stringify!($field),
            rule: $rule,
            roles: $roles,
            phrases: |v| keys(&v.$field),
        }
    };
}

/// Every class, in a fixed order (the order conflicts and errors are reported in).
pub static CLASSES: &[Class] = &[
    class!(politeness, Some("K_POLITE"), NONE, list),
    class!(verbs, Some("K_VERB"), NONE, list),
    class!(objects, Some("K_OBJECT"), NONE, list),
    class!(particles, Some("K_PARTICLE"), NONE, list),
    class!(fillers, Some("K_FILLER"), NP.and(TYPO), list),
    class!(articles, Some("K_ARTICLE"), NP, list),
    class!(demonstratives, Some("K_DEM"), NONE, list),
    class!(dummies, Some("K_DUMMY"), NP.and(TYPO), list),
    class!(clause_openers, Some("K_CLAUSE"), NP.and(TYPO), list),
    class!(conjunctions, Some("K_AND"), NP, list),
    class!(
        proximity,
        Some("K_PROX"),
        REL.and(START).and(TYPO).and(EXACT),
        keys
    ),
    class!(
        across,
        Some("K_ACROSS"),
        REL.and(START).and(TYPO).and(EXACT),
        list
    ),
    class!(adjacency, Some("K_ADJ"), REL.and(START).and(TYPO), keys),
    class!(
        between,
        Some("K_BETWEEN"),
        REL.and(START).and(TYPO).and(EXACT),
        list
    ),
    class!(
        containment,
        Some("K_CONTAIN"),
        REL.and(TYPO).and(EXACT),
        list
    ),
    class!(directions, Some("K_DIR"), NP.and(TYPO), keys),
    class!(direction_picks, Some("K_DIRPICK"), NONE, list),
    class!(direction_prefixes, Some("K_DIRPREFIX"), NONE, keys),
    class!(direction_nouns, Some("K_DIRNOUN"), TYPO, keys),
    class!(direction_links, Some("K_LINK"), NONE, list),
    class!(
        directional_prepositions,
        Some("K_DIRPREP"),
        REL.and(START).and(TYPO),
        keys
    ),
    class!(sizes, Some("K_SIZE"), NP, keys),
    class!(orientations, Some("K_ORIENT"), NP, keys),
    class!(shapes, Some("K_SHAPE"), NP, keys),
    class!(depths, Some("K_DEPTH"), NP.and(TYPO), keys),
    class!(counts, Some("K_COUNT"), NONE, keys),
    class!(amounts, Some("K_AMOUNT"), NONE, keys),
    class!(units, Some("K_UNIT"), EXACT, keys),
    class!(approximations, Some("K_APPROX"), NONE, keys),
    class!(vague_distances, Some("K_VAGUE"), NONE, keys),
    class!(nearest, Some("K_NEAR"), TYPO, list),
    class!(farthest, Some("K_FAR"), NONE, list),
    class!(ordinals, Some("K_ORDINAL"), NP.and(TYPO), keys),
    class!(tighteners, Some("K_TIGHT"), TYPO, keys),
    class!(
        ends,
        Some("K_END"),
        REL.and(START).and(TYPO).and(EXACT),
        keys
    ),
    class!(group_counts, Some("K_NUMBER"), NP.and(TYPO), keys),
    class!(negations, Some("K_NOT"), REL.and(START).and(TYPO), list),
    class!(
        superlatives,
        Some("K_SUPER"),
        REL.and(START).and(TYPO).and(EXACT),
        keys
    ),
    class!(
        orders,
        Some("K_ORDER"),
        REL.and(START).and(TYPO).and(EXACT),
        list
    ),
    class!(others, Some("K_OTHER"), NP, list),
    class!(together, Some("K_TOGETHER"), NP.and(EXACT), list),
    class!(origins, Some("K_ORIGIN"), REL.and(EXACT), list),
    class!(before, Some("K_BEFORE"), REL.and(EXACT), list),
    class!(across_links, Some("K_ACROSSLINK"), EXACT, list),
    class!(on_corridor, Some("K_ON"), EXACT, list),
    class!(middles, Some("K_MIDDLE"), EXACT, list),
    class!(middles_alone, Some("K_MIDDLEALONE"), EXACT, list),
    class!(travel, Some("K_TRAVEL"), REL.and(EXACT), list),
    class!(place_sides, Some("K_PLACESIDE"), NONE, list),
    class!(carry_verbs, Some("K_CARRY"), NONE, list),
    class!(carry_particles, Some("K_CARRYTO"), NONE, list),
    class!(egocentric, Some("K_EGO"), REL, keys),
    class!(
        landmark_frame,
        Some("K_LMFRAME"),
        REL.and(START).and(TYPO).and(EXACT),
        keys
    ),
    class!(facing_hints, Some("K_FACING"), EXACT, list),
    class!(wall_prepositions, Some("K_WALLPREP"), EXACT, list),
    class!(walls, Some("K_WALL"), NONE, list),
    class!(outer_walls, Some("K_OUTERWALL"), NONE, list),
    class!(
        outside,
        Some("K_OUTSIDE"),
        REL.and(START).and(TYPO).and(EXACT),
        list
    ),
    class!(
        passes,
        Some("K_PASSES"),
        REL.and(START).and(TYPO).and(EXACT),
        list
    ),
    class!(runs, Some("K_RUNS"), NONE, list),
    class!(runs_past, Some("K_RUNPAST"), NONE, list),
    class!(connects, Some("K_CONNECTS"), NONE, list),
    class!(connects_to, Some("K_CONNECTTO"), NONE, list),
    class!(
        relations,
        Some("K_RELATION"),
        REL.and(START).and(TYPO).and(EXACT),
        keys
    ),
    class!(floors, Some("K_FLOOR"), NONE, keys),
    class!(level_prefixes, Some("K_LEVELPREFIX"), REL, list),
    class!(level_steps, Some("K_LEVELSTEP"), REL, keys),
    class!(unknown_relations, Some("K_UNKNOWN"), REL.and(START), list),
    // "three metres past the kitchen along the corridor": a point on a way (grammar `past`); the
    // phrases are also proximity phrases, and the way words are read only after such a phrase.
    class!(beyond, Some("K_BEYOND"), NONE, list),
    class!(past_ways, Some("K_WAY"), EXACT, list),
    // Lists that qualify or are read beside the grammar's classes.
    class!(vertical_prepositions, None, NONE, keys),
    // Read before parsing: a hyphenated pair of them stays one word ("cut-through").
    class!(compounds, None, NONE, list),
    class!(count_directions, None, NONE, keys),
    class!(comparatives, None, NONE, list),
    class!(size_superlatives, None, NONE, list),
    class!(end_nouns, None, NONE, list),
    class!(whole_map, None, NONE, list),
    class!(door_words, None, NONE, list),
    class!(place_pronouns, None, NONE, list),
];

/// The class whose grammar terminal is `rule`.
pub fn by_rule(rule: &str) -> Option<&'static Class> {
    CLASSES.iter().find(|c| c.rule == Some(rule))
}
