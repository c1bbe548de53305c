//! Helpers shared by the CLI integration tests: the `rlpath` binary as a command with
//! assertions on its exit status and output ([`Command`], [`Assert`], [`predicate`]: the
//! part of `assert_cmd` and `predicates` these tests use, which spares the test build
//! their regular-expression crates), and the small runs the tests train.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

/// A command to run, as `std::process::Command`, with [`Command::assert`].
pub struct Command(std::process::Command);

impl Command {
    /// The built `rlpath` binary, with no arguments.
    pub fn rlpath() -> Self {
        Command(std::process::Command::new(binary()))
    }

    pub fn arg(&mut self, arg: impl AsRef<OsStr>) -> &mut Self {
        self.0.arg(arg);
        self
    }

    pub fn args<I, S>(&mut self, args: I) -> &mut Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<OsStr>,
    {
        self.0.args(args);
        self
    }

    pub fn current_dir(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        self.0.current_dir(dir);
        self
    }

    /// Runs it to the end, capturing stdout and stderr.
    pub fn output(&mut self) -> std::io::Result<Output> {
        self.0.output()
    }

    /// Runs it to the end, checks that it succeeded (else panics with its stderr) and
    /// returns its stdout parsed as JSON.
    pub fn json(&mut self) -> serde_json::Value {
        let out = self.0.output().expect("the command runs");
        assert!(
            out.status.success(),
            "{:?}: {}",
            self.0,
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).expect("JSON on stdout")
    }

    /// Runs it to the end, for assertions on how it ended.
    pub fn assert(&mut self) -> Assert {
        let out = self.0.output().expect("the command runs");
        Assert {
            what: format!("{:?}", self.0),
            out,
        }
    }
}

/// How a command ended; each check panics with the command, its status and its output.
pub struct Assert {
    what: String,
    out: Output,
}

impl Assert {
    fn fail(&self, why: &str) -> ! {
        panic!(
            "{why}\ncommand: {}\nstatus: {}\nstdout: {}\nstderr: {}",
            self.what,
            self.out.status,
            String::from_utf8_lossy(&self.out.stdout),
            String::from_utf8_lossy(&self.out.stderr)
        )
    }

    /// Exit status 0.
    pub fn success(self) -> Self {
        if !self.out.status.success() {
            self.fail("expected success");
        }
        self
    }

    /// Exit status `code`.
    pub fn code(self, code: i32) -> Self {
        if self.out.status.code() != Some(code) {
            self.fail(&format!("expected exit status {code}"));
        }
        self
    }

    pub fn stdout(self, p: predicate::Contains) -> Self {
        if !p.eval(&self.out.stdout) {
            self.fail(&format!("stdout: expected {p}"));
        }
        self
    }

    pub fn stderr(self, p: predicate::Contains) -> Self {
        if !p.eval(&self.out.stderr) {
            self.fail(&format!("stderr: expected {p}"));
        }
        self
    }
}

/// What the output must (or must not) hold.
pub mod predicate {
    /// Text the output must hold (or, after [`Contains::not`], must not).
    pub struct Contains {
        needle: String,
        negate: bool,
    }

    impl Contains {
        /// The opposite test.
        pub fn not(self) -> Self {
            Contains {
                negate: !self.negate,
                ..self
            }
        }

        pub(crate) fn eval(&self, bytes: &[u8]) -> bool {
            String::from_utf8_lossy(bytes).contains(&self.needle) != self.negate
        }
    }

    impl std::fmt::Display for Contains {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            let not = if self.negate { "no " } else { "" };
            write!(f, "{not}`{}`", self.needle)
        }
    }

    pub mod str {
        /// The output holds `needle`.
        pub fn contains(needle: impl Into<String>) -> super::Contains {
            super::Contains {
                needle: needle.into(),
                negate: false,
            }
        }
    }
}

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The 10 x 10 obstacle-free test map.
pub fn open_map() -> PathBuf {
    root().join("tests/maps/open10.toml")
}

/// The `rlpath` binary.
pub fn rlpath() -> Command {
    Command::rlpath()
}

/// `--set` pairs for a run that takes a fraction of a second: tiny networks, early updates.
pub const TINY: [&str; 14] = [
    "--set",
    "train.minimal_episodes=2",
    "--set",
    "train.n_train=4",
    "--set",
    "train.batch_size=16",
    "--set",
    "sac.hidden=[16, 16]",
    "--set",
    "td3.hidden=[16, 16]",
    "--set",
    "env.max_steps=20",
    "--set",
    "train.eval_every=3",
];

/// The built `rlpath` binary (cargo builds it for the integration tests), for tests that
/// spawn it and signal it.
pub fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_rlpath"))
}

/// Polls `cond` every 5 ms for up to a minute.
pub fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let t0 = std::time::Instant::now();
    while !cond() {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}
