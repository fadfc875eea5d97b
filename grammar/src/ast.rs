//! The parsed destination: a tree of descriptions with spans into the user's text.
//!
//! A [`Description`] is a noun phrase (the head) plus constraints that restrict where it is and
//! appositions that describe the same place again. The engine flattens this tree into the
//! paper's modifier chain (landmarks first, the head last).

use serde::Serialize;

/// Byte range `[start, end)` into the original input text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }
    /// The text this span covers in `input`.
    pub fn text<'a>(&self, input: &'a str) -> &'a str {
        input.get(self.start..self.end).unwrap_or("")
    }
}

impl From<Span> for miette::SourceSpan {
    fn from(s: Span) -> Self {
        (s.start, s.end.saturating_sub(s.start)).into()
    }
}

/// A word or phrase of the input, lower-cased, with the RON entry it matched when it is vocabulary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Token {
    pub text: String,
    pub span: Span,
}

/// How a directional phrase relates the candidate to its landmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum DirMode {
    /// Outside the landmark, on that side of it ("north of the lobby"): the paper's Eq. 13.
    Outside,
    /// Within the landmark, towards that side ("at the north end of the east wing").
    Inside,
    /// Inside when the landmark contains other areas, outside otherwise ("on the west side of").
    Auto,
}

/// Which way a size adjective ranks candidates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum SizeOrder {
    Larger,
    Smaller,
    /// Less long: measured along the area's long axis, not by its floor area ("the short
    /// corridor stub" is the stub, not the narrowest corridor).
    Shorter,
}

/// Which end of a distance ranking a superlative picks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Extreme {
    Nearest,
    Farthest,
}

/// How an area stands to its landmark across their walls ("opens onto", "backs onto", "faces").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Adjacency {
    /// "the room that opens onto the main corridor": shares a door with it.
    Opens,
    /// "the office that backs onto the kitchen": shares a wall with it, but no door.
    Backs,
    /// "the room facing the kitchen": its door opens onto a corridor across which it lies.
    Faces,
}

/// Which shapes a shape adjective ranks first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum ShapeOrder {
    /// "long", "narrow": long and thin areas first.
    Elongated,
    /// "square", "round": compact areas first.
    Compact,
    /// "octagonal", "eight-sided": areas whose outline has that many corners first.
    Sides(u32),
    /// "U-shaped", "L-shaped": areas with a notch in their outline first.
    Notched,
}

/// Which end of the building's depth a depth adjective ranks first ("inner", "outermost").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum DepthOrder {
    /// Farthest from the building's outline.
    Inner,
    /// Nearest to it.
    Outer,
    /// On the outline on two sides that meet at an angle: "the corner room".
    Corner,
}

/// A direction word used as an adjective or region ("the north exit", "on the west side").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirWord {
    pub token: Token,
    /// Degrees counter-clockwise from east: east 0, north 90, west 180, south 270.
    pub angle: f64,
}

/// A size adjective ("big", "little").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizeWord {
    pub token: Token,
    pub order: SizeOrder,
    /// A comparative (RON `comparatives`: "the smaller auditorium east of X"): it picks between
    /// the two best candidates rather than ranking every area.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub compares: bool,
    /// A superlative (RON `size_superlatives`: "the biggest classroom west of the lift"): the
    /// extreme of the set the rest of the phrase lets in, however far in it lies.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub extreme: bool,
}

