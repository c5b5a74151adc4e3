//! The Python package's tests (pytest, `planner/python/tests/test_*.py`), run from the README's
//! one test command: the test provisions Python with maturin, numpy, pytest, MuJoCo and Ray
//! (the workspace's venv under `target/`, `strata_tests::python`), builds the extension with
//! maturin into its own target folder (`target/python-build`, reused), installs the wheel there
//! and runs pytest. `STRATA_SKIP_PYTHON=1` skips it on a machine without network access (it
//! says so).

use std::path::Path;
use std::process::Command;

/// Run `cmd` (what it printed), or fail the test saying `what` failed and how.
fn run(cmd: &mut Command, what: &str) -> String {
    strata_tests::python::run(cmd).unwrap_or_else(|e| panic!("{what}: {e}"))
}

#[test]
fn the_python_package_passes_its_tests() {
    if std::env::var_os("STRATA_SKIP_PYTHON").is_some() {
        eprintln!("skipped: STRATA_SKIP_PYTHON is set");
        return;
    }
    let python = strata_tests::python::python_with(&[
        ("numpy", "numpy"),
        ("pytest", "pytest"),
        ("maturin", "maturin"),
        ("mujoco", "mujoco"),
        ("ray", "ray>=2.9"),
    ])
    .unwrap_or_else(|e| {
        panic!("the Python tests need their packages: {e} (or set STRATA_SKIP_PYTHON=1)")
    });
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = strata_tests::python::target_dir();
    let wheels = target.join("python-wheels");
    let _ = std::fs::remove_dir_all(&wheels);
    run(
        Command::new(&python)
            .args([
                "-m",
                "maturin",
                "build",
                "--quiet",
                "--profile",
                "dev",
                "--out",
            ])
            .arg(&wheels)
            .arg("--manifest-path")
            .arg(here.join("Cargo.toml"))
            .env("CARGO_TARGET_DIR", target.join("python-build")),
        "maturin build",
    );
    let wheel = std::fs::read_dir(&wheels)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .expect("maturin wrote a wheel");
    run(
        strata_tests::python::pip_install(&python)
            .args(["--force-reinstall", "--no-deps"])
            .arg(&wheel),
        "pip install",
    );
    let strata = target.join("debug").join("strata");
    let out = run(
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(here.join("tests"))
            .env("STRATA_BIN", &strata)
            .env("STRATA_ROOT", here.join("../..")),
        "pytest",
    );
    eprintln!("{out}");
}
