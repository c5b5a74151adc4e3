//! What the adversarial suites share: a scratch directory per test, and `strata` run as a user
//! runs it under a 3 GB address-space limit and a 20 s deadline, with its verdict checked
//! (exit 0, or exit 2 with one `error:` line naming the cause).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A scratch directory of one test, removed when dropped.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(test: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("strata-hostile-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run `strata args…` under `ulimit -v` 3 GB; returns (status, stderr, seconds).
pub fn strata(args: &[&str]) -> (Option<i32>, String, f64) {
    strata_with(args, None)
}

pub fn strata_with(args: &[&str], budget: Option<&str>) -> (Option<i32>, String, f64) {
    let t0 = Instant::now();
    let mut cmd = Command::new("sh");
    if let Some(b) = budget {
        cmd.env("STRATA_NODE_BUDGET", b);
    }
    let mut child = cmd
        .arg("-c")
        .arg("ulimit -v 3145728; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_strata"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Duration::from_secs(20);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return (status.code(), err, t0.elapsed().as_secs_f64());
        }
        if t0.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("strata {args:?} ran past 20 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The run ends with exit 2 and one `error:` line (naming `expect`), or succeeds.
pub fn refused_or_fine(what: &str, args: &[&str], expect: &str) {
    let (code, err, secs) = strata(args);
    assert!(!err.contains("panicked"), "{what}: {err}");
    match code {
        Some(0) => {}
        // `strata check` answers "not controllable" with exit 1 and its report
        Some(1) if args[0] == "check" => {}
        Some(2) => {
            // (clap adds its "For more information, try '--help'." to argument errors)
            let lines: Vec<&str> = err
                .lines()
                .filter(|l| !l.trim().is_empty() && !l.starts_with("For more information"))
                .collect();
            assert_eq!(lines.len(), 1, "{what}: {err}");
            assert!(lines[0].starts_with("error: "), "{what}: {err}");
            assert!(
                lines[0].len() < 600,
                "{what}: a {}-byte line",
                lines[0].len()
            );
            assert!(lines[0].contains(expect), "{what}: {err}");
        }
        other => panic!("{what}: exit {other:?} after {secs:.1} s: {err}"),
    }
}

pub fn refused(what: &str, args: &[&str], expect: &str) {
    let (code, err, _) = strata(args);
    assert_eq!(code, Some(2), "{what}: {err}");
    refused_or_fine(what, args, expect);
}

/// A smooth spec on (x, y, theta) whose first field's first component is `component`.
pub fn spec(d: &Path, name: &str, component: &str) -> String {
    let text = format!(
        "name = \"hostile\"\nstates = [\"x\", \"y\", \"theta\"]\n\n[[field]]\nname = \"a\"\ncomponents = [\"{component}\", \"0\", \"1\"]\n\n[[field]]\nname = \"b\"\ncomponents = [\"0\", \"1\", \"0\"]\n"
    );
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

pub fn nested(open: &str, core: &str, close: &str, n: usize) -> String {
    format!("{}{core}{}", open.repeat(n), close.repeat(n))
}
