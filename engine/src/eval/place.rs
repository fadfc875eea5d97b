//! The evaluator's dispatch of [`Relation::Place`](beliefnav_grammar::Relation::Place): grounds
//! its landmarks, builds the relation of `engine/src/relations/` the phrase names
//! (`relations::build`), and records its step.

use beliefnav_grammar::{Constraint, Description, Span};

use super::{Eval, Node, StepInfo};
use crate::belief::Belief;
use crate::relations::{self, Spatial};
use crate::result::StepKind;

impl Eval<'_> {
    /// A [`Relation::Place`](beliefnav_grammar::Relation::Place) constraint; constraints its
    /// landmarks hand back are returned with it, as [`Eval::relation`] does.
    pub(super) fn placed<'d>(
        &mut self,
        c: &'d Constraint,
        landmarks: &'d [Description],
    ) -> (Option<Node>, Vec<&'d Constraint>) {
        let mut floated = Vec::new();
        let mut nodes = Vec::new();
        for l in landmarks {
            let (n, up) = self.description(l, None, true);
            floated.extend(up);
            match n.filter(|n| n.b.informative) {
                Some(n) => nodes.push(n),
                None => {
                    let chain = self.chain_step(StepKind::Ignored, c.phrase.span, c.rule.clone());
                    let reason = "its landmark matched nothing on the map".to_string();
                    self.ignore(c.span, reason.clone());
                    let info = StepInfo::note(Some(format!("{reason}: constraint ignored")));
                    self.push(chain, nodes.iter().map(|n| n.step).collect(), None, info);
                    return (None, floated);
                }
            }
        }
        let ls: Vec<&Belief> = nodes.iter().map(|n| &n.b).collect();
        // The head's ordinal, for a relation that may count ("the second room above X" on a
        // plan of one level); the others are built without one.
        let build = relations::Build {
            ordinal: self.scope.ordinal.as_ref(),
            ..self.build(&ls)
        };
        let Some(built) = relations::build(c, &self.cx(), &build) else {
            return (None, floated);
        };
        if built.counted {
            self.scope.ordinal = None;
            self.scope.used = true;
        }
        (
            self.place(built.rel.as_ref(), c, c.phrase.span, nodes),
            floated,
        )
    }

    /// What a relation of the robot's or of a place is built with: the pose, where the robot
    /// is seen from ("three metres past X along the corridor"), no ordinal.
    pub(super) fn build<'b>(&self, l: &'b [&'b Belief]) -> relations::Build<'b> {
        relations::Build {
            l,
            pose: self.at.pose,
            robot: self.robot_point(),
            heading: self.dest.heading,
            ordinal: None,
            last: None,
        }
    }

    /// Where "past X" is seen from: where the phrase says the robot comes from, else its pose,
    /// else the centre of its area (`--from`, or the map's start). The same order as for the
    /// beyond relation of a proximity phrase.
    pub(super) fn robot_point(&self) -> Option<crate::map::geometry::P2> {
        let far_from = self.at.start.map(|f| self.e.map.areas[f].centroid);
        self.dest
            .origin
            .or(self.at.pose.map(|p| p.point()))
            .or(far_from)
    }

    /// Runs a placing relation on its grounded landmarks and records its step; one that cannot
    /// apply is reported and changes nothing.
    pub(super) fn place(
        &mut self,
        rel: &dyn Spatial,
        c: &Constraint,
        span: Span,
        landmarks: Vec<Node>,
    ) -> Option<Node> {
        let cx = self.cx();
        let ls: Vec<&Belief> = landmarks.iter().map(|l| &l.b).collect();
        let outcome = rel.apply(&cx, &ls);
        let inputs: Vec<usize> = landmarks.iter().map(|l| l.step).collect();
        let chain = self.chain_step(rel.kind(), span, c.rule.clone());
        match outcome {
            Ok(s) => {
                self.keep_points_and_doubt(c.span, s.points, s.doubt);
                let step = self.push(chain, inputs, Some(&s.b), StepInfo::note(s.note));
                Some(Node { b: s.b, step })
            }
            Err(why) => {
                self.ignore(c.span, why.clone());
                let info = StepInfo::note(Some(format!("{why}: ignored")));
                self.push(chain, inputs, None, info);
                None
            }
        }
    }
}
