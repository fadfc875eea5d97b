//! The relations of the phrase language, one file each, found by name.
//!
//! Two kinds. A **spatial relation** ([`Spatial`]) turns the belief over its landmark(s) into a
//! belief over the map ("near the kitchen" is a belief spread around the kitchen; "on your
//! left" has no landmark and is measured from the robot); the evaluator multiplies it into the
//! head's prior, and the trace names the frame each one used (map, robot, landmark, levels). A **selector** ([`Selector`]) picks among the
//! candidates the rest of the phrase leaves in play (the head within its constraints) and says
//! what it did.
//!
//! | relation | phrase | RON (vocabulary) | trait | file |
//! |---|---|---|---|---|
//! | proximity | "near the kitchen", "next to X" | `proximity` | `Spatial` | `proximity.rs` |
//! | beyond | "the first room past the kitchen" (from the robot) | `beyond` (of `proximity`) | `Spatial` | `beyond.rs` |
//! | before | "the last room before you reach the lobby" (from the robot) | `before` | `Spatial` | `before.rs` |
//! | directional | "north of the lobby" | `directions`, `direction_prefixes` | `Spatial` | `directional.rs` |
//! | inside | "at the north end of the west wing" | `direction_prefixes`, `direction_nouns` | `Spatial` | `inside.rs` |
//! | counted | "two doors east of X", "the second office east of X" | `counts`, `ordinals` | `Spatial` | `counted.rs` |
//! | from end | "the third room from the east end of the top row" (counted within the place, row by row) | `direction_prefixes`, `direction_nouns`, `ordinals` | `Spatial` | `from_end.rs` |
//! | between | "between 113 and 115" | `between` | `Spatial` | `between.rs` |
//! | across | "across the hall from the kitchen", "across the main corridor from X" | `across`, `across_links` | `Spatial` | `across.rs` |
//! | opens onto | "the room that opens onto the main corridor" | `adjacency` (`Opens`) | `Spatial` | `opens.rs` |
//! | backs onto | "the office that backs onto the kitchen" | `adjacency` (`Backs`) | `Spatial` | `backs.rs` |
//! | faces | "the meeting room facing the kitchen" | `adjacency` (`Faces`) | `Spatial` | `faces.rs` |
//! | containment | "in the west wing", "just inside the west exit" | `containment` | `Spatial` | `containment.rs` |
//! | end | "at the (far) end of the corridor" | `ends` | `Spatial` | `end.rs` |
//! | on | "the office on the north corridor", "off the hallway" | `on_corridor` | `Spatial` | `on.rs` |
//! | middle | "in the middle of the hallway", "the corridor in the middle" | `middles`, `middles_alone` | `Spatial` | `middle.rs` |
//! | superlative | "the office farthest from the entrance" | `superlatives` | `Selector` | `superlative.rs` |
//! | order | "the third room from the west exit" | `orders` | `Selector` | `order.rs` |
//! | group | "the middle one of the three offices" | `ordinals`, `group_counts` | `Selector` | `group.rs` |
//! | exclusion | "not the one by the kitchen" | `negations` | `Selector` | `exclusion.rs` |
//! | kind | the head's kind of place ("phone room") | `matching.generic_heads` | function | `kind.rs` |
//! | comparative | "the smaller auditorium east of 109" | `comparatives` | function | `comparative.rs` |
//! | other | "the other phone room" | `others` | `Selector` (exclusion) | `exclusion.rs` |
//! | egocentric | "the room on your left" (from the robot's pose) | `egocentric` | `Spatial` | `egocentric.rs` |
//! | landmark frame | "left of the printer as you face it", "behind X" | `landmark_frame`, `facing_hints` | `Spatial` | `facing.rs` |
//! | vertical | "the restroom above the lobby", "below X" | `vertical_prepositions` | `Spatial` | `vertical.rs` |
//! | floor of | "on the floor above the lobby", "one floor up from X" | `level_steps` | `Spatial` | `vertical.rs` |
//! | wall | "along the south wall", "on the outside wall of X" | `wall_prepositions`, `walls`, `outer_walls` | `Spatial` | `wall.rs` |
//! | outside | "right outside the kitchen" | `outside` | `Spatial` | `outside.rs` |
//! | passes | "the hallway that runs past A and B" | `passes` | `Spatial` | `passes.rs` |
//! | depth | "the inner of the two stairs", "the outermost office" | `depths` | `Selector` | `outline.rs` |
//! | offset | "three metres east of the kitchen" (a point) | `amounts`, `units`, `directions` | `Spatial` | `offset.rs` |
//! | past | "three metres past the kitchen along the north corridor" (a point on a way) | `beyond`, `past_ways`, `amounts`, `units` | `Spatial` | `past.rs` |
//! | diagonal | "the room diagonally across from the kitchen" | `relations` (`Diagonal`) | `Spatial` | `diagonal.rs` |
//! | inner / outer side | "on the inner side of the west wing" (facing the middle of the floor) | `relations` (`Inner`, `Outer`) | `Spatial` | `inward.rs` |
//!
//! A spatial relation declares its RON ([`Declared`]: the vocabulary classes whose phrases fire
//! it, the `updates` parameters it reads; a test checks both exist in the shipped rules), and
//! returns its belief with what the trace says about it, or the reason no area stands in the
//! relation. A selector reads the candidates (areas within `candidate_fraction` of the best
//! weight) and, when it needs one, a landmark belief grounded from the uniform prior. A selector
//! that cannot apply returns [`Outcome::Ignored`] with the reason, and the evaluator reports that
//! part of the phrase as not understood.
//!
//! Every spatial relation spreads from the landmark's *support* (its few strongest areas), so a
//! multi-modal landmark ("the phone booth" with four candidates) spreads around each of its
//! areas, and only areas near the support are visited (via the map's BVH). Distances are polygon
//! gaps, not centroid distances: "next to" means sharing a wall, and the Gaussian is evaluated
//! per area rather than integrated, which would favour big areas.

