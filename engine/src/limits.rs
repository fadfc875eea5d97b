//! Upper bounds on input, so that a hostile or broken file gets a clear error instead of
//! exhausting memory or time. Map bounds are `map.max_*` in the rule file (`MapParams`);
//! vocabulary bounds are the rule file's `limits` section (`rules::Limits`); the size of the
//! rule file itself is bounded by [`DEFAULT_MAX_FILE_BYTES`] unless the caller says otherwise
//! (`Rules::load_limited`).
//!
//! The lowest layer of the lexicon: the rule file's loader (`rules`) reads through it, and it
//! knows nothing of the rule file.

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
        return Err(not_regular(path, what));
    }
    Ok(())
}

/// The error for a FIFO, socket or device given as a file.
pub fn not_regular(path: &Path, what: &str) -> LimitError {
    LimitError {
        message: format!("{what} `{}` is not a regular file", path.display()),
        help: Some("give the path of a file (copy a stream to a file first)".into()),
    }
}

/// Ceiling of [`read_regular`] for readers that have no size setting of their own (their files
/// were measured against one before, by [`check_file`]): only a file growing while it is read
/// reaches it.
pub const HARD_MAX_READ_BYTES: u64 = 4 << 30;

/// Reads a regular file of at most `max` bytes, never blocking and never reading forever.
///
/// The file is opened with `O_NONBLOCK`, since opening a FIFO for reading waits for a writer
/// (a hot reload of a path that became a FIFO would hang for good), and checked on the open
/// handle, so a path swapped for a FIFO or `/dev/zero` after an earlier `metadata` call is
/// still refused. The read stops one byte past `max`: a file that grows meanwhile is refused
/// rather than read to exhaustion.
pub fn read_regular(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::{Error, ErrorKind, Read};
    let mut open = std::fs::OpenOptions::new();
    open.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        open.custom_flags(libc::O_NONBLOCK);
    }
    let file = open.open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("it is {what}; give the path of a regular file"),
        ));
    }
    let too_big = || {
        Error::new(
            ErrorKind::InvalidData,
            format!("it is larger than the limit of {max} bytes"),
        )
    };
    if meta.len() > max {
        return Err(too_big());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(too_big());
    }
    Ok(bytes)
}

/// [`read_regular`] as UTF-8 text.
pub fn read_regular_text(path: &Path, max: u64) -> std::io::Result<String> {
    String::from_utf8(read_regular(path, max)?).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "it is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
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
