//! Atomic output files: the text goes to `.NAME.tmpPID` beside the target, is synced, and is
//! renamed over the target, so a reader sees the old file or the whole new one, never part of
//! one. The temporary file is removed on every failure path (a failed write, a full disk, a
//! failed rename) and — through [`remove_temporaries`], which the `strata` program calls from
//! its SIGINT/SIGTERM handler — when the process is interrupted.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written now.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes its temporary file when dropped, unless it was renamed into place.
struct Temporary(Option<PathBuf>);

impl Temporary {
    fn new(path: PathBuf) -> Temporary {
        LIVE.lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(path.clone());
        Temporary(Some(path))
    }

    fn path(&self) -> &Path {
        self.0.as_deref().expect("present until committed")
    }

    fn commit(mut self, target: &Path) -> std::io::Result<()> {
        let tmp = self.0.take().expect("present until committed");
        let r = std::fs::rename(&tmp, target);
        if r.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        forget(&tmp);
        r
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_file(&p);
            forget(&p);
        }
    }
}

fn forget(path: &Path) {
    LIVE.lock()
        .unwrap_or_else(|e| e.into_inner())
        .retain(|p| p != path);
}

/// Remove every temporary file still being written (for a signal handler: it takes the list's
/// lock without waiting, so it cannot deadlock with an interrupted writer).
pub fn remove_temporaries() {
    if let Ok(live) = LIVE.try_lock() {
        for p in live.iter() {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// Stream into `path` atomically (a temporary file renamed over it once `fill` succeeds), or
/// into standard output for `None`: for outputs too large to build as one string.
pub fn write_with(
    path: Option<&Path>,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let Some(p) = path else {
        let mut out = std::io::stdout().lock();
        fill(&mut out)?;
        return out.flush();
    };
    let dir = p
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = Temporary::new(dir.join(format!(".{name}.tmp{}", std::process::id())));
    {
        let mut f = std::fs::File::create(tmp.path())?;
        fill(&mut f)?;
        f.sync_all()?;
    }
    tmp.commit(p)
}

/// Write `text` (with a final newline) to `path` atomically, or to standard output for `None`.
pub fn write(path: Option<&Path>, text: &str) -> std::io::Result<()> {
    write_with(path, |w| {
        w.write_all(text.as_bytes())?;
        if !text.ends_with('\n') {
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp"))
            .collect()
    }

    #[test]
    fn writes_whole_files_and_leaves_no_temporaries() {
        let dir = std::env::temp_dir().join(format!("strata-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("a.txt");
        write(Some(&target), "one").unwrap();
        write(Some(&target), "two\n").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "two\n");
        // a failed rename (the target is a non-empty directory): error, old state, no temporary
        let blocked = dir.join("blocked");
        std::fs::create_dir_all(blocked.join("inside")).unwrap();
        assert!(write(Some(&blocked), "x").is_err());
        assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
        assert!(LIVE.lock().unwrap().is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
