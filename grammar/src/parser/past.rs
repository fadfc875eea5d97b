//! "three metres past the kitchen along the north corridor", "just past X down the hallway"
//! (grammar `past`): a point on a way, beyond a landmark. Its own file so that the parser's
//! dispatch stays one line per relation.

use super::{phrase_key, Builder, Description, PlaceRelation, Relation, P};

impl Builder<'_> {
    /// The distance (none for "just past X down the hallway"), the `beyond` phrase and the way
    /// word; the landmarks are X, then the way when one is named.
    pub(super) fn past(&self, parts: &[P], landmarks: Vec<Description>) -> (Relation, String) {
        let mut rule = Vec::new();
        let (metres, spread) = match parts.iter().find(|c| c.as_rule() == "distance") {
            Some(d) => {
                let d = self.distance(d);
                let spread = match d.approximation {
                    Some((spread, approx)) => {
                        rule.push(approx);
                        spread
                    }
                    None => 0.0,
                };
                rule.extend(d.rule);
                (Some(d.metres), spread)
            }
            None => (None, 0.0),
        };
        for (class, field) in [("K_BEYOND", "beyond"), ("K_WAY", "past_ways")] {
            if let Some(k) = parts.iter().find(|c| c.as_rule() == class) {
                rule.push(format!("{field}[{:?}]", phrase_key(k.as_str())));
            }
        }
        let relation = Relation::Place {
            relation: PlaceRelation::Past { metres, spread },
            landmarks,
        };
        (relation, rule.join(" + "))
    }
}
