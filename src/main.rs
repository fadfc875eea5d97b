//! The `beliefnav` command line: one subcommand per stage (`parse`, `eval`, `bench`), and
//! `serve` for robots.

/// `println!` that ends the process quietly when stdout is closed (`beliefnav bench ... | head`)
/// instead of panicking.
macro_rules! outln {
    ($($t:tt)*) => { $crate::emit(&format!($($t)*)) };
}

/// `eprintln!` that never panics: a closed stderr (`2>&-`, `2>&1 | head`) must not turn a
/// diagnostic into a panic, and a panic while printing the panic into an abort.
macro_rules! errln {
    ($($t:tt)*) => { $crate::emit_err(&format!($($t)*)) };
}

mod areas;
mod bench;
mod cli;
mod interactive;
mod render;
mod report;
mod serve;

use clap::Parser;

use cli::exit;

/// The JSON answer of `eval --format json` lives in the engine, shared with the Python package.
pub use beliefnav_engine::pose::Versioned;
pub use beliefnav_engine::result::SCHEMA_VERSION;

fn main() {
    report::install();
    std::panic::set_hook(Box::new(|info| {
        errln!(
            "Error: beliefnav::internal\n\n  × internal error: {info}\n  help: this is a bug in beliefnav; please report it with the command line and the input files"
        );
    }));
    let cli = cli::Cli::parse();
    let code = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| cli::run(cli))) {
        Ok(Ok(code)) => code,
        Ok(Err(report)) => {
            errln!("Error: {report:?}");
            let internal = report
                .code()
                .is_some_and(|c| c.to_string() == "beliefnav::grammar::compile");
            if internal {
                exit::INTERNAL
            } else {
                exit::INPUT
            }
        }
        Err(_) => exit::INTERNAL,
    };
    std::process::exit(code);
}

/// Writes one line to stdout; a closed pipe ends the process with success.
pub fn emit(line: &str) {
    emit_raw(&format!("{line}\n"));
}

pub(crate) fn emit_raw(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        errln!("beliefnav: cannot write output: {e}");
        std::process::exit(exit::INPUT);
    }
}

/// A terminal stream whose reader went away (`beliefnav repl | head`): the process ends quietly
/// with success, as [`emit`] does, instead of reporting "broken pipe" as an input error.
pub(crate) struct QuietPipe<W>(pub W);

impl<W: std::io::Write> std::io::Write for QuietPipe<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        quiet(self.0.write(buf))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        quiet(self.0.flush())
    }
}

fn quiet<T>(r: std::io::Result<T>) -> std::io::Result<T> {
    match r {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        r => r,
    }
}

/// Writes one line to stderr. A stderr that cannot be written to is ignored: the exit code
/// still tells the outcome, and there is nowhere left to say more.
pub fn emit_err(line: &str) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    let _ = err
        .write_all(line.as_bytes())
        .and_then(|_| err.write_all(b"\n"))
        .and_then(|_| err.flush());
}
