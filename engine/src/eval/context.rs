//! The evaluator's honesty checks and the references a phrase makes to its context: a side that
//! contradicts the head ("the lab west of the lobby"), "the other one" (the area in play) and
//! the end an ordinal counts from ("the last room at the east end").

use beliefnav_grammar::{Description, NounPhrase, Relation, Span, Token};

use super::{Eval, Node, StepInfo};
use crate::belief::Belief;
use crate::relations;
use crate::result::StepKind;

impl Eval<'_> {
    /// A constraint with a hard edge that no area the head names satisfies ("the lab west of the
    /// lobby" where every lab is east of it) is reported, not silently outvoted by the head's
    /// words: the areas the head's words name (adjectives aside) hold less than
    /// `result.contradiction` of the weight the constraint gives its best area. The head's words
    /// are matched once for all of `hard`; its flag marks a level ("on level 1").
    pub(super) fn contradictions(&mut self, head: &NounPhrase, hard: &[(Belief, Span, bool)]) {
        if hard.is_empty() || head.words.is_empty() {
            return;
        }
        let bare = NounPhrase {
            span: head.span,
            words: head.words.clone(),
            ..NounPhrase::default()
        };
        let Some(named) = self.precise(&bare, &[], None, false) else {
            return;
        };
        if named.b.max() <= 0.0 {
            return;
        }
        let what = bare
            .words
            .iter()
            .map(|t| t.text.as_str())
            .collect::<Vec<_>>()
            .join(" ");
        for (constraint, said, level) in hard {
            let top = constraint.max();
            if top <= 0.0 {
                continue;
            }
            let fit = (0..constraint.w.len())
                // Every area the words name at all: a weaker match is still one ("open area"
                // for the lobby as well as for the open workspaces).
                .filter(|&j| named.b.w[j] > 0.0)
                .map(|j| constraint.w[j] / top)
                .fold(0.0, f64::max);
            if fit < self.e.rules.file.result.contradiction {
                let reason = if *level {
                    format!("contradicted: no `{what}` is on that level")
                } else {
                    format!(
                        "contradicted: no `{what}` lies there (the best holds {:.1} % of the weight of the area that fits it best)",
                        fit * 100.0
                    )
                };
                self.ignore(*said, reason);
                self.rec.contradicted.push((*said, what.clone()));
            }
        }
    }

    /// "the other phone room": the area in play (the last answer, else the robot's area) is
    /// excluded when it is one of the candidates; with none among them, "other" is reported.
    pub(super) fn other(&mut self, tok: &Token, n: Node) -> Node {
        let rule = format!("others[{:?}]", tok.text);
        let cands = self.cx().candidates(&n.b);
        let played = [self.at.in_play, self.at.start]
            .into_iter()
            .flatten()
            .find(|a| cands.contains(a));
        if played.is_none() && self.dest.excludes {
            // "the other phone booth, not the one by whitney": the phrase says which one is
            // the first; its exclusion does the work.
            let chain = self.chain_step(StepKind::Dummy, tok.span, rule);
            let note = "the one it is other than is excluded elsewhere in the phrase".to_string();
            self.push(chain, vec![n.step], Some(&n.b), StepInfo::note(Some(note)));
            return n;
        }
        let Some(a) = played else {
            let reason = "other than which? no candidate is in play (the last answer or the robot's area): name the one meant";
            self.ignore(tok.span, reason.into());
            let chain = self.chain_step(StepKind::Exclusion, tok.span, rule);
            self.push(
                chain,
                vec![n.step],
                None,
                StepInfo::note(Some(format!("{reason}: ignored"))),
            );
            return n;
        };
        let mut w = vec![0.0; self.e.map.len()];
        w[a] = 1.0;
        let l = Belief::from_weights(w).map(|b| Node {
            b,
            step: usize::MAX,
        });
        self.select(
            &relations::Exclusion,
            StepKind::Exclusion,
            tok.span,
            rule,
            n,
            l,
        )
    }

    /// The direction of an end the description names ("at the east end", "at the north end of
    /// the hallway"): where an ordinal with no reference counts from. An end is a region whose
    /// direction noun is one of RON `vocabulary.end_nouns` (the parser marks it).
    pub(super) fn counting_end(&self, d: &Description) -> Option<f64> {
        // "the second room as you go east": counted from the end one starts at; "the last" (and
        // "the next-to-last") from the end one walks to.
        let travel = travel_in(d);
        if let Some(angle) = travel {
            let n = d.head.ordinal.as_ref().map_or(0, |o| o.1);
            return Some(if n > 0 { angle + 180.0 } else { angle });
        }
        d.constraints.iter().find_map(|c| match &c.relation {
            Relation::Region {
                direction,
                end: true,
            } => Some(direction.angle),
            Relation::Directional {
                angle,
                mode: beliefnav_grammar::DirMode::Inside,
                count: None,
                end: true,
                ..
            } => Some(*angle),
            _ => None,
        })
    }
}

/// The direction of travel a description or one of its landmarks names ("the last office on the
/// south corridor going east": written after the landmark, it orders the head's count).
pub(super) fn travel_in(d: &Description) -> Option<f64> {
    d.constraints.iter().find_map(|c| match &c.relation {
        Relation::Travel { direction } => Some(direction.angle),
        r => r.landmarks().into_iter().find_map(travel_in),
    })
}
