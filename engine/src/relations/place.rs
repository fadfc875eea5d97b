//! Relations that place the described area relative to landmarks (or to the robot): each turns
//! its landmark beliefs into a belief over the map and says, for the trace, which frame it used.
//! The selectors of this module re-rank candidates instead; these build the belief the
//! candidates are then picked from (they are constraints, multiplied like proximity).

use super::{Context, Outcome};
use crate::belief::Belief;

/// One relation that turns landmark beliefs into a belief over the map.
pub(crate) trait Placer {
    /// The trace's name for it, e.g. `egocentric`.
    fn name(&self) -> &'static str;
    /// The belief over the map with a note naming the frame it used, or why it cannot apply.
    fn place(&self, cx: &Context, landmarks: &[&Belief]) -> Outcome;
}
