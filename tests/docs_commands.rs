//! Every command shown in README.md and docs/*.md runs, as the marker before its block says.
//!
//! A shell block (```sh, ```bash, ```console) must have a marker, an HTML comment on the line
//! before it, or this test fails, so that no command reaches the documentation untested:
//!
//! - `<!-- docs-test: run -->`: each line runs with bash in a scratch directory that holds
//!   links to the crate's `worlds/` and `benches/`, with the `nfnav` this test was built with
//!   first on `PATH`, and must exit 0. `cargo run --release --example NAME [-- ARGS]` runs the
//!   example's debug build, which `cargo test` has already built (no release build is made in
//!   a test); `cargo test` itself is not run again from inside it.
//! - `<!-- docs-test: dry-run -->`: for commands of whole benchmark suites, which take minutes to
//!   hours. Each `nfnav bench` line is checked with `--dry-run` (every suite and world loaded and
//!   checked, the episodes counted, none run), in two parts so that the many commands that share
//!   suites load each suite once: its options, on the `paper` suite, and each suite it names, on
//!   its own. `cargo build --release` is not run (the test has its binary),
//!   `target/release/nfnav` is this `nfnav`, and `nfnav bench summarize` lines are not run (they
//!   read what the full run writes).
//! - `<!-- docs-test: skip (REASON) -->`: not run, for the reason given (e.g. it installs from
//!   the network).
//! - `<!-- docs-test: file NAME -->`: the block is written to NAME in the page's scratch
//!   directory, for the commands after it.
//! - `<!-- docs-test: output COMMAND -->` before a ```text block: COMMAND, run as above, prints
//!   exactly the block.
//!
//! The inline commands of whole benchmarks quoted beside the figures (`` `nfnav bench
//! worlds/suites/… --controller robust` ``) are checked the same way, when they are concrete
//! (no placeholder such as `SUITE.ron` or `[--a | --b]`). The README's Rust block must be the one
//! the crate documentation opens with, which `cargo test` runs as a doctest.
//!
//! `DOCS_TEST_TIMES=1 cargo test --test docs_commands -- --nocapture` prints each command's time.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const NFNAV: &str = env!("CARGO_BIN_EXE_nfnav");
/// No documented command may take longer than this in a debug build.
const TIMEOUT: Duration = Duration::from_secs(120);

/// A fenced block of a page, with the marker before it.
struct Block {
    page: String,
    line: usize,
    info: String,
    marker: Option<String>,
    text: String,
}

fn pages() -> Vec<PathBuf> {
    let mut pages = vec![Path::new(ROOT).join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .expect("docs/")
        .map(|e| e.expect("docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    pages.extend(docs);
    pages
}

fn page_name(path: &Path) -> String {
    path.strip_prefix(ROOT).unwrap_or(path).display().to_string()
}

fn blocks(path: &Path) -> Vec<Block> {
    let text = std::fs::read_to_string(path).expect("page");
    let lines: Vec<&str> = text.lines().collect();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let Some(info) = lines[i].trim_start().strip_prefix("```") else {
            i += 1;
            continue;
        };
        let start = i;
        let marker = lines[..start]
            .iter()
            .rev()
            .find(|l| !l.trim().is_empty())
            .and_then(|l| l.trim().strip_prefix("<!-- docs-test:"))
            .and_then(|l| l.strip_suffix("-->"))
            .map(|m| m.trim().to_string());
        let mut body = Vec::new();
        i += 1;
        while i < lines.len() && !lines[i].trim_start().starts_with("```") {
            body.push(lines[i]);
            i += 1;
        }
        i += 1;
        blocks.push(Block {
            page: page_name(path),
            line: start + 1,
            info: info.trim().to_string(),
            marker,
            text: body.join("\n") + "\n",
        });
    }
    blocks
}

fn is_shell(info: &str) -> bool {
    matches!(info, "sh" | "bash" | "console" | "shell")
}

/// The page's scratch directory: the crate's worlds (with the suites and noise profiles) where
/// the commands expect them.
fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("scratch directory");
    #[cfg(unix)]
    std::os::unix::fs::symlink(Path::new(ROOT).join("worlds"), dir.path().join("worlds")).expect("link");
    let bin = dir.path().join(".bin");
    std::fs::create_dir(&bin).expect("bin directory");
    #[cfg(unix)]
    std::os::unix::fs::symlink(NFNAV, bin.join("nfnav")).expect("link nfnav");
    dir
}

/// The examples' debug builds, next to this test's own directory (`target/debug/examples`).
fn examples_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    exe.parent().and_then(Path::parent).expect("target/debug").join("examples")
}

