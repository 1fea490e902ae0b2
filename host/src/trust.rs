//! Whether a plugin file may be trusted, decided before a single byte of it runs:
//!
//! 1. [`open_checked`]: every folder on the path to the file, every symlink on the way and
//!    the file itself are owned by root or by the running user and are not writable by
//!    group or others (a folder with the sticky bit, like `/tmp`, may be world-writable:
//!    only an entry's owner can replace it there). Symlinks are resolved one component at a
//!    time, so a link's own folder is checked as well as its target's. The file must be a
//!    regular file; it is opened without following a final symlink and without blocking,
//!    so a FIFO is never opened.
//! 2. [`read_capped`]: the open file is read once into memory, at most
//!    [`MAX_PLUGIN_BYTES`].
//! 3. [`sha256_of`] over those bytes, compared with a pin by [`check_pin`].
//!
//! The ELF check and the loading of those same bytes are in [`super::library`].

use super::error::PluginLoadError;
use sha2::{Digest, Sha256};
use std::ffi::{CString, OsStr, OsString};
use std::fs::File;
use std::io::Read;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::os::unix::ffi::OsStrExt;
use std::path::{Component, Path, PathBuf};

/// The largest plugin file the executive reads: 256 MiB. The standard plugins are under
/// 10 MiB each with line-table debug information.
pub const MAX_PLUGIN_BYTES: u64 = 256 * 1024 * 1024;

/// Symlinks followed on one path before it is called a loop (the kernel's own limit).
const MAX_LINKS: usize = 40;

const GROUP_WRITABLE: u32 = 0o020;
const WORLD_WRITABLE: u32 = 0o002;
const STICKY: u32 = 0o1000;

fn io_error(file: &Path, e: std::io::Error) -> PluginLoadError {
    PluginLoadError::Unreadable {
        file: file.to_path_buf(),
        reason: e.to_string(),
    }
}

fn bad_file(file: &Path, reason: impl Into<String>) -> PluginLoadError {
    PluginLoadError::BadFile {
        file: file.to_path_buf(),
        reason: reason.into(),
    }
}

fn c_name(file: &Path, name: &OsStr) -> Result<CString, PluginLoadError> {
    CString::new(name.as_bytes()).map_err(|_| bad_file(file, "its path contains a NUL byte"))
}

fn fstatat(dir: RawFd, name: &CString, flags: libc::c_int) -> std::io::Result<libc::stat> {
    let mut st = std::mem::MaybeUninit::<libc::stat>::uninit();
    // SAFETY: `name` is NUL-terminated, `st` is a valid out-pointer for one `stat`.
    let r = unsafe { libc::fstatat(dir, name.as_ptr(), st.as_mut_ptr(), flags) };
    if r == 0 {
        // SAFETY: fstatat succeeded, so it filled `st`.
        Ok(unsafe { st.assume_init() })
    } else {
        Err(std::io::Error::last_os_error())
    }
}

fn fstat(fd: RawFd) -> std::io::Result<libc::stat> {
    fstatat(fd, &CString::default(), libc::AT_EMPTY_PATH)
}

fn openat(dir: RawFd, name: &CString, flags: libc::c_int) -> std::io::Result<OwnedFd> {
    // SAFETY: `name` is NUL-terminated; the result is checked before it is owned.
    let fd = unsafe { libc::openat(dir, name.as_ptr(), flags | libc::O_CLOEXEC) };
    if fd < 0 {
        Err(std::io::Error::last_os_error())
    } else {
        // SAFETY: `fd` is a fresh descriptor owned by nobody else.
        Ok(unsafe { OwnedFd::from_raw_fd(fd) })
    }
}

fn readlinkat(dir: RawFd, name: &CString) -> std::io::Result<PathBuf> {
    let mut buf = vec![0u8; libc::PATH_MAX as usize];
    // SAFETY: `buf` is writable for `buf.len()` bytes; `name` is NUL-terminated.
    let n = unsafe { libc::readlinkat(dir, name.as_ptr(), buf.as_mut_ptr().cast(), buf.len()) };
    if n < 0 {
        return Err(std::io::Error::last_os_error());
    }
    buf.truncate(n as usize);
    Ok(PathBuf::from(
        <OsString as std::os::unix::ffi::OsStringExt>::from_vec(buf),
    ))
}

