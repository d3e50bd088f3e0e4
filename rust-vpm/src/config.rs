//! Configuration files (TOML): reading a file into its schema, checking the values, and
//! pointing every error at the file, line and column of the offending key or value.
//!
//! The two schemas, a scene ([`crate::scene::config::SceneConfig`]) and the particles of a
//! coupled solver ([`crate::coupling::config::CouplingConfig`]), are assembled from tables
//! that live beside the code they configure, each with its range checks: `[fmm]`
//! ([`crate::velocity::options::FmmConfig`]), `[particles]` and `[[vortex]]`
//! ([`crate::lagrangian::vortices`]), `[diffusion]`, `[free_stream]`, `[remesh]`
//! ([`crate::lagrangian`]), `[seeding]` ([`crate::coupling::seeding::SeedingConfig`]),
//! `[sources]` ([`crate::coupling::sources::SourcesConfig`]). The key-by-key reference is
//! in `docs/vpm-physics.md` and `docs/coupling.md`; `scenes/*.toml` are commented examples.
//!
//! Every table rejects unknown keys, so a misspelt key is an error naming the nearest valid
//! one rather than a silently ignored setting. Every error, from TOML syntax to an
//! out-of-range value, is a [`VpmError::Config`] with the file and the 1-based line and
//! column (in characters) of the offending key or value: a check names the key path of
//! what is wrong (`Invalid`), and `parse_checked` finds that key in the file.

use crate::error::{Result, VpmError};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::Path;
use toml::Spanned;

/// One step of a key path such as `vortex[1].core_radius`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Seg {
    Key(&'static str),
    Index(usize),
}

/// A validation failure: where (key path) and why.
pub(crate) struct Invalid {
    pub(crate) path: Vec<Seg>,
    pub(crate) message: String,
}

/// The outcome of a table's checks.
pub(crate) type Check = std::result::Result<(), Invalid>;

/// A failure at `path`.
pub(crate) fn fail(path: Vec<Seg>, message: String) -> Check {
    Err(Invalid { path, message })
}

/// `v` must be finite and > 0; `what` names it in the message.
pub(crate) fn positive(path: Vec<Seg>, v: f64, what: &str) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        fail(path, format!("{what} must be finite and > 0, got {v}"))
    }
}

/// `v` must be finite.
pub(crate) fn finite(path: Vec<Seg>, v: f64) -> Check {
    if v.is_finite() {
        Ok(())
    } else {
        fail(path, format!("must be finite, got {v}"))
    }
}

/// Default of the switches that are on unless turned off.
pub(crate) fn yes() -> bool {
    true
}

fn key_path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// A failed check of a configuration built in code, named by its key path at 1:1 of
/// `path` (there is no file to point into).
pub(crate) fn unlocated(path: &Path, bad: Invalid) -> VpmError {
    VpmError::Config {
        path: path.to_path_buf(),
        line: 1,
        column: 1,
        message: format!("{}: {}", key_path_string(&bad.path), bad.message),
    }
}

/// Parse TOML `text` into `T` and run `check` on it. Every failure is a
/// [`VpmError::Config`] at the offending key: the value's span if it exists, else the
/// innermost enclosing table (a missing key), else the file start.
pub(crate) fn parse_checked<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
    check: impl Fn(&T) -> Check,
) -> Result<T> {
    let cfg: T = toml::from_str(text).map_err(|e| toml_error(text, path, &e))?;
    if let Err(bad) = check(&cfg) {
        let tree: Option<SpanTree> = toml::from_str(text).ok();
        let span = tree.as_ref().and_then(|t| t.locate(&bad.path));
        let (line, column) = span.map_or((1, 1), |s| line_column(text, s.start));
        return Err(VpmError::Config {
            path: path.to_path_buf(),
            line,
            column,
            message: format!("{}: {}", key_path_string(&bad.path), bad.message),
        });
    }
    Ok(cfg)
}

/// 1-based (line, column) of byte offset `offset` in `text`; the column counts characters.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |k| k + 1);
    (line, text[line_start..offset].chars().count() + 1)
}

/// Convert a toml error: position from its span, message kept (it lists the expected keys
/// for an unknown one), plus a "did you mean" for the closest expected key or variant.
fn toml_error(text: &str, path: &Path, e: &toml::de::Error) -> VpmError {
    let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
    let mut message = syntax_message(e);
    if let Some(hint) = suggestion(&message) {
        message.push_str(&format!("; did you mean `{hint}`?"));
    }
    VpmError::Config { path: path.to_path_buf(), line, column, message }
}

/// The parser's message, or (some syntax errors come without one) what it means.
pub(crate) fn syntax_message(e: &toml::de::Error) -> String {
    let m = e.message().trim_end();
    if m.is_empty() {
        "TOML syntax error here (an unfinished key, value, table header or string?)".to_string()
    } else {
        m.to_string()
    }
}

/// For serde's "unknown field `a`, expected one of `b`, `c`" (or "unknown variant …"), the
/// expected name closest to `a` in edit distance, if reasonably close.
fn suggestion(message: &str) -> Option<String> {
    if !(message.starts_with("unknown field") || message.starts_with("unknown variant")) {
        return None;
    }
    let quoted: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    let (given, expected) = quoted.split_first()?;
    let (best, dist) = expected.iter().map(|c| (*c, edit_distance(given, c))).min_by_key(|&(_, d)| d)?;
    // Beyond half the word it is a different word, not a typo.
    (dist <= given.chars().count().max(best.chars().count()).div_ceil(2)).then(|| best.to_string())
}

/// Levenshtein distance (case-insensitive).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The document's structure with the byte span of every value, used to point validation
/// errors at the offending key. Built by a hand-written visitor so that toml hands each
/// nested value over with its [`Spanned`] position.
enum SpanTree {
    Table(Vec<(String, Spanned<SpanTree>)>),
    Array(Vec<Spanned<SpanTree>>),
    Leaf,
}

impl SpanTree {
    /// Span of the value at `path`, or of the deepest existing ancestor.
    fn locate(&self, path: &[Seg]) -> Option<std::ops::Range<usize>> {
        let mut node = self;
        let mut span = None;
        for seg in path {
            let next = match (node, seg) {
                (SpanTree::Table(entries), Seg::Key(k)) => entries.iter().find(|(name, _)| name == k).map(|(_, v)| v),
                (SpanTree::Array(items), Seg::Index(i)) => items.get(*i),
                _ => None,
            };
            match next {
                Some(v) => {
                    span = Some(v.span());
                    node = v.get_ref();
                }
                None => break,
            }
        }
        span
    }
}

impl<'de> Deserialize<'de> for SpanTree {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(SpanTreeVisitor)
    }
}

struct SpanTreeVisitor;

impl<'de> Visitor<'de> for SpanTreeVisitor {
    type Value = SpanTree;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any TOML value")
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_str<E: de::Error>(self, _: &str) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<SpanTree, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<Spanned<SpanTree>>()? {
            items.push(v);
        }
        Ok(SpanTree::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<SpanTree, A::Error> {
        let mut entries = Vec::new();
        while let Some(k) = map.next_key::<String>()? {
            let v = map.next_value::<Spanned<SpanTree>>()?;
            entries.push((k, v));
        }
        Ok(SpanTree::Table(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\nσσx", 7), (2, 3));
        assert_eq!(line_column("ab", 0), (1, 1));
        assert_eq!(line_column("ab", 99), (1, 3));
        assert_eq!(edit_distance("core_radus", "core_radius"), 1);
        assert_eq!(suggestion("unknown field `zzzzzz`, expected `dt`"), None);
    }
}
