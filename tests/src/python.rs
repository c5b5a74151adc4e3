//! A Python interpreter with the packages a test needs, provisioned by the test itself.
//!
//! The README's one test command (`cargo test --workspace`) must pass on a fresh machine with no
//! manual step, and some tests drive Python (MuJoCo's physics replay). [`python_with`] returns
//! an interpreter that imports the packages asked for:
//!
//! 1. `STRATA_PYTHON`, where set (it must already have them);
//! 2. the machine's `python3`, where it already imports them;
//! 3. otherwise a virtual environment under the workspace's target directory,
//!    `target/strata-venv/`, created once with `python3 -m venv` and `pip install`, and reused by
//!    every later run. Concurrent tests (threads or processes) wait on one lock directory
//!    (`target/strata-venv.lock`) while one of them installs.
//!
//! Errors are returned, not panicked, so that a test can say what it needed.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How long a test waits for another process installing the environment.
const INSTALL_WAIT: Duration = Duration::from_secs(1200);

static LOCAL: Mutex<()> = Mutex::new(());

/// An interpreter that imports every module in `modules`, each installed from the pip
/// requirement beside it (`("mujoco", "mujoco")`), provisioning the workspace's venv if needed.
pub fn python_with(modules: &[(&str, &str)]) -> Result<PathBuf, String> {
    let _guard = LOCAL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = std::env::var_os("STRATA_PYTHON") {
        let p = PathBuf::from(p);
        return if imports(&p, modules) {
            Ok(p)
        } else {
            Err(format!(
                "STRATA_PYTHON={} does not import {}",
                p.display(),
                names(modules)
            ))
        };
    }
    let system = PathBuf::from("python3");
    if imports(&system, modules) {
        return Ok(system);
    }
    let venv = target_dir().join("strata-venv");
    let python = venv.join("bin").join("python");
    if imports(&python, modules) {
        return Ok(python);
    }
    let lock = target_dir().join("strata-venv.lock");
    acquire(&lock)?;
    let made = provision(&venv, &python, modules);
    let _ = std::fs::remove_dir(&lock);
    made.map(|()| python)
}

fn names(modules: &[(&str, &str)]) -> String {
    modules.iter().map(|m| m.0).collect::<Vec<_>>().join(", ")
}

/// Whether `python` runs and imports every module.
fn imports(python: &Path, modules: &[(&str, &str)]) -> bool {
    let code = modules
        .iter()
        .map(|m| format!("import {}", m.0))
        .collect::<Vec<_>>()
        .join("; ");
    Command::new(python)
        .args(["-c", &code])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The workspace's target directory (`CARGO_TARGET_DIR` where set).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"))
}

/// Take the lock directory, waiting while another process holds it; a lock older than the
/// wait is taken as left by a killed run.
fn acquire(lock: &Path) -> Result<(), String> {
    let start = Instant::now();
    std::fs::create_dir_all(lock.parent().unwrap()).map_err(|e| e.to_string())?;
    loop {
        match std::fs::create_dir(lock) {
            Ok(()) => return Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let stale = std::fs::metadata(lock)
                    .and_then(|m| m.modified())
                    .is_ok_and(|t| t.elapsed().is_ok_and(|d| d > INSTALL_WAIT));
                if stale {
                    let _ = std::fs::remove_dir(lock);
                } else if start.elapsed() > INSTALL_WAIT {
                    return Err(format!("{} is held by another run", lock.display()));
                }
                std::thread::sleep(Duration::from_millis(500));
            }
            Err(e) => return Err(format!("cannot create {}: {e}", lock.display())),
        }
    }
}

/// Create the venv (where missing) and install the requirements into it.
fn provision(venv: &Path, python: &Path, modules: &[(&str, &str)]) -> Result<(), String> {
    if imports(python, modules) {
        return Ok(()); // another process finished it while this one waited
    }
    if !python.exists() {
        eprintln!("creating the test venv {}", venv.display());
        run(Command::new("python3").args(["-m", "venv"]).arg(venv))?;
    }
    let reqs: Vec<&str> = modules.iter().map(|m| m.1).collect();
    eprintln!("installing {} into {}", reqs.join(" "), venv.display());
    run(pip_install(python).args(&reqs))?;
    if imports(python, modules) {
        Ok(())
    } else {
        Err(format!(
            "{} still does not import {} after pip install",
            python.display(),
            names(modules)
        ))
    }
}

/// `python -m pip install --quiet` (the packages to be added as arguments).
pub fn pip_install(python: &Path) -> Command {
    let mut cmd = Command::new(python);
    cmd.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    cmd
}

/// Run `cmd`: its standard output and error together where it succeeds, else what it printed
/// and its status.
pub fn run(cmd: &mut Command) -> Result<String, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if out.status.success() {
        Ok(text)
    } else {
        Err(format!(
            "{:?} failed ({}): {}",
            cmd.get_program(),
            out.status,
            text.trim()
        ))
    }
}