/// The head of a description: what kind of place, by which words.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct NounPhrase {
    pub span: Option<Span>,
    /// Content words for the matcher ("meeting", "room", "124", "golden", "gate").
    pub words: Vec<Token>,
    pub directions: Vec<DirWord>,
    pub sizes: Vec<SizeWord>,
    /// "the east-west corridor": the axis the area runs along (an angle, as for directions).
    #[serde(default)]
    pub orientations: Vec<DirWord>,
    /// "the long room": shape adjectives.
    #[serde(default)]
    pub shapes: Vec<(Token, ShapeOrder)>,
    /// "the inner of the two stairs", "the outermost office": depth adjectives.
    #[serde(default)]
    pub depths: Vec<(Token, DepthOrder)>,
    /// Articles, fillers and dummy words: identity updates, shown in the trace.
    pub dummies: Vec<Token>,
    /// "the nearest restroom": nearest to the robot, ranked by walking distance from its start.
    pub nearest: Option<Token>,
    /// The nearness word is a farthest one ("the farthest meeting room"): ranked the other way.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub farthest: bool,
    /// "the second office east of the lobby": the rank, counted among areas like the head
    /// (negative: from the far end, -1 the last; 0: the middle one).
    pub ordinal: Option<(Token, i64)>,
    /// "the two labs": how many areas the group of candidates should hold.
    pub count: Option<(Token, usize)>,
    /// "the other phone room": not the one already in play.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other: Option<Token>,
    /// "the two side-by-side offices": only candidates sharing a wall with another one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub together: Option<Token>,
    /// Its words are exactly a phrase of RON `whole_map` ("the building", "this floor"): the
    /// whole map, unless the map names an area so (the evaluator decides that).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub whole_map: bool,
}

impl NounPhrase {
    /// True when nothing in it can restrict the belief.
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
            && self.directions.is_empty()
            && self.sizes.is_empty()
            && self.orientations.is_empty()
            && self.shapes.is_empty()
            && self.depths.is_empty()
            && self.together.is_none()
            && self.nearest.is_none()
            && self.ordinal.is_none()
    }
}

