//! YAML input and where its nodes are: every YAML reader of awr (robot descriptions,
//! overlays, scenarios) parses through [`from_str`], and every YAML diagnostic finds its
//! line through [`KeyLines`], built from the parser's source spans (serde-saphyr), not by
//! searching the text.
//!
//! YAML 1.2 as serde-saphyr reads it: anchors and aliases (`&a`, `*a`) and merge keys
//! (`<<: *a`) work; `.inf`, `-.inf` and `.nan` read as the floats they spell and reach
//! awr's own checks, which name the element; duplicate keys are an error with their line.

use serde::Deserialize;
use serde::de::{self, DeserializeOwned, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{Budget, NonFiniteFloatPolicy, Options, SnippetMode, Spanned};
use std::collections::BTreeMap;
use std::fmt;

/// The parser options of every YAML reader: budgets sized for the 16 MiB a description
/// may have (the defaults stop at 250 000 nodes), nesting far deeper than any awr file
/// needs but bounded, non-finite floats passed on to awr's checks, and YAML 1.2's
/// booleans only (`y`, `no`, `on` stay text, as they were with serde_yaml).
fn options() -> Options {
    let mut budget = Budget::default();
    budget.max_events = 32_000_000;
    budget.max_nodes = 16_000_000;
    budget.max_depth = 256;
    serde_saphyr::options! {
        budget: Some(budget),
        non_finite_float_policy: NonFiniteFloatPolicy::PassThrough,
        strict_booleans: true,
        with_snippet: false,
    }
}

/// A YAML parse failure: the line (1-based) when the parser knows it, and the message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct YamlError {
    /// 1-based line of the problem.
    pub line: Option<usize>,
    /// What is wrong, with the line and column as the parser words them.
    pub message: String,
}

/// Parse `text` into `T` with awr's parser options. A message about valid YAML that
/// does not fit `T` starts with where it is (`branches[0].joints[0]: unknown field …`).
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, YamlError> {
    parse(text).map_err(|(e, at)| {
        let place = at.and_then(|(line, column)| KeyLines::new(text).path_at(line, column));
        YamlError {
            message: match place {
                Some(p) => format!("{p}: {}", e.message),
                None => e.message,
            },
            ..e
        }
    })
}

/// [`from_str`] without the path: the error and its (line, column).
#[allow(clippy::type_complexity)]
fn parse<T: DeserializeOwned>(text: &str) -> Result<T, (YamlError, Option<(u64, u64)>)> {
    serde_saphyr::from_str_with_options(text, options()).map_err(|e| {
        let render = serde_saphyr::render_options! { snippets: SnippetMode::Off };
        let at = e.location().map(|l| (l.line(), l.column()));
        let error = YamlError {
            line: e.location().and_then(|l| line_number(l.line())),
            message: e.render_with_options(render),
        };
        (error, at)
    })
}

/// A parser line (0 when unknown) as a 1-based line.
fn line_number(line: u64) -> Option<usize> {
    usize::try_from(line).ok().filter(|&l| l > 0)
}

/// The line of a spanned value: where it is written (for an alias, the alias).
pub fn line_of<T>(s: &Spanned<T>) -> Option<usize> {
    line_number(s.referenced.line())
}

/// The line of every node of a YAML document, by path: mapping keys joined with `.`,
/// sequence elements by index (`branches.0.joints.1.name`). A mapping entry's line is its
/// key's, a sequence element's is where the element starts.
#[derive(Debug, Clone, Default)]
pub struct KeyLines {
    lines: BTreeMap<String, usize>,
    /// Every mapping key's (line, column) and path, in document order.
    keys: Vec<((u64, u64), String)>,
}

impl KeyLines {
    /// Index a document. Text that does not parse as YAML gives an empty index (the
    /// typed parse reports it).
    #[must_use]
    pub fn new(text: &str) -> Self {
        let mut index = Self::default();
        if let Ok(root) = parse::<Node>(text) {
            root.collect("", &mut index);
        }
        index
    }

    /// The line of the node at `path`, if the document has it.
    #[must_use]
    pub fn line(&self, path: &str) -> Option<usize> {
        self.lines.get(path).copied()
    }

    /// Where a parser error at (`line`, `column`) is, as serde paths are written
    /// (`branches[0].joints[0]`): at a key, the mapping holding it; after a key on the
    /// same line, that key's value. None at the top level or off every key.
    fn path_at(&self, line: u64, column: u64) -> Option<String> {
        let path = match self.keys.iter().find(|(at, _)| *at == (line, column)) {
            Some((_, p)) => p.rsplit_once('.').map(|(parent, _)| parent)?,
            None => {
                let before = self
                    .keys
                    .iter()
                    .filter(|((l, c), _)| *l == line && *c < column);
                before
                    .max_by_key(|((_, c), _)| *c)
                    .map(|(_, p)| p.as_str())?
            }
        };
        let mut out = String::new();
        for part in path.split('.') {
            if part.bytes().all(|b| b.is_ascii_digit()) {
                out.push_str(&format!("[{part}]"));
            } else {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(part);
            }
        }
        Some(out)
    }
}

/// A YAML node with the spans of its children.
enum Node {
    Map(Vec<(Spanned<Key>, Node)>),
    Seq(Vec<Spanned<Node>>),
    Scalar,
}

impl Node {
    fn collect(&self, prefix: &str, out: &mut KeyLines) {
        let join = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        match self {
            Node::Map(entries) => {
                for (k, v) in entries {
                    let path = join(&k.value.0);
                    if let Some(l) = line_of(k) {
                        out.lines.entry(path.clone()).or_insert(l);
                        let at = (k.referenced.line(), k.referenced.column());
                        out.keys.push((at, path.clone()));
                    }
                    v.collect(&path, out);
                }
            }
            Node::Seq(items) => {
                for (i, v) in items.iter().enumerate() {
                    let path = join(&i.to_string());
                    if let Some(l) = line_of(v) {
                        out.lines.entry(path.clone()).or_insert(l);
                    }
                    v.value.collect(&path, out);
                }
            }
            Node::Scalar => {}
        }
    }
}

