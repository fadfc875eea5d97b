//! Checks of rule-file values that serde accepts but the engine cannot use: angles that are not
//! finite, a kind-matching calibration no cosine or probability can meet (per model too), a level step of 0, a belief floor so high
//! that constraints stop constraining; and keys written twice in one map, which RON reads as the
//! last one without a word.

use std::collections::HashMap;

use miette::NamedSource;

use super::spans::{tokens, Kind};
use super::{Calibration, RuleFile, RulesError, MAX_RANK};

/// The largest `updates.epsilon`: it is the weight an area a constraint rules out keeps,
/// relative to the best; at 0.5 and above a constraint no longer tells its areas apart.
pub const MAX_EPSILON: f64 = 0.5;

impl RuleFile {
    /// The values [`RuleFile::validate`]'s range tables do not cover.
    pub(super) fn validate_values(&self, path: &str) -> Result<(), RulesError> {
        let bad = |name: String, value: String, problem: &str, help: String| RulesError::Value {
            path: path.into(),
            name,
            value: crate::limits::clip(&value, 80).into_owned(),
            problem: problem.into(),
            help,
            src: None,
            span: None,
        };
        let v = &self.vocabulary;
        let angles = [
            ("orientations", &v.orientations),
            ("egocentric", &v.egocentric),
        ];
        for (class, map) in angles {
            for (field, angle) in map {
                if !angle.is_finite() {
                    return Err(bad(
                        format!("vocabulary.{class}[{field:?}]"),
                        angle.to_string(),
                        "is not a finite angle",
                        "give the angle in degrees, e.g. 90.0".into(),
                    ));
                }
            }
        }
        for (field, step) in &v.level_steps {
            if *step == 0 || step.unsigned_abs() > MAX_RANK as u64 {
                return Err(bad(
                    format!("vocabulary.level_steps[{field:?}]"),
                    step.to_string(),
                    "is not a step between levels",
                    format!("give the levels up (1, 2...) or down (-1, -2...) it names, at most {MAX_RANK}"),
                ));
            }
        }
        self.check_calibrations(path)?;
        let eps = self.updates.epsilon;
        if eps > MAX_EPSILON {
            return Err(bad(
                "updates.epsilon".into(),
                eps.to_string(),
                &format!("must be at most {MAX_EPSILON}"),
                "it is what an area a constraint rules out keeps of the best weight; 0.001 is the default".into(),
            ));
        }
        Ok(())
    }
}

impl RuleFile {
    /// The kinds section's calibration and each model's entry: a temperature above 0,
    /// probabilities and margins that are fractions, cosines in [-1, 1] (a floor above 1, or
    /// NaN, silently turns kind matching off).
    fn check_calibrations(&self, path: &str) -> Result<(), RulesError> {
        let k = &self.kinds;
        check_calibration(path, None, &k.calibration(None))?;
        for (model, c) in &k.models {
            check_calibration(path, Some(model), c)?;
        }
        let share = k.runner_up_share;
        if !(share.is_finite() && share > 0.0 && share <= 1.0) {
            return Err(crate::rules::value_error(
                path,
                "kinds.runner_up_share",
                &share,
                "must be above 0 and at most 1",
                "a fraction of the decided kind's probability, such as 0.25; 1 keeps the decided kind alone".into(),
            ));
        }
        Ok(())
    }
}

/// One calibration, of the section (`model` `None`, named `kinds.FIELD`) or of a model's entry
/// (named `kinds.models["MODEL"]`, whose key the error points at).
fn check_calibration(path: &str, model: Option<&str>, c: &Calibration) -> Result<(), RulesError> {
    let fields = [
        ("temperature", c.temperature),
        ("min_probability", c.min_probability),
        ("min_margin", c.min_margin),
        ("min_similarity", c.min_similarity),
        ("ok_probability", c.ok_probability),
        ("ok_similarity", c.ok_similarity),
    ];
    for (field, x) in fields {
        let (problem, help) = match field {
            "temperature" if !(x.is_finite() && x > 0.0) => (
                "must be a positive number",
                "the softmax temperature over cosines; 0.05 is the default",
            ),
            "min_similarity" | "ok_similarity" if !(x.is_finite() && (-1.0..=1.0).contains(&x)) => {
                (
                    "must be a cosine between -1 and 1",
                    "raise it towards 1 to decide kinds (or answer `ok` on them) more rarely",
                )
            }
            "min_probability" | "min_margin" | "ok_probability"
                if !(x.is_finite() && (0.0..=1.0).contains(&x)) =>
            {
                ("must be between 0 and 1", "use a fraction such as 0.5")
            }
            _ => continue,
        };
        let (name, problem) = match model {
            None => (format!("kinds.{field}"), problem.to_string()),
            Some(m) => (
                format!("kinds.models[{m:?}]"),
                format!("`{field}` {problem}"),
            ),
        };
        return Err(RulesError::Value {
            path: path.into(),
            name,
            value: crate::limits::clip(&x.to_string(), 80).into_owned(),
            problem,
            help: help.into(),
            src: None,
            span: None,
        });
    }
    Ok(())
}

