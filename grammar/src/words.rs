//! Word normalisation shared by the rule file's phrases, the query's words and the map's names:
//! lower case, apostrophes dropped, a plural "s" dropped, ids with digits kept whole. The parser
//! uses it to resolve RON meanings ("is this head a `whole_map` phrase?"), the engine to build
//! its term index (`text.rs` re-exports it), so both sides meet on the same words.

/// Normalises one word: lower case, no apostrophes, no plural "s" (numbers kept verbatim).
pub fn normalize_word(w: &str) -> String {
    let mut s: String = w
        .to_lowercase()
        .chars()
        .filter(|c| !matches!(c, '\'' | '\u{2019}'))
        .map(|c| if c == '\u{2011}' { '-' } else { c })
        .collect();
    let has_digit = s.chars().any(|c| c.is_ascii_digit());
    if !has_digit
        && s.chars().count() > 3
        && s.ends_with('s')
        && !s.ends_with("ss")
        && !s.ends_with("us")
        && !s.ends_with("is")
    {
        // "classes", "boxes", "benches", "dishes": the plural adds "es" after a hissing end;
        // "niches" and "caches" keep theirs (the singular ends in "e" there).
        let es = [
            "sses", "xes", "shes", "tches", "nches", "rches", "oaches", "eaches", "uches",
        ];
        if es.iter().any(|e| s.ends_with(e)) {
            s.truncate(s.len() - 2);
        } else {
            s.pop();
        }
    }
    s
}

/// Splits free text (a name, an alias, a subcategory) into normalised words.
/// A hyphen splits words ("north-east") except inside ids with digits ("c-n-1", "B3-2-117").
pub fn words(text: &str) -> Vec<String> {
    text.split(|c: char| {
        c.is_whitespace() || matches!(c, '/' | ',' | ';' | '(' | ')' | '"' | '_' | ':')
    })
    .flat_map(|piece| {
        let keep = piece.chars().any(|c| c.is_ascii_digit());
        piece
            // A hyphen the parser kept inside a compound ("cut-through": non-breaking) splits
            // here too: the place's words are "cut" and "through".
            .split(move |c: char| !keep && (c == '-' || c == '\u{2011}'))
            .collect::<Vec<_>>()
    })
    .map(|w| w.trim_matches(|c: char| matches!(c, '.' | '\'' | '-' | '#')))
    .filter(|w| !w.is_empty())
    .map(normalize_word)
    .collect()
}

#[cfg(test)]
mod tests {
    use super::normalize_word as n;

    #[test]
    fn plurals_meet_their_singular() {
        for (plural, one) in [
            ("rooms", "room"),
            ("classes", "class"),
            ("boxes", "box"),
            ("benches", "bench"),
            ("dishes", "dish"),
            ("switches", "switch"),
            ("couches", "couch"),
            ("niches", "niche"),
            ("caches", "cache"),
            ("Men's", "men"),
        ] {
            assert_eq!(n(plural), n(one), "{plural} / {one}");
        }
        // Not plurals: kept as written.
        for w in ["glass", "campus", "analysis", "b3-117s"] {
            assert_eq!(n(w), w.to_lowercase());
        }
    }
}