mod across;
mod backs;
mod before;
mod between;
mod beyond;
pub(crate) mod comparative;
mod containment;
mod counted;
mod diagonal;
mod directional;
mod egocentric;
mod end;
mod exclusion;
mod faces;
mod facing;
mod from_end;
pub(crate) mod group;
mod inside;
mod inward;
mod kind;
pub(crate) mod lining;
mod middle;
mod offset;
mod on;
mod opens;
pub(crate) mod order;
pub(crate) mod outline;
mod outside;
mod passes;
mod past;
pub(crate) mod pieces;
mod proximity;
mod superlative;
mod vertical;
mod wall;

pub(crate) use across::Across;
pub(crate) use backs::Backs;
pub(crate) use before::Before;
pub(crate) use between::Between;
pub(crate) use beyond::Beyond;
pub(crate) use containment::Containment;
pub(crate) use counted::Counted;
pub(crate) use diagonal::Diagonal;
pub(crate) use directional::Directional;
pub(crate) use egocentric::Egocentric;
pub(crate) use end::End;
pub(crate) use exclusion::Exclusion;
pub(crate) use faces::Faces;
pub(crate) use facing::{compass, LandmarkFrame};
pub(crate) use from_end::FromEnd;
pub(crate) use group::Group;
pub(crate) use inside::{is_container, Inside};
pub(crate) use inward::Inward;
pub(crate) use kind::{kind_mask, named_kind};
pub(crate) use lining::Lining;
pub(crate) use middle::Middle;
pub(crate) use offset::{Offset, Placed};

/// The step of a point offset, before it is built (the evaluator names it when its landmark
/// matched nothing).
pub(crate) fn offset_step() -> &'static crate::result::RelationStep {
    &offset::STEP
}
pub(crate) use on::On;
pub(crate) use opens::Opens;
pub(crate) use order::Order;
pub(crate) use outline::Depth;
pub(crate) use outside::Outside;
pub(crate) use passes::Passes;
pub(crate) use past::Past;
pub(crate) use proximity::Proximity;
pub(crate) use superlative::Superlative;
pub(crate) use vertical::{Floor, Vertical};
pub(crate) use wall::Wall;

use beliefnav_grammar::{Adjacency, Constraint, DirMode, PlaceRelation, Relation};
use nalgebra::Vector2;

use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::map::Map;
use crate::result::StepKind;
use crate::rules::UpdateParams;

/// What a relation sees: the map, its door graph and the `updates` parameters of the rules.
pub(crate) struct Context<'a> {
    pub map: &'a Map,
    pub graph: &'a crate::plan::DoorGraph,
    pub p: &'a UpdateParams,
    /// The building's outline, found on first use (outline.rs).
    pub outline: &'a std::sync::OnceLock<Vec<outline::Piece>>,
}

/// The RON a spatial relation is declared by. Documentation the compiler keeps honest: a test
/// holds every declaration to the shipped rules.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct Declared {
    /// Vocabulary classes (fields under `vocabulary:`) whose phrases fire it.
    pub phrases: &'static [&'static str],
    /// Fields under `updates:` it reads.
    pub params: &'static [&'static str],
}

/// What a spatial relation did: its belief over the map and its note for the trace.
pub(crate) struct Spread {
    pub b: Belief,
    pub note: Option<String>,
    /// The points a point relation ("three metres east of X") put in the areas of `b`.
    pub points: Vec<Placed>,
    /// Why the relation's own reading is a guess ("past X" along a way with arms): the
    /// evaluator reports it, so the answer asks.
    pub doubt: Option<String>,
}