/// One restriction on where the described place is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Relation {
    /// "near X": a Gaussian around X (Eq. 12); `spread` scales its width (RON).
    Proximity {
        spread: f64,
        /// Its phrase is one of RON `beyond` ("past X"): on the far side of X from the robot.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        beyond: bool,
        landmark: Box<Description>,
    },
    /// "north of X": a Gaussian around X masked to a half-plane (Eq. 13), or inside X.
    /// `count` is set for counted steps: "two doors east of X" is the second area east of X.
    Directional {
        angle: f64,
        mode: DirMode,
        count: Option<usize>,
        landmark: Box<Description>,
        /// Its phrase holds a word of RON `end_nouns` ("at the north end of X"): an end, where
        /// an ordinal with no reference counts from.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        end: bool,
        /// It is the whole landmark of a wall preposition (RON `wall_prepositions`) and its
        /// phrase holds a word of RON `walls`: "along the south wall of the building" names a
        /// wall, not the building's south side.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        wall: bool,
    },
    /// "three metres east of the kitchen": the point `metres` beyond X's wall on the side at
    /// `angle` (degrees counter-clockwise from east, in the map frame).
    Offset {
        metres: f64,
        /// "about three metres": the spread of the distance, a fraction of it (0: as said).
        #[serde(default, skip_serializing_if = "is_zero")]
        spread: f64,
        angle: f64,
        /// "a metre in front of the printer": `angle` is in the landmark's frame (as for
        /// [`PlaceRelation::LandmarkFrame`]), not the map's.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        framed: bool,
        /// "a bit north of the kitchen": the distance was said without a number (RON
        /// `vague_distances`). Alone in the destination it is a point that far; with a place of
        /// its own ("the office a bit north of X") it is the direction only.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        vague: bool,
        landmark: Box<Description>,
    },
    /// "between X and Y"; `second` is `None` for one plural landmark ("between the stairs"),
    /// whose pairs are drawn from it alone.
    Between {
        first: Box<Description>,
        second: Option<Box<Description>>,
    },
    /// "across (the hall) from X": the other side of the corridor X opens on.
    Across {
        landmark: Box<Description>,
        /// "across the main corridor from X": the corridor crossed, when one is named.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        crossed: Option<Box<Description>>,
    },
    /// "the room that opens onto / backs onto / faces X"; also written after its landmark, "the
    /// space that the main entrance opens into".
    Adjacency {
        kind: Adjacency,
        landmark: Box<Description>,
    },
    /// "coming from the west wing": the robot comes from X; relations measured from the robot
    /// ("before", "past", "the far end") measure from X.
    Origin { landmark: Box<Description> },
    /// "the last room before you reach the lobby": on the near side of X from the robot,
    /// counted from X.
    Before { landmark: Box<Description> },
    /// "in X": areas inside X, or X itself.
    Containment { landmark: Box<Description> },
    /// "at the end of X": near either end of X along its length; `far` ("the far end") picks
    /// the end away from the robot.
    End {
        far: bool,
        landmark: Box<Description>,
    },
    /// "on the north side" with no landmark: ranks the head like a direction adjective.
    Region {
        direction: DirWord,
        /// As for [`Relation::Directional`]: "at the east end" names an end.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        end: bool,
    },
    /// "not the one by the kitchen", "except yosemite": the place described is excluded from
    /// what the rest of the phrase keeps.
    Exclusion { landmark: Box<Description> },
    /// "the office farthest from the entrance": ranks the head's candidates by distance.
    Superlative {
        extreme: Extreme,
        landmark: Box<Description>,
    },
    /// "the third room from the west exit": the head's ordinal counted from the reference.
    Order { landmark: Box<Description> },
    /// "on level -1", "on the ground floor" (`label`), "upstairs" (`step` levels up from the
    /// robot's level): only areas on that level.
    Level {
        label: Option<LevelRef>,
        step: Option<i64>,
    },
    /// "as you go east": the direction of travel, which orders a count of the head ("the
    /// next-to-last room as you go east" is the second from the east end).
    Travel { direction: DirWord },
    /// "on your left", "in front of you": a direction in the robot's frame, `angle` degrees
    /// counter-clockwise from its heading.
    Egocentric {
        angle: f64,
        /// "two metres to your left": a point that far from the robot, not a side.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        metres: Option<f64>,
    },
    /// A relation evaluated by one file of `engine/src/relations/` that turns its landmarks
    /// (in the order written) into a belief over the map.
    Place {
        relation: PlaceRelation,
        landmarks: Vec<Description>,
    },
    /// A relation the rules do not define ("with the microwaves", "before the lobby"): kept
    /// out of the place words and reported as not understood.
    Unknown {
        landmark: Option<Box<Description>>,
        /// Why it is not understood.
        #[serde(default, skip_serializing_if = "Unknown::is_no_rule")]
        why: Unknown,
    },
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Why a [`Relation::Unknown`] is not understood.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Unknown {
    /// The rules define no relation for the phrase (RON `unknown_relations`).
    #[default]
    NoRule,
    /// A relation that needs a place was written with none ("the room that opens onto").
    NoPlace,
}

impl Unknown {
    fn is_no_rule(&self) -> bool {
        *self == Unknown::NoRule
    }
}

/// A level named by a phrase of RON `floors` or written out ("on level -1").
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LevelRef {
    /// The map's level with this label (or short label).
    Label(String),
    /// The highest level of the map: RON's reserved value `"top"` ("the top floor").
    Top,
    /// The lowest: `"bottom"` ("the bottom floor").
    Bottom,
}

impl LevelRef {
    /// The RON value `"top"` and `"bottom"` name the ends of the map's levels; any other string
    /// is a level label.
    pub fn from_ron(value: &str) -> LevelRef {
        match value {
            "top" => LevelRef::Top,
            "bottom" => LevelRef::Bottom,
            l => LevelRef::Label(l.to_string()),
        }
    }

    /// How RON writes it.
    pub fn as_ron(&self) -> &str {
        match self {
            LevelRef::Label(l) => l,
            LevelRef::Top => "top",
            LevelRef::Bottom => "bottom",
        }
    }
}

/// Written as RON writes it, so the parse output names the level as the rule file does.
impl Serialize for LevelRef {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_ron())
    }
}

