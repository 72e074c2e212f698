//! The one atomic writer of the workspace: every result file (fields, CSV tables, figures'
//! data) is written through [`AtomicFile`], so a reader sees the old file or the new one, never a
//! part, and an input is never lost.
//!
//! - A **regular file** (or a new name) is written to a temporary file in the same folder, synced,
//!   and renamed over the target; the folder is synced after the rename. On Linux the temporary is
//!   an unnamed `O_TMPFILE`: it has no name until the write is complete, so a run killed midway
//!   (SIGINT, SIGKILL, a crash) leaves nothing behind. Elsewhere (or on a file system without
//!   `O_TMPFILE`) it is a randomly named file created exclusively (`O_EXCL`, so a planted symlink
//!   cannot redirect the write), removed on any error or drop.
//! - A **symlink** is followed: the write goes to its target and the link stays.
//! - A **non-regular file** (a FIFO, `/dev/null`, a terminal) is written to directly, streamed,
//!   never renamed over. `-` is standard output.
//!
//! Those two rules are for names the user gave. A name the tool makes up itself (a resume
//! marker, a table in a results folder, an image of `fif render`, the files of `fif demo`) is
//! opened with [`AtomicFile::create_own`] / [`write_atomic_own`]: a symlink planted at it is
//! replaced by the new file, never written through (its target is left alone), and a FIFO or
//! device there is refused, so a planted name can neither redirect nor hang the write.
//!
//! A temporary's name is the target's name (cut to fit) with a random part: a target name of
//! up to 255 bytes, the usual limit, can be written.
//! - The target folder is checked when the file is created, so a caller that creates its output
//!   first fails before a long computation, not after it.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{FifError, Result};

/// An output being written; [`AtomicFile::commit`] makes it visible. Dropping it uncommitted
/// discards the temporary (a regular target is left as it was).
pub struct AtomicFile {
    shown: String,
    inner: Inner,
}

enum Inner {
    /// A temporary in `dir`, renamed to `target` on commit. `named` is the temporary's path when
    /// it has one (no `O_TMPFILE`).
    Temp {
        file: BufWriter<File>,
        dir: PathBuf,
        target: PathBuf,
        named: Option<PathBuf>,
    },
    /// A non-regular file, written in place.
    Direct(BufWriter<File>),
    /// Standard output (`-`).
    Stdout(BufWriter<std::io::Stdout>),
    /// Committed or failed: nothing left to clean up.
    Done,
}

fn io_err(path: &str, e: impl std::fmt::Display) -> FifError {
    FifError::Io {
        path: path.into(),
        why: e.to_string(),
    }
}

/// Follows a chain of symlinks at `path` (at most 40) to the path that is finally written.
pub fn resolve_symlinks(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target =
                    std::fs::read_link(&p).map_err(|e| io_err(&p.display().to_string(), e))?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io_err(
        &path.display().to_string(),
        "too many levels of symbolic links",
    ))
}

/// Whether `a` and `b` name the same existing file (after symlinks; device and inode).
pub fn is_same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

/// A name for a temporary beside `target` that nobody can guess in advance.
fn temp_name(target: &Path) -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    let local = 0u8;
    let key = crate::hash::content_key(&[
        &nanos.to_le_bytes(),
        &std::process::id().to_le_bytes(),
        &COUNTER.fetch_add(1, Ordering::Relaxed).to_le_bytes(),
        &(std::ptr::addr_of!(local) as usize).to_le_bytes(),
    ]);
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    format!(
        ".{}.{key}.tmp",
        prefix_within(&name, TEMP_NAME_MAX - key.len() - 6)
    )
}

/// The longest file name a temporary may have (the common file systems' limit).
const TEMP_NAME_MAX: usize = 255;

/// The longest prefix of `s` of at most `max` bytes that ends on a character boundary.
fn prefix_within(s: &str, max: usize) -> &str {
    let mut end = s.len().min(max);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    &s[..end]
}

#[cfg(target_os = "linux")]
fn open_unnamed(dir: &Path) -> Option<File> {
    use rustix::fs::{Mode, OFlags};
    rustix::fs::open(
        dir,
        OFlags::TMPFILE | OFlags::WRONLY | OFlags::CLOEXEC,
        Mode::from_raw_mode(0o666),
    )
    .ok()
    .map(File::from)
}

