//! Writes the report of a run folder and a PNG screenshot of each of its figures, rendered by
//! headless Chromium and stored as small palette PNGs:
//!
//! ```sh
//! cargo run --release -p seahelm-report --example screenshots -- RUN_DIR OUT_DIR
//! ```
//!
//! `docs/figures/` is made this way from AS5M062 (docs/TUTORIAL.md, "The figures").

use seahelm_report::{generate, png, screenshot};
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [run, out] = args.as_slice() else {
        eprintln!("usage: screenshots RUN_DIR OUT_DIR");
        return ExitCode::from(2);
    };
    match shoot(run, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn shoot(run: &std::path::Path, out: &std::path::Path) -> Result<(), String> {
    let svgs = generate(run).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut total = 0;
    for svg in &svgs {
        let text = std::fs::read_to_string(svg).map_err(|e| format!("{}: {e}", svg.display()))?;
        let (w, h) = screenshot::svg_size(&text)
            .ok_or_else(|| format!("{}: no width and height", svg.display()))?;
        let shot = std::env::temp_dir().join(format!("seahelm-shot-{}.png", std::process::id()));
        screenshot::capture(svg, &shot, w, h)?;
        let bytes = std::fs::read(&shot).map_err(|e| format!("{}: {e}", shot.display()))?;
        std::fs::remove_file(&shot).ok();
        let img = png::decode(&bytes)?;
        let small = png::encode_palette(&img);
        let name = svg.with_extension("png");
        let name = name.file_name().unwrap_or_default();
        let dest = out.join(name);
        std::fs::write(&dest, &small).map_err(|e| format!("{}: {e}", dest.display()))?;
        total += small.len();
        println!("{} ({} KB)", dest.display(), small.len() / 1024);
    }
    println!("{} figures, {} KB", svgs.len(), total / 1024);
    Ok(())
}