/// What a documented line becomes in the test, or why it is not run.
fn translate(line: &str, dry_run: bool) -> Result<String, &'static str> {
    let line = line.trim();
    if line == "cargo test" || line.starts_with("cargo test ") {
        return Err("the test suite this test is part of");
    }
    if line.starts_with("cargo build --release") {
        return Err("a release build; the test runs its own nfnav");
    }
    if let Some(rest) = line.strip_prefix("cargo run --release --example ") {
        let (name, args) = rest.split_once(' ').unwrap_or((rest, ""));
        let args = args.trim().strip_prefix("--").unwrap_or(args).trim();
        let built = examples_dir().join(name);
        let program = if built.exists() {
            built.display().to_string()
        } else {
            // Run on its own (`cargo test --test docs_commands`), the examples may not be built.
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            format!("{cargo} run --quiet --manifest-path {ROOT}/Cargo.toml --example {name} --")
        };
        return Ok(format!("{program} {args}"));
    }
    let line = line.replace("target/release/nfnav", "nfnav");
    if dry_run {
        if line.starts_with("nfnav bench summarize") {
            return Err("it reads the records the full run writes");
        }
        if !line.starts_with("nfnav bench ") {
            return Err("only benchmark commands run in a dry-run block");
        }
        return Ok(line.split(" #").next().unwrap_or(&line).trim_end().to_string());
    }
    Ok(line)
}

struct Ran {
    success: bool,
    stdout: String,
    stderr: String,
}

fn run(command: &str, dir: &Path) -> Ran {
    let path = format!("{}:{}", dir.join(".bin").display(), std::env::var("PATH").unwrap_or_default());
    let mut child = Command::new("bash")
        .args(["-c", &format!("set -o pipefail; {command}")])
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bash");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        out.read_to_string(&mut s).ok();
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        err.read_to_string(&mut s).ok();
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break Some(status);
        }
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            child.wait().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (stdout, mut stderr) = (out.join().unwrap(), err.join().unwrap());
    if status.is_none() {
        stderr.push_str(&format!("\n(killed after {} s)", TIMEOUT.as_secs()));
    }
    if std::env::var_os("DOCS_TEST_TIMES").is_some() {
        eprintln!("{:6.2} s  {command}", start.elapsed().as_secs_f64());
    }
    Ran { success: status.is_some_and(|s| s.success()), stdout, stderr }
}

/// Whether this nfnav has `bench --dry-run`.
fn has_dry_run() -> bool {
    let help = Command::new(NFNAV).args(["bench", "--help"]).output().expect("nfnav bench --help");
    String::from_utf8_lossy(&help.stdout).contains("--dry-run")
}

/// The inline code spans of a page that are concrete commands of whole benchmarks, with the
/// line each starts on (a span may wrap onto the next line).
fn inline_bench_commands(path: &Path) -> Vec<(usize, String)> {
    let text = std::fs::read_to_string(path).expect("page");
    let mut prose = String::new();
    let mut in_fence = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
            prose.push('\n');
        } else if !in_fence {
            prose.push_str(line);
            prose.push('\n');
        } else {
            prose.push('\n');
        }
    }
    let mut found = Vec::new();
    let mut at = 0;
    for (k, span) in prose.split('`').enumerate() {
        let line = prose[..at].matches('\n').count() + 1;
        at += span.len() + 1;
        let span = span.split_whitespace().collect::<Vec<_>>().join(" ");
        if k % 2 == 0 || !span.starts_with("nfnav bench ") || span.starts_with("nfnav bench summarize") {
            continue;
        }
        let placeholder = span.contains(['[', '…', '|', '<'])
            || span.split([' ', '/', '.']).any(|w| w.len() > 1 && w.chars().all(|c| c.is_ascii_uppercase()));
        if !placeholder {
            found.push((line, span));
        }
    }
    found
}

