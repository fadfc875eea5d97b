//! Upper bounds on input, so that a hostile or broken file gets a clear error instead of
//! exhausting memory or time. Map bounds are `map.max_*` in the rule file
//! ([`crate::rules::MapParams`]); vocabulary bounds are the rule file's `limits` section
//! ([`crate::rules::Limits`]); the size of the rule file itself is bounded by
//! [`DEFAULT_MAX_FILE_BYTES`] unless the caller says otherwise ([`crate::rules::Rules::load_limited`]).

use std::path::Path;

/// Largest file read by default (256 MiB): a 100,000-area campus in RON is about 60 MiB.
pub const DEFAULT_MAX_FILE_BYTES: u64 = 256 << 20;

/// A limit that was exceeded: what, and which setting raises it.
#[derive(Debug, Clone, thiserror::Error, miette::Diagnostic)]
#[error("{message}")]
#[diagnostic(code(beliefnav::limit))]
pub struct LimitError {
    pub message: String,
    #[help]
    pub help: Option<String>,
}

/// Refuses, before reading it, a file larger than `max` bytes, and anything that is neither a
/// file nor a folder (a FIFO or `/dev/zero` would be read forever). `what` names the file's
/// role ("map", "rule file"), `knob` the setting that raises the limit. A path that cannot be
/// inspected passes: reading it gives the better error.
pub fn check_file(path: &Path, max: u64, what: &str, knob: &str) -> Result<(), LimitError> {
    let Ok(meta) = std::fs::metadata(path) else {
        return Ok(());
    };
    if meta.is_file() && meta.len() > max {
        return Err(LimitError {
            message: format!(
                "{what} `{}` is {} bytes; at most {max} bytes are accepted",
                path.display(),
                meta.len()
            ),
            help: Some(format!(
                "raise {knob} if the file is meant to be this large"
            )),
        });
    }
    if !meta.is_file() && !meta.is_dir() {
        return Err(LimitError {
            message: format!("{what} `{}` is not a regular file", path.display()),
            help: Some("give the path of a file (copy a stream to a file first)".into()),
        });
    }
    Ok(())
}

/// `text` cut to at most `max` characters, with how much was left out.
pub fn clip(text: &str, max: usize) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(max) {
        None => text.into(),
        Some((at, _)) => {
            let rest = text[at..].chars().count();
            format!("{}… ({rest} more characters)", &text[..at]).into()
        }
    }
}
