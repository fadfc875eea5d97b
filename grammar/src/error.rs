//! Grammar errors: a bad vocabulary (at load time) or a phrase that cannot be parsed.

use miette::{Diagnostic, NamedSource, SourceSpan};
use thiserror::Error;

/// The vocabulary could not be turned into a grammar.
#[derive(Debug, Error, Diagnostic)]
pub enum GrammarError {
    #[error("phrase `{phrase}` in `vocabulary.{field}` is not usable: {reason}")]
    #[diagnostic(
        code(beliefnav::rules::phrase),
        help("phrases are words separated by spaces: letters, digits, apostrophes and dots")
    )]
    BadPhrase {
        field: &'static str,
        phrase: String,
        reason: String,
    },

    #[error("the composed grammar does not compile: {0}")]
    #[diagnostic(
        code(beliefnav::grammar::compile),
        help("this is a bug in grammar/src/phrase.pest or in the vocabulary translation; please report it")
    )]
    Compile(String),
}

/// A phrase that the grammar rejects, pointing at the place.
#[derive(Debug, Error, Diagnostic)]
#[error("{message}")]
#[diagnostic(code(beliefnav::parse))]
pub struct ParseError {
    pub message: String,
    #[source_code]
    pub src: NamedSource<String>,
    #[label("{label}")]
    pub span: SourceSpan,
    pub label: String,
    #[help]
    pub help: Option<String>,
}
