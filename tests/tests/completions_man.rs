//! Shell completions and manual pages through the binary, against the subcommands that
//! `seahelm --help` lists; and the README's command table, which must list every one.

mod common;

use std::path::Path;
use std::process::Command;

/// The subcommands `seahelm --help` lists (without clap's own `help`).
fn subcommands() -> Vec<String> {
    let o = common::seahelm(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let help = common::stdout(&o);
    let names: Vec<String> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .filter(|n| n != "help")
        .collect();
    assert!(
        names.len() >= 12,
        "the --help lists the subcommands:\n{help}"
    );
    names
}

#[test]
fn the_bash_completion_offers_every_subcommand() {
    let o = common::seahelm(&["completions", "bash"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let script = common::stdout(&o);
    assert!(script.contains("complete -F _seahelm"), "{script}");
    for name in subcommands() {
        // The case arm that completes the subcommand's own options.
        assert!(
            script.contains(&format!("seahelm,{name})")),
            "the bash completion misses `{name}`"
        );
    }
    // Nothing hidden is offered.
    assert!(!script.contains("__conformance-child"));
    // Each other shell gets a script of its own.
    for (shell, says) in [
        ("zsh", "#compdef seahelm"),
        ("fish", "complete -c seahelm"),
        ("elvish", "edit:completion:arg-completer[seahelm]"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let o = common::seahelm(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}");
        assert!(common::stdout(&o).contains(says), "{shell}");
    }
    let bad = common::seahelm(&["completions", "tcsh"]);
    assert_eq!(
        bad.status.code(),
        Some(2),
        "an unknown shell is a usage error"
    );
}

/// The roff of `page` is well formed for groff (no warning at the strictest level), when
/// groff is installed; its title and sections are checked in any case.
fn assert_valid_roff(page: &Path, title: &str) {
    let text = std::fs::read_to_string(page).expect("the page is readable");
    assert!(
        text.lines()
            .any(|l| l.starts_with(&format!(".TH {title} 1 "))),
        "{}: no .TH {title} 1:\n{text}",
        page.display()
    );
    for section in ["NAME", "SYNOPSIS", "DESCRIPTION"] {
        assert!(
            text.lines().any(|l| l == format!(".SH {section}")),
            "{}: no {section} section",
            page.display()
        );
    }
    if let Ok(o) = Command::new("groff")
        // -k: UTF-8 input through preconv, as man(1) reads a page.
        .args(["-k", "-man", "-Tutf8", "-ww", "-z"])
        .arg(page)
        .output()
    {
        assert!(o.status.success(), "groff fails on {}", page.display());
        let warnings = String::from_utf8_lossy(&o.stderr);
        assert!(warnings.is_empty(), "{}: {warnings}", page.display());
    }
}

#[test]
fn the_manual_page_lists_every_subcommand_and_parses() {
    let dir = tempfile::tempdir().expect("a temp folder");
    let o = common::seahelm(&["man"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let page = dir.path().join("printed.1");
    std::fs::write(&page, common::stdout(&o)).expect("a scratch file");
    assert_valid_roff(&page, "seahelm");
    let roff = common::stdout(&o);
    let listed: String = roff
        .split(".SH SUBCOMMANDS")
        .nth(1)
        .and_then(|rest| rest.split("\n.SH ").next())
        .expect("a SUBCOMMANDS section")
        .to_string();
    let names = subcommands();
    for name in &names {
        // roff escapes the hyphen of `seahelm-run(1)`.
        assert!(
            listed.contains(&format!("seahelm\\-{name}(1)")),
            "SUBCOMMANDS misses `{name}`:\n{listed}"
        );
    }

    // --out: one page per subcommand, each well formed, and what was written on stdout.
    let o = common::seahelm(&["man", "--out", &dir.path().display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert_eq!(common::stdout(&o).lines().count(), names.len() + 1);
    assert_valid_roff(&dir.path().join("seahelm.1"), "seahelm");
    for name in &names {
        assert_valid_roff(
            &dir.path().join(format!("seahelm-{name}.1")),
            &format!("seahelm-{name}"),
        );
    }
    // Every page SUBCOMMANDS refers to was written.
    for line in listed.lines().filter(|l| l.ends_with("(1)")) {
        let page = line.trim_end_matches("(1)").replace("\\-", "-");
        assert!(
            dir.path().join(format!("{page}.1")).is_file(),
            "seahelm(1) refers to {page}(1), which was not written"
        );
    }
    let missing = dir.path().join("no-such-folder");
    let o = common::seahelm(&["man", "--out", &missing.display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_readme_command_table_lists_every_subcommand() {
    let readme =
        std::fs::read_to_string(common::root().join("README.md")).expect("README.md is readable");
    let rows: Vec<&str> = readme
        .lines()
        .filter(|l| l.starts_with("| `seahelm "))
        .collect();
    for name in subcommands() {
        assert!(
            rows.iter()
                .any(|r| r.starts_with(&format!("| `seahelm {name}"))),
            "README's command table has no row for `seahelm {name}`"
        );
    }
}
