//! Study-file parameters declared once: key, unit, description, default and allowed range.
//!
//! [`params!`] turns one declaration into (1) a serde table that rejects unknown keys, with every
//! key optional at parse time, (2) a resolved struct with plain values, built by `resolve`, which
//! fills defaults and reports a missing or impossible value with its key path, and (3) a
//! documentation table from which the study-file reference is generated.

use std::fmt;

/// An allowed range for a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Check {
    /// > 0.
    Positive,
    /// ≥ 0.
    NonNegative,
    /// In [lo, hi].
    Range(f64, f64),
    /// In (lo, hi].
    AboveUpTo(f64, f64),
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Check::Positive => write!(f, "> 0"),
            Check::NonNegative => write!(f, "≥ 0"),
            Check::Range(a, b) => write!(f, "{} … {}", number(a), number(b)),
            Check::AboveUpTo(a, b) => write!(f, "> {} and ≤ {}", number(a), number(b)),
        }
    }
}

/// A number as a reader wants it in a message: `1e-7`, `0.01`, `20000`, `1e12`.
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() < 1e-3 || v.abs() >= 1e6) { format!("{v:e}") } else { format!("{v}") }
}

impl Check {
    fn admits(&self, v: f64) -> bool {
        v.is_finite()
            && match *self {
                Check::Positive => v > 0.0,
                Check::NonNegative => v >= 0.0,
                Check::Range(a, b) => v >= a && v <= b,
                Check::AboveUpTo(a, b) => v > a && v <= b,
            }
    }
}