fn file_type(mode: u32) -> &'static str {
    match mode & libc::S_IFMT {
        libc::S_IFREG => "a regular file",
        libc::S_IFDIR => "a folder",
        libc::S_IFLNK => "a symlink",
        libc::S_IFIFO => "a FIFO (named pipe)",
        libc::S_IFSOCK => "a socket",
        libc::S_IFCHR => "a character device",
        libc::S_IFBLK => "a block device",
        _ => "of an unknown file type",
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Node {
    Folder,
    Link,
    File,
}

/// The running user's effective uid.
fn me() -> u32 {
    // SAFETY: geteuid cannot fail and touches no memory.
    unsafe { libc::geteuid() }
}

/// Refuses `st` (the node at `here`, on the way to plugin `file`) unless it is owned by
/// root or the running user and, for a file or a non-sticky folder, is not writable by
/// group or others.
fn check_node(
    file: &Path,
    here: &Path,
    node: Node,
    st: &libc::stat,
) -> Result<(), PluginLoadError> {
    let what = match node {
        Node::Folder => format!("the folder `{}` on its path", here.display()),
        Node::Link => format!("the symlink `{}` on its path", here.display()),
        Node::File if here == file => "the plugin file".to_string(),
        Node::File => format!("the file it resolves to, `{}`,", here.display()),
    };
    let untrusted = |problem: String, fix: String| PluginLoadError::Untrusted {
        file: file.to_path_buf(),
        what: what.clone(),
        problem,
        fix,
    };
    let uid = st.st_uid;
    if uid != 0 && uid != me() {
        return Err(untrusted(
            format!(
                "is owned by uid {uid}, neither root nor the running user (uid {})",
                me()
            ),
            format!("`chown` it to root or to uid {}", me()),
        ));
    }
    if node == Node::Link {
        return Ok(()); // a symlink's own mode is always 777 and never used
    }
    let mode = st.st_mode & 0o7777;
    if node == Node::Folder && mode & STICKY != 0 {
        return Ok(()); // only an entry's owner may rename or remove it (checked above)
    }
    if mode & WORLD_WRITABLE != 0 {
        return Err(untrusted(
            format!("is world-writable (mode {mode:o})"),
            "run `chmod o-w` on it".to_string(),
        ));
    }
    if mode & GROUP_WRITABLE != 0 {
        return Err(untrusted(
            format!("is group-writable (mode {mode:o})"),
            "run `chmod g-w` on it".to_string(),
        ));
    }
    Ok(())
}

fn push_components(pending: &mut Vec<OsString>, path: &Path) {
    let parts: Vec<OsString> = path
        .components()
        .filter_map(|c| match c {
            Component::Normal(n) => Some(n.to_os_string()),
            Component::ParentDir => Some(OsString::from("..")),
            Component::CurDir | Component::RootDir | Component::Prefix(_) => None,
        })
        .collect();
    pending.extend(parts.into_iter().rev());
}

/// Opens plugin file `path` for reading after checking the owner and mode of every folder
/// and symlink on the way to it and of the file itself (see the module documentation).
/// Returns the open file and the real path it resolved to. Nothing is followed twice: the
/// checks are made on descriptors, so a component cannot be swapped between check and use.
pub fn open_checked(path: &Path) -> Result<(File, PathBuf), PluginLoadError> {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|e| io_error(path, e))?
            .join(path)
    };
    let root = openat(
        libc::AT_FDCWD,
        &CString::from(c"/"),
        libc::O_PATH | libc::O_DIRECTORY,
    )
    .map_err(|e| io_error(path, e))?;
    let st = fstat(root.as_raw_fd()).map_err(|e| io_error(path, e))?;
    check_node(path, Path::new("/"), Node::Folder, &st)?;
    let mut stack: Vec<(OwnedFd, PathBuf)> = vec![(root, PathBuf::from("/"))];
    let mut pending: Vec<OsString> = Vec::new();
    push_components(&mut pending, &abs);
    let mut links = 0usize;
    while let Some(name) = pending.pop() {
        if name == ".." {
            if stack.len() > 1 {
                stack.pop();
            }
            continue;
        }
        let (dir, dir_path) = stack.last().expect("the root stays on the stack");
        let dir = dir.as_raw_fd();
        let here = dir_path.join(&name);
        let c = c_name(path, &name)?;
        let st = match fstatat(dir, &c, libc::AT_SYMLINK_NOFOLLOW) {
            Ok(st) => st,
            Err(e) if e.raw_os_error() == Some(libc::ENOENT) && links > 0 => {
                return Err(bad_file(
                    path,
                    format!(
                        "it is a dangling symlink: `{}` on its path does not exist",
                        here.display()
                    ),
                ))
            }
            Err(e) => {
                return Err(bad_file(
                    path,
                    format!("`{}` on its path cannot be read: {e}", here.display()),
                ))
            }
        };
        let last = pending.is_empty();
        match st.st_mode & libc::S_IFMT {
            libc::S_IFLNK => {
                links += 1;
                if links > MAX_LINKS {
                    return Err(bad_file(
                        path,
                        format!("it is a symlink loop (more than {MAX_LINKS} links followed)"),
                    ));
                }
                check_node(path, &here, Node::Link, &st)?;
                let target = readlinkat(dir, &c).map_err(|e| io_error(path, e))?;
                if target.is_absolute() {
                    stack.truncate(1);
                }
                push_components(&mut pending, &target);
            }
            libc::S_IFDIR if !last => {
                let fd = openat(dir, &c, libc::O_PATH | libc::O_DIRECTORY | libc::O_NOFOLLOW)
                    .map_err(|e| io_error(path, e))?;
                let st = fstat(fd.as_raw_fd()).map_err(|e| io_error(path, e))?;
                check_node(path, &here, Node::Folder, &st)?;
                stack.push((fd, here));
            }
            libc::S_IFREG if last => {
                check_node(path, &here, Node::File, &st)?;
                let fd = openat(
                    dir,
                    &c,
                    libc::O_RDONLY | libc::O_NOFOLLOW | libc::O_NONBLOCK,
                )
                .map_err(|e| io_error(path, e))?;
                let now = fstat(fd.as_raw_fd()).map_err(|e| io_error(path, e))?;
                if (now.st_dev, now.st_ino) != (st.st_dev, st.st_ino)
                    || now.st_mode & libc::S_IFMT != libc::S_IFREG
                {
                    return Err(bad_file(path, "it was replaced while it was being opened"));
                }
                check_node(path, &here, Node::File, &now)?;
                return Ok((File::from(fd), here));
            }
            _ if last => {
                let via = if here == abs {
                    String::new()
                } else {
                    format!(" (it resolves to `{}`)", here.display())
                };
                return Err(bad_file(
                    path,
                    format!("it is {}, not a regular file{via}", file_type(st.st_mode)),
                ));
            }
            _ => {
                return Err(bad_file(
                    path,
                    format!(
                        "`{}` on its path is {}, not a folder",
                        here.display(),
                        file_type(st.st_mode)
                    ),
                ))
            }
        }
    }
    Err(bad_file(path, "it is a folder, not a regular file"))
}