/// The reason a spatial relation gives when it could not apply, unless it says more.
pub(crate) const NO_AREA: &str = "no area stands in this relation to its landmark";

impl Spread {
    /// A belief from raw weights, with no note; [`NO_AREA`] when nothing has weight.
    pub fn of(w: Vec<f64>) -> Result<Spread, String> {
        Belief::from_weights(w)
            .map(|b| Spread {
                b,
                note: None,
                points: Vec::new(),
                doubt: None,
            })
            .ok_or_else(|| NO_AREA.to_string())
    }

    /// A belief already made, with its note for the trace.
    pub fn with(b: Belief, note: String) -> Result<Spread, String> {
        Ok(Spread {
            b,
            note: Some(note),
            points: Vec::new(),
            doubt: None,
        })
    }

    /// The same, with a note for the trace.
    pub fn noted(w: Vec<f64>, note: String) -> Result<Spread, String> {
        Spread::of(w).map(|s| Spread {
            note: Some(note),
            ..s
        })
    }

    /// The spread with `frame` ("frame: robot approach; ...") put before its own note: what a
    /// relation built on another (a counted step, a directional) says it was measured from.
    pub fn framed(self, frame: String) -> Spread {
        let note = match self.note {
            Some(n) => format!("{frame}; {n}"),
            None => frame,
        };
        Spread {
            note: Some(note),
            ..self
        }
    }
}

/// The centre of a landmark's strong support (weight >= half the top), weighted: where "past
/// X", "before X" and "coming from X" take X to be. `None` for a belief with no weight.
pub(crate) fn support_centre(map: &Map, max_support: usize, landmark: &Belief) -> Option<P2> {
    let support = landmark.support(0.5, max_support);
    let total: f64 = support.iter().map(|s| s.1).sum();
    (total > 0.0).then(|| {
        P2::from(
            support
                .iter()
                .map(|&(i, w)| map.areas[i].centroid.coords * w)
                .sum::<Vector2<f64>>()
                / total,
        )
    })
}

/// The first landmark, which every relation but between needs.
fn first<'b>(landmarks: &[&'b Belief]) -> Result<&'b Belief, String> {
    landmarks
        .first()
        .copied()
        .ok_or_else(|| NO_AREA.to_string())
}

/// One relation from landmark beliefs to a belief over the map ("near X", "between X and Y").
pub(crate) trait Spatial {
    /// The trace's kind for its step.
    fn kind(&self) -> StepKind;
    /// Its RON phrases and parameters.
    #[cfg_attr(not(test), allow(dead_code))]
    fn declared(&self) -> Declared;
    /// The belief over the map, given the beliefs over its landmarks (one each, in the order the
    /// phrase names them); the reason, for the trace, when no area stands in this relation.
    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String>;
}

/// What a selector did.
pub(crate) enum Outcome {
    /// The re-weighted belief, with a note for the trace.
    Applied(Belief, String),
    /// It could not apply; the belief is unchanged and the reason is reported.
    Ignored(String),
}

/// One relation that ranks or filters the candidates of a head.
pub(crate) trait Selector {
    /// The trace's name for it, e.g. `superlative`.
    fn name(&self) -> &'static str;
    /// Re-weights `candidates`; `landmark` is the grounded reference, when the phrase has one.
    fn select(&self, cx: &Context, candidates: &Belief, landmark: Option<&Belief>) -> Outcome;
}

/// What the builder of a spatial relation may read besides its constraint: where the robot is,
/// and the head whose constraint it is.
pub(crate) struct Build<'b> {
    /// The grounded landmarks, in the order the phrase names them.
    pub l: &'b [&'b Belief],
    /// The robot's pose, when known: the frame of "on your left", "left of X as you face it".
    pub pose: Option<crate::world::Pose>,
    /// Where the robot is (its pose, else its area, or where the phrase says it comes from):
    /// what "past X", "the far end" and "before X" are measured from.
    pub robot: Option<P2>,
    /// The direction of travel the phrase names ("going east"), compass degrees: with no robot
    /// position, what "past X" and "before X" are measured along.
    pub heading: Option<f64>,
    /// The head's ordinal and which areas are like the head, offered to a counted step.
    pub ordinal: Option<&'b (usize, Vec<bool>)>,
    /// The head's count from the far end ("the last room before X": 1).
    pub last: Option<usize>,
}

/// A spatial relation built for a constraint, and whether it used the head's ordinal or count
/// (which then counts no more).
pub(crate) struct Built {
    pub rel: Box<dyn Spatial>,
    pub counted: bool,
}