/// A mapping key as text (scalars); other keys read as an empty name.
struct Key(String);

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor).map(|n| match n {
            Scalar(Some(t)) => Key(t),
            _ => Key(String::new()),
        })
    }
}

/// What the visitor saw: a scalar's text, or a node.
enum Seen {
    Node(Node),
    Text(Option<String>),
}
use Seen::Text as Scalar;

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor).map(|n| match n {
            Seen::Node(n) => n,
            Seen::Text(_) => Node::Scalar,
        })
    }
}

struct NodeVisitor;

macro_rules! scalar_visits {
    ($($name:ident: $ty:ty),*) => {$(
        fn $name<E: de::Error>(self, v: $ty) -> Result<Seen, E> {
            Ok(Scalar(Some(v.to_string())))
        }
    )*};
}

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Seen;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML node")
    }

    scalar_visits!(visit_bool: bool, visit_i64: i64, visit_u64: u64, visit_i128: i128,
        visit_u128: u128, visit_f64: f64, visit_str: &str);

    fn visit_bytes<E: de::Error>(self, _: &[u8]) -> Result<Seen, E> {
        Ok(Scalar(None))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Seen, E> {
        Ok(Scalar(None))
    }
    fn visit_none<E: de::Error>(self) -> Result<Seen, E> {
        Ok(Scalar(None))
    }
    fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<Seen, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_newtype_struct<D: de::Deserializer<'de>>(self, d: D) -> Result<Seen, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Seen, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<Spanned<Node>>()? {
            items.push(v);
        }
        Ok(Seen::Node(Node::Seq(items)))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Seen, A::Error> {
        let mut entries = Vec::new();
        while let Some(k) = map.next_key::<Spanned<Key>>()? {
            entries.push((k, map.next_value::<Node>()?));
        }
        Ok(Seen::Node(Node::Map(entries)))
    }
}

/// The entries of a YAML mapping in file order, each key with its span (for readers that
/// report problems per entry: parameters, overlay wheels and rollers).
#[derive(Debug, Clone)]
pub(crate) struct Entries<V>(pub Vec<(Spanned<String>, V)>);

impl<V> Default for Entries<V> {
    fn default() -> Self {
        Entries(Vec::new())
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Entries<V> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V2<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for V2<V> {
            type Value = Entries<V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entries<V>, A::Error> {
                let mut out = Vec::new();
                while let Some(k) = map.next_key::<Spanned<String>>()? {
                    out.push((k, map.next_value::<V>()?));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V2(std::marker::PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_by_path() {
        let t =
            "a: 1\nlist:\n  - name: hip\n    x: l0\n  - { name: hip_2, y: [1, on] }\nm:\n  k: v\n";
        let k = KeyLines::new(t);
        assert_eq!(k.line("a"), Some(1));
        assert_eq!(k.line("list"), Some(2));
        assert_eq!(k.line("list.0"), Some(3));
        assert_eq!(k.line("list.0.x"), Some(4));
        assert_eq!(k.line("list.1.name"), Some(5));
        assert_eq!(k.line("list.1.y.1"), Some(5));
        assert_eq!(k.line("m.k"), Some(7));
        assert_eq!(k.line("m.x"), None);
        assert_eq!(k.line("x"), None);
    }

    #[test]
    fn aliases_and_merge_keys_read() {
        #[derive(Deserialize)]
        struct T {
            base: BTreeMap<String, f64>,
            a: Vec<f64>,
            b: Vec<f64>,
            c: BTreeMap<String, f64>,
        }
        let t: T = from_str("base: &m { x: 1.5 }\na: &v [1, .inf]\nb: *v\nc:\n  <<: *m\n  y: 2\n")
            .unwrap();
        assert_eq!(t.base["x"], 1.5);
        assert_eq!(t.a, [1.0, f64::INFINITY]);
        assert_eq!(t.b, t.a);
        assert_eq!(t.c["x"], 1.5);
    }

    #[test]
    fn errors_have_lines() {
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            a: f64,
        }
        let e = from_str::<T>("a: 1\nb: 2\n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e:?}");
        assert!(e.message.starts_with("unknown field `b`"), "{e:?}");
        #[derive(Debug, Deserialize)]
        #[allow(dead_code)]
        struct U {
            list: Vec<T>,
        }
        let e = from_str::<U>("list:\n  - a: 1\n  - { a: 2, c: 3 }\n").unwrap_err();
        assert_eq!(e.line, Some(3), "{e:?}");
        assert!(e.message.starts_with("list[1]: unknown field `c`"), "{e:?}");
        let e = from_str::<U>("list:\n  - a: x\n").unwrap_err();
        assert!(e.message.starts_with("list[0].a: "), "{e:?}");
        let e = from_str::<T>("a: [1,\n").unwrap_err();
        assert!(e.line.is_some(), "{e:?}");
        let e = from_str::<BTreeMap<String, f64>>("a: 1\na: 2\n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e:?}");
    }

    #[test]
    fn entries_keep_order_and_lines() {
        let e: Entries<f64> = from_str("z: 1\na: 2\n").unwrap();
        let keys: Vec<(&str, Option<usize>)> =
            e.0.iter()
                .map(|(k, _)| (k.value.as_str(), line_of(k)))
                .collect();
        assert_eq!(keys, [("z", Some(1)), ("a", Some(2))]);
    }
}