/// Refuses a key written twice in one `{...}` map of a RON file: serde keeps the last value
/// without a word, so an edit to the first one would silently change nothing. The error points
/// at the second key and names the line and column of the first.
pub(super) fn duplicate_keys(text: &str, name: &str) -> Result<(), RulesError> {
    struct Frame {
        /// `Some` for a `{...}` map: key -> byte offset of its first occurrence.
        keys: Option<HashMap<String, usize>>,
        expect_key: bool,
        /// The field this bracket is the value of (`orientations`), for the message.
        field: Option<String>,
        last_field: Option<String>,
    }
    let toks = tokens(text);
    let mut stack = vec![Frame {
        keys: None,
        expect_key: false,
        field: None,
        last_field: None,
    }];
    for (i, t) in toks.iter().enumerate() {
        let colon_next = toks
            .get(i + 1)
            .is_some_and(|n| matches!(n.kind, Kind::Punct(':')));
        match &t.kind {
            Kind::Punct(c @ ('{' | '(' | '[')) => {
                let field = stack.last().and_then(|f| f.last_field.clone());
                stack.push(Frame {
                    keys: (*c == '{').then(HashMap::new),
                    expect_key: *c == '{',
                    field,
                    last_field: None,
                });
            }
            Kind::Punct('}' | ')' | ']') if stack.len() > 1 => {
                stack.pop();
            }
            Kind::Punct(',') => {
                if let Some(top) = stack.last_mut() {
                    top.expect_key = top.keys.is_some();
                }
            }
            Kind::Ident(k) if colon_next => {
                if let Some(top) = stack.last_mut() {
                    top.last_field = Some(k.clone());
                    top.expect_key = false;
                }
            }
            Kind::Str(k) | Kind::Num(k) | Kind::Ident(k) => {
                let Some(top) = stack.last_mut() else {
                    continue;
                };
                let (true, Some(keys)) = (top.expect_key && colon_next, top.keys.as_mut()) else {
                    continue;
                };
                top.expect_key = false;
                if let Some(&first) = keys.get(k) {
                    let (line, col) = line_col(text, first);
                    let within = top
                        .field
                        .as_ref()
                        .map(|f| format!(" of `{f}`"))
                        .unwrap_or_default();
                    return Err(RulesError::Syntax {
                        path: name.into(),
                        message: format!(
                            "key `{k}` appears twice in the map{within} (first at {line}:{col}); only the last value would be used"
                        ),
                        src: NamedSource::new(name, text.to_string()),
                        span: (t.start, t.end - t.start).into(),
                        help: Some(format!(
                            "keep one `{k}` entry{within}: delete this one or the one at {line}:{col}"
                        )),
                    });
                }
                keys.insert(k.clone(), t.start);
            }
            _ => {}
        }
    }
    Ok(())
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_twice_in_one_map_is_refused_with_both_places() {
        let text =
            "(vocabulary: (orientations: {\n  \"a\": 1.0,\n  \"b\": 2.0,\n  \"a\": 3.0,\n}))";
        let Err(RulesError::Syntax { message, span, .. }) = duplicate_keys(text, "r.ron") else {
            panic!("a duplicated key loads");
        };
        assert!(
            message.contains("`a` appears twice") && message.contains("2:3"),
            "{message}"
        );
        assert!(message.contains("`orientations`"), "{message}");
        assert_eq!(&text[span.offset()..span.offset() + span.len()], "\"a\"");
    }

    #[test]
    fn the_same_key_in_two_maps_and_repeated_values_are_fine() {
        let text = "(a: {\"x\": 1, \"y\": \"x\"}, b: {\"x\": 2}, c: [\"x\", \"x\"], d: (x: 1))";
        assert!(duplicate_keys(text, "r.ron").is_ok());
    }
}