#[cfg(not(target_os = "linux"))]
fn open_unnamed(_dir: &Path) -> Option<File> {
    None
}

#[cfg(target_os = "linux")]
fn link_unnamed(file: &File, to: &Path) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let proc_path = format!("/proc/self/fd/{}", file.as_raw_fd());
    rustix::fs::linkat(
        rustix::fs::CWD,
        proc_path.as_str(),
        rustix::fs::CWD,
        to,
        rustix::fs::AtFlags::SYMLINK_FOLLOW,
    )
    .map_err(std::io::Error::from)
}

#[cfg(not(target_os = "linux"))]
fn link_unnamed(_file: &File, _to: &Path) -> std::io::Result<()> {
    Err(std::io::Error::other("unnamed temporary files need Linux"))
}

impl AtomicFile {
    /// Opens `path`, a name the user gave, for writing (see the module docs for what each kind
    /// of target gets). Fails at once when the folder does not exist or cannot be written.
    pub fn create(path: &Path) -> Result<Self> {
        let shown = path.display().to_string();
        if path.as_os_str() == "-" {
            return Ok(Self {
                shown: "standard output".into(),
                inner: Inner::Stdout(BufWriter::new(std::io::stdout())),
            });
        }
        let target = resolve_symlinks(path)?;
        Self::create_at(shown, target)
    }

    /// Opens `path`, a name the tool made up itself, for writing: a symlink at it is replaced
    /// (never written through), anything but a regular file or nothing there is refused.
    /// Fails at once when the folder does not exist or cannot be written.
    pub fn create_own(path: &Path) -> Result<Self> {
        let shown = path.display().to_string();
        match std::fs::symlink_metadata(path) {
            Ok(m) if m.is_dir() => Err(io_err(&shown, "is a folder, not a file")),
            Ok(m) if !(m.is_file() || m.file_type().is_symlink()) => Err(io_err(
                &shown,
                "is not a regular file (a FIFO or a device?): the tool names this file itself \
                 and writes only regular files there; remove it",
            )),
            _ => Self::temp(shown, path.to_path_buf()),
        }
    }

