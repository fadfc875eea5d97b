//! The relations of a constraint: from the parse of one relation rule to its typed
//! [`Relation`], with the rule names the trace shows.

use super::*;

impl Builder<'_> {
    pub(super) fn build_constraint(
        &self,
        span: Span,
        dummies: Vec<Token>,
        tight: f64,
        rel: P,
    ) -> Constraint {
        let kind = rel.as_rule();
        let (phrase, parts, mut lm) = self.relation_parts(rel);
        let (relation, rule) = match kind {
            "proximity" | "end" | "containment" | "exclusion" | "superlative" | "place_side"
            | "order" | "origin" | "before" => {
                self.landmark_relation(kind, &parts, lm.next().expect("landmark"))
            }
            "floor_of" | "wall" | "outside" | "on_place" | "middle" | "passes" | "runs"
            | "connects" | "landmark_frame" => {
                self.place_relation(kind, &parts, lm.map(|l| *l).collect())
            }
            "named" => {
                let key = first_key(&parts);
                let relation = self.vocab.relations.get(&key).copied();
                let rule = format!("relations[{key:?}]");
                let relation = relation.expect("grammar: a K_RELATION phrase is a key");
                let landmarks = lm.map(|l| *l).collect();
                (
                    Relation::Place {
                        relation,
                        landmarks,
                    },
                    rule,
                )
            }
            "across" => {
                // Written first, the corridor crossed: "across the main corridor from X".
                let (crossed, landmark) = match (lm.next(), lm.next()) {
                    (Some(c), Some(l)) => (Some(c), l),
                    (Some(l), None) => (None, l),
                    _ => unreachable!("grammar: across holds a landmark"),
                };
                self.across(&parts, crossed, landmark)
            }
            "adjacency" => {
                let key = phrase_key(parts[0].as_str());
                let rule = format!("adjacency[{key:?}]");
                match (lm.next(), self.vocab.adjacency.get(&key)) {
                    (Some(landmark), Some(&kind)) => (Relation::Adjacency { kind, landmark }, rule),
                    // No place after it: the clause's own noun phrase may be its landmark
                    // (`clause_landmark`); anywhere else it is not understood.
                    (landmark, _) => (
                        Relation::Unknown {
                            landmark,
                            why: Unknown::NoPlace,
                        },
                        rule,
                    ),
                }
            }
            "between" => {
                let key = phrase_key(parts[0].as_str());
                let first = lm.next().expect("landmark");
                // One plural landmark ("between the stairs"): pairs are drawn from it alone. Not
                // a copy of it: nested, copies would double the tree at each "between".
                let second = lm.next();
                (
                    Relation::Between { first, second },
                    format!("between[{key:?}]"),
                )
            }
            "prep_directional" => self.prep_directional(&parts, lm.next().expect("landmark")),
            "directional" => self.directional(&parts, lm.next().expect("landmark")),
            "offset" => self.offset(&parts, lm.next().expect("landmark")),
            "past" => self.past(&parts, lm.map(|l| *l).collect()),
            "travel" => self.travel(&parts),
            "egocentric" => {
                let ego = parts.iter().find(|c| c.as_rule() == "K_EGO");
                let key = ego.map(|c| phrase_key(c.as_str())).unwrap_or_default();
                let angle = self.vocab.egocentric.get(&key).copied().unwrap_or(0.0);
                let distance = parts.iter().find(|c| c.as_rule() == "distance");
                // The robot's frame keeps no spread (FromRobot places one point).
                let (metres, mut rule) = match distance {
                    Some(d) => {
                        let d = self.distance(d);
                        let mut rule = d.rule;
                        // "a bit to your left": what the distance stands for is the rule.
                        if let Some((_, vague)) = d.approximation.filter(|_| d.vague) {
                            rule.push(vague);
                        }
                        (Some(d.metres), rule)
                    }
                    None => (None, Vec::new()),
                };
                rule.push(format!("egocentric[{key:?}]"));
                (Relation::Egocentric { angle, metres }, rule.join(" + "))
            }
            "floor" => self.floor(&parts),
            "dangling" => {
                // Named after the first word class of the relation it begins ("next to" is a
                // proximity phrase, "north of" a direction).
                let class = parts
                    .iter()
                    .flat_map(|p| {
                        std::iter::once(p.clone()).chain(p.clone().into_inner().flatten())
                    })
                    .find_map(|p| crate::classes::by_rule(p.as_rule()))
                    .map_or("relation", |c| c.field);
                let key = phrase_key(&phrase.text);
                (
                    Relation::Unknown {
                        landmark: None,
                        why: Unknown::NoPlace,
                    },
                    format!("{class}[{key:?}]"),
                )
            }
            "unknown" => {
                let key = phrase_key(parts[0].as_str());
                (
                    Relation::Unknown {
                        landmark: lm.next(),
                        why: Unknown::NoRule,
                    },
                    format!("unknown_relations[{key:?}]"),
                )
            }
            _ => {
                // region: same parts as a dir_phrase, with no landmark
                let (dir, _, rule) = self.dir_phrase_parts(parts);
                (
                    Relation::Region {
                        direction: dir,
                        end: false,
                    },
                    rule,
                )
            }
        };
        Constraint {
            span,
            phrase,
            rule,
            relation,
            dummies,
            tight,
            point: false,
        }
    }

    /// A relation's phrase (from its start to the start of its first landmark), its parts other
    /// than landmarks, and its landmarks in order.
    pub(super) fn relation_parts<'i>(
        &self,
        rel: P<'i>,
    ) -> (Token, Vec<P<'i>>, std::vec::IntoIter<Box<Description>>) {
        let rel_span = rel.as_span();
        let mut parts: Vec<P> = rel.into_inner().collect();
        let is_landmark = |c: &P| {
            matches!(
                c.as_rule(),
                "landmark"
                    | "side_landmark"
                    | "framed_landmark"
                    | "crossed"
                    | "way_landmark"
                    | "joined_landmark"
            )
        };
        let landmarks: Vec<Box<Description>> = parts
            .iter()
            .filter(|c| is_landmark(c))
            .map(|c| self.landmark(c.clone()))
            .collect();
        parts.retain(|c| !is_landmark(c));
        // The relation phrase: from the start of the relation to the start of its first landmark.
        let phrase_end = landmarks
            .first()
            .map(|l| l.span.start)
            .unwrap_or_else(|| self.norm.original_end(rel_span.end()));
        let phrase_start = self.norm.original(rel_span.start());
        let phrase_text = parts
            .iter()
            .filter(|c| !matches!(c.as_rule(), "K_AND" | "K_WAY"))
            .map(|c| c.as_str())
            .collect::<Vec<_>>()
            .join(" ");
        // The phrase ends where its landmark starts, less the space between them.
        let phrase_end = phrase_start
            + self
                .input_text(phrase_start, phrase_end.max(phrase_start))
                .trim_end()
                .len();
        let phrase = Token {
            text: phrase_key(&phrase_text),
            span: Span::new(phrase_start, phrase_end),
        };
        (phrase, parts, landmarks.into_iter())
    }

    /// A relation of `kind` to one landmark, named by its first word (or, for `place_side`, its
    /// side word) in the vocabulary class the rule records.
    pub(super) fn landmark_relation(
        &self,
        kind: &str,
        parts: &[P],
        landmark: Box<Description>,
    ) -> (Relation, String) {
        let key = first_key(parts);
        match kind {
            "proximity" => {
                let spread = self.vocab.proximity.get(&key).copied().unwrap_or(1.0);
                (
                    Relation::Proximity {
                        spread,
                        beyond: false,
                        landmark,
                    },
                    format!("proximity[{key:?}]"),
                )
            }
            "end" => {
                let far = self.vocab.ends.get(&key).copied().unwrap_or(false);
                (Relation::End { far, landmark }, format!("ends[{key:?}]"))
            }
            "containment" => (
                Relation::Containment { landmark },
                format!("containment[{key:?}]"),
            ),
            "exclusion" => (
                Relation::Exclusion { landmark },
                format!("negations[{key:?}]"),
            ),
            "superlative" => {
                let extreme = self
                    .vocab
                    .superlatives
                    .get(&key)
                    .copied()
                    .unwrap_or(Extreme::Nearest);
                (
                    Relation::Superlative { extreme, landmark },
                    format!("superlatives[{key:?}]"),
                )
            }
            "place_side" => {
                let key = parts
                    .iter()
                    .find(|c| c.as_rule() == "K_PLACESIDE")
                    .map(|c| phrase_key(c.as_str()))
                    .unwrap_or_default();
                (
                    Relation::Superlative {
                        extreme: Extreme::Nearest,
                        landmark,
                    },
                    format!("place_sides[{key:?}]"),
                )
            }
            "order" => (Relation::Order { landmark }, format!("orders[{key:?}]")),
            "origin" => (Relation::Origin { landmark }, format!("origins[{key:?}]")),
            "before" => (Relation::Before { landmark }, format!("before[{key:?}]")),
            _ => unreachable!("grammar: `{kind}` is not a relation to one landmark"),
        }
    }

    /// A place relation of `kind` ([`Relation::Place`]) to its landmarks: the floor of, a wall,
    /// outside, on, the middle, passing, a side as the landmark faces it.
    pub(super) fn place_relation(
        &self,
        kind: &str,
        parts: &[P],
        landmarks: Vec<Description>,
    ) -> (Relation, String) {
        let key = first_key(parts);
        let (relation, rule) = match kind {
            "floor_of" => {
                let step = self.vocab.level_steps.get(&key).copied().unwrap_or(0);
                (
                    PlaceRelation::Floor { step },
                    format!("level_steps[{key:?}]"),
                )
            }
            "wall" => {
                let angle = parts
                    .iter()
                    .find(|c| c.as_rule() == "K_DIR")
                    .map(|c| self.dir_word(c).angle);
                let words: Vec<String> = parts
                    .iter()
                    .filter(|c| matches!(c.as_rule(), "K_WALLPREP" | "K_WALL" | "K_OUTERWALL"))
                    .map(|c| phrase_key(c.as_str()))
                    .collect();
                (
                    PlaceRelation::Wall { angle },
                    format!("walls[{:?}]", words.join(" ")),
                )
            }
            "outside" => (PlaceRelation::Outside, format!("outside[{key:?}]")),
            "on_place" => (PlaceRelation::On, format!("on_corridor[{key:?}]")),
            "middle" => {
                let class = if parts
                    .first()
                    .is_some_and(|p| p.as_rule() == "K_MIDDLEALONE")
                {
                    "middles_alone"
                } else {
                    "middles"
                };
                (PlaceRelation::Middle, format!("{class}[{key:?}]"))
            }
            "passes" => (PlaceRelation::Passes, format!("passes[{key:?}]")),
            "runs" => (PlaceRelation::Passes, format!("runs[{key:?}] + runs_past")),
            "connects" => (PlaceRelation::Passes, format!("connects[{key:?}]")),
            "landmark_frame" => {
                let angle = self.vocab.landmark_frame.get(&key).copied().unwrap_or(0.0);
                let hint = parts
                    .iter()
                    .find(|c| c.as_rule() == "K_FACING")
                    .map(|c| format!(" + facing_hints[{:?}]", phrase_key(c.as_str())))
                    .unwrap_or_default();
                (
                    PlaceRelation::LandmarkFrame { angle },
                    format!("landmark_frame[{key:?}]{hint}"),
                )
            }
            _ => unreachable!("grammar: `{kind}` is not a place relation"),
        };
        (
            Relation::Place {
                relation,
                landmarks,
            },
            rule,
        )
    }

    /// "across (the corridor) from X": the landmark and, when written, the corridor crossed.
    pub(super) fn across(
        &self,
        parts: &[P],
        crossed: Option<Box<Description>>,
        landmark: Box<Description>,
    ) -> (Relation, String) {
        let key = phrase_key(parts[0].as_str());
        let rule = match parts.get(1) {
            Some(link) if crossed.is_some() => format!(
                "across[{key:?}] + across_links[{:?}]",
                phrase_key(link.as_str())
            ),
            _ => format!("across[{key:?}]"),
        };
        (Relation::Across { landmark, crossed }, rule)
    }

    /// A directional preposition ("above", "behind"): a floor up or down when the rule file
    /// gives it a level step, else a direction outside the landmark.
    pub(super) fn prep_directional(
        &self,
        parts: &[P],
        landmark: Box<Description>,
    ) -> (Relation, String) {
        let key = phrase_key(parts[0].as_str());
        let angle = self
            .vocab
            .directional_prepositions
            .get(&key)
            .copied()
            .unwrap_or(0.0);
        match self.vocab.vertical_prepositions.get(&key) {
            Some(&step) if step != 0 => (
                Relation::Place {
                    relation: PlaceRelation::Vertical { step, angle },
                    landmarks: vec![*landmark],
                },
                format!("vertical_prepositions[{key:?}]"),
            ),
            _ => (
                Relation::Directional {
                    angle,
                    mode: DirMode::Outside,
                    count: None,
                    landmark,
                    end: false,
                    wall: false,
                },
                format!("directional_prepositions[{key:?}]"),
            ),
        }
    }

    /// "(the second) north of X": a direction phrase, its link word and an optional count.
    pub(super) fn directional(
        &self,
        parts: &[P],
        landmark: Box<Description>,
    ) -> (Relation, String) {
        let dp = parts
            .iter()
            .find(|c| c.as_rule() == "dir_phrase")
            .cloned()
            .expect("dir_phrase");
        let (dir, mode, rule) = self.dir_phrase(dp);
        let link = parts
            .iter()
            .find(|c| c.as_rule() == "K_LINK")
            .map(|c| phrase_key(c.as_str()))
            .unwrap_or_default();
        let count_key = parts
            .iter()
            .find(|c| c.as_rule() == "K_COUNT")
            .map(|c| phrase_key(c.as_str()));
        let count = count_key
            .as_ref()
            .and_then(|k| self.vocab.counts.get(k).copied());
        let counted = count_key
            .map(|k| format!("counts[{k:?}] + "))
            .unwrap_or_default();
        (
            Relation::Directional {
                angle: dir.angle,
                mode,
                count,
                landmark,
                end: false,
                wall: false,
            },
            format!("{counted}{rule} + direction_links[{link:?}]"),
        )
    }

    /// "three metres east of X", "a metre in front of X": the distance in metres and the
    /// direction of the phrase (in the landmark's frame after a `landmark_frame` phrase).
    pub(super) fn offset(&self, parts: &[P], landmark: Box<Description>) -> (Relation, String) {
        let d = parts
            .iter()
            .find(|c| c.as_rule() == "distance")
            .map(|d| self.distance(d))
            .unwrap_or_default();
        let (metres, mut rule) = (d.metres, d.rule);
        let spread = match d.approximation {
            Some((spread, approx)) => {
                rule.insert(0, approx);
                spread
            }
            None => 0.0,
        };
        let framed = parts.iter().find(|c| c.as_rule() == "K_LMFRAME");
        let (angle, framed) = match framed {
            Some(k) => {
                let key = phrase_key(k.as_str());
                rule.push(format!("landmark_frame[{key:?}]"));
                let angle = self.vocab.landmark_frame.get(&key).copied().unwrap_or(0.0);
                (angle, true)
            }
            None => {
                let dp = parts
                    .iter()
                    .find(|c| c.as_rule() == "dir_phrase")
                    .cloned()
                    .expect("grammar: an offset has a direction");
                let (dir, _, dir_rule) = self.dir_phrase(dp);
                rule.push(dir_rule);
                (dir.angle, false)
            }
        };
        let relation = Relation::Offset {
            metres,
            spread,
            angle,
            framed,
            vague: d.vague,
            landmark,
        };
        (relation, rule.join(" + "))
    }

    /// A distance ("three metres", "1.5 m", "about half a metre").
    pub(super) fn distance(&self, d: &P) -> Distance {
        let (mut amount, mut unit) = (0.0, 0.0);
        let mut out = Distance::default();
        for c in d.clone().into_inner() {
            let key = phrase_key(c.as_str());
            match c.as_rule() {
                "decimal" => amount = key.parse().unwrap_or(0.0),
                "K_VAGUE" => {
                    let v = self
                        .vocab
                        .vague_distances
                        .get(&key)
                        .copied()
                        .unwrap_or_default();
                    (amount, unit) = (v.metres, 1.0);
                    out.vague = true;
                    out.approximation = Some((v.spread, format!("vague_distances[{key:?}]")));
                }
                "K_APPROX" => {
                    let spread = self.vocab.approximations.get(&key).copied().unwrap_or(0.0);
                    out.approximation = Some((spread, format!("approximations[{key:?}]")));
                }
                "K_AMOUNT" => {
                    amount = self.vocab.amounts.get(&key).copied().unwrap_or(0.0);
                    out.rule.push(format!("amounts[{key:?}]"));
                }
                "K_UNIT" => {
                    unit = self.vocab.units.get(&key).copied().unwrap_or(0.0);
                    out.rule.push(format!("units[{key:?}]"));
                }
                "and_amount" => {
                    amount += self.vocab.amounts.get(&key).copied().unwrap_or(0.0);
                    out.rule.push(format!("amounts[{key:?}]"));
                }
                _ => {}
            }
        }
        out.metres = amount * unit;
        out
    }

    /// "heading north": a direction of travel, with no landmark.
    pub(super) fn travel(&self, parts: &[P]) -> (Relation, String) {
        let key = phrase_key(parts[0].as_str());
        let dir = parts
            .iter()
            .find(|c| c.as_rule() == "K_DIR")
            .expect("grammar: travel has a direction");
        let direction = self.dir_word(dir);
        let rule = format!("travel[{key:?}] + directions[{:?}]", direction.token.text);
        (Relation::Travel { direction }, rule)
    }

    /// "on the second floor", "upstairs", "on level -1": a level by its label or by a step.
    pub(super) fn floor(&self, parts: &[P]) -> (Relation, String) {
        let mut label = None;
        let mut step = None;
        let mut key = String::new();
        for c in parts {
            match c.as_rule() {
                "K_FLOOR" => {
                    key = phrase_key(c.as_str());
                    label = self.vocab.floors.get(&key).map(|v| LevelRef::from_ron(v));
                }
                "K_LEVELPREFIX" => key = phrase_key(c.as_str()),
                // A hyphen before a digit was kept as a non-breaking one: "-1" again.
                "level_label" => label = Some(LevelRef::Label(c.as_str().replace('\u{2011}', "-"))),
                "K_LEVELSTEP" => {
                    key = phrase_key(c.as_str());
                    step = self.vocab.level_steps.get(&key).copied();
                }
                _ => {}
            }
        }
        (Relation::Level { label, step }, format!("levels[{key:?}]"))
    }

    pub(super) fn dir_phrase(&self, p: P) -> (DirWord, DirMode, String) {
        self.dir_phrase_parts(p.into_inner().collect())
    }

    pub(super) fn dir_phrase_parts(&self, parts: Vec<P>) -> (DirWord, DirMode, String) {
        let mut dir = None;
        let mut mode = DirMode::Outside;
        let mut rule = Vec::new();
        for c in &parts {
            let key = phrase_key(c.as_str());
            match c.as_rule() {
                "K_DIRPREFIX" => {
                    mode = self
                        .vocab
                        .direction_prefixes
                        .get(&key)
                        .copied()
                        .unwrap_or(DirMode::Outside);
                    rule.push(format!("direction_prefixes[{key:?}]"));
                }
                "K_DIR" => {
                    dir = Some(self.dir_word(c));
                    rule.push(format!("directions[{key:?}]"));
                }
                "K_DIRNOUN" => {
                    // A noun ("side", "end") says more about the relation than the preposition.
                    mode = self
                        .vocab
                        .direction_nouns
                        .get(&key)
                        .copied()
                        .unwrap_or(mode);
                    rule.push(format!("direction_nouns[{key:?}]"));
                }
                _ => {}
            }
        }
        let dir = dir.expect("grammar: a direction phrase holds a direction");
        (dir, mode, rule.join(" + "))
    }
}

/// A distance as the parser read it.
#[derive(Default)]
pub(super) struct Distance {
    pub(super) metres: f64,
    /// "about": the spread (a fraction of the distance) and the rule that said so.
    pub(super) approximation: Option<(f64, String)>,
    /// The rules of its number word and unit.
    pub(super) rule: Vec<String>,
    /// Said without a number ("a bit"): `approximation` holds its spread and rule.
    pub(super) vague: bool,
}

/// The phrase key of a relation's first word (empty for a relation without words).
pub(super) fn first_key(parts: &[P]) -> String {
    parts
        .first()
        .map(|p| phrase_key(p.as_str()))
        .unwrap_or_default()
}