/// The spatial relation constraint `c` names, built with what it needs: the paper's directional
/// becomes a counted step with a count ("two doors east of"), or with the head's ordinal, and
/// "inside" towards that side for an `Inside` preposition or a landmark that contains areas;
/// "past X" is beyond X from the robot; a [`Relation::Place`] is the relation it names.
/// `None` for relations that are not spatial (levels, selectors), and for "on your left" with no
/// pose.
pub(crate) fn build(c: &Constraint, cx: &Context, b: &Build) -> Option<Built> {
    let plain = |rel: Box<dyn Spatial>| {
        Some(Built {
            rel,
            counted: false,
        })
    };
    let tight = c.tight;
    match &c.relation {
        // "past the kitchen": beyond it from where the robot is (beyond.rs).
        Relation::Proximity { beyond: true, .. } if b.robot.is_some() => plain(Box::new(Beyond {
            from: b.robot.expect("checked"),
            tight,
        })),
        // "past the stairwell, going east": its east side.
        Relation::Proximity { beyond: true, .. } if b.heading.is_some() => {
            plain(Box::new(beyond::AlongTravel {
                angle: b.heading.expect("checked"),
                tight,
            }))
        }
        Relation::Proximity { spread, .. } => plain(Box::new(Proximity {
            spread: *spread * tight,
        })),
        Relation::Directional {
            angle,
            count: Some(n),
            mode: DirMode::Outside | DirMode::Auto,
            ..
        } => plain(Box::new(Counted {
            angle: *angle,
            n: *n,
            like: None,
        })),
        Relation::Directional {
            angle,
            count: None,
            mode: mode @ (DirMode::Outside | DirMode::Auto),
            ..
        } if b.ordinal.is_some()
            && !is_container(cx, b.l[0])
            && !(*mode == DirMode::Auto && lines_a_corridor(cx, b.l[0])) =>
        {
            // "the second room on the east side of F07" counts along the row that lines the
            // corridor, from an end the phrase must name (the head's group pick or order),
            // not away from the corridor.
            counted_by_ordinal(*angle, b)
        }
        // "the third room from the east end of the top row": counted within the place from
        // that end, not within the few areas at the end (from_end.rs).
        Relation::Directional {
            angle,
            mode: DirMode::Inside,
            count: None,
            end: true,
            ..
        } if b.ordinal.is_some() => from_end(*angle, b),
        Relation::Directional { angle, mode, .. } => plain(toward(*angle, *mode, c, cx, b)),

        Relation::Offset { .. } => offset_of(c, b).and_then(plain),
        Relation::Across { crossed, .. } => plain(Box::new(Across {
            crossed: crossed.is_some(),
        })),
        Relation::Adjacency { kind, .. } => plain(match kind {
            Adjacency::Opens => Box::new(Opens),
            Adjacency::Backs => Box::new(Backs),
            Adjacency::Faces => Box::new(Faces { tight }),
        }),
        Relation::Containment { .. } => plain(Box::new(Containment { tight })),
        Relation::End { far, .. } => plain(Box::new(End {
            away_from: b.robot.filter(|_| *far),
            far: *far,
            point: c.point,
        })),
        Relation::Between { .. } => plain(Box::new(Between { point: c.point })),
        // "the last room before the lobby": the head's "last" counts from the landmark.
        Relation::Before { .. } => Some(Built {
            rel: Box::new(Before {
                from: b.robot,
                heading: b.heading,
                n: b.last.unwrap_or(1),
            }),
            counted: b.last.is_some(),
        }),
        Relation::Egocentric {
            angle,
            metres: Some(metres),
        } => plain(Box::new(offset::FromRobot {
            pose: b.pose?,
            angle: *angle,
            metres: *metres,
        })),
        Relation::Egocentric { angle, .. } => plain(Box::new(Egocentric {
            pose: b.pose?,
            angle: *angle,
            tight,
        })),
        // "the second room above stairs TR02" on a map of one level: a plan side, counted as
        // "the second room north of" is.
        Relation::Place {
            relation: PlaceRelation::Vertical { angle, .. },
            ..
        } if b.ordinal.is_some()
            && crate::map::levels(cx.map).len() < 2
            && !is_container(cx, b.l[0]) =>
        {
            counted_by_ordinal(*angle, b)
        }
        Relation::Place { relation, .. } => plain(placed(c, *relation, cx, b)),
        _ => None,
    }
}

