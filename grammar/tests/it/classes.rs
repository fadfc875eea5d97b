//! The class table, the grammar's structure and the vocabulary's fields agree: every `K_*`
//! terminal of `phrase.pest` is one class of the table, every phrase list of [`Vocabulary`] is
//! one class, and no class is named twice.

use crate::common;

use std::collections::BTreeSet;

use beliefnav_grammar::{Roles, Vocabulary, CLASSES, STRUCTURE};
use serde::de::{self, Deserialize, Visitor};

/// The `K_*` names the structure uses (comments left out).
fn structure_terminals() -> BTreeSet<String> {
    STRUCTURE
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .flat_map(|l| l.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')))
        .filter(|w| w.starts_with("K_"))
        .map(str::to_string)
        .collect()
}

/// The field names serde knows for [`Vocabulary`], taken from its derived `Deserialize`.
fn vocabulary_fields() -> Vec<&'static str> {
    struct Fields;
    #[derive(Debug)]
    struct Got(Vec<&'static str>);
    impl std::fmt::Display for Got {
        fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "{:?}", self.0)
        }
    }
    impl std::error::Error for Got {}
    impl de::Error for Got {
        fn custom<T: std::fmt::Display>(_: T) -> Self {
            Got(vec![])
        }
    }
    impl<'de> de::Deserializer<'de> for Fields {
        type Error = Got;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Got> {
            Err(Got(vec![]))
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Got> {
            Err(Got(fields.to_vec()))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
            option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
            ignored_any
        }
    }
    match Vocabulary::deserialize(Fields) {
        Err(Got(fields)) => fields,
        Ok(_) => unreachable!("nothing to deserialize from"),
    }
}

#[test]
fn every_terminal_of_the_structure_is_one_class() {
    let table: BTreeSet<String> = CLASSES
        .iter()
        .filter_map(|c| c.rule)
        .map(str::to_string)
        .collect();
    assert_eq!(
        structure_terminals(),
        table,
        "phrase.pest's K_* names and the class table's rules differ"
    );
    let rules: Vec<&str> = CLASSES.iter().filter_map(|c| c.rule).collect();
    assert_eq!(rules.len(), table.len(), "a rule is named by two classes");
}

#[test]
fn every_phrase_list_of_the_vocabulary_is_one_class() {
    // The limits are numbers, not phrase lists.
    let lists: BTreeSet<&str> = vocabulary_fields()
        .into_iter()
        .filter(|f| !matches!(*f, "max_phrase_chars" | "max_relations" | "max_parse_calls"))
        .collect();
    assert!(lists.len() > 50, "the fields were read: {lists:?}");
    let table: BTreeSet<&str> = CLASSES.iter().map(|c| c.field).collect();
    assert_eq!(
        lists, table,
        "the vocabulary's lists and the class table differ"
    );
    assert_eq!(
        CLASSES.len(),
        table.len(),
        "a field is named by two classes"
    );
}

/// `        name: ...`: a field of `vocabulary: (...)` in rules/default.ron.
fn is_field_line(line: &str) -> bool {
    line.strip_prefix("        ")
        .and_then(|l| l.split_once(':'))
        .is_some_and(|(name, _)| {
            !name.is_empty() && name.chars().all(|c| c.is_ascii_lowercase() || c == '_')
        })
}

#[test]
fn each_class_reads_its_own_field() {
    // Each class's accessor returns the phrases written under its field: a class whose
    // accessor read another field would be limited, matched and checked as the wrong list.
    let v = common::vocabulary();
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../rules/default.ron"))
            .unwrap();
    for class in CLASSES {
        let phrases = (class.phrases)(&v);
        let at = text
            .find(&format!("\n        {}: ", class.field))
            .unwrap_or_else(|| panic!("`{}` is written in rules/default.ron", class.field));
        let first = phrases
            .first()
            .unwrap_or_else(|| panic!("`{}` has phrases in rules/default.ron", class.field));
        // The field's text: its line and the deeper-indented lines after it.
        let section: Vec<&str> = text[at + 1..]
            .lines()
            .enumerate()
            .take_while(|(i, l)| *i == 0 || !is_field_line(l))
            .map(|(_, l)| l)
            .collect();
        assert!(
            section.concat().contains(&format!("\"{first}\"")),
            "`{first}` of `{}` is not written under `{}`",
            class.field,
            class.field
        );
    }
}

#[test]
fn roles_are_those_the_parser_relies_on() {
    let has = |field: &str, r: Roles| {
        CLASSES
            .iter()
            .find(|c| c.field == field)
            .is_some_and(|c| c.roles.has(r))
    };
    assert!(has("between", Roles::RELATION_START));
    assert!(has("articles", Roles::NP_SLOT));
    assert!(
        !has("articles", Roles::TYPO_TARGET),
        "`a` is no typo of anything"
    );
    assert!(has("proximity", Roles::EXACT));
    assert!(!Roles::NONE.has(Roles::NONE), "no class has the empty role");
}
