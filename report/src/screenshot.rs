//! Screenshots of the report's figures in headless Chromium: what the tests check is drawn,
//! and what `examples/screenshots.rs` puts in the documentation.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What to tell whoever runs this without a browser.
pub const INSTALL_HINT: &str = "headless Chromium is needed to render the report's figures \
    and was not found on PATH (tried chromium, chromium-browser): install it, \
    e.g. `apt-get install -y chromium` on Debian";

/// The Chromium executable on PATH.
pub fn chromium() -> Result<PathBuf, String> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            let p = dir.join(name);
            if p.is_file() {
                return Ok(p);
            }
        }
    }
    Err(INSTALL_HINT.to_string())
}

/// The `width` and `height` attributes of an SVG file's root element, px.
pub fn svg_size(svg: &str) -> Option<(u32, u32)> {
    let root = &svg[svg.find("<svg")?..];
    let root = &root[..root.find('>')?];
    let attr = |name: &str| -> Option<u32> {
        let i = root.find(&format!(" {name}=\""))? + name.len() + 3;
        root[i..].split('"').next()?.parse().ok()
    };
    Some((attr("width")?, attr("height")?))
}

/// Renders `page` (an SVG or HTML file) at `width` × `height` px into `png`.
pub fn capture(page: &Path, png: &Path, width: u32, height: u32) -> Result<(), String> {
    let name = png.file_name().and_then(|n| n.to_str()).unwrap_or("shot");
    run(
        page,
        name,
        &[
            format!("--window-size={width},{height}"),
            format!("--screenshot={}", png.display()),
        ],
    )?;
    if !png.is_file() {
        return Err(format!("Chromium wrote no {}", png.display()));
    }
    Ok(())
}

/// The DOM of `page` once loaded and its scripts run, as Chromium serialises it.
pub fn dump_dom(page: &Path) -> Result<String, String> {
    run(page, "dom", &["--dump-dom".to_string()])
}

/// Runs headless Chromium on `page` with `extra` arguments; returns its standard output.
fn run(page: &Path, tag: &str, extra: &[String]) -> Result<String, String> {
    let exe = chromium()?;
    let page = std::fs::canonicalize(page).map_err(|e| format!("{}: {e}", page.display()))?;
    let profile =
        std::env::temp_dir().join(format!("seahelm-chromium-{}-{tag}", std::process::id()));
    let out_path = profile.with_extension("out");
    let out =
        std::fs::File::create(&out_path).map_err(|e| format!("{}: {e}", out_path.display()))?;
    let mut child = Command::new(&exe)
        .args([
            "--headless",
            // Chromium's sandbox refuses to run as root (containers, CI); the page is our own.
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
            "--force-device-scale-factor=1",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdout(out)
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break Some(s);
        }
        if started.elapsed() > Duration::from_secs(120) {
            child.kill().ok();
            child.wait().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    std::fs::remove_dir_all(&profile).ok();
    let stdout = std::fs::read_to_string(&out_path).unwrap_or_default();
    std::fs::remove_file(&out_path).ok();
    match status {
        None => Err(format!("{} did not finish within 120 s", exe.display())),
        Some(s) if !s.success() => Err(format!(
            "{} failed ({s}) on {}",
            exe.display(),
            page.display()
        )),
        Some(_) => Ok(stdout),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_size_of_a_plotters_svg() {
        let svg = "<svg width=\"1200\" height=\"340\" viewBox=\"0 0 1200 340\" xmlns=\"x\">";
        assert_eq!(super::svg_size(svg), Some((1200, 340)));
        assert_eq!(super::svg_size("<svg viewBox=\"0 0 1 1\">"), None);
    }
}
