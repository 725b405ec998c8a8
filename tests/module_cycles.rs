//! No import cycle between the source files of the workspace's crates (issue 21): each file's
//! imports are read, resolved to the files that define what they name, and every strongly
//! connected set of two or more files is listed with the lines that tie it.
//!
//! Each `.rs` file is a module, found as rustc finds it: from the crate root (`lib.rs`) through
//! its `mod name;` declarations (`name.rs` or `name/mod.rs` beside or below the declaring file);
//! declaring a child is no edge. A file's edges come from
//! - `use` trees, `pub use` re-exports included: paths starting with `crate::`, `self::`,
//!   `super::`, a child module, or a name an earlier `use` of the file brought in;
//! - paths of two or more segments in code starting the same way (`crate::a::b::f()`,
//!   `super::Item`, `child::f()`).
//!
//! A path leads to the file that defines what it names: its deepest module file, or, where that
//! file only re-exports the name (`pub use paper::PaperFigure` in `plot/mod.rs`), on through
//! the re-export to the defining file. A `use` binding a module only (`use crate::plot;`) is no
//! edge by itself; the paths through it are.
//!
//! Parents and children: a file's use of its own ancestors' items (`super::Item` defined in
//! the parent's `mod.rs`) is allowed. The parent is the module's face: it declares the children
//! and re-exports their items (those re-exports are edges), and its private items are, by
//! Rust's privacy rules, the shared part of the module meant for its children; counting both
//! directions would make every module with a shared helper a cycle. Because re-exports are
//! followed to their defining file, two siblings that use each other through their parent
//! (`super::A` in `b.rs`, `super::B` in `a.rs`) are still a cycle. What this leaves unseen: a
//! parent's own code that uses a child `a.rs` which in turn uses the parent's item, or a child
//! reaching a sibling only through code (not a re-export) in the parent.
//!
//! Stripped before reading: comments and doc comments (intra-doc links are no import), string
//! and char literals, and the item, statement or field after each exact `#[cfg(test)]` (a
//! `#[cfg(test)] mod x;` drops the file `x`). Limits: `#[path]` attributes, inline `mod x {..}`
//! blocks outside tests, macros (textual scope, `$crate`), `cfg(any(test, ..))` and names
//! brought in by globs (`use a::*` is an edge to `a`, its names are not followed) are not
//! understood. Other crates' paths (`underarm_control::..`) are no edge: Cargo refuses cycles
//! between crates.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A leaf of a `use` tree: its path and the name it binds (`None` for globs and `_`).
type Leaf = (Vec<String>, Option<String>);

/// One token of stripped source: an identifier or one punctuation character (`::` is two `:`).
#[derive(Clone, Debug, PartialEq)]
struct Token {
    text: String,
    line: usize,
}

/// A module file: where it is, what it declares, its stripped tokens.
struct File {
    /// Path as shown in reports, e.g. `app/src/plot/paper.rs`.
    shown: String,
    tokens: Vec<Token>,
    children: Vec<String>,
}

/// One import: from a file to another, where, and the path as written.
#[derive(Clone, Debug)]
struct Edge {
    to: Vec<String>,
    line: usize,
    written: String,
}

/// A crate's module tree: module path (`["plot", "paper"]`) to its file.
struct Crate {
    files: BTreeMap<Vec<String>, File>,
}

impl Crate {
    /// Reads the crate rooted at `root` (a `lib.rs`), `shown` prefixing its reported paths.
    fn load(root: &Path, shown: &str) -> Crate {
        let mut files = BTreeMap::new();
        let mut todo = vec![(Vec::new(), root.to_path_buf(), shown.to_string())];
        while let Some((module, path, shown)) = todo.pop() {
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let tokens = strip_test_items(tokenize(&strip(&text)));
            let children = declared_children(&tokens);
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or_default();
            let owns_dir = matches!(name, "lib.rs" | "main.rs" | "mod.rs");
            let (dir, shown_dir) = if owns_dir {
                (path.parent().unwrap().to_path_buf(), parent_shown(&shown))
            } else {
                let stem = name.trim_end_matches(".rs");
                (
                    path.with_file_name(stem),
                    format!("{}/{stem}", parent_shown(&shown)),
                )
            };
            for child in &children {
                let (file, shown) = child_file(&dir, &shown_dir, child)
                    .unwrap_or_else(|| panic!("{shown}: no file for `mod {child};`"));
                let mut path = module.clone();
                path.push(child.clone());
                todo.push((path, file, shown));
            }
            files.insert(
                module,
                File {
                    shown,
                    tokens,
                    children,
                },
            );
        }
        Crate { files }
    }