/// The paper's directional `angle` with the preposition's `mode`, as the landmark calls for:
/// "inside" towards that side, the row lining a corridor on that side, or beyond the landmark.
fn toward(angle: f64, mode: DirMode, c: &Constraint, cx: &Context, b: &Build) -> Box<dyn Spatial> {
    let inside = match mode {
        DirMode::Inside => true,
        DirMode::Outside => false,
        // "the east side of the east wing" where no area is a wing: within that part.
        // A corridor's side is the row lining it, even where rooms are drawn inside it.
        DirMode::Auto => {
            (is_container(cx, b.l[0]) && !lines_a_corridor(cx, b.l[0])) || b.l[0].region
        }
    };
    let tight = c.tight;
    if inside {
        Box::new(Inside {
            angle,
            point: c.point,
            // "the restrooms on the north-east side of the foyer": a side of a place that
            // holds others is also what borders it there.
            beside: mode == DirMode::Auto,
        })
    } else if mode == DirMode::Auto && lines_a_corridor(cx, b.l[0]) {
        Box::new(Lining { angle, tight })
    } else {
        Box::new(Directional { angle, tight })
    }
}

/// "three metres east of the kitchen": the point (offset.rs); "the office a bit north of the
/// kitchen", a distance said without a number by a place of its own, is the direction only.
fn offset_of(c: &Constraint, b: &Build) -> Option<Box<dyn Spatial>> {
    let Relation::Offset {
        metres,
        spread,
        angle,
        framed,
        vague,
        ..
    } = c.relation
    else {
        return None;
    };
    if vague && !framed && !c.point {
        return Some(Box::new(Directional {
            angle,
            tight: c.tight,
        }));
    }
    Some(Box::new(Offset {
        metres,
        spread,
        angle,
        framed,
        pose: b.pose,
    }))
}

/// The head's ordinal counted within the landmark from one of its ends (from_end.rs).
fn from_end(angle: f64, b: &Build) -> Option<Built> {
    let (n, like) = b.ordinal.cloned()?;
    Some(Built {
        rel: Box::new(FromEnd {
            angle,
            n: n as i64,
            like,
        }),
        counted: true,
    })
}

/// "the second office east of X": the head's ordinal counts, along `angle`, the areas like
/// the head; `None` without an ordinal.
fn counted_by_ordinal(angle: f64, b: &Build) -> Option<Built> {
    let (n, like) = b.ordinal.cloned()?;
    Some(Built {
        rel: Box::new(Counted {
            angle,
            n,
            like: Some(like),
        }),
        counted: true,
    })
}

/// The relation a [`Relation::Place`] names.
fn placed(c: &Constraint, relation: PlaceRelation, cx: &Context, b: &Build) -> Box<dyn Spatial> {
    let (tight, pose) = (c.tight, b.pose);
    match relation {
        PlaceRelation::LandmarkFrame { angle } => Box::new(LandmarkFrame { angle, tight, pose }),
        PlaceRelation::Vertical { step, angle } => Box::new(Vertical { step, angle, tight }),
        PlaceRelation::Floor { step } => Box::new(Floor { step }),
        PlaceRelation::Wall { angle } => Box::new(Wall { angle, tight }),
        PlaceRelation::Outside => Box::new(Outside),
        PlaceRelation::Passes => Box::new(Passes { tight }),
        PlaceRelation::Middle => Box::new(Middle { point: c.point }),
        PlaceRelation::Past { metres, spread } => Box::new(Past {
            metres,
            spread,
            tight,
            point: c.point,
            from: b.robot,
        }),
        PlaceRelation::Diagonal => Box::new(Diagonal { tight }),
        // "on the inner side of the west wing": its side towards the middle of the floor,
        // read as "on the <that way> side of" is.
        PlaceRelation::Inner => Box::new(Inward::build(false, c, cx, b)),
        PlaceRelation::Outer => Box::new(Inward::build(true, c, cx, b)),
        PlaceRelation::On => Box::new(On {
            tight,
            // "along the east side of the east wing": a side (no head of its own) is where
            // the place is, not what it is near.
            side: landmarks_of(c)
                .first()
                .is_some_and(|l| l.head.words.is_empty()),
        }),
    }
}

/// The landmarks of a [`Relation::Place`] constraint (none for another relation).
fn landmarks_of(c: &Constraint) -> &[beliefnav_grammar::Description] {
    match &c.relation {
        Relation::Place { landmarks, .. } => landmarks,
        _ => &[],
    }
}

/// The trace's kind of an adjacency relation, before it is dispatched.
pub(crate) fn step_of(kind: Adjacency) -> StepKind {
    match kind {
        Adjacency::Opens => StepKind::OpensOnto,
        Adjacency::Backs => StepKind::BacksOnto,
        Adjacency::Faces => StepKind::Faces,
    }
}

