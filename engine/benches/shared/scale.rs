//! Rule files with more phrases: the vocabulary-scaling bench (`load/rules-compile-10x`) and
//! the limit tests (engine/tests/it/limits.rs) put phrases into rules/default.ron's text.
#![allow(dead_code)]

/// `text` with `extra` phrases put first in the list or map of `vocabulary.field`; a map entry
/// copies the value of the field's first entry.
pub fn with_phrases(text: &str, field: &str, extra: &[String]) -> String {
    let key = format!("\n        {field}: ");
    let at = text
        .find(&key)
        .unwrap_or_else(|| panic!("`{field}` is in the rule file"))
        + key.len();
    let open = text[at..].chars().next().expect("a value");
    let body = &text[at + 1..];
    let entries: Vec<String> = match open {
        '[' => extra.iter().map(|p| format!("{p:?}, ")).collect(),
        '{' => {
            // `"key": value,`: the value runs up to the next comma or brace.
            // A struct value (`(metres: 1.5, spread: 0.5)`) runs to its closing parenthesis.
            let colon = body.find(':').expect("a map entry");
            let rest = body[colon + 1..].trim_start();
            let value = match rest.strip_prefix('(') {
                Some(inner) => format!("({}", &inner[..=inner.find(')').expect("a struct value")]),
                None => rest
                    .split([',', '}'])
                    .next()
                    .expect("a value")
                    .trim()
                    .to_string(),
            };
            extra.iter().map(|p| format!("{p:?}: {value}, ")).collect()
        }
        other => panic!("`{field}` opens with `{other}`"),
    };
    format!("{}{}{}", &text[..at + 1], entries.concat(), body)
}

/// rules/default.ron's `text` with `factor` times the phrases of every class (each phrase
/// again with ` zq1` ... appended, so new phrases share their first words with real ones) and
/// limits raised to let them in.
pub fn scaled(text: &str, vocab: &beliefnav_grammar::Vocabulary, factor: usize) -> String {
    let mut out = text.to_string();
    for class in beliefnav_grammar::CLASSES {
        let phrases = (class.phrases)(vocab);
        let extra: Vec<String> = (1..factor)
            .flat_map(|k| phrases.iter().map(move |p| format!("{p} zq{k}")))
            .collect();
        if !extra.is_empty() {
            out = with_phrases(&out, class.field, &extra);
        }
    }
    out.replacen(
        "\n    map: (",
        "\n    limits: (max_vocabulary_phrases: 100000, max_class_phrases: 10000),\n    map: (",
        1,
    )
}