/// Where a key acts: the condition under which setting it changes anything, declared once
/// beside the key. A key set where its condition fails has no effect and is refused (warned
/// where a `based_on` entry inherited it); the study reference states the condition.
///
/// A path names a key of the same table (`notch_hz`), of the enclosing table (`../supply.kind`
/// from `[design.pump]`) or of the document (`/sea.kind`). An unset key has its declared default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Acts {
    /// The key at the path is set.
    Set(&'static str),
    /// The key at the path has one of these values, as a study file writes them (`hull`, `true`).
    Is(&'static str, &'static [&'static str]),
    /// The key at the path is a number above 0.
    Positive(&'static str),
    /// The key at the path is unset (or at its default): the two keys say one thing two ways,
    /// and both set contradict each other (refused naming both).
    Unset(&'static str),
    /// One of the conditions holds.
    Any(&'static [Acts]),
    /// Every condition holds.
    All(&'static [Acts]),
}

impl fmt::Display for Acts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let key = |p: &str| format!("`{}`", p.trim_start_matches('/').trim_start_matches("../"));
        match *self {
            Acts::Set(p) => write!(f, "{} is set", key(p)),
            Acts::Is(p, [v]) => write!(f, "{} is `{v}`", key(p)),
            Acts::Is(p, vs) => {
                let vs: Vec<String> = vs.iter().map(|v| format!("`{v}`")).collect();
                write!(f, "{} is {}", key(p), vs.join(" or "))
            }
            Acts::Positive(p) => write!(f, "{} is above 0", key(p)),
            Acts::Unset(p) => write!(f, "{} is not given", key(p)),
            Acts::Any(cs) => write!(f, "{}", cs.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", or ")),
            Acts::All(cs) => write!(f, "{}", cs.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", and ")),
        }
    }
}

/// A value outside its key's allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{} is not allowed; allowed: {allowed}", number(*value))]
pub struct NotAllowed {
    pub value: f64,
    pub allowed: Check,
}

impl NotAllowed {
    /// The same value against a typical range: the warning's text.
    pub fn atypical(&self) -> String {
        format!("{} is outside the typical range: {}", number(self.value), self.allowed)
    }
}

/// Values a [`Check`] can be applied to.
pub trait Checkable {
    /// Err when `self` (or a value in it) is outside `c`.
    fn check(&self, c: Check) -> Result<(), NotAllowed>;
}

impl Checkable for f64 {
    fn check(&self, c: Check) -> Result<(), NotAllowed> {
        if c.admits(*self) { Ok(()) } else { Err(NotAllowed { value: *self, allowed: c }) }
    }
}
impl Checkable for Option<f64> {
    fn check(&self, c: Check) -> Result<(), NotAllowed> {
        self.map_or(Ok(()), |v| v.check(c))
    }
}
impl Checkable for u64 {
    fn check(&self, c: Check) -> Result<(), NotAllowed> {
        (*self as f64).check(c)
    }
}
impl Checkable for Option<u64> {
    fn check(&self, c: Check) -> Result<(), NotAllowed> {
        self.map_or(Ok(()), |v| v.check(c))
    }
}
impl Checkable for Vec<f64> {
    fn check(&self, c: Check) -> Result<(), NotAllowed> {
        self.iter().try_for_each(|v| v.check(c))
    }
}

impl Checkable for Option<Vec<f64>> {
    fn check(&self, c: Check) -> Result<(), NotAllowed> {
        self.as_ref().map_or(Ok(()), |v| v.check(c))
    }
}

/// A raw table that resolves into checked values.
pub trait Resolve: Default {
    type Resolved;
    /// Fills defaults and checks ranges; `path` is the table's key path.
    fn resolve(&self, path: &str) -> Result<Self::Resolved, KeyError>;
}

/// Resolves a table that must be present; a missing one is an error at `path`.
pub fn required<R: Resolve>(raw: &Option<R>, path: &str, errs: &mut Vec<KeyError>) -> Option<R::Resolved> {
    match raw {
        None => {
            errs.push(KeyError::value(path, "missing table"));
            None
        }
        Some(r) => r.resolve(path).map_err(|e| errs.push(e)).ok(),
    }
}

/// Resolves a table that may be absent (then `None`).
pub fn optional<R: Resolve>(raw: &Option<R>, path: &str, errs: &mut Vec<KeyError>) -> Option<R::Resolved> {
    raw.as_ref().and_then(|r| r.resolve(path).map_err(|e| errs.push(e)).ok())
}

/// Resolves a table whose keys all have defaults, from its defaults when absent.
pub fn defaulted<R: Resolve>(raw: &Option<R>, path: &str, errs: &mut Vec<KeyError>) -> Option<R::Resolved> {
    match raw {
        Some(r) => r.resolve(path),
        None => R::default().resolve(path),
    }
    .map_err(|e| errs.push(e))
    .ok()
}

/// Documentation of one key.
#[derive(Debug, Clone, Copy)]
pub struct ParamDoc {
    pub key: &'static str,
    /// Its Rust type as declared (`f64`, `u64`, `Option<u64>`, …).
    pub ty: &'static str,
    pub unit: &'static str,
    pub doc: &'static str,
    /// Default as written in the declaration; `None` when the key is required.
    pub default: Option<&'static str>,
    pub check: Option<Check>,
    /// Where values usually lie: outside it a study loads with a warning.
    pub typical: Option<Check>,
    /// Where the key acts; `None`: wherever its table is.
    pub acts: Option<Acts>,
}

thread_local! {
    /// Warnings of the study being resolved on this thread (see [`warn`], [`take_warnings`]).
    static WARNINGS: std::cell::RefCell<Vec<KeyError>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Records a warning on `key` for the study being resolved on this thread.
pub fn warn(key: &str, message: &str) {
    WARNINGS.with(|w| w.borrow_mut().push(KeyError::new(key, message)));
}

/// The warnings recorded on this thread since the last call.
pub fn take_warnings() -> Vec<KeyError> {
    WARNINGS.with(|w| std::mem::take(&mut *w.borrow_mut()))
}

/// Documentation of one table.
#[derive(Debug, Clone, Copy)]
pub struct TableDoc {
    /// Where the table sits in a study file, e.g. `design.valve`.
    pub table: &'static str,
    pub doc: &'static str,
    pub params: &'static [ParamDoc],
}

/// What kind of mistake a key error is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The value itself is not one its key admits: missing, of the wrong type, out of range, an
    /// unknown key.
    Value,
    /// Values that are each admissible but do not work together (a rod wider than its bore, a
    /// load the actuator cannot hold).
    Rule,
}

/// A study-file error: the key path and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyError {
    pub key: String,
    pub message: String,
    pub kind: ErrorKind,
}

impl KeyError {
    /// A rule across keys or tables that the values break.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        KeyError { key: key.into(), message: message.into(), kind: ErrorKind::Rule }
    }

    /// A value its key does not admit.
    pub fn value(key: impl Into<String>, message: impl Into<String>) -> Self {
        KeyError { key: key.into(), message: message.into(), kind: ErrorKind::Value }
    }
}

