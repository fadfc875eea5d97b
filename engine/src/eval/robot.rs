//! Relations measured from the robot rather than from a landmark on the plan: "on your left"
//! (its pose) and floors ("upstairs", "on level -1", counted from its level).

use beliefnav_grammar::{Constraint, LevelRef};

use super::{Eval, Node, StepInfo};
use crate::belief::Belief;
use crate::relations;
use crate::result::StepKind;

impl Eval<'_> {
    /// "on your left": from the robot's point and heading (relations/egocentric.rs); the frame
    /// is the robot's, so the trace says so.
    pub(super) fn egocentric(&mut self, c: &Constraint) -> Option<Node> {
        let Some(ego) = relations::build(c, &self.cx(), &self.build(&[])) else {
            let why = "where is the robot facing? give its pose (--at X,Y,HEADING)";
            self.ignore(c.span, why.to_string());
            let chain = self.chain_step(StepKind::Directional, c.span, c.rule.clone());
            let info = StepInfo::note(Some(format!("frame: robot; {why}: ignored")));
            self.push(chain, vec![], None, info);
            return None;
        };
        self.place(ego.rel.as_ref(), c, c.span, vec![])
    }

    /// "on level -1", "on the ground floor", "upstairs": the areas on that level, uniformly.
    pub(super) fn level(
        &mut self,
        c: &Constraint,
        label: Option<&LevelRef>,
        step: Option<i64>,
    ) -> Option<Node> {
        let map = &self.e.map;
        let levels = crate::map::levels(map);
        let target = match (label, step) {
            (Some(LevelRef::Top), _) => levels.last().map(|l| l.1.clone()),
            (Some(LevelRef::Bottom), _) => levels.first().map(|l| l.1.clone()),
            (Some(LevelRef::Label(l)), _) => levels
                .iter()
                .find(|x| &x.1 == l || crate::map::level_short(&x.1) == l)
                .map(|x| x.1.clone()),
            (None, Some(k)) => {
                let here = self.at.start.and_then(|f| map.areas[f].level.clone());
                let at = here.and_then(|h| levels.iter().position(|x| x.1 == h));
                at.and_then(|i| usize::try_from(i as i64 + k).ok())
                    .and_then(|i| levels.get(i))
                    .map(|x| x.1.clone())
            }
            (None, None) => None,
        };
        let chain = self.chain_step(StepKind::Level, c.span, c.rule.clone());
        let Some(target) = target else {
            let known: Vec<String> = levels.iter().map(|l| format!("`{}`", l.1)).collect();
            let why = if known.is_empty() {
                "this map has no levels".to_string()
            } else if step.is_some() && self.at.start.is_none() {
                "which level is the robot on? give --from".to_string()
            } else {
                format!("no such level; the map has {}", known.join(", "))
            };
            self.ignore(c.span, why.clone());
            let info = StepInfo::note(Some(format!("{why}: ignored")));
            self.push(chain, vec![], None, info);
            return None;
        };
        let w: Vec<f64> = map
            .areas
            .iter()
            .map(|a| f64::from(u8::from(crate::map::on_level(a, &target))))
            .collect();
        let b = Belief::from_weights(w)?;
        let n = b.w.iter().filter(|&&x| x > 0.0).count();
        let info = StepInfo::note(Some(format!("the {n} areas on level `{target}`")));
        let step = self.push(chain, vec![], Some(&b), info);
        Some(Node { b, step })
    }
}

impl Eval<'_> {
    /// "coming from the west wing": grounds the place the robot comes from and keeps the centre
    /// of its strong support as the robot's position for this phrase (`None`, reported, when it
    /// names nothing).
    pub(super) fn origin(
        &mut self,
        c: &Constraint,
        landmark: &beliefnav_grammar::Description,
    ) -> Option<crate::map::geometry::P2> {
        let node = self.description(landmark, None, true).0;
        let Some(n) = node.filter(|n| n.b.informative) else {
            let reason = "the place the robot comes from matched nothing on the map".to_string();
            self.ignore(c.span, reason.clone());
            let chain = self.chain_step(StepKind::Ignored, c.phrase.span, c.rule.clone());
            let info = StepInfo::note(Some(format!("{reason}: ignored")));
            self.push(chain, vec![], None, info);
            return None;
        };
        let max_support = self.e.rules.file.updates.max_support;
        let at = relations::support_centre(&self.e.map, max_support, &n.b)?;
        let chain = self.chain_step(StepKind::Dummy, c.phrase.span, c.rule.clone());
        let note = format!(
            "frame: robot; it comes from ({:.1}, {:.1}): \"before\", \"past\" and \"the far end\" are measured from there",
            at.x, at.y
        );
        self.push(chain, vec![n.step], None, StepInfo::note(Some(note)));
        Some(at)
    }
}
