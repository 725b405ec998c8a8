//! No dead links: every relative link and image of the README points at a file of the
//! repository or a heading of the README, and every `docs/` path a scene's comments cite exists.

use std::path::Path;

const README: &str = include_str!("../README.md");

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

/// The targets of the Markdown links `[text](target)` and images `![alt](target)` outside code.
fn links(markdown: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        for part in line.split("](").skip(1) {
            if let Some(end) = part.find(')') {
                out.push(part[..end].to_string());
            }
        }
    }
    out
}

#[test]
fn every_relative_link_resolves() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let anchors: Vec<String> = README
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(|l| slug(l.trim_start_matches('#')))
        .collect();
    let found = links(README);
    assert!(found.len() > 10, "{found:?}");
    let mut dead = Vec::new();
    for target in found {
        if target.starts_with("http://") || target.starts_with("https://") {
            continue;
        }
        match target.strip_prefix('#') {
            Some(anchor) => {
                if !anchors.iter().any(|a| a == anchor) {
                    dead.push(target);
                }
            }
            None => {
                let path = target.split('#').next().unwrap_or_default();
                if !root.join(path).exists() {
                    dead.push(target);
                }
            }
        }
    }
    assert!(dead.is_empty(), "dead links in README.md: {dead:?}");
}

#[test]
fn docs_the_scenes_cite_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dead = Vec::new();
    let mut stack = vec![root.join("scenes")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for part in text.split("docs/").skip(1) {
                let name: String = part
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '/'))
                    .collect();
                let name = name.trim_end_matches('.');
                if !root.join("docs").join(name).exists() {
                    dead.push(format!("{}: docs/{name}", path.display()));
                }
            }
        }
    }
    assert!(dead.is_empty(), "{dead:?}");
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
}
