//! The grammar on arbitrary UTF-8, through the public API (the shipped rules).
#![no_main]

use std::sync::OnceLock;

use beliefnav_engine::rules::Rules;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|phrase: &str| {
    static RULES: OnceLock<Rules> = OnceLock::new();
    let rules = RULES.get_or_init(Rules::builtin);
    if let Ok(cmd) = rules.grammar.parse(phrase) {
        assert_eq!(cmd.input, phrase);
        let d = &cmd.destination;
        assert!(d.span.start <= d.span.end && d.span.end <= phrase.len());
        assert!(phrase.is_char_boundary(d.span.start) && phrase.is_char_boundary(d.span.end));
    }
});
