//! Errors raised while reading or validating a map, as miette diagnostics pointing into the file.

use miette::{Diagnostic, NamedSource, SourceSpan};
use thiserror::Error;

/// Anything that stops a map from loading.
#[derive(Debug, Error, Diagnostic)]
pub enum MapError {
    #[error("cannot read map `{path}`: {source}")]
    #[diagnostic(code(beliefnav::map::io), help("check the path given to --map"))]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },

    #[error("map `{path}` is not valid {format}: {message}")]
    #[diagnostic(code(beliefnav::map::syntax))]
    Syntax {
        path: String,
        format: &'static str,
        message: String,
        #[source_code]
        src: NamedSource<String>,
        #[label("here")]
        span: Option<SourceSpan>,
        #[help]
        help: Option<String>,
    },

    #[error("unsupported map format `{path}`")]
    #[diagnostic(
        code(beliefnav::map::format),
        help("use a `.ron` map, a `.geojson`/`.json` FeatureCollection, an `.osm` file, or an IMDF folder")
    )]
    Format { path: String },

    #[error("invalid map: {message}")]
    #[diagnostic(code(beliefnav::map::invalid))]
    Invalid {
        message: String,
        #[help]
        help: Option<String>,
    },
}

impl MapError {
    /// Shorthand for a semantic problem with an optional fix suggestion.
    pub fn invalid(message: impl Into<String>, help: Option<String>) -> Self {
        MapError::Invalid {
            message: message.into(),
            help,
        }
    }
}
