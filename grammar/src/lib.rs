//! The destination-phrase grammar of beliefnav.
//!
//! A static pest file gives the structure of a destination ("the meeting room near the north
//! exit": a head, a relation, a landmark), compiled once when the crate is built; the vocabulary
//! of every slot comes from the RON rule file and is read at load time ([`Grammar::compile`],
//! linear in the phrases), so authoring a new phrase means editing RON, never recompiling. The
//! result is a [`Command`] tree with byte spans.
//!
//! | stage | module | what |
//! |---|---|---|
//! | classes | `classes` | the one table of vocabulary classes and their roles |
//! | normalise | `normalize` | quotes, punctuation; offsets back to the input |
//! | lex | `lexer` | where each class's longest phrase ends, per word |
//! | parse | `vm` | the structure (`phrase.pest`) run over the input and the lattice |
//! | build | `parser` | the [`Command`] tree, typo corrections, errors in user words |
//! | resolve | `resolve` | RON meanings the structure does not give ("past" is beyond, "end" an end), so the engine never reads the vocabulary |

// Errors carry the user's text so miette can point into it; they are built once per failed
// load or parse, never on a hot path, so their size does not matter.
#![allow(clippy::result_large_err)]

pub mod ast;
pub mod classes;
pub mod error;
mod lexer;
mod normalize;
mod parser;
mod resolve;
mod vm;
pub mod vocabulary;
pub mod words;

pub use ast::*;
pub use classes::{Class, Roles, CLASSES};
pub use error::{GrammarError, ParseError};
pub use parser::{Grammar, STRUCTURE};
pub use vocabulary::{phrase_key, VagueDistance, Vocabulary};
