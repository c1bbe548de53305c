//! `compare.json`: what a comparison was asked to do, written atomically by
//! `rlpath compare` before it trains: the command line, the resolved algorithms, maps,
//! seeds, configuration directory, `--set` overrides and planners, the rlpath version and
//! the machine. The report reads it back for its "how this was made" section, and to know
//! which runs belong to the experiment.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;

/// The name of the manifest in a results directory.
pub const MANIFEST: &str = "compare.json";

/// A map of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestMap {
    pub name: String,
    pub file: String,
    pub optimal_path_length: f64,
}

/// Facts about the machine a comparison ran on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Machine {
    /// `model name` from /proc/cpuinfo.
    pub cpu_model: String,
    /// Cores available to the process.
    pub cores: usize,
    /// `PRETTY_NAME` from /etc/os-release, else the OS family.
    pub os: String,
    /// The kernel release (/proc/sys/kernel/osrelease).
    pub kernel: String,
    pub arch: String,
}

fn first_value(text: &str, key: &str, sep: char) -> Option<String> {
    text.lines().find_map(|l| {
        let (k, v) = l.split_once(sep)?;
        (k.trim() == key).then(|| v.trim().trim_matches('"').to_string())
    })
}

impl Machine {
    /// This machine.
    pub fn detect() -> Self {
        let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
        Self {
            cpu_model: first_value(&read("/proc/cpuinfo"), "model name", ':')
                .unwrap_or_else(|| "unknown".into()),
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            os: first_value(&read("/etc/os-release"), "PRETTY_NAME", '=')
                .unwrap_or_else(|| std::env::consts::OS.to_string()),
            kernel: {
                let k = read("/proc/sys/kernel/osrelease").trim().to_string();
                if k.is_empty() {
                    "unknown".into()
                } else {
                    k
                }
            },
            arch: std::env::consts::ARCH.to_string(),
        }
    }

    /// One line for reports.
    pub fn describe(&self) -> String {
        format!(
            "{} ({} cores available), {}, kernel {}, {}",
            self.cpu_model, self.cores, self.os, self.kernel, self.arch
        )
    }
}

/// The manifest of a comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub rlpath_version: String,
    /// The command line as given, program name first.
    pub argv: Vec<String>,
    /// When it started (UTC, `YYYYmmdd-HHMMSS`).
    pub started: String,
    /// The working directory relative paths are resolved from.
    pub working_directory: String,
    pub preset: Option<String>,
    pub algos: Vec<String>,
    pub maps: Vec<ManifestMap>,
    /// Seeds `0..seeds` of every algorithm and map.
    pub seeds: u64,
    pub episodes: Option<usize>,
    pub config_dir: Option<String>,
    /// The `--set` overrides applied to every run (`--episodes` included).
    pub sets: Vec<String>,
    pub planners: Vec<String>,
    pub planner_resolution: f64,
    pub jobs: usize,
    pub out: String,
    pub machine: Machine,
}

impl Manifest {
    /// The command line, quoted for a POSIX shell.
    pub fn command_line(&self) -> String {
        shell_join(&self.argv)
    }

    /// Writes `{out}/compare.json` atomically.
    pub fn write(&self, out: &Path) -> Result<(), ExperimentError> {
        let path = out.join(MANIFEST);
        let text = serde_json::to_string_pretty(self).map_err(|e| ExperimentError::Parse {
            path: path.clone(),
            message: e.to_string(),
        })?;
        rlpath_core::write_atomic(&path, text.as_bytes())
            .map_err(|source| ExperimentError::io(path, source))
    }

    /// Reads `{out}/compare.json`: `None` when there is none.
    pub fn load(out: &Path) -> Result<Option<Self>, ExperimentError> {
        let path = out.join(MANIFEST);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => return Err(ExperimentError::io(path, source)),
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| ExperimentError::Parse {
                path,
                message: format!("not a comparison manifest: {e}"),
            })
    }
}

/// Quotes `arg` for a POSIX shell when it needs it.
pub fn shell_quote(arg: &str) -> String {
    let plain = !arg.is_empty()
        && arg
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./,=:+@%".contains(c));
    if plain {
        arg.to_string()
    } else {
        format!("'{}'", arg.replace('\'', r"'\''"))
    }
}

/// The arguments as one shell command line.
pub fn shell_join(argv: &[String]) -> String {
    argv.iter()
        .map(|a| shell_quote(a))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_lines_are_quoted_for_the_shell() {
        let argv: Vec<String> = ["rlpath", "compare", "--set", "sac.hidden=[16, 16]", "it's"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(
            shell_join(&argv),
            r"rlpath compare --set 'sac.hidden=[16, 16]' 'it'\''s'"
        );
    }

    #[test]
    fn machine_facts_come_from_proc_and_os_release() {
        let cpuinfo = "processor\t: 0\nmodel name\t: Test CPU @ 3GHz\n";
        assert_eq!(
            first_value(cpuinfo, "model name", ':').as_deref(),
            Some("Test CPU @ 3GHz")
        );
        let os = "NAME=\"Debian\"\nPRETTY_NAME=\"Debian GNU/Linux 13 (trixie)\"\n";
        assert_eq!(
            first_value(os, "PRETTY_NAME", '=').as_deref(),
            Some("Debian GNU/Linux 13 (trixie)")
        );
        let m = Machine::detect();
        assert!(m.cores >= 1 && !m.cpu_model.is_empty());
    }

    #[test]
    fn manifests_round_trip_and_a_missing_one_is_none() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(Manifest::load(dir.path()).unwrap(), None);
        let m = Manifest {
            rlpath_version: "0.1.0".into(),
            argv: vec!["rlpath".into(), "compare".into()],
            started: "20260101-000000".into(),
            working_directory: "/".into(),
            preset: None,
            algos: vec!["sac".into()],
            maps: vec![ManifestMap {
                name: "m".into(),
                file: "m.toml".into(),
                optimal_path_length: 1.0,
            }],
            seeds: 2,
            episodes: Some(5),
            config_dir: None,
            sets: vec![],
            planners: vec!["exact".into()],
            planner_resolution: 0.1,
            jobs: 1,
            out: "o".into(),
            machine: Machine::detect(),
        };
        m.write(dir.path()).unwrap();
        assert_eq!(Manifest::load(dir.path()).unwrap(), Some(m));
        std::fs::write(dir.path().join(MANIFEST), "{").unwrap();
        let e = Manifest::load(dir.path()).unwrap_err().to_string();
        assert!(e.contains("compare.json"), "{e}");
    }
}