    /// The deepest module file `path` (absolute segments) names.
    fn module_of(&self, path: &[String]) -> Vec<String> {
        let mut found = Vec::new();
        for segment in path {
            let mut next = found.clone();
            next.push(segment.clone());
            if !self.files.contains_key(&next) {
                break;
            }
            found = next;
        }
        found
    }

    /// The names each file's `use` declarations bind, as absolute paths.
    fn imports(&self) -> BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>> {
        let mut all = BTreeMap::new();
        for (module, file) in &self.files {
            let mut names = BTreeMap::new();
            for (_, leaves) in uses(&file.tokens) {
                for (path, alias) in leaves {
                    if let (Some(absolute), Some(alias)) =
                        (self.absolute(module, file, &names, &path), alias)
                    {
                        names.insert(alias, absolute);
                    }
                }
            }
            all.insert(module.clone(), names);
        }
        all
    }

    /// The module file that defines what `path` (absolute) names: its deepest module, or where
    /// that module's `use` of the next segment leads.
    fn defining(
        &self,
        imports: &BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>>,
        path: &[String],
    ) -> Vec<String> {
        let mut path = path.to_vec();
        for _ in 0..32 {
            let module = self.module_of(&path);
            let Some(next) = path
                .get(module.len())
                .and_then(|name| imports[&module].get(name))
            else {
                return module;
            };
            let mut redirected = next.clone();
            redirected.extend(path[module.len() + 1..].iter().cloned());
            if redirected == path {
                return module;
            }
            path = redirected;
        }
        self.module_of(&path)
    }

    /// Every file's imports: the files defining what it names, its own ancestors left out.
    fn edges(&self) -> BTreeMap<Vec<String>, Vec<Edge>> {
        let imports = self.imports();
        let mut all = BTreeMap::new();
        for (module, file) in &self.files {
            let mut edges = Vec::new();
            let mut push = |path: &[String], line: usize, written: String| {
                let to = self.defining(&imports, path);
                if !module.starts_with(&to) {
                    edges.push(Edge { to, line, written });
                }
            };
            let names = &imports[module];
            let tokens = &file.tokens;
            let use_spans = uses(tokens);
            for (line, leaves) in &use_spans {
                for (path, _) in leaves {
                    let Some(absolute) = self.absolute(module, file, names, path) else {
                        continue;
                    };
                    // A `use` that binds a module only is no edge; the paths through it are.
                    if self.module_of(&absolute).len() < absolute.len()
                        || path.last().is_some_and(|s| s == "*")
                    {
                        push(&absolute, *line, path.join("::"));
                    }
                }
            }
            for (line, path) in code_paths(tokens) {
                if let Some(absolute) = self.absolute(module, file, names, &path) {
                    push(&absolute, line, path.join("::"));
                }
            }
            all.insert(module.clone(), edges);
        }
        all
    }

    /// `path` as written in `module`, made absolute; `None` for another crate's path or a local
    /// name.
    fn absolute(
        &self,
        module: &[String],
        file: &File,
        aliases: &BTreeMap<String, Vec<String>>,
        path: &[String],
    ) -> Option<Vec<String>> {
        let first = path.first()?;
        let mut base: Vec<String> = match first.as_str() {
            "crate" => Vec::new(),
            "self" => module.to_vec(),
            "super" => {
                let mut base = module.to_vec();
                let supers = path.iter().take_while(|s| *s == "super").count();
                for _ in 0..supers {
                    base.pop()?;
                }
                base.extend(path[supers..].iter().cloned());
                return Some(base);
            }
            name if file.children.iter().any(|c| c == name) => {
                let mut base = module.to_vec();
                base.push(name.to_string());
                base
            }
            name => aliases.get(name)?.clone(),
        };
        base.extend(path[1..].iter().cloned());
        Some(base)
    }
}