/// The mean of `pts` and the unit vector of their major principal axis (the eigenvector of
/// their covariance with the larger eigenvalue); `None` for fewer than two points.
pub(crate) fn principal_axis(pts: &[P2]) -> Option<(P2, Vector2<f64>)> {
    if pts.len() < 2 {
        return None;
    }
    let mean = pts.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / pts.len() as f64;
    let cov = pts.iter().fold(nalgebra::Matrix2::zeros(), |c, p| {
        let d = p.coords - mean;
        c + d * d.transpose()
    });
    let eig = cov.symmetric_eigen();
    let k = usize::from(eig.eigenvalues[0] < eig.eigenvalues[1]);
    Some((P2::from(mean), eig.eigenvectors.column(k).into_owned()))
}

/// Two areas this close (metres) in a count from a reference are as far as each other: mirror
/// images across a corridor, which no person would put in an order.
pub(crate) const TIE_COUNT_METRES: f64 = 0.05;

/// The weight a count gives the candidate at position `rank` when it asks for position `target`:
/// `exp(-(rank - target)^2 / 0.5)`, the n-th 1 and its neighbours a little.
pub(crate) fn rank_bump(rank: f64, target: f64) -> f64 {
    (-(rank - target).powi(2) / 0.5).exp()
}

/// The rank of each entry of a sorted line, entries within [`TIE_COUNT_METRES`] of the one
/// before sharing the mean rank of their run.
pub(crate) fn tied_positions(line: &[(f64, usize)]) -> Vec<f64> {
    let mut out = vec![0.0; line.len()];
    let mut start = 0;
    for k in 1..=line.len() {
        if k == line.len() || line[k].0 - line[k - 1].0 > TIE_COUNT_METRES {
            let mean = (start + k - 1) as f64 / 2.0;
            out[start..k].iter_mut().for_each(|x| *x = mean);
            start = k;
        }
    }
    out
}

/// Sorts `(position, area)` pairs along a line, nearest first. Positions within a nanometre are
/// one position, kept in index order: rooms of one row are equally far north of the hallway,
/// and rounding must not order them (differently when the map is turned).
pub(crate) fn sort_line(line: &mut [(f64, usize)]) {
    let key = |x: f64| (x / crate::map::TIE_METRES).round();
    line.sort_by(|a, b| key(a.0).total_cmp(&key(b.0)).then(a.1.cmp(&b.1)));
}

/// "on the south side of corridor F10": the landmark's best area is a corridor, so its side is
/// the row that lines it ([`Lining`]).
fn lines_a_corridor(cx: &Context, landmark: &Belief) -> bool {
    cx.support(landmark)
        .first()
        .is_some_and(|&(i, _)| cx.is_corridor(i))
}

