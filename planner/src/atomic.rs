//! Atomic output files: the text goes to `.NAME.tmpPID` beside the target (the file a symbolic
//! link names, not the link), is synced, and is renamed over the target, so a reader sees the old file or the whole new one, never part of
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

/// Where an output path leads: a regular file (new or existing) written by rename, or a
/// character device (`/dev/null`, `/dev/stdout` on a terminal) written in place.
enum Destination {
    File(PathBuf),
    Device(PathBuf),
}

/// Symbolic links followed from an output path before giving up (as the kernel's `ELOOP`).
const MAX_LINKS: usize = 40;

fn refused(path: &Path, why: String) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("{}: {why}", path.display()),
    )
}

/// Follow symbolic links from `path` to the node they name (which may not exist yet).
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(refused(
        path,
        format!("more than {MAX_LINKS} symbolic links in a row"),
    ))
}

/// Decide how `path` is written, or refuse it: a directory, FIFO, socket or block device is
/// never replaced, and neither is a file this process read as an input.
fn destination(path: &Path) -> std::io::Result<Destination> {
    let target = resolve_links(path)?;
    let meta = match std::fs::metadata(&target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Destination::File(target)),
        Err(e) => return Err(e),
    };
    if meta.is_file() {
        if lie_core::input::is_input(&meta) {
            return Err(refused(
                path,
                "is one of this command's input files; write the output elsewhere".into(),
            ));
        }
        return Ok(Destination::File(target));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if meta.file_type().is_char_device() {
            return Ok(Destination::Device(target));
        }
    }
    let kind = lie_core::input::kind_of(&meta).unwrap_or("not a regular file");
    Err(refused(
        path,
        format!("is {kind}; outputs go to regular files (or character devices such as /dev/null), never over other nodes"),
    ))
}

/// Refuse `path` as an output before any work: what [`write_with`] would refuse, and also a
/// path that is one of `inputs` (same device and inode, through any links) though they are
/// not read yet.
pub fn check(path: &Path, inputs: &[&Path]) -> std::io::Result<()> {
    if let Destination::File(target) = destination(path)? {
        if let Ok(out) = std::fs::metadata(&target) {
            for input in inputs {
                if std::fs::metadata(input).is_ok_and(|m| same_file(&m, &out)) {
                    return Err(refused(
                        path,
                        format!(
                            "is this command's input {}; write the output elsewhere",
                            input.display()
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        a.dev() == b.dev() && a.ino() == b.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (a, b);
        false
    }
}

/// Stream into `path` atomically (a temporary file renamed over it once `fill` succeeds), or
/// into standard output for `None`: for outputs too large to build as one string.
///
/// A symbolic link is followed, and the file it names is replaced (the temporary beside that
/// file, so the rename stays on its file system); a character device is written in place (a
/// full device reports its error); a directory, FIFO, socket or block device is refused, and so
/// is a file this process read as an input ([`lie_core::input::is_input`]).
pub fn write_with(
    path: Option<&Path>,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let Some(p) = path else {
        let mut out = std::io::stdout().lock();
        fill(&mut out)?;
        return out.flush();
    };
    let p = match destination(p)? {
        Destination::File(target) => target,
        Destination::Device(device) => {
            let mut f = std::fs::OpenOptions::new().write(true).open(&device)?;
            fill(&mut f)?;
            return f.flush();
        }
    };
    let p = p.as_path();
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
        let err = write(Some(&blocked), "x").unwrap_err();
        assert!(err.to_string().contains("is a directory"), "{err}");
        assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
        // none of this test's temporaries is still registered (other tests of this binary may
        // hold their own while they run)
        assert!(!LIVE.lock().unwrap().iter().any(|p| p.starts_with(&dir)));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_devices_in_place() {
        let dir = std::env::temp_dir().join(format!("strata-atomic-link-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("real")).unwrap();
        let target = dir.join("real").join("t.txt");
        std::fs::write(&target, "old").unwrap();
        let link = dir.join("link.txt");
        std::os::unix::fs::symlink("real/t.txt", &link).unwrap();
        write(Some(&link), "new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new\n");
        // /dev/null stays a device; /dev/full reports that it is full
        write(Some(Path::new("/dev/null")), "x").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
        if Path::new("/dev/full").exists() {
            let err = write(Some(Path::new("/dev/full")), "x").unwrap_err();
            assert_eq!(err.raw_os_error(), Some(28), "{err}");
        }
        // a file read as an input is refused as an output
        let input = dir.join("spec.toml");
        std::fs::write(&input, "x").unwrap();
        lie_core::input::read_text(&input, 100).unwrap();
        let err = write(Some(&input), "y").unwrap_err();
        assert!(err.to_string().contains("input"), "{err}");
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "x");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