/// Each `use` declaration (its line) with the leaves of its tree.
fn uses(tokens: &[Token]) -> Vec<(usize, Vec<Leaf>)> {
    let mut found = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        if tokens[i].text == "use" {
            let end = (i..tokens.len())
                .find(|&j| tokens[j].text == ";")
                .unwrap_or(tokens.len());
            let mut leaves = Vec::new();
            use_tree(&tokens[i + 1..end], &[], &mut leaves);
            found.push((tokens[i].line, leaves));
            i = end;
        }
        i += 1;
    }
    found
}

/// The paths of two or more segments outside `use` declarations (`a::b::c`, not after `::` or
/// `$`), with their lines.
fn code_paths(tokens: &[Token]) -> Vec<(usize, Vec<String>)> {
    let text = |k: usize| tokens.get(k).map_or("", |t| t.text.as_str());
    let mut found = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        if text(i) == "use" {
            while i < tokens.len() && text(i) != ";" {
                i += 1;
            }
            continue;
        }
        let after_colons = i >= 2 && text(i - 1) == ":" && text(i - 2) == ":";
        let after_dollar = i >= 1 && text(i - 1) == "$";
        if !is_ident(text(i)) || after_colons || after_dollar {
            i += 1;
            continue;
        }
        let mut path = vec![text(i).to_string()];
        let mut j = i + 1;
        while text(j) == ":" && text(j + 1) == ":" && is_ident(text(j + 2)) {
            path.push(text(j + 2).to_string());
            j += 3;
        }
        if path.len() >= 2 {
            found.push((tokens[i].line, path));
        }
        i = j;
    }
    found
}

/// The shown directory of a shown file path.
fn parent_shown(shown: &str) -> String {
    shown
        .rsplit_once('/')
        .map_or(String::new(), |(dir, _)| dir.to_string())
}

/// `dir/name.rs` or `dir/name/mod.rs`, with its shown path.
fn child_file(dir: &Path, shown_dir: &str, name: &str) -> Option<(PathBuf, String)> {
    let flat = dir.join(format!("{name}.rs"));
    if flat.is_file() {
        return Some((flat, format!("{shown_dir}/{name}.rs")));
    }
    let nested = dir.join(name).join("mod.rs");
    nested
        .is_file()
        .then(|| (nested, format!("{shown_dir}/{name}/mod.rs")))
}

fn is_ident(text: &str) -> bool {
    text.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
}

/// The leaves of a `use` tree (the tokens between `use` and `;`), each with the name it binds
/// (`None` for `_` and globs).
fn use_tree(tokens: &[Token], prefix: &[String], leaves: &mut Vec<Leaf>) {
    // Split at top-level commas (a group's members), then read each member.
    let mut start = 0;
    let mut depth = 0;
    for k in 0..=tokens.len() {
        let at_end = k == tokens.len();
        if !at_end {
            match tokens[k].text.as_str() {
                "{" => depth += 1,
                "}" => depth -= 1,
                _ => {}
            }
        }
        if at_end || (depth == 0 && tokens[k].text == ",") {
            use_member(&tokens[start..k], prefix, leaves);
            start = k + 1;
        }
    }
}

fn use_member(tokens: &[Token], prefix: &[String], leaves: &mut Vec<Leaf>) {
    let mut path = prefix.to_vec();
    let mut k = 0;
    while k < tokens.len() {
        let t = tokens[k].text.as_str();
        match t {
            ":" => k += 1,
            "{" => {
                let close =
                    tokens.len() - 1 - tokens.iter().rev().position(|t| t.text == "}").unwrap_or(0);
                use_tree(&tokens[k + 1..close], &path, leaves);
                return;
            }
            "*" => {
                path.push("*".into());
                leaves.push((path, None));
                return;
            }
            "as" => {
                let alias = tokens
                    .get(k + 1)
                    .map(|t| t.text.clone())
                    .filter(|a| a != "_");
                leaves.push((path, alias));
                return;
            }
            "self" if k == 0 && !prefix.is_empty() => {
                // `{self, ..}` names the group's prefix itself.
                k += 1;
            }
            _ if is_ident(t) => {
                path.push(t.to_string());
                k += 1;
            }
            _ => k += 1,
        }
    }
    if path.len() > prefix.len()
        || (!path.is_empty() && tokens.first().is_some_and(|t| t.text == "self"))
    {
        let alias = path.last().cloned();
        leaves.push((path, alias));
    }
}

