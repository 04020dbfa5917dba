//! The layers run one way: every `crate::` path in `src/` (and `super::`, `self::`, a child
//! module's name, a name a `use` brought in) is resolved to the file that defines what it names,
//! and the test fails, naming file, line and the two layers, on any import that runs up the order
//! of [`heavecomp::LAYERS`], on any circle of files that spans folders, on any circle of top-level
//! modules, and on a circle of files inside a folder that the folder's module doc does not
//! explain in a `Circle:` line naming each of its files. A re-export (`pub use`) in a folder's
//! `mod.rs` (or `lib.rs`) is a facade, not a dependency: a path through it leads to the file that
//! defines the item. Anywhere else a `pub use` is an import like any other.
//!
//! The checker is tested on small in-memory trees below, so that it is known to fail.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

// ---------------------------------------------------------------------------------------------
// Tokens

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Path, // `::`
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Bang,
    Other,
}

/// The file's tokens with their line numbers; comments, strings and char literals dropped.
fn tokens(text: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0usize, 1usize);
    let n = c.len();
    let count_lines = |from: usize, to: usize, line: &mut usize| {
        *line += c[from..to].iter().filter(|&&ch| ch == '\n').count();
    };
    while i < n {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && i + 1 < n && c[i + 1] == '/' {
            while i < n && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && i + 1 < n && c[i + 1] == '*' {
            let start = i;
            let mut depth = 0;
            while i < n {
                if c[i] == '/' && i + 1 < n && c[i + 1] == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && i + 1 < n && c[i + 1] == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            count_lines(start, i.min(n), &mut line);
        } else if ch == '"' || ((ch == 'r' || ch == 'b') && raw_or_byte_string_start(&c, i).is_some()) {
            let start = i;
            let (raw, hashes, body) =
                if ch == '"' { (false, 0, i + 1) } else { raw_or_byte_string_start(&c, i).unwrap() };
            i = body;
            while i < n {
                if !raw && c[i] == '\\' {
                    i += 2;
                    continue;
                }
                if c[i] == '"' && (0..hashes).all(|h| i + 1 + h < n && c[i + 1 + h] == '#') {
                    i += 1 + hashes;
                    break;
                }
                i += 1;
            }
            count_lines(start, i.min(n), &mut line);
            out.push((Tok::Other, line));
        } else if ch == '\'' {
            // a char literal ('a', '\n', '\u{..}') or a lifetime ('a)
            if i + 1 < n && c[i + 1] == '\\' {
                i += 2;
                while i < n && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if i + 2 < n && c[i + 2] == '\'' {
                i += 3;
            } else {
                i += 1;
                while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
            }
            out.push((Tok::Other, line));
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let mut word: String = c[start..i].iter().collect();
            if word == "r" && i < n && c[i] == '#' {
                // a raw identifier r#name
                let s2 = i + 1;
                i = s2;
                while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                word = c[s2..i].iter().collect();
            }
            out.push((Tok::Ident(word), line));
        } else if ch.is_ascii_digit() {
            while i < n && (c[i].is_alphanumeric() || c[i] == '_' || c[i] == '.') {
                if c[i] == '.' && i + 1 < n && c[i + 1] == '.' {
                    break;
                }
                i += 1;
            }
            out.push((Tok::Other, line));
        } else if ch == ':' && i + 1 < n && c[i + 1] == ':' {
            out.push((Tok::Path, line));
            i += 2;
        } else {
            out.push((
                match ch {
                    '{' => Tok::Open,
                    '}' => Tok::Close,
                    ',' => Tok::Comma,
                    ';' => Tok::Semi,
                    '*' => Tok::Star,
                    '!' => Tok::Bang,
                    _ => Tok::Other,
                },
                line,
            ));
            i += 1;
        }
    }
    out
}

/// At `i`, the start of `r"`, `r#"`, `b"`, `br"`, `br#"`: (raw, number of #, index after the quote).
fn raw_or_byte_string_start(c: &[char], i: usize) -> Option<(bool, usize, usize)> {
    if i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_') {
        return None;
    }
    let mut j = i;
    let mut raw = false;
    if c[j] == 'b' {
        j += 1;
    }
    if j < c.len() && c[j] == 'r' {
        raw = true;
        j += 1;
    }
    if j == i {
        return None;
    }
    let mut hashes = 0;
    while raw && j < c.len() && c[j] == '#' {
        hashes += 1;
        j += 1;
    }
    (j < c.len() && c[j] == '"').then_some((raw, hashes, j + 1))
}

// ---------------------------------------------------------------------------------------------
// Files, modules and what each file refers to

/// One source file: its module path and what it declares and refers to.
#[derive(Debug, Default)]
struct FileInfo {
    /// Module path: `system/heave.rs` → [system, heave]; `system/mod.rs` → [system].
    module: Vec<String>,
    /// Names bound by `use` at any level: name → absolute path.
    uses: BTreeMap<String, Vec<String>>,
    /// `pub use` re-exports: name → absolute path; glob re-exports separately.
    reexports: BTreeMap<String, Vec<String>>,
    glob_reexports: Vec<Vec<String>>,
    /// Items this file defines (any level), and macros it exports.
    items: BTreeSet<String>,
    exported_macros: BTreeSet<String>,
    /// Each reference: (absolute path, line, glob, from a `pub use`).
    refs: Vec<(Vec<String>, usize, bool, bool)>,
}

fn module_path(rel: &str) -> Vec<String> {
    let p = rel.trim_end_matches(".rs");
    let mut segs: Vec<String> = p.split('/').map(String::from).collect();
    if segs.last().is_some_and(|s| s == "mod" || s == "lib") {
        segs.pop();
    }
    segs
}

/// Folder of a file relative to `src/` ("" for the top).
fn folder(rel: &str) -> &str {
    rel.rfind('/').map(|k| &rel[..k]).unwrap_or("")
}

fn is_ident(t: &Tok) -> Option<&str> {
    match t {
        Tok::Ident(s) => Some(s),
        _ => None,
    }
}

/// A parsed use tree: (path, binding name or None for glob).
fn parse_use_tree(
    toks: &[(Tok, usize)],
    i: &mut usize,
    prefix: Vec<String>,
    out: &mut Vec<(Vec<String>, Option<String>)>,
) {
    let mut path = prefix;
    if toks.get(*i).map(|t| &t.0) == Some(&Tok::Path) {
        *i += 1;
    }
    loop {
        match toks.get(*i).map(|t| &t.0) {
            Some(Tok::Ident(s)) => {
                path.push(s.clone());
                *i += 1;
                if toks.get(*i).map(|t| &t.0) == Some(&Tok::Path) {
                    *i += 1;
                    continue;
                }
                // `as name`
                let mut bind = path.last().cloned();
                if let Some(Tok::Ident(a)) = toks.get(*i).map(|t| &t.0)
                    && a == "as"
                {
                    *i += 1;
                    if let Some(Tok::Ident(b)) = toks.get(*i).map(|t| &t.0) {
                        bind = Some(b.clone());
                        *i += 1;
                    }
                }
                if path.last().is_some_and(|s| s == "self") {
                    path.pop();
                    if bind.as_deref() == Some("self") {
                        bind = path.last().cloned();
                    }
                }
                out.push((path, bind));
                return;
            }
            Some(Tok::Star) => {
                *i += 1;
                out.push((path, None));
                return;
            }
            Some(Tok::Open) => {
                *i += 1;
                loop {
                    match toks.get(*i).map(|t| &t.0) {
                        Some(Tok::Close) => {
                            *i += 1;
                            return;
                        }
                        Some(Tok::Comma) => *i += 1,
                        None => return,
                        _ => parse_use_tree(toks, i, path.clone(), out),
                    }
                }
            }
            _ => return,
        }
    }
}

/// One binding of a `use`: its path as written, the name it binds (`None`: a glob), the line,
/// whether it is a facade re-export, and the module it is written in.
type RawUse = (Vec<String>, Option<String>, usize, bool, Vec<String>);

const ITEM_KEYWORDS: &[&str] = &["fn", "struct", "enum", "trait", "type", "const", "static", "union", "mod"];

/// Reads one file: declarations, uses and every path that may name something of the crate.
fn read_file(rel: &str, text: &str) -> FileInfo {
    let toks = tokens(text);
    let file_module = module_path(rel);
    let mut info = FileInfo { module: file_module.clone(), ..Default::default() };
    // Inline modules: (name, brace depth inside it).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut child_modules: BTreeSet<String> = BTreeSet::new();
    // First pass: items, child modules, macros, uses (bindings are file-wide).
    let mut raw_uses: Vec<RawUse> = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        let (t, line) = (&toks[i].0, toks[i].1);
        match t {
            Tok::Open => depth += 1,
            Tok::Close => {
                depth = depth.saturating_sub(1);
                while inline.last().is_some_and(|(_, d)| *d > depth) {
                    inline.pop();
                }
            }
            Tok::Ident(w) if w == "macro_rules" && toks.get(i + 1).map(|t| &t.0) == Some(&Tok::Bang) => {
                if let Some(name) = toks.get(i + 2).and_then(|t| is_ident(&t.0)) {
                    info.items.insert(name.to_string());
                    let exported = i >= 1 && text_has_macro_export_before(&toks, i);
                    if exported {
                        info.exported_macros.insert(name.to_string());
                    }
                }
            }
            Tok::Ident(w) if ITEM_KEYWORDS.contains(&w.as_str()) => {
                if let Some(name) = toks.get(i + 1).and_then(|t| is_ident(&t.0)) {
                    info.items.insert(name.to_string());
                    if w == "mod" {
                        match toks.get(i + 2).map(|t| &t.0) {
                            Some(Tok::Semi) if inline.is_empty() => {
                                child_modules.insert(name.to_string());
                            }
                            Some(Tok::Open) => {
                                inline.push((name.to_string(), depth + 1));
                            }
                            _ => {}
                        }
                    }
                }
            }
            Tok::Ident(w) if w == "use" => {
                // a `pub use` is a facade (not an edge) only in a folder's mod.rs or lib.rs
                let facade = rel == "lib.rs" || rel.ends_with("/mod.rs");
                let public = facade
                    && i >= 1
                    && (matches!(&toks[i - 1].0, Tok::Ident(p) if p == "pub")
                        || (i >= 4 && matches!(&toks[i - 4].0, Tok::Ident(p) if p == "pub")));
                let here: Vec<String> =
                    file_module.iter().cloned().chain(inline.iter().map(|(n, _)| n.clone())).collect();
                let mut j = i + 1;
                let mut trees = Vec::new();
                parse_use_tree(&toks, &mut j, Vec::new(), &mut trees);
                for (p, bind) in trees {
                    raw_uses.push((p, bind, line, public && inline.is_empty(), here.clone()));
                }
                i = j;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    // Absolute path of a use path seen from module `here`.
    let absolutise = |p: &[String], here: &[String], uses: &BTreeMap<String, Vec<String>>| -> Option<Vec<String>> {
        let first = p.first()?;
        let mut base: Vec<String>;
        let mut rest = &p[1..];
        match first.as_str() {
            "crate" => base = Vec::new(),
            "heavecomp" if rel == "main.rs" => base = Vec::new(),
            "self" => base = here.to_vec(),
            "super" => {
                base = here.to_vec();
                base.pop();
                while rest.first().is_some_and(|s| s == "super") {
                    base.pop();
                    rest = &rest[1..];
                }
            }
            name if here == file_module.as_slice() && child_modules.contains(name) => {
                base = here.to_vec();
                rest = p;
            }
            name => {
                let bound = uses.get(name)?;
                base = bound.clone();
            }
        }
        base.extend(rest.iter().cloned());
        Some(base)
    };
    // Bind uses in order (a later use may start from an earlier binding).
    let mut bound: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (p, bind, line, public, here) in &raw_uses {
        let Some(abs) = absolutise(p, here, &bound) else { continue };
        match bind {
            Some(name) => {
                bound.insert(name.clone(), abs.clone());
                if *public {
                    info.reexports.insert(name.clone(), abs.clone());
                }
                info.refs.push((abs, *line, false, *public));
            }
            None => {
                if *public {
                    info.glob_reexports.push(abs.clone());
                }
                info.refs.push((abs, *line, true, *public));
            }
        }
    }
    info.uses = bound.clone();
    // Second pass: paths in code (`crate::a::b`, `super::x`, `child::y`, `bound::z`, `name!`).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    while i < toks.len() {
        let t = &toks[i].0;
        match t {
            Tok::Open => depth += 1,
            Tok::Close => {
                depth = depth.saturating_sub(1);
                while inline.last().is_some_and(|(_, d)| *d > depth) {
                    inline.pop();
                }
            }
            Tok::Ident(w) if w == "use" => {
                while i < toks.len() && toks[i].0 != Tok::Semi {
                    i += 1;
                }
            }
            Tok::Ident(w) if w == "mod" => {
                if let (Some(name), Some(Tok::Open)) =
                    (toks.get(i + 1).and_then(|t| is_ident(&t.0)), toks.get(i + 2).map(|t| &t.0))
                {
                    inline.push((name.to_string(), depth + 1));
                    depth += 1;
                    i += 3;
                    continue;
                }
            }
            Tok::Ident(w) => {
                let preceded_by_path = i >= 1 && toks[i - 1].0 == Tok::Path;
                if !preceded_by_path {
                    // a path: ident (:: ident)*
                    let mut segs = vec![w.clone()];
                    let mut j = i + 1;
                    while toks.get(j).map(|t| &t.0) == Some(&Tok::Path) {
                        match toks.get(j + 1).map(|t| &t.0) {
                            Some(Tok::Ident(s)) => {
                                segs.push(s.clone());
                                j += 2;
                            }
                            _ => break,
                        }
                    }
                    let line = toks[i].1;
                    let here: Vec<String> =
                        file_module.iter().cloned().chain(inline.iter().map(|(n, _)| n.clone())).collect();
                    let is_macro = toks.get(j).map(|t| &t.0) == Some(&Tok::Bang);
                    if segs.len() > 1 {
                        if let Some(abs) = absolutise(&segs, &here, &bound) {
                            info.refs.push((abs, line, false, false));
                        }
                    } else if is_macro && let Some(abs) = bound.get(w) {
                        info.refs.push((abs.clone(), line, false, false));
                    }
                    i = j;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    info
}

/// Whether `#[macro_export]` stands right before the `macro_rules!` at `i`.
fn text_has_macro_export_before(toks: &[(Tok, usize)], i: usize) -> bool {
    let lo = i.saturating_sub(6);
    toks[lo..i].iter().any(|(t, _)| matches!(t, Tok::Ident(w) if w == "macro_export"))
}

/// Every file of the tree, keyed by relative path.
struct Tree {
    files: BTreeMap<String, FileInfo>,
    /// module path → file.
    by_module: BTreeMap<Vec<String>, String>,
    /// exported macro name → file.
    macros: BTreeMap<String, String>,
}

impl Tree {
    fn new(sources: &[(String, String)]) -> Tree {
        let mut files = BTreeMap::new();
        let mut by_module = BTreeMap::new();
        let mut macros = BTreeMap::new();
        for (rel, text) in sources {
            let info = read_file(rel, text);
            if rel != "main.rs" {
                by_module.insert(info.module.clone(), rel.clone());
            }
            for m in &info.exported_macros {
                macros.insert(m.clone(), rel.clone());
            }
            files.insert(rel.clone(), info);
        }
        Tree { files, by_module, macros }
    }

    /// The file that defines what the absolute path names, and whether it names a module.
    fn resolve(&self, path: &[String], hops: usize) -> Option<(String, bool)> {
        if hops > 16 {
            return None;
        }
        // an exported macro is at the crate root: crate::name
        if path.len() == 1
            && let Some(f) = self.macros.get(&path[0])
        {
            return Some((f.clone(), false));
        }
        let mut k = 0;
        let mut module: Vec<String> = Vec::new();
        while k < path.len() {
            let mut next = module.clone();
            next.push(path[k].clone());
            if self.by_module.contains_key(&next) {
                module = next;
                k += 1;
            } else {
                break;
            }
        }
        let file = self.by_module.get(&module)?;
        if k == path.len() {
            return Some((file.clone(), true));
        }
        let info = &self.files[file];
        let item = &path[k];
        if let Some(target) = info.reexports.get(item) {
            let mut p = target.clone();
            p.extend(path[k + 1..].iter().cloned());
            return self.resolve(&p, hops + 1).or(Some((file.clone(), false)));
        }
        if !info.items.contains(item) {
            for g in &info.glob_reexports {
                let mut p = g.clone();
                p.extend(path[k..].iter().cloned());
                if let Some(r) = self.resolve(&p, hops + 1) {
                    return Some(r);
                }
            }
        }
        Some((file.clone(), false))
    }

    /// File → file edges with the line and the path as written (re-exports and module imports
    /// are not edges; self-edges dropped).
    fn edges(&self) -> Vec<Edge> {
        let mut out = Vec::new();
        for (rel, info) in &self.files {
            for (path, line, glob, public) in &info.refs {
                if *public {
                    continue;
                }
                let Some((to, is_module)) = self.resolve(path, 0) else { continue };
                if (is_module && !glob) || &to == rel {
                    continue;
                }
                out.push(Edge { from: rel.clone(), to, line: *line, path: format!("crate::{}", path.join("::")) });
            }
        }
        out
    }
}

#[derive(Debug, Clone)]
struct Edge {
    from: String,
    to: String,
    line: usize,
    path: String,
}

// ---------------------------------------------------------------------------------------------
// The rules

/// The top-level module a file belongs to (`main` for the binary, `lib` for the root).
fn top_module(rel: &str) -> String {
    if rel == "lib.rs" {
        return "lib".into();
    }
    module_path(rel).first().cloned().unwrap_or_default()
}

/// Strongly connected components with more than one member (Tarjan).
fn circles(nodes: &BTreeSet<String>, edges: &BTreeSet<(String, String)>) -> Vec<Vec<String>> {
    let idx: BTreeMap<&String, usize> = nodes.iter().enumerate().map(|(k, n)| (n, k)).collect();
    let names: Vec<&String> = nodes.iter().collect();
    let mut adj = vec![Vec::new(); nodes.len()];
    for (a, b) in edges {
        if let (Some(&x), Some(&y)) = (idx.get(a), idx.get(b)) {
            adj[x].push(y);
        }
    }
    struct S {
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(v: usize, adj: &[Vec<usize>], s: &mut S) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on[v] = true;
        for &w in &adj[v] {
            if s.index[w].is_none() {
                visit(w, adj, s);
                s.low[v] = s.low[v].min(s.low[w]);
            } else if s.on[w] {
                s.low[v] = s.low[v].min(s.index[w].unwrap());
            }
        }
        if s.low[v] == s.index[v].unwrap() {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                s.out.push(comp);
            }
        }
    }
    let n = nodes.len();
    let mut s = S { index: vec![None; n], low: vec![0; n], on: vec![false; n], stack: vec![], next: 0, out: vec![] };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(v, &adj, &mut s);
        }
    }
    let mut out: Vec<Vec<String>> = s
        .out
        .into_iter()
        .map(|c| {
            let mut v: Vec<String> = c.into_iter().map(|k| names[k].clone()).collect();
            v.sort();
            v
        })
        .collect();
    out.sort();
    out
}

/// Every breach of the rules, one line each; `layers` from the bottom up.
fn violations(sources: &[(String, String)], layers: &[(&str, &[&str])]) -> Vec<String> {
    let tree = Tree::new(sources);
    let mut out = Vec::new();
    // each module's place in the order: (layer, position in the whole list), and its layer's name
    let layer_of: BTreeMap<&str, (usize, usize, &str)> = layers
        .iter()
        .enumerate()
        .flat_map(|(k, (name, mods))| mods.iter().map(move |m| (*m, k, *name)))
        .enumerate()
        .map(|(pos, (m, k, name))| (m, (k, pos, name)))
        .collect();
    // every top-level module has a layer
    let mut tops = BTreeSet::new();
    for rel in tree.files.keys() {
        let top = top_module(rel);
        if top != "lib" && !layer_of.contains_key(top.as_str()) && tops.insert(top.clone()) {
            out.push(format!("src/{rel}: module `{top}` is in no layer: add it to heavecomp::LAYERS"));
        }
    }
    for (_, mods) in layers {
        for m in *mods {
            if !tree.files.keys().any(|rel| top_module(rel) == *m) {
                out.push(format!("heavecomp::LAYERS names `{m}`, which src/ does not have"));
            }
        }
    }
    let edges = tree.edges();
    // upward imports
    for e in &edges {
        let (a, b) = (top_module(&e.from), top_module(&e.to));
        if a == "lib" || b == "lib" {
            continue;
        }
        if let (Some(&(la, pa, na)), Some(&(lb, pb, nb))) = (layer_of.get(a.as_str()), layer_of.get(b.as_str()))
            && pb > pa
        {
            let why = if lb > la { "a layer above it" } else { "listed after it in its layer" };
            out.push(format!("src/{}:{}: `{}`: `{a}` ({na}) imports `{b}` ({nb}), {why}", e.from, e.line, e.path));
        }
    }
    // circles of files
    let nodes: BTreeSet<String> = tree.files.keys().cloned().collect();
    let pairs: BTreeSet<(String, String)> = edges.iter().map(|e| (e.from.clone(), e.to.clone())).collect();
    for comp in circles(&nodes, &pairs) {
        let folders: BTreeSet<&str> = comp.iter().map(|f| folder(f)).collect();
        if folders.len() > 1 {
            out.push(format!("a circle of files across folders: {}", comp.join(" ↔ ")));
            continue;
        }
        let dir = folders.into_iter().next().unwrap();
        let doc_file = if dir.is_empty() { "lib.rs".to_string() } else { format!("{dir}/mod.rs") };
        let explained = sources.iter().find(|(r, _)| *r == doc_file).is_some_and(|(_, text)| {
            let circle_lines: Vec<&str> = text
                .lines()
                .filter_map(|l| l.trim_start().strip_prefix("//!"))
                .filter(|l| l.trim_start().starts_with("Circle:"))
                .collect();
            circle_lines.iter().any(|l| comp.iter().all(|f| l.contains(f.rsplit('/').next().unwrap_or(f))))
        });
        if !explained {
            out.push(format!(
                "a circle of files in src/{dir}/ that src/{doc_file} does not explain with a `Circle:` line: {}",
                comp.join(" ↔ ")
            ));
        }
    }
    // circles of top-level modules
    let tops: BTreeSet<String> = tree.files.keys().map(|r| top_module(r)).filter(|m| m != "lib").collect();
    let top_pairs: BTreeSet<(String, String)> = edges
        .iter()
        .map(|e| (top_module(&e.from), top_module(&e.to)))
        .filter(|(a, b)| a != b && a != "lib" && b != "lib")
        .collect();
    for comp in circles(&tops, &top_pairs) {
        let mut why = Vec::new();
        for e in &edges {
            let (a, b) = (top_module(&e.from), top_module(&e.to));
            if a != b
                && comp.contains(&a)
                && comp.contains(&b)
                && !why.iter().any(|w: &String| w.starts_with(&format!("{a} → {b}")))
            {
                why.push(format!("{a} → {b} (src/{}:{})", e.from, e.line));
            }
        }
        out.push(format!("a circle of modules: {} — {}", comp.join(" ↔ "), why.join(", ")));
    }
    out
}

// ---------------------------------------------------------------------------------------------
// The real tree

fn read_sources(dir: &Path, root: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            read_sources(&p, root, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

fn real_sources() -> Vec<(String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    read_sources(&src, &src, &mut out);
    out
}

fn layers() -> Vec<(&'static str, &'static [&'static str])> {
    heavecomp::LAYERS.iter().map(|l| (l.name, l.modules)).collect()
}

#[test]
fn the_layers_run_one_way_in_src() {
    let v = violations(&real_sources(), &layers());
    assert!(v.is_empty(), "{} breaches of the layering:\n{}", v.len(), v.join("\n"));
}

#[test]
fn docs_architecture_shows_the_declared_layers() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md")).unwrap();
    for l in heavecomp::LAYERS {
        let mods: Vec<String> = l.modules.iter().map(|m| format!("`{m}`")).collect();
        let row = format!("| {} | {} |", l.name, mods.join(", "));
        assert!(doc.contains(&row), "docs/architecture.md lacks the row `{row}`");
    }
}

// ---------------------------------------------------------------------------------------------
// The checker on small trees

fn tree(files: &[(&str, &str)]) -> Vec<(String, String)> {
    files.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect()
}

const SMALL_LAYERS: &[(&str, &[&str])] =
    &[("numerics", &["solver"]), ("components", &["hydraulics", "mechanics"]), ("assembly", &["system"])];

fn small_tree(extra: &[(&str, &str)]) -> Vec<(String, String)> {
    let mut base = vec![
        ("lib.rs", "pub mod solver; pub mod hydraulics; pub mod mechanics; pub mod system;"),
        ("solver/mod.rs", "//! The integrator.\npub struct Account; pub fn step() {}"),
        ("hydraulics/mod.rs", "//! Valves.\npub mod valve;\npub use valve::Valve;"),
        ("hydraulics/valve.rs", "use crate::solver::Account;\npub struct Valve { a: Account }"),
        ("mechanics/mod.rs", "pub fn cable() -> f64 { crate::solver::step(); 1.0 }"),
        ("system/mod.rs", "use crate::hydraulics::Valve;\nuse crate::mechanics;\npub fn run() { mechanics::cable(); }"),
    ];
    for (path, text) in extra {
        if let Some(slot) = base.iter_mut().find(|(p, _)| p == path) {
            slot.1 = text;
        } else {
            base.push((path, text));
        }
    }
    tree(&base)
}

#[test]
fn a_tree_that_keeps_its_layers_passes() {
    assert_eq!(violations(&small_tree(&[]), SMALL_LAYERS), Vec::<String>::new());
}

#[test]
fn an_upward_import_is_named_with_file_line_and_layers() {
    let t = small_tree(&[(
        "hydraulics/valve.rs",
        "use crate::solver::Account;\n// crate::system::run in a comment is not an import\npub struct Valve { a: Account }\nfn f() { crate::system::run() }",
    )]);
    let v = violations(&t, SMALL_LAYERS);
    assert_eq!(v.len(), 3, "{v:?}"); // the upward import, and the circles of files and of modules
    assert!(
        v[0].contains("src/hydraulics/valve.rs:4")
            && v[0].contains("`hydraulics` (components) imports `system` (assembly)"),
        "{v:?}"
    );
    assert!(v[1].contains("a circle of files across folders: hydraulics/valve.rs ↔ system/mod.rs"), "{v:?}");
    assert!(v[2].contains("a circle of modules: hydraulics ↔ system"), "{v:?}");
}

#[test]
fn an_upward_import_through_a_use_binding_or_a_string_is_told_apart() {
    // through a `use` of the module, then a path from it
    let t = small_tree(&[("mechanics/mod.rs", "use crate::system as s;\npub fn cable() -> f64 { s::run(); 1.0 }")]);
    let v = violations(&t, SMALL_LAYERS);
    assert!(v.iter().any(|l| l.contains("src/mechanics/mod.rs:2") && l.contains("imports `system`")), "{v:?}");
    // a path inside a string literal or a raw string is not an import
    let t = small_tree(&[(
        "mechanics/mod.rs",
        "pub fn cable() -> &'static str { \"crate::system::run\"; r#\"crate::system\"# }",
    )]);
    assert_eq!(violations(&t, SMALL_LAYERS), Vec::<String>::new());
}

#[test]
fn a_circle_across_folders_fails_even_within_one_layer() {
    let t = small_tree(&[
        ("hydraulics/valve.rs", "pub struct Valve; pub fn v() { crate::mechanics::cable(); }"),
        ("mechanics/mod.rs", "pub fn cable() -> f64 { let _ = crate::hydraulics::valve::v; 1.0 }"),
    ]);
    let v = violations(&t, SMALL_LAYERS);
    assert_eq!(v.len(), 3, "{v:?}");
    assert!(
        v[0].contains("src/hydraulics/valve.rs:1")
            && v[0]
                .contains("`hydraulics` (components) imports `mechanics` (components), listed after it in its layer"),
        "{v:?}"
    );
    assert!(v[1].contains("across folders") && v[1].contains("hydraulics/valve.rs ↔ mechanics/mod.rs"), "{v:?}");
    assert!(v[2].contains("a circle of modules: hydraulics ↔ mechanics"), "{v:?}");
}

#[test]
fn inside_a_layer_a_module_uses_only_those_listed_before_it() {
    let t = small_tree(&[("hydraulics/valve.rs", "pub struct Valve; pub fn v() { crate::mechanics::cable(); }")]);
    let v = violations(&t, SMALL_LAYERS);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("listed after it in its layer"), "{v:?}");
    let reordered: &[(&str, &[&str])] =
        &[("numerics", &["solver"]), ("components", &["mechanics", "hydraulics"]), ("assembly", &["system"])];
    assert_eq!(violations(&t, reordered), Vec::<String>::new());
}

#[test]
fn a_circle_inside_a_folder_needs_its_reason_in_the_module_doc() {
    let a = ("hydraulics/a.rs", "pub fn a() { super::b::b() }");
    let b = ("hydraulics/b.rs", "pub fn b() { super::a::a() }");
    let v = violations(
        &small_tree(&[a, b, ("hydraulics/mod.rs", "//! Valves.\npub mod a; pub mod b; pub struct Valve;")]),
        SMALL_LAYERS,
    );
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("src/hydraulics/") && v[0].contains("hydraulics/a.rs ↔ hydraulics/b.rs"), "{v:?}");
    let doc = "//! Valves.\n//! Circle: a.rs and b.rs call each other because the spool and the sleeve are one.\npub mod a; pub mod b; pub struct Valve;";
    assert_eq!(violations(&small_tree(&[a, b, ("hydraulics/mod.rs", doc)]), SMALL_LAYERS), Vec::<String>::new());
}

#[test]
fn a_reexport_leads_to_the_defining_file_and_a_module_outside_the_layers_is_named() {
    // system/mod.rs imports Valve through the facade hydraulics/mod.rs; the edge is to valve.rs
    let t = small_tree(&[("tools/mod.rs", "pub fn t() {}")]);
    let v = violations(&t, SMALL_LAYERS);
    assert_eq!(v, vec!["src/tools/mod.rs: module `tools` is in no layer: add it to heavecomp::LAYERS".to_string()]);
    let tr = Tree::new(&small_tree(&[]));
    let e = tr.edges();
    assert!(e.iter().any(|e| e.from == "system/mod.rs" && e.to == "hydraulics/valve.rs"), "{e:?}");
    assert!(!e.iter().any(|e| e.to == "hydraulics/mod.rs"), "{e:?}");
}

#[test]
fn exported_macros_and_super_paths_resolve() {
    let t = small_tree(&[
        ("solver/mod.rs", "pub mod block;\npub struct Account; pub fn step() {}"),
        ("solver/block.rs", "#[macro_export]\nmacro_rules! state_block { () => {} }"),
        (
            "hydraulics/valve.rs",
            "crate::state_block! {}\npub struct Valve;\nmod tests { use super::*; fn t() { super::super::Valve; } }",
        ),
    ]);
    let tr = Tree::new(&t);
    let e = tr.edges();
    assert!(e.iter().any(|e| e.from == "hydraulics/valve.rs" && e.to == "solver/block.rs" && e.line == 1), "{e:?}");
    assert!(violations(&t, SMALL_LAYERS).is_empty());
}

/// `cargo test --test architecture -- --ignored --nocapture print_graph`: the module graph.
#[test]
#[ignore]
fn print_graph() {
    let tree = Tree::new(&real_sources());
    let mut m: BTreeMap<(String, String), Vec<String>> = BTreeMap::new();
    for e in tree.edges() {
        let (a, b) = (top_module(&e.from), top_module(&e.to));
        if a != b {
            m.entry((a, b)).or_default().push(format!("{}:{}→{}", e.from, e.line, e.to));
        }
    }
    for ((a, b), v) in m {
        println!("{a} -> {b} ({}): {}", v.len(), v.iter().take(4).cloned().collect::<Vec<_>>().join(", "));
    }
}

/// `cargo test --test architecture -- --ignored --nocapture print_folder -- DIR`: file edges in a folder.
#[test]
#[ignore]
fn print_folder() {
    let dir = std::env::var("ARCH_DIR").unwrap_or_default();
    let tree = Tree::new(&real_sources());
    let mut m: BTreeMap<(String, String), Vec<usize>> = BTreeMap::new();
    for e in tree.edges() {
        if folder(&e.from) == dir && folder(&e.to) == dir {
            m.entry((e.from, e.to)).or_default().push(e.line);
        }
    }
    for ((a, b), v) in m {
        println!("{a} -> {b} lines {v:?}");
    }
}
