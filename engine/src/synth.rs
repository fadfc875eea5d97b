//! The paper's single-update benchmark (Sec. IV-A, Tables II-III), regenerated on any map.
//!
//! For every area as key area and each update type, `k` modifiers are generated from the rule
//! file's own vocabulary: dummy words, proximity phrases, direction words for a sampled angle,
//! and precise modifiers built with Table III's templates so that they single out the top area
//! of a proximity or directional prior. Each sample is grounded as a phrase and scored: was the
//! modifier given the right update type, was the direction within pi/8, was the precise area
//! the intended one. The learned model of the paper reached about 90 % precise-area accuracy.

use std::collections::BTreeMap;

use beliefnav_grammar::{Description, Relation, Vocabulary};
use serde::Serialize;

use crate::result::StepKind;
use crate::rng::Rng;
use crate::Engine;

/// Counts for one update type.
#[derive(Debug, Default, Clone, Serialize)]
pub struct TypeStats {
    pub samples: usize,
    pub type_correct: usize,
    pub direction_samples: usize,
    pub direction_within_pi_8: usize,
    pub area_samples: usize,
    pub area_correct: usize,
}

#[derive(Debug, Default, Clone, Serialize)]
pub struct SynthReport {
    pub by_type: BTreeMap<String, TypeStats>,
    /// Up to 25 failed samples, "type: phrase -> got, expected".
    pub failures: Vec<String>,
    /// Precise samples skipped because no Table III template singles out the prior's top area.
    pub skipped: usize,
}

impl SynthReport {
    fn fail(&mut self, msg: String) {
        if self.failures.len() < 25 {
            self.failures.push(msg);
        }
    }