/// A documented `nfnav bench` command in its two dry-run checks: its options on the `paper`
/// suite, and the suites it names (bash expands its globs and braces).
fn bench_checks(command: &str, dir: &Path) -> Result<(String, Vec<String>), String> {
    let words = run(&format!("printf '%s\\n' {command}"), dir);
    if !words.success {
        return Err(words.stderr);
    }
    let words: Vec<&str> = words.stdout.lines().collect();
    let Some(["nfnav", "bench"]) = words.get(..2) else {
        return Err(format!("not an `nfnav bench` command: {command}"));
    };
    let mut suites = Vec::new();
    let mut rest = &words[2..];
    while let Some((w, more)) = rest.split_first() {
        if w.starts_with('-') {
            break;
        }
        suites.push(w.to_string());
        rest = more;
    }
    let options = rest.join(" ");
    Ok((format!("nfnav bench worlds/suites/paper.ron {options} --dry-run"), suites))
}

/// A page's benchmark commands: the lines of its dry-run blocks and its concrete inline ones.
fn bench_commands(page: &Path) -> (Vec<(String, String)>, usize) {
    let (mut commands, mut skipped) = (Vec::new(), 0);
    for block in blocks(page) {
        if block.marker.as_deref() != Some("dry-run") {
            continue;
        }
        for line in block.text.lines().filter(|l| !l.trim().is_empty() && !l.trim().starts_with('#')) {
            match translate(line, true) {
                Ok(c) => commands.push((format!("{}:{}", block.page, block.line), c)),
                Err(why) => {
                    eprintln!("{}:{}: not run ({why}): {line}", block.page, block.line);
                    skipped += 1;
                }
            }
        }
    }
    for (line, span) in inline_bench_commands(page) {
        commands.push((format!("{}:{line}", page_name(page)), span));
    }
    (commands, skipped)
}

/// Checks benchmark commands as dry runs: each one's options on the paper suite, then every
/// suite they name, once each. Returns how many ran and what failed.
fn check_bench_commands(commands: &[(String, String)]) -> (usize, Vec<String>) {
    let dir = scratch();
    let (mut ran, mut failures) = (0, Vec::new());
    let mut suites: Vec<String> = Vec::new();
    for (at, command) in commands {
        match bench_checks(command, dir.path()) {
            Ok((options, named)) => {
                let r = run(&options, dir.path());
                ran += 1;
                if !r.success {
                    failures.push(format!(
                        "{at}: `{command}`'s options, as `{options}`, failed:\n{}{}",
                        r.stdout, r.stderr
                    ));
                }
                for s in named {
                    if !suites.contains(&s) {
                        suites.push(s);
                    }
                }
            }
            Err(e) => failures.push(format!("{at}: `{command}`: {e}")),
        }
    }
    for s in suites {
        let r = run(&format!("nfnav bench {s} --dry-run"), dir.path());
        ran += 1;
        if !r.success {
            failures.push(format!(
                "the suite `{s}` of a documented command failed its dry run:\n{}{}",
                r.stdout, r.stderr
            ));
        }
    }
    (ran, failures)
}

