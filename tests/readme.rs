//! No dead links: every relative link and image of the README and of every guide page (`docs/`)
//! points at a file of the repository (relative to its page) and, where it names one, at a
//! heading of that page; the guide's index reaches every page; every `scenes/...toml` path and
//! every file a command-line example names exists; and every `docs/` path a scene or a source
//! comment cites exists, headings included.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::{Component, Path, PathBuf};

/// The repository's root.
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The README and every Markdown page under `docs/`, with their paths.
fn pages() -> Vec<(PathBuf, String)> {
    let mut out = vec![(root().join("README.md"), read(&root().join("README.md")))];
    let mut stack = vec![root().join("docs")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "md") {
                let text = read(&path);
                out.push((path, text));
            }
        }
    }
    out.sort();
    out
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A path relative to the root, for messages.
fn shown(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// GitHub's anchor for a heading: lower case, punctuation but `-` and `_` dropped, spaces to `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The lines of a page outside fenced code blocks.
fn prose(markdown: &str) -> impl Iterator<Item = &str> {
    let mut fenced = false;
    markdown.lines().filter(move |line| {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            return false;
        }
        !fenced
    })
}

/// The anchors of a page's headings, as GitHub makes them (a repeated one gets `-1`, `-2`, ...).
fn anchors(markdown: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for line in prose(markdown).filter(|l| l.starts_with('#')) {
        let base = slug(line.trim_start_matches('#'));
        let seen = out
            .iter()
            .filter(|a| **a == base || a.strip_prefix(&format!("{base}-")).is_some_and(is_count))
            .count();
        out.push(if seen == 0 {
            base
        } else {
            format!("{base}-{seen}")
        });
    }
    out
}

fn is_count(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_digit())
}

/// The prose of a page (outside fenced blocks) without its inline code spans, which may run
/// over a line break.
fn without_code(markdown: &str) -> String {
    let prose: Vec<&str> = prose(markdown).collect();
    prose
        .join("\n")
        .split('`')
        .step_by(2)
        .collect::<Vec<_>>()
        .join(" ")
}

/// The inline code spans of a page's prose, each on one line.
fn code_spans(markdown: &str) -> Vec<String> {
    let prose: Vec<&str> = prose(markdown).collect();
    let text = prose.join("\n");
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(|s| s.replace('\n', " "))
        .collect()
}

/// The targets of the Markdown links `[text](target)` and images `![alt](target)` outside code.
fn links(markdown: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in without_code(markdown).lines() {
        for part in line.split("](").skip(1) {
            if let Some(end) = part.find(')') {
                out.push(part[..end].to_string());
            }
        }
    }
    out
}

/// `path` with `.` and `..` resolved, or `None` where it climbs out of the root.
fn inside_root(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out.starts_with(root()).then_some(out)
}

/// What is wrong with a link `target` on the page `page`, if anything.
fn dead(page: &Path, text: &str, target: &str) -> Option<String> {
    if target.starts_with("http://") || target.starts_with("https://") {
        return None;
    }
    let (path, anchor) = match target.split_once('#') {
        Some((path, anchor)) => (path, Some(anchor)),
        None => (target, None),
    };
    let (file, text) = if path.is_empty() {
        (page.to_path_buf(), text.to_string())
    } else {
        if path.starts_with('/') {
            return Some(format!("{target} (absolute)"));
        }
        let Some(file) = inside_root(&page.parent().unwrap().join(path)) else {
            return Some(format!("{target} (outside the repository)"));
        };
        if !file.exists() {
            return Some(format!("{target} (no such file)"));
        }
        let text = match anchor {
            Some(_) => read(&file),
            None => String::new(),
        };
        (file, text)
    };
    match anchor {
        Some(anchor) if !anchors(&text).iter().any(|a| a == anchor) => Some(format!(
            "{target} (no heading #{anchor} in {})",
            shown(&file)
        )),
        _ => None,
    }
}

#[test]
fn every_relative_link_resolves() {
    let mut dead_links = Vec::new();
    let mut count = 0;
    for (page, text) in pages() {
        for target in links(&text) {
            count += 1;
            if let Some(why) = dead(&page, &text, &target) {
                dead_links.push(format!("{}: {why}", shown(&page)));
            }
        }
    }
    assert!(count > 80, "{count} links");
    assert!(dead_links.is_empty(), "dead links: {dead_links:#?}");
}

