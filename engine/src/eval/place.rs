//! The evaluator's dispatch of [`Relation::Place`](beliefnav_grammar::Relation::Place): grounds
//! its landmarks, builds the relation of `engine/src/relations/` the phrase names, and records
//! its step. Adding such a relation touches the RON file, the grammar, its own file and one arm
//! here.

use beliefnav_grammar::{Constraint, Description, PlaceRelation, Span};

use super::{Eval, Node, StepInfo};
use crate::belief::Belief;
use crate::relations::{self, Outcome, Placer};
use crate::result::StepKind;

impl Eval<'_> {
    /// A [`Relation::Place`](beliefnav_grammar::Relation::Place) constraint; constraints its
    /// landmarks hand back are returned with it, as [`Eval::relation`] does.
    pub(super) fn placed<'d>(
        &mut self,
        c: &'d Constraint,
        relation: &PlaceRelation,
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
        let (rel, kind): (Box<dyn Placer>, StepKind) = match *relation {
            PlaceRelation::LandmarkFrame { angle } => (
                Box::new(relations::LandmarkFrame {
                    angle,
                    tight: c.tight,
                    pose: self.pose,
                }),
                StepKind::Directional,
            ),
            PlaceRelation::Vertical { step, angle } => (
                Box::new(relations::Vertical {
                    step,
                    angle,
                    tight: c.tight,
                }),
                StepKind::Directional,
            ),
            PlaceRelation::Wall { angle } => (
                Box::new(relations::Wall {
                    angle,
                    tight: c.tight,
                }),
                StepKind::Directional,
            ),
            PlaceRelation::Outside => (Box::new(relations::Outside), StepKind::Proximity),
            PlaceRelation::Passes => (
                Box::new(relations::Passes { tight: c.tight }),
                StepKind::Proximity,
            ),
        };
        (
            self.place(rel.as_ref(), kind, c, c.phrase.span, nodes),
            floated,
        )
    }

    /// Runs a placing relation on its grounded landmarks and records its step; one that cannot
    /// apply is reported and changes nothing.
    pub(super) fn place(
        &mut self,
        rel: &dyn Placer,
        kind: StepKind,
        c: &Constraint,
        span: Span,
        landmarks: Vec<Node>,
    ) -> Option<Node> {
        let cx = self.cx();
        let ls: Vec<&Belief> = landmarks.iter().map(|l| &l.b).collect();
        let outcome = rel.place(&cx, &ls);
        let inputs: Vec<usize> = landmarks.iter().map(|l| l.step).collect();
        let chain = self.chain_step(kind, span, c.rule.clone());
        match outcome {
            Outcome::Applied(b, note) => {
                let step = self.push(chain, inputs, Some(&b), StepInfo::note(Some(note)));
                Some(Node { b, step })
            }
            Outcome::Ignored(why) => {
                self.ignore(c.span, format!("{}: {why}", rel.name()));
                let info = StepInfo::note(Some(format!("{why}: ignored")));
                self.push(chain, inputs, None, info);
                None
            }
        }
    }
}