/// The names of `mod name;` declarations.
fn declared_children(tokens: &[Token]) -> Vec<String> {
    let mut children = Vec::new();
    for w in tokens.windows(3) {
        if w[0].text == "mod" && is_ident(&w[1].text) && w[2].text == ";" {
            children.push(w[1].text.clone());
        }
    }
    children
}

/// `text` with comments, string and char literals blanked (newlines kept, so lines still count).
fn strip(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let mut i = 0;
    while i < c.len() {
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                    out.push_str("  ");
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    out.push_str("  ");
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && (c.get(i + 1) == Some(&'#') || c.get(i + 1) == Some(&'"'))
            && !(i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
            && {
                let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
                c.get(i + 1 + hashes) == Some(&'"')
            }
        {
            let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
            i += 2 + hashes;
            out.push_str("\"\"");
            while i < c.len() {
                if c[i] == '"'
                    && c[i + 1..]
                        .iter()
                        .take(hashes)
                        .filter(|&&h| h == '#')
                        .count()
                        == hashes
                {
                    i += 1 + hashes;
                    break;
                }
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '"' {
            out.push_str("\"\"");
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            i += 1;
        } else if c[i] == '\'' && (c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'')) {
            // A char literal ('a', '\n', '\''); a lifetime ('a) has no closing quote.
            i += 1;
            if c[i] == '\\' {
                i += 2;
            } else {
                i += 1;
            }
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            i += 1;
            out.push_str("' '");
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Identifiers and single punctuation characters, with their lines.
fn tokenize(text: &str) -> Vec<Token> {
    let mut tokens = Vec::new();
    let mut line = 1;
    let mut current = String::new();
    for ch in text.chars() {
        if ch.is_alphanumeric() || ch == '_' {
            current.push(ch);
            continue;
        }
        if !current.is_empty() {
            tokens.push(Token {
                text: std::mem::take(&mut current),
                line,
            });
        }
        if ch == '\n' {
            line += 1;
        } else if !ch.is_whitespace() {
            tokens.push(Token {
                text: ch.to_string(),
                line,
            });
        }
    }
    if !current.is_empty() {
        tokens.push(Token {
            text: current,
            line,
        });
    }
    tokens
}

/// `tokens` without the item, statement or field after each `#[cfg(test)]`.
fn strip_test_items(tokens: Vec<Token>) -> Vec<Token> {
    let text = |k: usize| tokens.get(k).map_or("", |t| t.text.as_str());
    let attribute = ["#", "[", "cfg", "(", "test", ")", "]"];
    let mut kept = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        if !(0..attribute.len()).all(|k| text(i + k) == attribute[k]) {
            kept.push(tokens[i].clone());
            i += 1;
            continue;
        }
        i += attribute.len();
        // Skip to the end of the next item: a `;` or `,` at its own depth, or its block closing.
        let mut depth = 0i32;
        while i < tokens.len() {
            match text(i) {
                "(" | "[" | "{" => depth += 1,
                ")" | "]" | "}" => {
                    depth -= 1;
                    if depth < 0 {
                        break;
                    }
                    if depth == 0 && text(i) == "}" {
                        i += 1;
                        break;
                    }
                }
                ";" | "," if depth == 0 => {
                    i += 1;
                    break;
                }
                _ => {}
            }
            i += 1;
        }
    }
    kept
}

/// The strongly connected components of two or more files (Tarjan).
fn cycles(
    nodes: &[Vec<String>],
    edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
) -> Vec<Vec<Vec<String>>> {
    struct State<'a> {
        edges: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<Vec<String>, usize>,
        low: BTreeMap<Vec<String>, usize>,
        stack: Vec<Vec<String>>,
        found: Vec<Vec<Vec<String>>>,
    }
    fn visit(s: &mut State, v: &Vec<String>) {
        let n = s.index.len();
        s.index.insert(v.clone(), n);
        s.low.insert(v.clone(), n);
        s.stack.push(v.clone());
        for w in s.edges.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v.clone(), low);
            } else if s.stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v.clone(), low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                let done = &w == v;
                component.push(w);
                if done {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        found: Vec::new(),
    };
    for v in nodes {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.found.sort();
    s.found
}

/// The report of every cycle in the crate rooted at `root` (empty when there is none).
fn report(root: &Path, shown: &str) -> String {
    let krate = Crate::load(root, shown);
    let shown_of = |m: &Vec<String>| krate.files[m].shown.clone();
    let all = krate.edges();
    let mut out = String::new();
    let mut graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (from, edges) in &all {
        for edge in edges {
            graph
                .entry(from.clone())
                .or_default()
                .insert(edge.to.clone());
        }
    }
    let nodes: Vec<_> = krate.files.keys().cloned().collect();
    for component in cycles(&nodes, &graph) {
        let names: Vec<_> = component.iter().map(&shown_of).collect();
        let _ = writeln!(out, "cycle of {} files: {}", names.len(), names.join(", "));
        for from in &component {
            let mut seen = BTreeSet::new();
            for edge in &all[from] {
                if component.contains(&edge.to)
                    && graph[from].contains(&edge.to)
                    && seen.insert(&edge.to)
                {
                    let _ = writeln!(
                        out,
                        "  {}:{} -> {} ({})",
                        shown_of(from),
                        edge.line,
                        shown_of(&edge.to),
                        edge.written
                    );
                }
            }
        }
    }
    out
}

/// Checks the crate under `crate_dir` (nothing when it does not exist): its library, and its
/// binary's own modules (`main.rs`).
fn check(crate_dir: &str) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(crate_dir)
        .join("src");
    for root in ["lib.rs", "main.rs"] {
        if src.join(root).is_file() {
            let found = report(&src.join(root), &format!("{crate_dir}/src/{root}"));
            assert!(
                found.is_empty(),
                "import cycles between the files of {crate_dir}/src:\n{found}"
            );
        }
    }
}

#[test]
fn app_has_no_import_cycle() {
    check("app");
}

#[test]
fn control_has_no_import_cycle() {
    check("control");
}

#[test]
fn cli_has_no_import_cycle() {
    check("cli");
}

/// A synthetic crate: `a` and `b` import each other (the check must fail); `c/mod.rs`
/// re-exports its children `d` and `f`, which use `super::Shared` from it (allowed) and each
/// other's items through its re-exports (a cycle); the imports hidden in comments, strings and
/// test code are no edges.
#[test]
fn a_synthetic_cycle_is_found() {
    let dir = std::env::temp_dir().join(format!("module_cycles_{}", std::process::id()));
    let write = |rel: &str, text: &str| {
        let path = dir.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write(
        "lib.rs",
        "pub mod a;\nmod b;\npub mod c;\npub mod e;\n#[cfg(test)]\nmod t;\n",
    );
    write(
        "a.rs",
        "use crate::b::Thing;\n// crate::e::E\nconst S: &str = \"crate::e::E\";\n",
    );
    write(
        "b.rs",
        "pub struct Thing;\n/// [`crate::e::E`]\npub fn f() {\n    crate::a::g();\n}\n\
         #[cfg(test)]\nmod tests {\n    use crate::e::E;\n}\n",
    );
    write(
        "c/mod.rs",
        "mod d;\nmod f;\npub use d::D;\npub use f::F;\npub struct Shared;\n",
    );
    write(
        "c/d.rs",
        "pub struct D(super::Shared);\nfn g(_: super::F) {}\n",
    );
    write(
        "c/f.rs",
        "use super::{D, Shared};\npub struct F(D, Shared);\n",
    );
    write("e.rs", "use crate::c;\npub struct E(c::Shared);\n");
    write("t.rs", "use crate::a;\n");
    let found = report(&dir.join("lib.rs"), "src/lib.rs");
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        found,
        "cycle of 2 files: src/a.rs, src/b.rs\n  src/a.rs:1 -> src/b.rs (crate::b::Thing)\n  \
         src/b.rs:4 -> src/a.rs (crate::a::g)\n\
         cycle of 2 files: src/c/d.rs, src/c/f.rs\n  src/c/d.rs:2 -> src/c/f.rs (super::F)\n  \
         src/c/f.rs:1 -> src/c/d.rs (super::D)\n"
    );
}