#[test]
fn the_guide_is_reachable_from_the_readme() {
    let readme = read(&root().join("README.md"));
    assert!(links(&readme).iter().any(|l| l == "docs/README.md"));
    let index = read(&root().join("docs/README.md"));
    let linked: Vec<String> = links(&index)
        .iter()
        .map(|l| l.split('#').next().unwrap().to_string())
        .collect();
    let mut unlinked = Vec::new();
    for (page, _) in pages() {
        let Ok(name) = page.strip_prefix(root().join("docs")) else {
            continue;
        };
        let name = name.display().to_string();
        if name != "README.md" && !linked.contains(&name) {
            unlinked.push(name);
        }
    }
    assert!(unlinked.is_empty(), "not in docs/README.md: {unlinked:?}");
}

/// The characters of a path as the pages write one.
fn path_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '/')
}

/// Every path through `scenes/` a page names: `scenes/arai/ptp.toml`,
/// `examples/brake_pd/scenes/swing_and_hold.toml`, `scenes/hong/`.
fn scene_paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find("scenes/").map(|i| from + i) {
        let start = text[..i]
            .char_indices()
            .rev()
            .take_while(|(_, c)| path_char(*c))
            .last()
            .map_or(i, |(j, _)| j);
        let end = text[i..]
            .find(|c| !path_char(c))
            .map_or(text.len(), |j| i + j);
        from = end;
        let path = text[start..end].trim_end_matches('.');
        let next = text[end..].chars().next();
        if matches!(next, Some('{' | '*' | '<')) || path.starts_with('/') {
            continue; // a pattern: `table1/q{target}_from_q{start}.toml`
        }
        if path.ends_with(".toml") || path.ends_with('/') {
            out.push(path.to_string());
        }
    }
    out
}

/// Where a page's path can be: the root, or the crate of an example (`examples/brake_pd/`),
/// whose own paths a snippet of its code writes from there.
fn exists_in_repo(path: &str) -> bool {
    if root().join(path).exists() {
        return true;
    }
    std::fs::read_dir(root().join("examples"))
        .unwrap()
        .any(|e| e.unwrap().path().join(path).exists())
}

#[test]
fn every_scene_the_pages_name_exists() {
    let mut missing = Vec::new();
    let mut count = 0;
    for (page, text) in pages() {
        for path in scene_paths(&text) {
            count += 1;
            if !exists_in_repo(&path) {
                missing.push(format!("{}: {path}", shown(&page)));
            }
        }
    }
    assert!(count > 50, "{count} scene paths");
    assert!(missing.is_empty(), "{missing:#?}");
}

/// The command lines of a page: every line of a fenced block and every inline code span that
/// starts with one of the commands below, without its `#` comment.
fn command_lines(markdown: &str) -> Vec<String> {
    const COMMANDS: [&str; 6] = ["underarm ", "cargo ", "xvfb-run ", "cp ", "python ", "./"];
    let mut candidates = code_spans(markdown);
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if fenced {
            candidates.push(line.trim().to_string());
        }
    }
    candidates
        .into_iter()
        .map(|l| l.split(" #").next().unwrap().trim().to_string())
        .filter(|l| COMMANDS.iter().any(|c| l.starts_with(c)))
        .collect()
}

/// What is missing of the files a command line names: its program where that is a path
/// (`./scripts/test`), every argument that is a path into the repository's own folders
/// (`scenes/...`, `examples/...`, `python/...`), `--example NAME` and `--bench NAME`.
/// Outputs (`--out DIR`, `--save`, `--screenshot`) and names a user makes (`my.toml`) are not
/// looked for.
fn missing_files(command: &str) -> Vec<String> {
    const FOLDERS: [&str; 10] = [
        "app", "assets", "benches", "control", "docs", "examples", "python", "scenes", "scripts",
        "tests",
    ];
    let words: Vec<&str> = command.split_whitespace().collect();
    let mut out = Vec::new();
    let mut check = |path: String| {
        if !exists_in_repo(&path) {
            out.push(path);
        }
    };
    if words[0].starts_with("./") {
        check(words[0].to_string());
    }
    for (i, word) in words.iter().enumerate().skip(1) {
        let flag = words[i - 1];
        if matches!(flag, "--out" | "--save" | "--screenshot") {
            continue;
        }
        match flag {
            "--example" => check(format!("examples/{word}.rs")),
            "--bench" => check(format!("benches/{word}.rs")),
            _ => {
                let path = word.trim_start_matches("./");
                let first = path.split('/').next().unwrap();
                if path.contains('/') && FOLDERS.contains(&first) && !path.contains('[') {
                    check(path.to_string());
                }
            }
        }
    }
    out
}

