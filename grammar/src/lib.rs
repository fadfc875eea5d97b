//! The destination-phrase grammar of beliefnav.
//!
//! A static pest file gives the structure of a destination ("the meeting room near the north
//! exit": a head, a relation, a landmark); the vocabulary of every slot comes from the RON rule
//! file and is compiled into the grammar at load time ([`Grammar::compile`]), so authoring a new
//! phrase means editing RON, never recompiling. The result is a [`Command`] tree with byte spans.

// Errors carry the user's text so miette can point into it; they are built once per failed
// load or parse, never on a hot path, so their size does not matter.
#![allow(clippy::result_large_err)]

pub mod ast;
pub mod error;
mod normalize;
mod parser;
pub mod vocabulary;

pub use ast::*;
pub use error::{GrammarError, ParseError};
pub use parser::{Grammar, STRUCTURE};
pub use vocabulary::{phrase_key, Vocabulary};