#[test]
fn every_documented_command_runs() {
    let dry_run = has_dry_run();
    let (mut ran, mut skipped) = (0, 0);
    let mut benches = Vec::new();
    for page in pages() {
        let (commands, not_run) = bench_commands(&page);
        benches.extend(commands);
        skipped += not_run;
    }
    // The benchmark checks load whole suites, most of this test's time: on a thread of their
    // own, beside the pages' commands.
    let bench_checks = if dry_run {
        Some(std::thread::spawn(move || check_bench_commands(&benches)))
    } else {
        eprintln!("this nfnav has no `bench --dry-run`: {} benchmark commands not checked", benches.len());
        skipped += benches.len();
        None
    };
    let mut failures = Vec::new();
    for page in pages() {
        let dir = scratch();
        for block in blocks(&page) {
            let at = format!("{}:{}", block.page, block.line);
            let Some(marker) = &block.marker else {
                if is_shell(&block.info) {
                    failures.push(format!("{at}: a ```{} block without a docs-test marker", block.info));
                }
                continue;
            };
            let (kind, arg) = marker.split_once(' ').unwrap_or((marker.as_str(), ""));
            match kind {
                "skip" => skipped += 1,
                "dry-run" => {} // with the benchmark checks
                "file" => {
                    std::fs::write(dir.path().join(arg.trim()), &block.text).expect("write the block's file");
                }
                "run" => {
                    for line in
                        block.text.lines().filter(|l| !l.trim().is_empty() && !l.trim().starts_with('#'))
                    {
                        let command = match translate(line, false) {
                            Ok(c) => c,
                            Err(why) => {
                                eprintln!("{at}: not run ({why}): {line}");
                                skipped += 1;
                                continue;
                            }
                        };
                        let r = run(&command, dir.path());
                        ran += 1;
                        if !r.success {
                            failures.push(format!("{at}: `{command}` failed:\n{}{}", r.stdout, r.stderr));
                        }
                    }
                }
                "output" => {
                    let command = translate(arg.trim(), false).expect("an output block's command");
                    let r = run(&command, dir.path());
                    ran += 1;
                    if !r.success || r.stdout != block.text {
                        failures.push(format!(
                            "{at}: `{command}` printed\n{}{}\nwhere the page shows\n{}",
                            r.stdout, r.stderr, block.text
                        ));
                    }
                }
                other => failures.push(format!("{at}: unknown docs-test marker `{other}`")),
            }
        }
    }
    if let Some(checks) = bench_checks {
        let (n, bench_failures) = checks.join().expect("the benchmark checks");
        ran += n;
        failures.extend(bench_failures);
    }
    eprintln!("documented commands: {ran} run, {skipped} not run");
    assert!(
        failures.is_empty(),
        "{} documented commands failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_readme_rust_example_is_the_crate_docs_doctest() {
    let readme = blocks(&Path::new(ROOT).join("README.md"));
    let lib = std::fs::read_to_string(Path::new(ROOT).join("src/lib.rs")).expect("src/lib.rs");
    let doc: String = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n");
    let rust: Vec<&Block> = readme.iter().filter(|b| b.info == "rust").collect();
    assert!(!rust.is_empty(), "the README shows the controller in Rust");
    for b in rust {
        assert!(
            doc.contains(b.text.trim_end()),
            "README.md:{}: this Rust block is not in src/lib.rs's docs, where it would be tested",
            b.line
        );
    }
}

#[test]
fn the_readme_opens_with_the_two_commands() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).expect("README.md");
    let first = readme.find("\n## ").expect("a section");
    assert!(readme[first..].starts_with("\n## Two commands for a new machine"), "the README's first section");
    let block = &blocks(&Path::new(ROOT).join("README.md"))[0];
    let commands: Vec<&str> =
        block.text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')).collect();
    assert_eq!(commands, ["cargo run --release --example dynamic_target", "cargo test"]);
}

#[test]
fn no_page_refers_to_a_release_relatively() {
    let relative = [
        "previous release",
        "releases ago",
        "release ago",
        "this release",
        "the release before",
        "a release earlier",
        "earlier release",
        "last release",
    ];
    let mut found = Vec::new();
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("page").to_lowercase();
        for (n, line) in text.lines().enumerate() {
            for phrase in relative {
                if line.contains(phrase) {
                    found.push(format!("{}:{}: \"{phrase}\"", page_name(&page), n + 1));
                }
            }
        }
    }
    assert!(found.is_empty(), "name the version instead:\n{}", found.join("\n"));
}

/// A heading's anchor as GitHub makes it: lower case, spaces to hyphens, other punctuation gone.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

#[test]
fn every_relative_link_resolves() {
    let mut broken = Vec::new();
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("page");
        let mut rest = text.as_str();
        while let Some(i) = rest.find("](") {
            rest = &rest[i + 2..];
            let Some(end) = rest.find(')') else { break };
            let target = &rest[..end];
            if target.contains("://") || target.is_empty() {
                continue;
            }
            let (file, fragment) = target.split_once('#').unwrap_or((target, ""));
            let file = if file.is_empty() { page.clone() } else { page.parent().unwrap().join(file) };
            if !file.exists() {
                broken.push(format!("{}: {target}: no such file", page_name(&page)));
                continue;
            }
            if !fragment.is_empty() {
                let linked = std::fs::read_to_string(&file).unwrap_or_default();
                let found = linked
                    .lines()
                    .filter_map(|l| l.strip_prefix('#'))
                    .map(|l| anchor(l.trim_start_matches('#')))
                    .any(|a| a == fragment);
                if !found {
                    broken.push(format!("{}: {target}: no such heading", page_name(&page)));
                }
            }
        }
    }
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}