#[test]
fn every_file_a_command_line_names_exists() {
    let mut missing = Vec::new();
    let mut count = 0;
    for (page, text) in pages() {
        for command in command_lines(&text) {
            count += 1;
            for path in missing_files(&command) {
                missing.push(format!("{}: `{command}`: {path}", shown(&page)));
            }
        }
    }
    assert!(count > 40, "{count} command lines");
    assert!(missing.is_empty(), "{missing:#?}");
}

/// The files whose comments cite the guide: scenes (the project's and the examples') and the
/// Rust sources of the crates, tests, benches and examples.
fn citing_files() -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack: Vec<PathBuf> = ["scenes", "examples", "app", "control", "tests", "benches"]
        .iter()
        .map(|d| root().join(d))
        .collect();
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "toml" || e == "rs")
                && path
                    .file_name()
                    .is_some_and(|n| n != "Cargo.toml" && n != "readme.rs")
            {
                out.push(path);
            }
        }
    }
    out
}

#[test]
fn docs_the_scenes_and_sources_cite_exist() {
    let mut dead_citations = Vec::new();
    let mut count = 0;
    for path in citing_files() {
        let text = read(&path);
        for part in text.split("docs/").skip(1) {
            let cited: String = part
                .chars()
                .take_while(|c| path_char(*c) || *c == '#')
                .collect();
            let cited = cited.trim_end_matches('.');
            if cited.is_empty() {
                continue;
            }
            count += 1;
            let docs = root().join("docs").join("README.md");
            if let Some(why) = dead(&docs, "", cited) {
                dead_citations.push(format!("{}: docs/{why}", shown(&path)));
            }
        }
    }
    assert!(count > 10, "{count} citations");
    assert!(dead_citations.is_empty(), "{dead_citations:#?}");
}

#[test]
fn the_slug_is_githubs() {
    assert_eq!(
        slug(" Arai & Tachi 1991: brake-switching control of the passive joint"),
        "arai--tachi-1991-brake-switching-control-of-the-passive-joint"
    );
    assert_eq!(
        slug("The window: `underarm view`"),
        "the-window-underarm-view"
    );
    assert_eq!(
        anchors("# Speed\n## Speed\n```\n# not a heading\n```\n## Speed"),
        ["speed", "speed-1", "speed-2"]
    );
}

#[test]
fn the_checks_catch_what_they_are_for() {
    let page = root().join("docs").join("README.md");
    assert_eq!(dead(&page, "", "scenes.md"), None);
    assert_eq!(dead(&page, "", "scenes.md#controllers"), None);
    assert!(dead(&page, "", "scenes.md#no-such-heading").is_some());
    assert!(dead(&page, "", "images/none.png").is_some());
    assert!(dead(&page, "", "../../outside.md").is_some());
    assert!(dead(&page, "# Here\n", "#here").is_none());
    assert_eq!(
        scene_paths("`underarm run scenes/arai/ptp.toml` and examples/brake_pd/scenes/x.toml."),
        ["scenes/arai/ptp.toml", "examples/brake_pd/scenes/x.toml"]
    );
    assert_eq!(
        missing_files("underarm render scenes/none.toml --out out/bb"),
        ["scenes/none.toml"]
    );
    assert_eq!(
        missing_files("cargo run --release --example none"),
        ["examples/none.rs"]
    );
    assert!(missing_files("cp scenes/default.toml my.toml").is_empty());
    assert_eq!(
        command_lines("see `underarm check\nx`\n```sh\nunderarm run my.toml   # a comment\n```"),
        ["underarm check x", "underarm run my.toml"]
    );
}