impl Relation {
    /// The places this relation names, in the order written, but for "across" (its landmark,
    /// then the corridor crossed); none for a region, a level, a direction of the robot's or of
    /// travel.
    pub fn landmarks_mut(&mut self) -> Vec<&mut Description> {
        match self {
            Relation::Proximity { landmark, .. }
            | Relation::Directional { landmark, .. }
            | Relation::Offset { landmark, .. }
            | Relation::Adjacency { landmark, .. }
            | Relation::Containment { landmark }
            | Relation::Before { landmark }
            | Relation::Origin { landmark }
            | Relation::End { landmark, .. }
            | Relation::Exclusion { landmark }
            | Relation::Superlative { landmark, .. }
            | Relation::Order { landmark }
            | Relation::Unknown {
                landmark: Some(landmark),
                ..
            } => vec![&mut **landmark],
            Relation::Between { first, second } => std::iter::once(&mut **first)
                .chain(second.as_deref_mut())
                .collect(),
            Relation::Across { landmark, crossed } => std::iter::once(&mut **landmark)
                .chain(crossed.as_deref_mut())
                .collect(),
            Relation::Place { landmarks, .. } => landmarks.iter_mut().collect(),
            Relation::Region { .. }
            | Relation::Level { .. }
            | Relation::Egocentric { .. }
            | Relation::Travel { .. }
            | Relation::Unknown { landmark: None, .. } => Vec::new(),
        }
    }

    /// The relation's name in the parse tree (`beliefnav parse`): its variant, "inside" for a
    /// direction within its landmark.
    pub fn name(&self) -> &'static str {
        match self {
            Relation::Proximity { .. } => "proximity",
            Relation::Directional {
                mode: DirMode::Inside,
                ..
            } => "inside",
            Relation::Directional { .. } => "directional",
            Relation::Offset { .. } => "offset",
            Relation::Between { .. } => "between",
            Relation::Across { .. } => "across",
            Relation::Adjacency { .. } => "adjacency",
            Relation::Containment { .. } => "containment",
            Relation::Before { .. } => "before",
            Relation::Origin { .. } => "origin",
            Relation::End { .. } => "end",
            Relation::Region { .. } => "region",
            Relation::Exclusion { .. } => "exclusion",
            Relation::Superlative { .. } => "superlative",
            Relation::Order { .. } => "order",
            Relation::Level { .. } => "level",
            Relation::Egocentric { .. } => "egocentric",
            Relation::Travel { .. } => "travel",
            Relation::Place { .. } => "place",
            Relation::Unknown { .. } => "unknown",
        }
    }

    /// [`Relation::landmarks_mut`], read only.
    pub fn landmarks(&self) -> Vec<&Description> {
        match self {
            Relation::Proximity { landmark, .. }
            | Relation::Directional { landmark, .. }
            | Relation::Offset { landmark, .. }
            | Relation::Adjacency { landmark, .. }
            | Relation::Containment { landmark }
            | Relation::Before { landmark }
            | Relation::Origin { landmark }
            | Relation::End { landmark, .. }
            | Relation::Exclusion { landmark }
            | Relation::Superlative { landmark, .. }
            | Relation::Order { landmark }
            | Relation::Unknown {
                landmark: Some(landmark),
                ..
            } => vec![&**landmark],
            Relation::Between { first, second } => {
                std::iter::once(&**first).chain(second.as_deref()).collect()
            }
            Relation::Across { landmark, crossed } => std::iter::once(&**landmark)
                .chain(crossed.as_deref())
                .collect(),
            Relation::Place { landmarks, .. } => landmarks.iter().collect(),
            Relation::Region { .. }
            | Relation::Level { .. }
            | Relation::Egocentric { .. }
            | Relation::Travel { .. }
            | Relation::Unknown { landmark: None, .. } => Vec::new(),
        }
    }
}