impl Context<'_> {
    /// The areas within `candidate_fraction` of the best weight, best first.
    pub fn candidates(&self, b: &Belief) -> Vec<usize> {
        let top = b.max();
        let mut c: Vec<usize> = (0..b.w.len())
            .filter(|&j| b.w[j] > 0.0 && b.w[j] >= self.p.candidate_fraction * top)
            .collect();
        c.sort_by(|&x, &y| b.w[y].total_cmp(&b.w[x]).then(x.cmp(&y)));
        c
    }

    /// Distance of area `j` from a landmark: the gap to each area of its strong support (at least
    /// half the top weight) plus a little of the centroid distance (ties between touching
    /// areas), averaged with the landmark's weights.
    /// Infinite for an area on another level than all of the support.
    pub fn distance(&self, landmark: &Belief, j: usize) -> f64 {
        // Only the landmark's strong support: a spread region ("the east end") must be measured
        // from its end, not from every area it touches.
        let support = landmark.support(0.5, self.p.max_support);
        let (mut sum, mut weight) = (0.0, 0.0);
        for (i, li) in support {
            let g = self.map.gap(i, j);
            if !g.is_finite() {
                continue;
            }
            let c = (self.map.areas[i].centroid - self.map.areas[j].centroid).norm();
            sum += li * (g + self.p.centroid_weight * c);
            weight += li;
        }
        if weight > 0.0 {
            sum / weight
        } else {
            f64::INFINITY
        }
    }

    /// Walking distance from a landmark to each of `targets` (plan.rs, door to door), averaged
    /// over the landmark's strong support like [`Context::distance`]; infinite where no door
    /// path leads from any of it.
    pub fn walking(&self, landmark: &Belief, targets: &[usize]) -> Vec<f64> {
        let support = landmark.support(0.5, self.p.max_support);
        let mut sum = vec![0.0; targets.len()];
        let mut weight = vec![0.0; targets.len()];
        for (i, li) in support {
            for (t, d) in self
                .graph
                .walking(self.map, i, targets)
                .into_iter()
                .enumerate()
            {
                if d.is_finite() {
                    sum[t] += li * d;
                    weight[t] += li;
                }
            }
        }
        sum.iter()
            .zip(&weight)
            .map(|(s, w)| if *w > 0.0 { s / w } else { f64::INFINITY })
            .collect()
    }

    /// Whether `j` is of a kind that is passed over when counting rooms (corridors, exits).
    pub fn uncounted(&self, j: usize) -> bool {
        self.map.areas[j].is_any_of(&self.p.uncounted_categories)
    }

    /// Multiplies the candidates' weights by `factor(rank)` for a ranking of them, and every
    /// other area by the factor of the rank after the last: the result, normalised.
    pub fn reweight_ranked(&self, b: &Belief, ranked: &[usize], target: f64) -> Option<Belief> {
        let positions: Vec<f64> = (0..ranked.len()).map(|k| k as f64).collect();
        self.reweight_at(b, ranked, &positions, target)
    }

    /// [`Context::reweight_ranked`] with each candidate at its own position in the ranking
    /// (tied candidates share the mean of their ranks, [`tied_positions`]).
    pub fn reweight_at(
        &self,
        b: &Belief,
        ranked: &[usize],
        positions: &[f64],
        target: f64,
    ) -> Option<Belief> {
        let outside = rank_bump(ranked.len() as f64, target);
        self.reweight_lines(b, &[(ranked, positions, target)], outside)
    }

    /// [`Context::reweight_at`] over several lines at once, each with its own target ("the
    /// second from the east" in each row): the areas of a line get the bump of their position
    /// about its target, every other area `outside`.
    pub fn reweight_lines(
        &self,
        b: &Belief,
        lines: &[(&[usize], &[f64], f64)],
        outside: f64,
    ) -> Option<Belief> {
        let mut w: Vec<f64> = b.w.iter().map(|x| x * outside).collect();
        for &(ranked, positions, target) in lines {
            for (&j, &pos) in ranked.iter().zip(positions) {
                w[j] = b.w[j] * rank_bump(pos, target);
            }
        }
        Belief::from_weights(w)
    }

    pub fn label(&self, j: usize) -> String {
        self.map.areas[j].label()
    }

    /// The interval area `j`'s outline covers along the unit vector `u`.
    pub fn extent(&self, j: usize, u: &nalgebra::Vector2<f64>) -> (f64, f64) {
        self.map.areas[j]
            .shapes
            .iter()
            .flat_map(|s| &s.outer)
            .map(|p| p.coords.dot(u))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    }

    /// Eq. 12's width around area `i`: `clamp(sqrt(rho |B_i|), sigma_min, sigma_max) * spread`.
    pub fn sigma(&self, i: usize, spread: f64) -> f64 {
        (self.p.rho * self.map.areas[i].size)
            .sqrt()
            .clamp(self.p.sigma_min, self.p.sigma_max)
            * spread
    }

    /// The landmark's support that spatial relations spread from (`support_cutoff`,
    /// `max_support`).
    pub fn support(&self, b: &Belief) -> Vec<(usize, f64)> {
        b.support(self.p.support_cutoff, self.p.max_support)
    }

    /// Removes the landmark itself: "near X" is never X.
    pub fn exclude_support(&self, out: &mut [f64], landmark: &Belief) {
        let top = landmark.max();
        if top > 0.0 {
            for (o, l) in out.iter_mut().zip(&landmark.w) {
                *o *= (1.0 - l / top).max(0.0);
            }
        }
    }

    /// Distance from the centre of `j` to area `i`, which breaks ties between areas touching it,
    /// and the vector from `i`'s closest point to that centre.
    pub fn reach(&self, i: usize, j: usize) -> (f64, Vector2<f64>) {
        self.map.offset_from(i, &self.map.areas[j].centroid)
    }

    /// For each area sharing a wall with an area `i` of `support` (and not itself in it),
    /// `max_i L(i)/max L * weight(i, w)`, `w` the middle of the wall they share; 0 for the
    /// others. What borders a landmark at one end (inside.rs) or in its middle (middle.rs).
    pub fn bordering(
        &self,
        support: &[(usize, f64)],
        weight: impl Fn(usize, &P2) -> f64,
    ) -> Vec<f64> {
        let mut out = vec![0.0f64; self.map.len()];
        let top = support.iter().map(|s| s.1).fold(0.0, f64::max);
        if top <= 0.0 {
            return out;
        }
        for &(i, li) in support {
            for &(j, _, wall) in &self.map.touching[i] {
                if support.iter().all(|s| s.0 != j) {
                    out[j] = out[j].max(li / top * weight(i, &wall));
                }
            }
        }
        out
    }

    /// Whether `j` is a corridor (`corridor_categories`).
    pub fn is_corridor(&self, j: usize) -> bool {
        self.map.areas[j].is_any_of(&self.p.corridor_categories)
    }
}

