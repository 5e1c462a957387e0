//! Property and macro tables, chained as xacro chains them: a macro call opens a table whose
//! parent is the caller's (xacro scopes dynamically), an include with `ns` opens a namespace.
//! Properties are stored as text and evaluated on first use (xacro's lazy evaluation).

use crate::value::{Value, literal_value};
use crate::xml::Element;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// A property's stored form.
#[derive(Clone, Debug)]
pub(crate) enum Slot {
    Value(Value),
    /// Text with `${…}` or `$(…)` not yet evaluated, and where it was written.
    Lazy(Rc<str>, crate::xml::Origin),
}

/// One level of properties.
#[derive(Debug)]
pub(crate) struct Table {
    pub vars: RefCell<HashMap<String, Slot>>,
    pub parent: Option<Rc<Table>>,
    /// An include's namespace (`scope="parent"` skips these from a macro).
    pub namespace: bool,
    /// The lazy properties being evaluated, to name a circular definition.
    pub resolving: RefCell<Vec<String>>,
}

impl Table {
    pub(crate) fn new(parent: Option<Rc<Table>>, namespace: bool) -> Rc<Table> {
        Rc::new(Table {
            vars: RefCell::new(HashMap::new()),
            parent,
            namespace,
            resolving: RefCell::new(Vec::new()),
        })
    }

    /// Stores a property: text is read as a literal (`"1"` → 1), and text that stays text
    /// is kept for evaluation at first use when `lazy`.
    pub(crate) fn set(&self, name: &str, value: Value, lazy: bool, at: crate::xml::Origin) {
        let value = literal_value(value);
        let slot = match value {
            Value::Str(s) if lazy && (s.contains('$')) => Slot::Lazy(s, at),
            other => Slot::Value(other),
        };
        self.vars.borrow_mut().insert(name.to_string(), slot);
    }

    /// Whether `name` is defined here or in a parent.
    pub(crate) fn contains(&self, name: &str) -> bool {
        self.vars.borrow().contains_key(name)
            || self.parent.as_ref().is_some_and(|p| p.contains(name))
    }

    /// The table that holds `name`, nearest first.
    pub(crate) fn holder(self: &Rc<Self>, name: &str) -> Option<Rc<Table>> {
        let mut t = Some(self.clone());
        while let Some(table) = t {
            if table.vars.borrow().contains_key(name) {
                return Some(table);
            }
            t = table.parent.clone();
        }
        None
    }

    /// `scope="global"`: the document's table.
    pub(crate) fn top(self: &Rc<Self>) -> Rc<Table> {
        let mut t = self.clone();
        while let Some(p) = t.parent.clone() {
            t = p;
        }
        t
    }

    /// `remove="true"`: gone from this table and every parent.
    pub(crate) fn remove(&self, name: &str) {
        self.vars.borrow_mut().remove(name);
        if let Some(p) = &self.parent {
            p.remove(name);
        }
    }
}

/// Per parameter with a default: forwarded from the caller (`:=^`), and the default text.
pub(crate) type Defaults = HashMap<String, (bool, Option<String>)>;

/// A macro: its parameters as declared, their defaults, its body.
#[derive(Debug)]
pub(crate) struct Macro {
    pub params: Vec<String>,
    /// Per parameter: forwarded from the caller (`:=^`) and the default text.
    pub defaults: Defaults,
    pub body: Rc<Element>,
}

#[derive(Clone, Debug)]
pub(crate) enum MacroSlot {
    Macro(Rc<Macro>),
    /// The macros of an include with `ns`.
    Namespace(Rc<Macros>),
}

/// One level of macros.
#[derive(Debug)]
pub(crate) struct Macros {
    pub map: RefCell<HashMap<String, MacroSlot>>,
    pub parent: Option<Rc<Macros>>,
}

impl Macros {
    pub(crate) fn new(parent: Option<Rc<Macros>>) -> Rc<Macros> {
        Rc::new(Macros {
            map: RefCell::new(HashMap::new()),
            parent,
        })
    }

    pub(crate) fn get(&self, name: &str) -> Option<MacroSlot> {
        match self.map.borrow().get(name) {
            Some(slot) => Some(slot.clone()),
            None => self.parent.as_ref().and_then(|p| p.get(name)),
        }
    }

    pub(crate) fn set(&self, name: &str, slot: MacroSlot) {
        self.map.borrow_mut().insert(name.to_string(), slot);
    }
}

/// Splits a macro's `params` into names and defaults, as xacro's `parse_macro_arg` does:
/// `a b:=1 c:=^ d:=^|2 *block **blocks e:='x y' f:=${1+2}`.
pub(crate) fn parse_params(spec: &str) -> Result<(Vec<String>, Defaults), String> {
    let mut params = Vec::new();
    let mut defaults = HashMap::new();
    let mut rest = spec.trim_start();
    while !rest.is_empty() {
        let name_end = rest
            .find(|c: char| c.is_whitespace() || c == ':' || c == '=')
            .unwrap_or(rest.len());
        let name = &rest[..name_end];
        let after = rest[name_end..].trim_start();
        let assign = after.strip_prefix(":=").or_else(|| after.strip_prefix('='));
        let Some(value) = assign else {
            if name.is_empty() {
                return Err(format!("a parameter without a name in {spec:?}"));
            }
            params.push(name.to_string());
            rest = after;
            continue;
        };
        if name.is_empty() {
            return Err(format!("a default without a parameter name in {spec:?}"));
        }
        let mut value = value.trim_start();
        let mut forward = false;
        if let Some(v) = value.strip_prefix('^') {
            forward = true;
            value = v.strip_prefix('|').unwrap_or(v);
        }
        let (default, tail) = default_value(value)?;
        params.push(name.to_string());
        defaults.insert(
            name.to_string(),
            (forward, (!default.is_empty()).then(|| default.to_string())),
        );
        rest = tail.trim_start();
    }
    Ok((params, defaults))
}

/// The default text at the start of `s`, and what follows it.
fn default_value(s: &str) -> Result<(&str, &str), String> {
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if s.starts_with(open)
            && let Some(end) = s.find(close)
        {
            let tail = &s[end + 1..];
            if tail.is_empty() || tail.starts_with(char::is_whitespace) {
                return Ok((&s[..=end], tail));
            }
        }
    }
    let mut i = 0;
    let b = s.as_bytes();
    while i < b.len() && !b[i].is_ascii_whitespace() {
        if b[i] == b'\'' || b[i] == b'"' {
            let q = b[i];
            match b[i + 1..].iter().position(|c| *c == q) {
                Some(k) => i += k + 2,
                None => return Err(format!("a quote is not closed in the default {s:?}")),
            }
        } else {
            i += 1;
        }
    }
    Ok((&s[..i], &s[i..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn macro_params_split_as_xacro_splits_them() {
        let (p, d) = parse_params(
            "prefix  parent:=base *origin **blocks len:='a b' r:=^ s:=^|2 t:=${1 + 2} u:=",
        )
        .unwrap();
        assert_eq!(
            p,
            [
                "prefix", "parent", "*origin", "**blocks", "len", "r", "s", "t", "u"
            ]
        );
        assert_eq!(d["parent"], (false, Some("base".into())));
        assert_eq!(d["len"], (false, Some("'a b'".into())));
        assert_eq!(d["r"], (true, None));
        assert_eq!(d["s"], (true, Some("2".into())));
        assert_eq!(d["t"], (false, Some("${1 + 2}".into())));
        assert_eq!(d["u"], (false, None));
        assert!(!d.contains_key("prefix"));
    }
}
