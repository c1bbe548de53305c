//! `rlpath`: the command-line tool, a thin binary over the library crates (ripgrep's
//! split): each subcommand in `commands/` parses its flags, calls the libraries and prints;
//! this file maps errors to exit codes (0 success, 1 failure, 2 usage error).

mod commands;
mod interrupt;

use std::process::ExitCode;

use clap::Parser;

use commands::Cli;

/// The error and its causes, one line: each cause whose text the line already holds is
/// left out (library errors name their cause in their own message and also return it from
/// `source()`, for programs that walk the chain).
fn describe(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

fn main() -> ExitCode {
    // Output piped into `head` and closed early: end quietly, as other Unix tools do,
    // instead of panicking on the failed write (Rust ignores SIGPIPE by default).
    // SAFETY: restoring a signal's default disposition before any thread exists.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    match commands::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", describe(&e));
            if commands::is_usage(&e) {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Inner;
    impl std::fmt::Display for Inner {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("disk full")
        }
    }
    impl std::error::Error for Inner {}

    #[derive(Debug)]
    struct Outer(Inner);
    impl std::fmt::Display for Outer {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "runs/x/episodes.csv: {}", self.0)
        }
    }
    impl std::error::Error for Outer {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn a_cause_already_in_the_message_is_not_repeated() {
        let e = anyhow::Error::new(Outer(Inner)).context("writing the run directory runs/x");
        assert_eq!(
            describe(&e),
            "writing the run directory runs/x: runs/x/episodes.csv: disk full"
        );
    }
}