/// Declares a parameter table; see the module documentation.
#[macro_export]
macro_rules! params {
    (
        $(#[doc = $sdoc:literal])*
        pub struct $name:ident / $raw:ident ($table:literal) {
            $( $(#[doc = $fdoc:literal])* $field:ident : $ty:ty [$unit:literal] $( = $default:expr )? $( , check $check:expr )? $( , typical $typical:expr )? $( , acts $acts:expr )? ; )*
        }
    ) => {
        /// Raw study-file table (every key optional at parse time).
        #[derive(Debug, Clone, Default, PartialEq, serde::Deserialize, serde::Serialize)]
        #[serde(deny_unknown_fields)]
        pub struct $raw {
            $( #[serde(default, skip_serializing_if = "Option::is_none")] pub $field: Option<$ty>, )*
        }

        $(#[doc = $sdoc])*
        #[derive(Debug, Clone, PartialEq)]
        pub struct $name {
            $( $(#[doc = $fdoc])* #[doc = concat!("Unit: ", $unit, ".")] pub $field: $ty, )*
        }

        impl $crate::study::params::Resolve for $raw {
            type Resolved = $name;
            fn resolve(&self, path: &str) -> Result<$name, $crate::study::params::KeyError> {
                $raw::resolve(self, path)
            }
        }

        impl $raw {
            /// Fills defaults and checks ranges; `path` is this table's key path.
            #[allow(unused_variables)]
            pub fn resolve(&self, path: &str) -> Result<$name, $crate::study::params::KeyError> {
                #[allow(unused_imports)]
                use $crate::study::params::Checkable as _;
                Ok($name { $( $field: {
                    let key = if path.is_empty() { stringify!($field).to_string() } else { format!("{}.{}", path, stringify!($field)) };
                    let v: Option<$ty> = self.$field.clone().or_else(|| $crate::params!(@default $ty $(, $default)?));
                    let v = v.ok_or_else(|| $crate::study::params::KeyError::value(key.clone(), format!("missing value ({})", $unit)))?;
                    $( v.check($check).map_err(|m| $crate::study::params::KeyError::value(key.clone(), m.to_string()))?; )?
                    $( if let Err(m) = v.check($typical) {
                        $crate::study::params::warn(&key, &m.atypical());
                    } )?
                    v
                }, )* })
            }
        }

        impl $name {
            /// Reference documentation of this table.
            pub const DOC: $crate::study::params::TableDoc = $crate::study::params::TableDoc {
                table: $table,
                doc: concat!($($sdoc),*),
                params: &[ $( $crate::study::params::ParamDoc {
                    key: stringify!($field),
                    ty: stringify!($ty),
                    unit: $unit,
                    doc: concat!($($fdoc),*),
                    default: $crate::params!(@defstr $($default)?),
                    check: $crate::params!(@check $($check)?),
                    typical: $crate::params!(@check $($typical)?),
                    acts: $crate::params!(@check $($acts)?),
                } ),* ],
            };
        }
    };
    (@default $ty:ty) => { None };
    (@default $ty:ty, $d:expr) => { Some(<$ty>::from($d)) };
    (@defstr) => { None };
    (@defstr $d:expr) => { Some(stringify!($d)) };
    (@check) => { None };
    (@check $c:expr) => { Some($c) };
}

/// A default as a study file would write it: `Kind::DormandPrince` → `"dormand-prince"`,
/// `vec![a, b]` → `[a, b]`, `Vec::new()` → `[]`, `String::new()` → `""`, `1u64` → `1`.
pub fn pretty_default(d: &str) -> String {
    let mut out = String::new();
    let d = d
        .replace("Vec::new()", "[]")
        .replace("Vec :: new()", "[]")
        .replace("String::new()", "\"\"")
        .replace("String :: new()", "\"\"")
        .replace("vec![", "[")
        .replace("u64", "");
    for (i, part) in d.split(", ").enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        let (pre, rest) = part.split_at(part.find(|c: char| c.is_alphanumeric() || c == '"' || c == '-').unwrap_or(0));
        let (body, post) = rest.split_at(rest.rfind(|c: char| c.is_alphanumeric() || c == '"').map_or(0, |k| k + 1));
        out.push_str(pre);
        match body.rsplit_once("::") {
            Some((_, variant)) => {
                let mut kebab = String::new();
                for (k, c) in variant.chars().enumerate() {
                    if c.is_uppercase() && k > 0 {
                        kebab.push('-');
                    }
                    kebab.push(c.to_ascii_lowercase());
                }
                out.push_str(&format!("\"{kebab}\""));
            }
            None => out.push_str(body),
        }
        out.push_str(post);
    }
    out
}

/// Markdown reference of the given tables.
pub fn reference_markdown(tables: &[TableDoc]) -> String {
    let mut s = String::new();
    for t in tables {
        s.push_str(&format!("### `[{}]`\n\n{}\n\n", t.table, t.doc.trim()));
        s.push_str("| key | unit | default | allowed | typical | meaning |\n| --- | --- | --- | --- | --- | --- |\n");
        for p in t.params {
            let def = match p.default {
                None => "required".to_string(),
                Some("None") => "unset".to_string(),
                Some(d) => format!("`{}`", pretty_default(d)),
            };
            let chk = p.check.map(|c| c.to_string()).unwrap_or_default();
            let typ = p.typical.map(|c| c.to_string()).unwrap_or_default();
            let acts = p.acts.map(|a| format!(" *Acts only when {a}.*")).unwrap_or_default();
            s.push_str(&format!(
                "| `{}` | {} | {} | {} | {} | {}{acts} |\n",
                p.key,
                p.unit,
                def,
                chk,
                typ,
                p.doc.trim().replace('\n', " ")
            ));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {

    params! {
        /// A test table.
        pub struct Demo / RawDemo ("demo") {
            /// Needed.
            length_m: f64 ["m"], check super::Check::Positive;
            /// Has a default.
            count: u64 ["-"] = 3u64;
            /// Optional.
            extra_bar: Option<f64> ["bar"] = None, check super::Check::NonNegative;
        }
    }

    #[test]
    fn missing_unknown_and_out_of_range_keys_are_reported() {
        let r: RawDemo = toml::from_str("length_m = 2.0").unwrap();
        let d = r.resolve("x").unwrap();
        assert_eq!((d.length_m, d.count, d.extra_bar), (2.0, 3, None));
        let e = RawDemo::default().resolve("x").unwrap_err();
        assert_eq!(e.key, "x.length_m");
        let r: RawDemo = toml::from_str("length_m = -1.0").unwrap();
        assert!(r.resolve("x").unwrap_err().message.contains("> 0"));
        assert!(toml::from_str::<RawDemo>("length_ft = 1.0").is_err());
        let r: RawDemo = toml::from_str("length_m = 1.0\nextra_bar = -2.0").unwrap();
        assert_eq!(r.resolve("x").unwrap_err().key, "x.extra_bar");
        assert_eq!(Demo::DOC.params.len(), 3);
        assert_eq!(super::pretty_default("vec![Task::Simulate, Task::Inspect]"), "[\"simulate\", \"inspect\"]");
        assert_eq!(super::pretty_default("IntegratorKind::DormandPrince"), "\"dormand-prince\"");
        assert_eq!(super::pretty_default("1u64"), "1");
        assert_eq!(super::pretty_default("\"\""), "\"\"");
        assert_eq!(super::pretty_default("Vec::new()"), "[]");
        assert!(super::reference_markdown(&[Demo::DOC]).contains("| `length_m` | m | required | > 0 |  | Needed. |"));
    }
}
