//! Input files, read safely: every spec, URDF or grasp file any front door reads goes through
//! [`read_text`], which
//!
//! - refuses anything but a regular file (a FIFO would block forever, `/dev/zero` never ends,
//!   a directory has no text) before opening it, and checks again on the opened handle;
//! - reads at most `limit` bytes (a larger file is refused, naming the limit);
//! - records the file's identity (device and inode), so that an output path that names one of
//!   the process's inputs — `strata gen spec.toml --output spec.toml` — is refused by the
//!   writer ([`is_input`]) instead of replacing the input.
//!
//! ```
//! let path = std::env::temp_dir().join(format!("strata-input-doc-{}", std::process::id()));
//! std::fs::write(&path, "name = \"x\"").unwrap();
//! assert_eq!(lie_core::input::read_text(&path, 1 << 20).unwrap(), "name = \"x\"");
//! assert!(lie_core::input::is_input(&std::fs::metadata(&path).unwrap()));
//! // a directory is not an input
//! let err = lie_core::input::read_text(&std::env::temp_dir(), 1 << 20).unwrap_err();
//! assert!(err.to_string().contains("directory, not a regular file"), "{err}");
//! std::fs::remove_file(&path).unwrap();
//! ```

use std::fs::{File, Metadata};
use std::io::{Error, ErrorKind, Read};
use std::path::Path;
use std::sync::Mutex;

/// Device and inode of every file read through [`read_text`] by this process.
static INPUTS: Mutex<Vec<(u64, u64)>> = Mutex::new(Vec::new());

/// The largest spec file read (a spec is kilobytes).
pub const MAX_SPEC_BYTES: u64 = 16 << 20;

/// What kind of node a path is, in words, for errors (`None` for a regular file).
pub fn kind_of(meta: &Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_socket() {
            return Some("a socket");
        }
        if t.is_char_device() {
            return Some("a character device");
        }
        if t.is_block_device() {
            return Some("a block device");
        }
    }
    Some("not a regular file")
}

fn identity(meta: &Metadata) -> (u64, u64) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        (meta.dev(), meta.ino())
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        (0, 0)
    }
}

fn not_regular(kind: &str) -> Error {
    let what = if kind == "not a regular file" {
        kind.to_string()
    } else {
        format!("{kind}, not a regular file")
    };
    Error::new(ErrorKind::InvalidInput, format!("is {what}"))
}

/// Read the regular file at `path` as UTF-8 text of at most `limit` bytes (see the module
/// docs), and remember it as one of this process's inputs.
pub fn read_text(path: &Path, limit: u64) -> std::io::Result<String> {
    let mut text = String::new();
    open_input(path, limit)?.read_to_string(&mut text)?;
    if text.len() as u64 > limit {
        return Err(too_large(text.len() as u64, limit));
    }
    Ok(text)
}

/// Read the regular file at `path` as bytes, at most `limit` of them (see the module docs),
/// and remember it as one of this process's inputs: [`read_text`] for binary files (a binary
/// STL mesh).
pub fn read_bytes(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    open_input(path, limit)?.read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64, limit));
    }
    Ok(bytes)
}

/// Open the regular file at `path` for reading at most `limit + 1` bytes (so a file that grew
/// past the limit is caught by its reader), after checking it is a regular file no larger than
/// `limit`, and remember it.
fn open_input(path: &Path, limit: u64) -> std::io::Result<std::io::Take<File>> {
    // stat first: opening a FIFO for reading blocks until a writer comes
    if let Some(kind) = kind_of(&std::fs::metadata(path)?) {
        return Err(not_regular(kind));
    }
    let file = File::open(path)?;
    let meta = file.metadata()?;
    if let Some(kind) = kind_of(&meta) {
        return Err(not_regular(kind));
    }
    if meta.len() > limit {
        return Err(too_large(meta.len(), limit));
    }
    remember(&meta);
    Ok(file.take(limit + 1))
}

fn too_large(len: u64, limit: u64) -> Error {
    Error::new(
        ErrorKind::InvalidData,
        format!("is {len} bytes, larger than the limit of {limit} bytes"),
    )
}

fn remember(meta: &Metadata) {
    let id = identity(meta);
    let mut inputs = INPUTS.lock().unwrap_or_else(|e| e.into_inner());
    if !inputs.contains(&id) {
        inputs.push(id);
    }
}

/// Whether the file with these metadata was read as an input by this process.
pub fn is_input(meta: &Metadata) -> bool {
    cfg!(unix)
        && INPUTS
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .contains(&identity(meta))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = std::env::temp_dir().join(format!("strata-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("spec.toml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.map(|s| s.success()).unwrap_or(false) {
            let err = read_text(&fifo, 1024).unwrap_err();
            assert!(err.to_string().contains("FIFO"), "{err}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_over_the_limit_is_refused() {
        let path = std::env::temp_dir().join(format!("strata-big-{}", std::process::id()));
        std::fs::write(&path, "x".repeat(100)).unwrap();
        let err = read_text(&path, 10).unwrap_err();
        assert!(err.to_string().contains("limit of 10 bytes"), "{err}");
        std::fs::remove_file(&path).unwrap();
    }
}
