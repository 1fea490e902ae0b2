//! Whether a plugin file may be trusted: not replaceable by anyone (world-writable), and,
//! when the vehicle file pins it, byte-for-byte the file that was pinned.
//!
//! Loading a `.so` runs its code with the executive's privileges, so these checks run
//! before the library is opened.

use super::error::PluginLoadError;
use sha2::{Digest, Sha256};
use std::io::Read;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;

const WORLD_WRITABLE: u32 = 0o002;

/// Refuses `path` when the file it resolves to, or the folder holding that file, is
/// world-writable. Symlinks are followed: the file that would be loaded is what counts.
pub fn refuse_world_writable(path: &Path) -> Result<(), PluginLoadError> {
    let io_err = |e: std::io::Error| PluginLoadError::Unloadable {
        file: path.to_path_buf(),
        reason: e.to_string(),
    };
    let real = std::fs::canonicalize(path).map_err(io_err)?;
    let mode = std::fs::metadata(&real)
        .map_err(io_err)?
        .permissions()
        .mode();
    if mode & WORLD_WRITABLE != 0 {
        return Err(PluginLoadError::WorldWritable {
            file: path.to_path_buf(),
            what: "the plugin file".to_string(),
            mode: mode & 0o7777,
        });
    }
    if let Some(folder) = real.parent() {
        let mode = std::fs::metadata(folder)
            .map_err(io_err)?
            .permissions()
            .mode();
        if mode & WORLD_WRITABLE != 0 {
            return Err(PluginLoadError::WorldWritable {
                file: path.to_path_buf(),
                what: format!("its folder `{}`", folder.display()),
                mode: mode & 0o7777,
            });
        }
    }
    Ok(())
}

/// The SHA-256 of a file, as 64 lowercase hexadecimal digits.
pub fn sha256_hex(path: &Path) -> std::io::Result<String> {
    let mut file = std::fs::File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.update(&buf[..n]);
    }
    Ok(hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// Checks that `expected` is a SHA-256 in hex (either case) and that `path` hashes to it.
pub fn verify_sha256(id: &str, path: &Path, expected: &str) -> Result<(), PluginLoadError> {
    let pin = expected.trim();
    if pin.len() != 64 || !pin.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(PluginLoadError::BadPin {
            id: id.to_string(),
            pin: expected.to_string(),
        });
    }
    let actual = sha256_hex(path).map_err(|e| PluginLoadError::Unloadable {
        file: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    if actual != pin.to_ascii_lowercase() {
        return Err(PluginLoadError::PinMismatch {
            id: id.to_string(),
            file: path.to_path_buf(),
            expected: pin.to_ascii_lowercase(),
            actual,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("seahelm-trust-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o755)).unwrap();
        d
    }

    #[test]
    fn sha256_matches_the_fips_180_2_test_vector() {
        // FIPS 180-2, appendix B.1: SHA-256("abc").
        let d = scratch("sha");
        let f = d.join("abc");
        std::fs::write(&f, b"abc").unwrap();
        let want = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        assert_eq!(sha256_hex(&f).unwrap(), want);
        verify_sha256("x", &f, &want.to_ascii_uppercase()).unwrap();
        let e = verify_sha256("x", &f, &"0".repeat(64)).unwrap_err();
        assert!(matches!(e, PluginLoadError::PinMismatch { .. }), "{e}");
        assert!(e.to_string().contains(want), "{e}");
        let e = verify_sha256("x", &f, "abc").unwrap_err();
        assert!(matches!(e, PluginLoadError::BadPin { .. }), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn world_writable_file_or_folder_is_refused() {
        let d = scratch("ww");
        let f = d.join("p.so");
        std::fs::write(&f, b"x").unwrap();
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o644)).unwrap();
        refuse_world_writable(&f).unwrap();

        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o666)).unwrap();
        let e = refuse_world_writable(&f).unwrap_err().to_string();
        assert!(
            e.contains("world-writable") && e.contains("the plugin file"),
            "{e}"
        );

        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o644)).unwrap();
        std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o777)).unwrap();
        let e = refuse_world_writable(&f).unwrap_err().to_string();
        assert!(
            e.contains("world-writable") && e.contains("its folder"),
            "{e}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
