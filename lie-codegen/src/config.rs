//! [`Config`]: the build-script front door, in the style of `prost-build`.

use crate::spec::generate_spec;
use crate::CodegenError;
use std::path::{Path, PathBuf};

/// Build-script configuration: which specs, at which degree, written where.
///
/// ```no_run
/// // in build.rs, inside `fn main`:
/// lie_codegen::Config::new().system("my_hand.toml").compile().unwrap();
/// // src/main.rs:
/// // mod my_hand { include!(concat!(env!("OUT_DIR"), "/my_hand.rs")); }
/// // let plan = my_hand::planner().plan(&my_hand::task())?;
/// ```
#[derive(Clone, Debug, Default)]
pub struct Config {
    systems: Vec<PathBuf>,
    degree: Option<usize>,
    out_dir: Option<PathBuf>,
}

impl Config {
    /// Defaults: the least degree that works for each spec, output in `$OUT_DIR`.
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a spec file of any kind (relative to the crate root, as cargo runs build scripts
    /// there).
    pub fn system(mut self, path: impl AsRef<Path>) -> Self {
        self.systems.push(path.as_ref().to_path_buf());
        self
    }
    /// Bracket degree of the extended system, for every spec; without it each spec gets the
    /// least degree at which its rank condition (stratified manipulability for hands) holds.
    /// A degree that does not work is a build error naming the one that does.
    pub fn degree(mut self, k: usize) -> Self {
        self.degree = Some(k);
        self
    }
    /// Write here instead of `$OUT_DIR`.
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Generate every spec's complete module into `<out>/<spec name>.rs`, print
    /// `cargo::rerun-if-changed` for each spec, and on error print `cargo::error=` with the
    /// located message.
    pub fn compile(self) -> Result<Vec<PathBuf>, CodegenError> {
        let result = self.compile_inner();
        if let Err(e) = &result {
            for line in e.to_string().lines() {
                println!("cargo::error={line}");
            }
        }
        result
    }

    fn compile_inner(&self) -> Result<Vec<PathBuf>, CodegenError> {
        let out = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| {
                    CodegenError::Config(
                        "OUT_DIR is not set (call from build.rs or set out_dir)".into(),
                    )
                })?,
        };
        let mut written = Vec::new();
        for path in &self.systems {
            println!("cargo::rerun-if-changed={}", path.display());
            let g = generate_spec(path, self.degree)?;
            let target = out.join(format!("{}.rs", g.stem));
            // write only when changed, so dependants are not rebuilt needlessly
            if std::fs::read_to_string(&target).ok().as_deref() != Some(g.source.as_str()) {
                std::fs::write(&target, &g.source).map_err(|source| CodegenError::Io {
                    path: target.clone(),
                    source,
                })?;
            }
            written.push(target);
        }
        Ok(written)
    }
}