/// The relations of [`Relation::Place`], each with what its RON phrase says. Those of RON
/// `vocabulary.relations` are written there by these names (`"kitty-corner from": Diagonal`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub enum PlaceRelation {
    /// "left of the printer (as you face it)", "in front of X", "behind X": `angle` degrees
    /// counter-clockwise from the side X opens onto, as seen by someone facing it.
    LandmarkFrame { angle: f64 },
    /// "the restroom above the lobby": `step` levels up (negative: down) over the landmark's
    /// footprint; on a map with no level there, the plan direction `angle` of the same word.
    Vertical { step: i64, angle: f64 },
    /// "on the floor above the lobby", "two floors down from X": every area of the level `step`
    /// levels up (negative: down) from the landmark's.
    Floor { step: i64 },
    /// "along the south wall", "on the outside wall of the west wing": areas on the building's
    /// outline, on its side facing `angle` (any side when `None`), near the landmark if any.
    Wall { angle: Option<f64> },
    /// "right outside the kitchen": the area the landmark's door opens onto, outside it.
    Outside,
    /// "the hallway that runs past A and B": a corridor near every landmark.
    Passes,
    /// "the office on the north corridor": what opens onto the landmark corridor (near the
    /// landmark when it is no corridor).
    On,
    /// "in the middle of the hallway": around the middle of the landmark (of the whole map
    /// with none: "the corridor in the middle").
    Middle,
    /// "the room diagonally across from the kitchen": across the corridor from the landmark,
    /// one place along.
    Diagonal,
    /// "on the inner side of the west wing": the landmark's side that faces the middle of its
    /// floor (the courtyard of a U, the core a ring corridor runs round).
    Inner,
    /// "along the outer side of the east wing": the landmark's side that faces away from the
    /// middle of its floor.
    Outer,
    /// "three metres past the kitchen along the north corridor", "just past X down the
    /// hallway": a point `metres` beyond the first landmark on the way, the second (when named),
    /// as the robot comes. With no distance ("just past"), the rule file's `past_metres`.
    Past {
        metres: Option<f64>,
        /// "about three metres past": the spread of the distance, a fraction of it.
        #[serde(default)]
        spread: f64,
    },
}

/// A relation with the phrase that introduced it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Constraint {
    pub span: Span,
    /// The relation phrase as written ("next to", "to the north of").
    pub phrase: Token,
    /// RON class and key that fired, e.g. `proximity["next to"]`.
    pub rule: String,
    pub relation: Relation,
    /// Dummy words in front of the relation.
    pub dummies: Vec<Token>,
    /// Product of the tighteners in front of it ("just", "right", "directly"): scales the spread.
    pub tight: f64,
    /// The destination is only this relation, with no head nor a word standing for a place of
    /// its own ("the middle of the lobby", "halfway between A and B", "the spot between A and
    /// B"; not "the one between A and B"): it asks for the point the relation names, in the
    /// place named itself rather than in what lies in it (resolve.rs).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub point: bool,
}

/// A description of a place: head, constraints, appositions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Description {
    pub span: Span,
    pub head: NounPhrase,
    pub constraints: Vec<Constraint>,
    /// Further descriptions of the same place after a comma, "and" or a relative clause
    /// ("Leto, the coffee place"). Those without a head of their own only add constraints.
    pub appositions: Vec<Description>,
}

/// A word read as a vocabulary word it is one edit away from ("betwen" as "between").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Correction {
    pub span: Span,
    pub written: String,
    pub read_as: String,
}

/// A whole parsed command.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Command {
    pub input: String,
    /// Relation and filler words read through a typo.
    pub corrections: Vec<Correction>,
    /// The command opener that was stripped ("could you please head over to").
    pub opener: Option<Token>,
    pub destination: Description,
    /// Where the structure could not read on, everything from there to the end: the
    /// destination is what came before it ("the printer, the one my colleague mentioned
    /// yesterday"). The evaluator reports it as not understood, so the answer is never `ok`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unread: Option<Token>,
    /// The first words, when no reading takes them and the rest reads without them ("where
    /// are the gents' toilets at ..."): reported as not understood, like [`Command::unread`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skipped: Option<Token>,
    /// The destination's own head (or a dummy in front of its relations) holds a word of RON
    /// `door_words` ("the kitchen door"): the goal is the door into the area.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub door: bool,
    /// Some noun phrase of the tree is a `whole_map` phrase ([`NounPhrase::whole_map`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub whole_map: bool,
}