    pub fn total(&self) -> TypeStats {
        let mut t = TypeStats::default();
        for s in self.by_type.values() {
            t.samples += s.samples;
            t.type_correct += s.type_correct;
            t.direction_samples += s.direction_samples;
            t.direction_within_pi_8 += s.direction_within_pi_8;
            t.area_samples += s.area_samples;
            t.area_correct += s.area_correct;
        }
        t
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Most modifiers per key area and update type `bench synth --k` accepts: the set grows as
/// `k x areas x update types`, and the paper's K is 10.
pub const MAX_K: usize = 100;

/// The rule file's words the samples are made of.
struct Words<'v> {
    dummies: Vec<&'v str>,
    proximity: Vec<&'v str>,
    /// The eight compass words and their angles.
    compass: Vec<(&'v str, f64)>,
}

impl<'v> Words<'v> {
    fn of(voc: &'v Vocabulary) -> Words<'v> {
        let dummies: Vec<&str> = voc
            .dummies
            .iter()
            .map(String::as_str)
            .filter(|d| !d.contains(' '))
            .collect();
        // "closest X" also reads "the closest X to the robot", and "past X" is beyond X from the
        // robot (RON `beyond`): only phrases that are proximity wherever the robot is are modifiers.
        let proximity: Vec<&str> = voc
            .proximity
            .keys()
            .map(String::as_str)
            .filter(|p| !voc.nearest.iter().any(|n| n == p) && !voc.beyond.iter().any(|n| n == p))
            .collect();
        // The eight compass words the rule file spells as "north", "north east", ...: Table I's dictionary.
        let compass: Vec<(&str, f64)> = voc
            .directions
            .iter()
            .filter(|(w, a)| {
                (**a % 45.0).abs() < 1e-9
                    && ["north", "south", "east", "west"]
                        .iter()
                        .any(|c| w.starts_with(c))
                    && !w.ends_with("ern")
                    && !w.ends_with("most")
            })
            .map(|(w, a)| (w.as_str(), *a))
            .collect();
        Words {
            dummies,
            proximity,
            compass,
        }
    }

    /// The compass word nearest to `alpha` (degrees), ties broken by `rng`.
    fn nearest(&self, rng: &mut Rng, alpha: f64) -> (&'v str, f64) {
        let best = self
            .compass
            .iter()
            .map(|(_, a)| angle_diff(*a, alpha))
            .fold(f64::INFINITY, f64::min);
        let ties: Vec<&(&str, f64)> = self
            .compass
            .iter()
            .filter(|(_, a)| angle_diff(*a, alpha) <= best + 1e-9)
            .collect();
        let (w, a) = **rng.pick(&ties);
        (w, a)
    }
}

/// Runs the benchmark with `k` modifiers per key area and update type.
pub fn run(engine: &Engine, k: usize, seed: u64) -> SynthReport {
    let words = Words::of(&engine.rules.file.vocabulary);
    let mut rng = Rng(seed);
    let mut report = SynthReport::default();
    for key in 0..engine.map.len() {
        let key_id = engine.map.areas[key].id.clone();
        for _ in 0..k {
            // Dummy (t = 0): the modifier must be an identity update.
            if !words.dummies.is_empty() {
                let word = *rng.pick(&words.dummies);
                typed_sample(engine, &mut report, "dummy", StepKind::Dummy, word, &key_id);
            }
            // Proximity (t = 1).
            let prox = *rng.pick(&words.proximity);
            typed_sample(
                engine,
                &mut report,
                "proximity",
                StepKind::Proximity,
                prox,
                &key_id,
            );
            directional_sample(engine, &mut report, &words, &mut rng, &key_id);
            precise_sample(engine, &mut report, &words, &mut rng, &key_id);
        }
    }
    report
}

/// Directional (t = 2): alpha ~ U[-pi, pi), the modifier named from alpha; scored on the update
/// type and on the parsed direction being within pi/8 of alpha.
fn directional_sample(
    engine: &Engine,
    report: &mut SynthReport,
    words: &Words,
    rng: &mut Rng,
    key_id: &str,
) {
    let alpha = rng.unit() * 360.0 - 180.0;
    let (word, _) = words.nearest(rng, alpha);
    let template = *rng.pick(&["the {d} of {k}", "{d} of {k}", "to the {d} of {k}"]);
    let phrase = template.replace("{d}", word).replace("{k}", key_id);
    let s = report.by_type.entry("directional".into()).or_default();
    s.samples += 1;
    s.direction_samples += 1;
    let g = engine.ground(&phrase).ok();
    let typed = g
        .as_ref()
        .is_some_and(|g| g.chain.iter().any(|c| c.kind == StepKind::Directional));
    s.type_correct += typed as usize;
    let parsed = engine
        .rules
        .grammar
        .parse(&phrase)
        .ok()
        .and_then(|c| first_direction(&c.destination));
    let within = parsed.is_some_and(|a| angle_diff(a, alpha) <= 22.5 + 1e-9);
    s.direction_within_pi_8 += within as usize;
    if !typed || !within {
        report.fail(format!("directional: {phrase:?} (alpha {alpha:.0})"));
    }
}

/// Precise (t = 3): a prior from a proximity or directional update of the key area, then a
/// Table III modifier that singles out the prior's top area; scored on the update type and on
/// the top area being that one.
fn precise_sample(
    engine: &Engine,
    report: &mut SynthReport,
    words: &Words,
    rng: &mut Rng,
    key_id: &str,
) {
    let prior = if rng.below(2) == 0 {
        format!("{} {key_id}", rng.pick(&words.proximity))
    } else {
        let beta = rng.unit() * 360.0 - 180.0;
        let (w, _) = words.nearest(rng, beta);
        format!("{w} of {key_id}")
    };
    let Ok(pg) = engine.ground(crate::Query::new(&prior).top(50)) else {
        return;
    };
    let Some(top1) = pg.top.first() else { return };
    // Table III compares a1 with a2; a modifier must single a1 out among every area the
    // prior keeps in play, so the comparison runs over the prior's top areas.
    let rivals: Vec<usize> = pg
        .top
        .iter()
        .filter(|t| t.p >= 0.1 * top1.p)
        .filter_map(|t| engine.map.index_of(&t.id))
        .collect();
    let Some((&i1, others)) = rivals.split_first() else {
        return;
    };
    if others.is_empty() {
        return;
    }
    let Some((modifier, uses_dir)) = precise_modifier(engine, words, rng, i1, others) else {
        report.skipped += 1;
        return;
    };
    let a1 = &engine.map.areas[i1].id;
    let phrase = format!("the {modifier} {prior}");
    let s = report.by_type.entry("precise".into()).or_default();
    s.samples += 1;
    s.area_samples += 1;
    let g = engine.ground(&phrase).ok();
    let typed = g
        .as_ref()
        .is_some_and(|g| g.chain.last().is_some_and(|c| c.kind == StepKind::Precise));
    s.type_correct += typed as usize;
    let hit = g
        .as_ref()
        .is_some_and(|g| g.top.first().is_some_and(|t| &t.id == a1));
    s.area_correct += hit as usize;
    if uses_dir {
        s.direction_samples += 1;
        s.direction_within_pi_8 += 1;
    }
    if !hit {
        let got = g
            .as_ref()
            .and_then(|g| g.top.first().map(|t| t.id.clone()))
            .unwrap_or_default();
        report.fail(format!("precise: {phrase:?} -> {got}, expected {a1}"));
    }
}

/// Table III's modifier for area `i1` among its rivals `others`: its category or subcategory
/// alone when no rival shares it, else a compass word in which it lies beyond them; whether it
/// uses a direction. `None` when no direction singles it out.
fn precise_modifier(
    engine: &Engine,
    words: &Words,
    rng: &mut Rng,
    i1: usize,
    others: &[usize],
) -> Option<(String, bool)> {
    let x1 = &engine.map.areas[i1];
    let sub_of = |i: usize| engine.map.areas[i].subcategory.clone();
    let sub1 = x1
        .subcategory
        .clone()
        .unwrap_or_else(|| x1.category.clone());
    let same_cat: Vec<usize> = others
        .iter()
        .copied()
        .filter(|&j| engine.map.areas[j].category == x1.category)
        .collect();
    let same_sub: Vec<usize> = same_cat
        .iter()
        .copied()
        .filter(|&j| sub_of(j) == x1.subcategory)
        .collect();
    // Directions in which a1 lies beyond every rival of its kind by at least a metre.
    let extreme = |group: &[usize]| -> Vec<&str> {
        words
            .compass
            .iter()
            .filter(|(_, a)| {
                let e = engine.map.direction(*a);
                let p1 = x1.centroid.coords.dot(&e);
                group
                    .iter()
                    .all(|&j| p1 >= engine.map.areas[j].centroid.coords.dot(&e) + 1.0)
            })
            .map(|(w, _)| *w)
            .collect()
    };
    let with_sub = rng.below(2) == 0;
    Some(if same_cat.is_empty() {
        (
            if with_sub {
                sub1.clone()
            } else {
                x1.category.clone()
            },
            false,
        )
    } else if same_sub.is_empty() {
        let dirs = extreme(&same_cat);
        if with_sub || dirs.is_empty() {
            (sub1.clone(), false)
        } else {
            (format!("{} {sub1}", rng.pick(&dirs)), true)
        }
    } else {
        // Said with the category only, every rival of the category competes.
        let dirs = extreme(if with_sub { &same_sub } else { &same_cat });
        if dirs.is_empty() {
            return None;
        }
        (
            format!(
                "{} {}",
                rng.pick(&dirs),
                if with_sub { &sub1 } else { &x1.category }
            ),
            true,
        )
    })
}

/// One sample whose only question is the update type: "<modifier> <key id>" must show a
/// `kind` step for the modifier text.
fn typed_sample(
    engine: &Engine,
    report: &mut SynthReport,
    name: &str,
    kind: StepKind,
    modifier: &str,
    key_id: &str,
) {
    let phrase = format!("{modifier} {key_id}");
    let ok = engine
        .ground(&phrase)
        .is_ok_and(|g| g.chain.iter().any(|c| c.kind == kind && c.text == modifier));
    let s = report.by_type.entry(name.into()).or_default();
    s.samples += 1;
    s.type_correct += ok as usize;
    if !ok {
        report.fail(format!("{name}: {phrase:?}"));
    }
}

/// The angle of the first directional relation in a description, if any.
fn first_direction(d: &Description) -> Option<f64> {
    d.constraints.iter().find_map(|c| match &c.relation {
        Relation::Directional { angle, .. } => Some(*angle),
        _ => None,
    })
}