    fn create_at(shown: String, target: PathBuf) -> Result<Self> {
        match std::fs::metadata(&target) {
            Ok(m) if m.is_dir() => return Err(io_err(&shown, "is a folder, not a file")),
            Ok(m) if !m.is_file() => {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| io_err(&shown, e))?;
                return Ok(Self {
                    shown,
                    inner: Inner::Direct(BufWriter::new(f)),
                });
            }
            _ => {}
        }
        Self::temp(shown, target)
    }

    /// A temporary beside `target`, renamed over it on commit.
    fn temp(shown: String, target: PathBuf) -> Result<Self> {
        let dir = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        match std::fs::metadata(&dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => return Err(io_err(&shown, format!("{} is not a folder", dir.display()))),
            Err(e) => return Err(io_err(&shown, format!("folder {}: {e}", dir.display()))),
        }
        let (file, named) = match open_unnamed(&dir) {
            Some(f) => (f, None),
            None => {
                let tmp = dir.join(temp_name(&target));
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(&tmp)
                    .map_err(|e| io_err(&shown, e))?;
                (f, Some(tmp))
            }
        };
        Ok(Self {
            shown,
            inner: Inner::Temp {
                file: BufWriter::with_capacity(1 << 20, file),
                dir,
                target,
                named,
            },
        })
    }

    /// The output as given (for messages).
    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// Flushes, syncs and puts the file in place.
    pub fn commit(mut self) -> Result<()> {
        let inner = std::mem::replace(&mut self.inner, Inner::Done);
        let shown = self.shown.clone();
        let err = |e: std::io::Error| io_err(&shown, e);
        match inner {
            Inner::Temp {
                file,
                dir,
                target,
                named,
            } => {
                let file = file.into_inner().map_err(|e| err(e.into_error()))?;
                file.sync_all().map_err(err)?;
                let tmp = match named {
                    Some(t) => t,
                    None => {
                        let t = dir.join(temp_name(&target));
                        link_unnamed(&file, &t).map_err(err)?;
                        t
                    }
                };
                if let Err(e) = std::fs::rename(&tmp, &target) {
                    let _ = std::fs::remove_file(&tmp);
                    return Err(err(e));
                }
                // Make the rename durable; a folder that cannot be opened or synced (some file
                // systems) does not undo the write.
                if let Ok(d) = File::open(&dir) {
                    let _ = d.sync_all();
                }
                Ok(())
            }
            Inner::Direct(mut f) => f.flush().map_err(err),
            Inner::Stdout(mut f) => f.flush().map_err(err),
            Inner::Done => Ok(()),
        }
    }

    fn writer(&mut self) -> &mut dyn Write {
        match &mut self.inner {
            Inner::Temp { file, .. } => file,
            Inner::Direct(f) => f,
            Inner::Stdout(f) => f,
            Inner::Done => unreachable!("an AtomicFile is not written after commit"),
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer().write_all(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Inner::Temp {
            named: Some(tmp), ..
        } = &self.inner
        {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Writes `bytes` to `path`, a name the user gave, through an [`AtomicFile`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_all(AtomicFile::create(path)?, path, bytes)
}

/// Writes `bytes` to `path`, a name the tool made up, through [`AtomicFile::create_own`].
pub fn write_atomic_own(path: &Path, bytes: &[u8]) -> Result<()> {
    write_all(AtomicFile::create_own(path)?, path, bytes)
}

fn write_all(mut f: AtomicFile, path: &Path, bytes: &[u8]) -> Result<()> {
    f.write_all(bytes)
        .map_err(|e| io_err(&path.display().to_string(), e))?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("fif-atomic-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_a_file_and_leaves_no_temporary() {
        let d = scratch("replace");
        let p = d.join("a.csv");
        std::fs::write(&p, "old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(entries(&d), vec!["a.csv"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn an_uncommitted_file_changes_nothing() {
        let d = scratch("drop");
        let p = d.join("a.csv");
        std::fs::write(&p, "old").unwrap();
        {
            let mut f = AtomicFile::create(&p).unwrap();
            f.write_all(b"half").unwrap();
        }
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(entries(&d), vec!["a.csv"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn writes_through_a_symlink_and_keeps_it() {
        let d = scratch("link");
        let target = d.join("target.csv");
        std::fs::write(&target, "old").unwrap();
        let link = d.join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert!(is_same_file(&link, &target));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_in_place_not_replaced() {
        let null = Path::new("/dev/null");
        if !null.exists() {
            return;
        }
        write_atomic(null, b"x").unwrap();
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::metadata(null)
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }

    /// A planted symlink at a name the tool made up is replaced, its target left alone; a FIFO
    /// there is refused at once (writing into it would block until someone reads).
    #[cfg(unix)]
    #[test]
    fn an_own_name_replaces_a_planted_symlink_and_refuses_a_fifo() {
        let d = scratch("own");
        let outside = d.join("outside.csv");
        std::fs::write(&outside, "precious").unwrap();
        std::fs::create_dir(d.join("out")).unwrap();
        let link = d.join("out/summary.csv");
        std::os::unix::fs::symlink(&outside, &link).unwrap();
        write_atomic_own(&link, b"result").unwrap();
        assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
        assert!(std::fs::symlink_metadata(&link).unwrap().is_file());
        assert_eq!(std::fs::read_to_string(&link).unwrap(), "result");
        let fifo = d.join("out/marker.toml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = write_atomic_own(&fifo, b"x").unwrap_err().to_string();
            assert!(
                e.contains("marker.toml") && e.contains("not a regular file"),
                "{e}"
            );
        }
        assert!(write_atomic_own(&d.join("out"), b"x").is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A target name of 255 bytes (the usual limit) fits: its temporary's name is cut to fit.
    #[test]
    fn a_255_byte_name_can_be_written() {
        let d = scratch("long");
        for len in [200, 234, 250, 255] {
            let name = format!(
                "{}.csv",
                "é".repeat((len - 4) / 2) + &"a".repeat((len - 4) % 2)
            );
            assert_eq!(name.len(), len);
            let p = d.join(&name);
            write_atomic(&p, b"x").unwrap();
            write_atomic_own(&p, b"y").unwrap();
            assert_eq!(std::fs::read_to_string(&p).unwrap(), "y");
            assert!(temp_name(&p).len() <= TEMP_NAME_MAX, "{len}");
        }
        assert_eq!(entries(&d).len(), 4);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_missing_folder_fails_at_create() {
        let d = scratch("missing");
        let e = AtomicFile::create(&d.join("no/such/dir/a.csv"))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("a.csv") && e.contains("folder"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
