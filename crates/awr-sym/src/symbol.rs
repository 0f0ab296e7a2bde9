//! Symbols: typed names. A symbol is a [`Kind`] and a name; two symbols are the same only
//! when both agree, so a parameter called `hip_1` and the joint `hip_1` are different
//! variables everywhere (canonical form, evaluation, substitution, straight-line programs).
//!
//! Symbols are ordered by name first and kind second, so every ordering in the engine is the
//! same in every process and, for descriptions whose names are all distinct, exactly the
//! ordering by name. No global table: a symbol owns its name (`Arc<str>`, cheap to clone).

use std::fmt;
use std::sync::Arc;

/// What a symbol stands for. The engine treats every kind alike; the kind only keeps
/// namespaces apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A plain symbol (parsed text, tests, tools).
    Free,
    /// A named parameter of a description.
    Param,
    /// A joint coordinate: a revolute joint's angle or a prismatic joint's offset.
    Joint,
    /// A wheel's contact angle γ.
    Contact,
}

/// A typed symbol (parameter, joint coordinate, contact angle, or a free symbol).
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Symbol {
    name: Arc<str>,
    kind: Kind,
}

impl Ord for Symbol {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.name.cmp(&o.name).then(self.kind.cmp(&o.kind))
    }
}
impl PartialOrd for Symbol {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Symbol {
    /// A free symbol called `name` (what [`crate::Expr::parse`] produces).
    pub fn new(name: &str) -> Symbol {
        Symbol::with_kind(Kind::Free, name)
    }
    /// A symbol of a kind.
    pub fn with_kind(kind: Kind, name: &str) -> Symbol {
        Symbol {
            name: Arc::from(name),
            kind,
        }
    }
    /// A description parameter.
    pub fn param(name: &str) -> Symbol {
        Symbol::with_kind(Kind::Param, name)
    }
    /// A joint coordinate.
    pub fn joint(name: &str) -> Symbol {
        Symbol::with_kind(Kind::Joint, name)
    }
    /// A contact angle.
    pub fn contact(name: &str) -> Symbol {
        Symbol::with_kind(Kind::Contact, name)
    }
    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Its kind.
    pub fn kind(&self) -> Kind {
        self.kind
    }
}

impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            Kind::Free => f.write_str(&self.name),
            k => write!(f, "{}:{k:?}", self.name),
        }
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name)
    }
}
