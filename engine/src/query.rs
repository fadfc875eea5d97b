//! What to ground: the phrase, and where the robot stands when it hears it.
//!
//! One [`Query`] replaces the nine `ground_*` variants the engine once had, so every front end
//! (CLI, `serve`, Python) asks the same question the same way, and the start of "the nearest",
//! "upstairs" and of the plan is resolved once, by [`Query::start`], for all of them.

use beliefnav_grammar::{Command, ParseError};

use crate::map::{Map, MapError};
use crate::plan::Planner;

pub use crate::world::Pose;

/// The phrase itself, as text or already parsed (benchmarks of the evaluator alone).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Said<'a> {
    Text(&'a str),
    Parsed(&'a Command),
}

/// A phrase to ground and the situation it is said in; build it with the methods below.
///
/// ```
/// # use beliefnav_engine::{Query, Pose, plan::Planner};
/// let q = Query::new("the nearest restroom")
///     .from("124")
///     .at(Pose { x: 3.0, y: 4.0, heading_deg: 90.0 })
///     .top(3)
///     .plan(Planner::Shortest);
/// # let _ = q;
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Query<'a> {
    pub(crate) said: Said<'a>,
    pub(crate) from: Option<&'a str>,
    pub(crate) at: Option<Pose>,
    /// Where the robot stands when its heading is not known: the start, never a frame.
    pub(crate) standing: Option<(f64, f64)>,
    pub(crate) previous: Option<&'a str>,
    pub(crate) top: Option<usize>,
    pub(crate) keep_steps: bool,
    pub(crate) planner: Option<Planner>,
}

impl<'a> Query<'a> {
    /// The phrase `text`, said at the map's start area, ranking `result.top_k` areas, no plan.
    pub fn new(text: &'a str) -> Self {
        Query::said(Said::Text(text))
    }

    /// An already parsed command ([`crate::Engine::parse`]).
    pub fn parsed(cmd: &'a Command) -> Self {
        Query::said(Said::Parsed(cmd))
    }

    /// The same query about another phrase (a dialogue's next turn).
    pub fn with_text<'b>(self, text: &'b str) -> Query<'b>
    where
        'a: 'b,
    {
        Query {
            said: Said::Text(text),
            ..self
        }
    }

    /// The phrase, when given as text.
    pub fn text(&self) -> Option<&'a str> {
        match self.said {
            Said::Text(t) => Some(t),
            Said::Parsed(_) => None,
        }
    }

    fn said(said: Said<'a>) -> Self {
        Query {
            said,
            from: None,
            at: None,
            standing: None,
            previous: None,
            top: None,
            keep_steps: false,
            planner: None,
        }
    }

    /// The robot stands in the area with id `id`: where "the nearest" counts from, and the
    /// plan's start. Wins over the area of [`Query::at`].
    pub fn from(mut self, id: &'a str) -> Self {
        self.from = Some(id);
        self
    }

    /// [`Query::from`] when `id` is `Some`.
    pub fn from_opt(mut self, id: Option<&'a str>) -> Self {
        self.from = id.or(self.from);
        self
    }

    /// The robot's pose: the frame of "on your left", and (without [`Query::from`]) its area
    /// is the start.
    pub fn at(mut self, pose: Pose) -> Self {
        self.at = Some(pose);
        self
    }

    /// [`Query::at`] when `pose` is `Some`.
    pub fn at_opt(mut self, pose: Option<Pose>) -> Self {
        self.at = pose.or(self.at);
        self
    }

    /// Where the robot stands (map metres) when its heading is not known: without
    /// [`Query::from`] or [`Query::at`], its area is the start; "on your left" still needs a
    /// pose. A point in no area is an error, as for [`Query::at`].
    pub fn standing(mut self, x: f64, y: f64) -> Self {
        self.standing = Some((x, y));
        self
    }

    /// The last answer of a dialogue (an area id): the place in play, so "the other phone
    /// room" is not it.
    pub fn previous(mut self, id: Option<&'a str>) -> Self {
        self.previous = id;
        self
    }

    /// Rank the top `k` areas instead of the rules' `result.top_k` (at least one).
    pub fn top(mut self, k: usize) -> Self {
        self.top = Some(k.max(1));
        self
    }

    /// Keep each trace step's full belief ([`crate::result::Grounding::step_beliefs`]; the
    /// trace itself keeps only the top 3), for pictures of every update and explanations.
    pub fn keep_steps(mut self) -> Self {
        self.keep_steps = true;
        self
    }

    /// Also plan from the start to the goal with `planner`.
    pub fn plan(mut self, planner: Planner) -> Self {
        self.planner = Some(planner);
        self
    }

    /// The area the robot starts from: [`Query::from`], else the area containing
    /// [`Query::at`], else the map's start area (`None` when the map names none).
    ///
    /// An unknown `from` id, or a pose in no area of the map, is an error: grounding "the
    /// nearest" from somewhere else would be a confident wrong answer.
    pub fn start(&self, map: &Map) -> Result<Option<usize>, GroundError> {
        let at = self.at.or(self.standing.map(|(x, y)| Pose {
            x,
            y,
            heading_deg: 0.0,
        }));
        start_of(map, self.from, at)
    }
}

/// Where the robot starts: the area `from`, else the area the pose `at` is in, else the map's
/// start. The one rule for grounding, the door of a door goal and the plan
/// ([`Query::start`], [`crate::Engine::plan`]).
pub(crate) fn start_of(
    map: &Map,
    from: Option<&str>,
    at: Option<Pose>,
) -> Result<Option<usize>, GroundError> {
    if let Some(i) = given(map, from)? {
        return Ok(Some(i));
    }
    match at {
        Some(pose) => match crate::map::area_at(map, pose.point()) {
            Some(i) => Ok(Some(i)),
            None => Err(GroundError::Outside {
                x: pose.x,
                y: pose.y,
            }),
        },
        None => Ok(map.start),
    }
}

/// The area `from` names, when it names one; an unknown id is an error.
pub(crate) fn given(map: &Map, from: Option<&str>) -> Result<Option<usize>, MapError> {
    from.map(|id| map.require(id, "the start area")).transpose()
}

impl<'a> From<&'a str> for Query<'a> {
    fn from(text: &'a str) -> Self {
        Query::new(text)
    }
}

impl<'a> From<&'a String> for Query<'a> {
    fn from(text: &'a String) -> Self {
        Query::new(text)
    }
}

impl<'a> From<&'a Command> for Query<'a> {
    fn from(cmd: &'a Command) -> Self {
        Query::parsed(cmd)
    }
}

/// Why a [`Query`] could not be grounded.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum GroundError {
    /// The phrase could not be read.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Parse(#[from] ParseError),
    /// The start area is not on the map.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Start(#[from] MapError),
    /// The robot's pose lies in no area of the map, and no start area was given.
    #[error("the robot's position ({x}, {y}) is in no area of the map")]
    #[diagnostic(
        code(beliefnav::query::outside),
        help("give the area the robot is in (`--from AREA`, `from`), or check that the position is in map metres")
    )]
    Outside { x: f64, y: f64 },
}

impl GroundError {
    /// The parse error, when the phrase was what failed.
    pub fn as_parse(&self) -> Option<&ParseError> {
        match self {
            GroundError::Parse(e) => Some(e),
            _ => None,
        }
    }
}