/// Reads all of `file` (plugin `path`) into memory, refusing more than
/// [`MAX_PLUGIN_BYTES`].
pub fn read_capped(mut file: File, path: &Path) -> Result<Vec<u8>, PluginLoadError> {
    let too_big = |n: u64| {
        bad_file(
            path,
            format!(
                "it is {n} bytes, more than the {} MiB a plugin file may be",
                MAX_PLUGIN_BYTES >> 20
            ),
        )
    };
    let size = file.metadata().map_err(|e| io_error(path, e))?.len();
    if size > MAX_PLUGIN_BYTES {
        return Err(too_big(size));
    }
    let mut bytes = Vec::with_capacity(size as usize);
    (&mut file)
        .take(MAX_PLUGIN_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io_error(path, e))?;
    if bytes.len() as u64 > MAX_PLUGIN_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The SHA-256 of `bytes`, as 64 lowercase hexadecimal digits.
pub fn sha256_of(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The SHA-256 of a file, as 64 lowercase hexadecimal digits (for tools and tests; the
/// loader hashes the bytes it loads, [`sha256_of`]).
pub fn sha256_hex(path: &Path) -> std::io::Result<String> {
    Ok(sha256_of(&std::fs::read(path)?))
}

/// `expected` as a SHA-256 in lowercase hex, or [`PluginLoadError::BadPin`].
pub fn parse_pin(id: &str, expected: &str) -> Result<String, PluginLoadError> {
    let pin = expected.trim();
    if pin.len() != 64 || !pin.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(PluginLoadError::BadPin {
            id: id.to_string(),
            pin: expected.to_string(),
        });
    }
    Ok(pin.to_ascii_lowercase())
}

/// Checks that pin `expected` (hex, either case) of plugin `id` is `actual`, the SHA-256 of
/// the bytes loaded from `file`.
pub fn check_pin(
    id: &str,
    file: &Path,
    actual: &str,
    expected: &str,
) -> Result<(), PluginLoadError> {
    let pin = parse_pin(id, expected)?;
    if actual != pin {
        return Err(PluginLoadError::PinMismatch {
            id: id.to_string(),
            file: file.to_path_buf(),
            expected: pin,
            actual: actual.to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("seahelm-trust-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o755)).unwrap();
        d
    }

    fn mode(p: &Path, m: u32) {
        std::fs::set_permissions(p, std::fs::Permissions::from_mode(m)).unwrap();
    }

    fn refusal(p: &Path) -> String {
        open_checked(p).map(|_| ()).unwrap_err().to_string()
    }

    #[test]
    fn sha256_matches_the_fips_180_2_test_vector() {
        // FIPS 180-2, appendix B.1: SHA-256("abc").
        let d = scratch("sha");
        let f = d.join("abc");
        std::fs::write(&f, b"abc").unwrap();
        let want = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        assert_eq!(sha256_hex(&f).unwrap(), want);
        assert_eq!(sha256_of(b"abc"), want);
        check_pin("x", &f, want, &want.to_ascii_uppercase()).unwrap();
        let e = check_pin("x", &f, want, &"0".repeat(64)).unwrap_err();
        assert!(matches!(e, PluginLoadError::PinMismatch { .. }), "{e}");
        assert!(e.to_string().contains(want), "{e}");
        let e = check_pin("x", &f, want, "abc").unwrap_err();
        assert!(matches!(e, PluginLoadError::BadPin { .. }), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn writable_file_or_folder_is_refused() {
        let d = scratch("ww");
        let f = d.join("p.so");
        std::fs::write(&f, b"x").unwrap();
        mode(&f, 0o644);
        let (_, real) = open_checked(&f).unwrap();
        assert_eq!(real, f);

        mode(&f, 0o666);
        let e = refusal(&f);
        assert!(
            e.contains("world-writable") && e.contains("the plugin file"),
            "{e}"
        );
        mode(&f, 0o664);
        let e = refusal(&f);
        assert!(
            e.contains("group-writable") && e.contains("chmod g-w"),
            "{e}"
        );

        mode(&f, 0o644);
        mode(&d, 0o777);
        let e = refusal(&f);
        assert!(e.contains("world-writable") && e.contains("folder"), "{e}");
        // The sticky bit makes a world-writable folder safe (only owners replace entries).
        mode(&d, 0o1777);
        open_checked(&f).unwrap();
        mode(&d, 0o755);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_symlink_is_judged_by_its_own_folder_too() {
        let d = scratch("link");
        let (good, open) = (d.join("good"), d.join("open"));
        std::fs::create_dir(&good).unwrap();
        std::fs::create_dir(&open).unwrap();
        mode(&good, 0o755);
        let f = good.join("p.so");
        std::fs::write(&f, b"x").unwrap();
        mode(&f, 0o644);
        std::os::unix::fs::symlink(&f, open.join("p.so")).unwrap();
        // A relative link through `..` resolves the same way.
        std::os::unix::fs::symlink("../good/p.so", open.join("q.so")).unwrap();
        mode(&open, 0o755);
        assert_eq!(open_checked(&open.join("p.so")).unwrap().1, f);
        assert_eq!(open_checked(&open.join("q.so")).unwrap().1, f);
        mode(&open, 0o777);
        let e = refusal(&open.join("p.so"));
        assert!(
            e.contains(&format!("`{}`", open.display())) && e.contains("world-writable"),
            "{e}"
        );
        mode(&open, 0o755);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn loops_dangling_links_folders_and_fifos_are_not_plugin_files() {
        let d = scratch("kinds");
        std::os::unix::fs::symlink(d.join("b.so"), d.join("a.so")).unwrap();
        std::os::unix::fs::symlink(d.join("a.so"), d.join("b.so")).unwrap();
        assert!(refusal(&d.join("a.so")).contains("symlink loop"));
        std::os::unix::fs::symlink(d.join("gone"), d.join("dangling.so")).unwrap();
        assert!(refusal(&d.join("dangling.so")).contains("dangling symlink"));
        std::fs::create_dir(d.join("dir.so")).unwrap();
        assert!(refusal(&d.join("dir.so")).contains("is a folder, not a regular file"));
        let fifo = CString::new(d.join("fifo.so").as_os_str().as_bytes()).unwrap();
        // SAFETY: a NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o644) }, 0);
        // Never opened, so this does not block waiting for a writer.
        assert!(refusal(&d.join("fifo.so")).contains("FIFO"));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_file_owned_by_another_user_is_refused() {
        let d = scratch("owner");
        let f = d.join("p.so");
        std::fs::write(&f, b"x").unwrap();
        mode(&f, 0o644);
        // SAFETY: NUL-terminated path; failure (not privileged) is handled below.
        let c = CString::new(f.as_os_str().as_bytes()).unwrap();
        if unsafe { libc::chown(c.as_ptr(), 65534, 65534) } == 0 {
            let e = refusal(&f);
            assert!(
                e.contains("owned by uid 65534") && e.contains("chown"),
                "{e}"
            );
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_file_over_the_size_cap_is_refused_before_it_is_read() {
        let d = scratch("cap");
        let f = d.join("big.so");
        // Sparse: no disk space used, and the size check refuses it before any read.
        File::create(&f)
            .unwrap()
            .set_len(MAX_PLUGIN_BYTES + 1)
            .unwrap();
        mode(&f, 0o644);
        let (file, _) = open_checked(&f).unwrap();
        let e = read_capped(file, &f).unwrap_err().to_string();
        assert!(
            e.contains("268435457 bytes") && e.contains("256 MiB"),
            "{e}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