/// Whether the head's ordinal may count along constraint `c` ("the second office east of X",
/// "the third room above X" on a plan of one level): the evaluator grounds these after the
/// head's other constraints, so the count runs within what those leave (the row on one side of
/// a corridor, not both sides).
pub(crate) fn may_count(c: &Constraint) -> bool {
    matches!(
        c.relation,
        Relation::Directional {
            count: None,
            mode: DirMode::Outside | DirMode::Auto,
            ..
        } | Relation::Place {
            relation: PlaceRelation::Vertical { .. },
            ..
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One of each spatial relation, by name.
    fn all() -> Vec<(&'static str, Box<dyn Spatial>)> {
        vec![
            ("proximity", Box::new(Proximity { spread: 1.0 })),
            (
                "directional",
                Box::new(Directional {
                    angle: 90.0,
                    tight: 1.0,
                }),
            ),
            (
                "inside",
                Box::new(Inside {
                    angle: 90.0,
                    point: false,
                    beside: false,
                }),
            ),
            (
                "counted",
                Box::new(Counted {
                    angle: 0.0,
                    n: 2,
                    like: None,
                }),
            ),
            (
                "from end",
                Box::new(FromEnd {
                    angle: 0.0,
                    n: 2,
                    like: Vec::new(),
                }),
            ),
            ("between", Box::new(Between { point: false })),
            ("across", Box::new(Across { crossed: false })),
            ("containment", Box::new(Containment { tight: 1.0 })),
            (
                "end",
                Box::new(End {
                    away_from: None,
                    far: true,
                    point: false,
                }),
            ),
            ("opens", Box::new(Opens)),
            ("backs", Box::new(Backs)),
            ("faces", Box::new(Faces { tight: 1.0 })),
            (
                "egocentric",
                Box::new(Egocentric {
                    pose: crate::world::Pose {
                        x: 0.0,
                        y: 0.0,
                        heading_deg: 0.0,
                    },
                    angle: 90.0,
                    tight: 1.0,
                }),
            ),
            (
                "landmark frame",
                Box::new(LandmarkFrame {
                    angle: 90.0,
                    tight: 1.0,
                    pose: None,
                }),
            ),
            (
                "vertical",
                Box::new(Vertical {
                    step: 1,
                    angle: 90.0,
                    tight: 1.0,
                }),
            ),
            (
                "wall",
                Box::new(Wall {
                    angle: None,
                    tight: 1.0,
                }),
            ),
            ("floor of", Box::new(Floor { step: 1 })),
            (
                "before",
                Box::new(Before {
                    from: None,
                    heading: None,
                    n: 1,
                }),
            ),
            (
                "past going east",
                Box::new(beyond::AlongTravel {
                    angle: 0.0,
                    tight: 1.0,
                }),
            ),
            ("outside", Box::new(Outside)),
            ("passes", Box::new(Passes { tight: 1.0 })),
            ("middle", Box::new(Middle { point: false })),
            (
                "past",
                Box::new(Past {
                    metres: Some(3.0),
                    spread: 0.0,
                    tight: 1.0,
                    point: true,
                    from: None,
                }),
            ),
            ("diagonal", Box::new(Diagonal { tight: 1.0 })),
            (
                "offset",
                Box::new(Offset {
                    metres: 2.0,
                    spread: 0.0,
                    angle: 0.0,
                    framed: false,
                    pose: None,
                }),
            ),
            (
                "on",
                Box::new(On {
                    tight: 1.0,
                    side: false,
                }),
            ),
        ]
    }

    /// Every class and parameter a relation declares is one the shipped rules define.
    #[test]
    fn declared_ron_exists_in_the_rules() {
        let text = include_str!("../../../rules/default.ron");
        let v: ron::Value = ron::from_str(text).expect("default rules parse");
        let section = |name: &str| -> Vec<String> {
            let ron::Value::Map(top) = &v else {
                panic!("rules are a struct")
            };
            let Some(ron::Value::Map(m)) = top.get(&ron::Value::String(name.into())) else {
                panic!("no `{name}` section")
            };
            m.keys()
                .filter_map(|k| match k {
                    ron::Value::String(s) => Some(s.clone()),
                    _ => None,
                })
                .collect()
        };
        let (vocabulary, updates) = (section("vocabulary"), section("updates"));
        for (name, r) in all() {
            let d = r.declared();
            assert!(!d.phrases.is_empty(), "{name} declares no phrases");
            for c in d.phrases {
                assert!(
                    vocabulary.iter().any(|k| k == c),
                    "{name}: no vocabulary `{c}`"
                );
            }
            for p in d.params {
                assert!(updates.iter().any(|k| k == p), "{name}: no updates `{p}`");
            }
        }
    }
}
