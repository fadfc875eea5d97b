//! The RON rule loader on arbitrary text, and the rule check on the same text.
#![no_main]

use beliefnav_engine::rules::Rules;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    if let Ok(rules) = Rules::from_str(text, "fuzz.ron") {
        // A file that loads is a file that parses phrases.
        let _ = rules.grammar.parse("the kitchen");
    }
});
