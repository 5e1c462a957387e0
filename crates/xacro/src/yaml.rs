//! `xacro.load_yaml`: YAML read as PyYAML's `safe_load` reads it (YAML 1.1 scalars: `yes` is
//! true, `1e3` without a dot stays text), with xacro's unit tags (`!degrees 90`,
//! `!millimeters 5`), merge keys and anchors. The UR descriptions read their kinematics so.

use crate::expr::{self, Scope};
use crate::value::Value;
use granit_parser::{Event, Parser, ScalarStyle};
use std::collections::HashMap;
use std::rc::Rc;

enum Frame {
    Seq(Vec<Value>, usize),
    /// Its pairs, the key waiting for its value, its anchor, and what `<<` merges in.
    Map(
        Vec<(Value, Value)>,
        Option<Value>,
        usize,
        Vec<(Value, Value)>,
    ),
}

/// The most values a YAML file may hold, aliases counted at the size of what they repeat.
const MAX_NODES: usize = 1 << 20;

/// The first (and only) document of `text`.
pub(crate) fn load(text: &str) -> Result<Value, String> {
    let mut stack: Vec<Frame> = Vec::new();
    let mut anchors: HashMap<usize, (Value, usize)> = HashMap::new();
    // values read, aliases counted at the size of what they repeat: a file of nested aliases
    // (a "billion laughs") is refused before it is printed
    let mut nodes = 0usize;
    let mut sizes: Vec<usize> = Vec::new();
    let mut doc: Option<Value> = None;
    let mut documents = 0usize;
    for item in Parser::new_from_str(text) {
        let (event, span) = item.map_err(|e| e.to_string())?;
        let line = span.start.line();
        let done = match event {
            Event::DocumentStart { .. } => {
                documents += 1;
                if documents > 1 {
                    return Err(format!(
                        "line {line}: a second YAML document (load_yaml reads one)"
                    ));
                }
                None
            }
            Event::Scalar {
                value,
                style,
                anchor_id,
                tag,
                ..
            } => {
                let v = match tag {
                    Some(tag) => tagged(tag.handle(), tag.suffix(), &value)
                        .map_err(|e| format!("line {line}: {e}"))?,
                    None if matches!(style, ScalarStyle::Plain { .. }) => plain(&value),
                    None => Value::str(&value),
                };
                if anchor_id != 0 {
                    anchors.insert(anchor_id, (v.clone(), 1));
                }
                nodes += 1;
                Some(v)
            }
            Event::Alias { anchor_id, .. } => {
                let (v, size) = anchors
                    .get(&anchor_id)
                    .cloned()
                    .ok_or_else(|| format!("line {line}: an alias to an unknown anchor"))?;
                nodes = nodes.saturating_add(size);
                Some(v)
            }
            Event::SequenceStart { anchor_id, .. } => {
                stack.push(Frame::Seq(Vec::new(), anchor_id));
                sizes.push(nodes);
                None
            }
            Event::MappingStart { anchor_id, .. } => {
                stack.push(Frame::Map(Vec::new(), None, anchor_id, Vec::new()));
                sizes.push(nodes);
                None
            }
            Event::SequenceEnd { .. } => match stack.pop() {
                Some(Frame::Seq(items, anchor)) => {
                    let v = Value::List(Rc::new(items));
                    let size = nodes - sizes.pop().unwrap_or(0) + 1;
                    nodes += 1;
                    if anchor != 0 {
                        anchors.insert(anchor, (v.clone(), size));
                    }
                    Some(v)
                }
                _ => return Err(format!("line {line}: unbalanced sequence")),
            },
            Event::MappingEnd { .. } => match stack.pop() {
                Some(Frame::Map(own, _, anchor, merged)) => {
                    // PyYAML puts merged pairs first, then the mapping's own, later keys
                    // overriding earlier ones in their first place
                    let mut items = merged;
                    for (k, v) in own {
                        match items.iter_mut().find(|(k2, _)| k2.equals(&k)) {
                            Some(slot) => slot.1 = v,
                            None => items.push((k, v)),
                        }
                    }
                    let v = Value::Dict(Rc::new(items));
                    let size = nodes - sizes.pop().unwrap_or(0) + 1;
                    nodes += 1;
                    if anchor != 0 {
                        anchors.insert(anchor, (v.clone(), size));
                    }
                    Some(v)
                }
                _ => return Err(format!("line {line}: unbalanced mapping")),
            },
            _ => None,
        };
        if nodes > MAX_NODES {
            return Err(format!(
                "line {line}: more than {MAX_NODES} values (aliases count as what they repeat): dhx's xacro stops there"
            ));
        }
        let Some(v) = done else { continue };
        match stack.last_mut() {
            Some(Frame::Seq(items, _)) => items.push(v),
            Some(Frame::Map(items, key, _, merged)) => match key.take() {
                None => *key = Some(v),
                Some(k) => {
                    if matches!(&k, Value::Str(s) if &**s == "<<") {
                        merge(merged, &v).map_err(|e| format!("line {line}: {e}"))?;
                    } else {
                        match items.iter_mut().find(|(k2, _)| k2.equals(&k)) {
                            Some(slot) => slot.1 = v,
                            None => items.push((k, v)),
                        }
                    }
                }
            },
            None => doc = Some(v),
        }
    }
    Ok(doc.unwrap_or(Value::None))
}

/// `<<: *base` or `<<: [*a, *b]`: keys not already present are taken.
fn merge(items: &mut Vec<(Value, Value)>, from: &Value) -> Result<(), String> {
    let sources: Vec<Value> = match from {
        Value::List(v) => v.to_vec(),
        other => vec![other.clone()],
    };
    for s in sources {
        let Value::Dict(d) = s else {
            return Err("a merge key `<<` takes a mapping".into());
        };
        for (k, v) in d.iter() {
            if !items.iter().any(|(k2, _)| k2.equals(k)) {
                items.push((k.clone(), v.clone()));
            }
        }
    }
    Ok(())
}

/// A plain scalar as YAML 1.1 (PyYAML's resolver) reads it.
fn plain(s: &str) -> Value {
    match s {
        "" | "~" | "null" | "Null" | "NULL" => return Value::None,
        "yes" | "Yes" | "YES" | "true" | "True" | "TRUE" | "on" | "On" | "ON" => {
            return Value::Bool(true);
        }
        "no" | "No" | "NO" | "false" | "False" | "FALSE" | "off" | "Off" | "OFF" => {
            return Value::Bool(false);
        }
        _ => {}
    }
    if let Some(i) = yaml_int(s) {
        return Value::Int(i);
    }
    if let Some(f) = yaml_float(s) {
        return Value::Float(f);
    }
    Value::str(s)
}

fn yaml_int(s: &str) -> Option<i64> {
    let (neg, body) = match s.as_bytes().first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let clean: String = body.chars().filter(|c| *c != '_').collect();
    let v = if let Some(h) = body.strip_prefix("0x") {
        if h.is_empty() || !h.bytes().all(|b| b.is_ascii_hexdigit() || b == b'_') {
            return None;
        }
        i64::from_str_radix(&clean[2..], 16).ok()?
    } else if let Some(b) = body.strip_prefix("0b") {
        if b.is_empty() || !b.bytes().all(|c| matches!(c, b'0' | b'1' | b'_')) {
            return None;
        }
        i64::from_str_radix(&clean[2..], 2).ok()?
    } else if body.len() > 1 && body.starts_with('0') {
        if !body.bytes().all(|b| matches!(b, b'0'..=b'7' | b'_')) {
            return None;
        }
        i64::from_str_radix(&clean[1..], 8).ok()?
    } else {
        if body.is_empty()
            || body.starts_with('_')
            || !body.bytes().all(|b| b.is_ascii_digit() || b == b'_')
        {
            return None;
        }
        clean.parse().ok()?
    };
    Some(if neg { -v } else { v })
}

fn yaml_float(s: &str) -> Option<f64> {
    let body = s.strip_prefix(['-', '+']).unwrap_or(s);
    let neg = s.starts_with('-');
    let signed = |v: f64| if neg { -v } else { v };
    if matches!(body, ".inf" | ".Inf" | ".INF") {
        return Some(signed(f64::INFINITY));
    }
    if matches!(s, ".nan" | ".NaN" | ".NAN") {
        return Some(f64::NAN);
    }
    // [0-9][0-9_]*\.[0-9_]*([eE][-+][0-9]+)?  or (unsigned) \.[0-9_]+([eE][-+][0-9]+)?
    let (mantissa, exp) = match body.find(['e', 'E']) {
        Some(i) => (&body[..i], Some(&body[i + 1..])),
        None => (body, None),
    };
    let (int, frac) = mantissa.split_once('.')?;
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit() || b == b'_');
    let ok_int = if int.is_empty() {
        !frac.is_empty() && s.len() == body.len() && frac.as_bytes()[0] != b'_'
    } else {
        int.as_bytes()[0].is_ascii_digit() && digits(int)
    };
    if !ok_int || !digits(frac) {
        return None;
    }
    if let Some(e) = exp {
        let rest = e.strip_prefix(['-', '+'])?;
        if rest.is_empty() || !rest.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
    }
    let clean: String = s.chars().filter(|c| *c != '_').collect();
    let clean = if clean.ends_with('.') {
        format!("{clean}0")
    } else {
        clean
    };
    clean.replace("-.", "-0.").replace("+.", "0.").parse().ok()
}

/// Units xacro defines as YAML tags, with their factor to SI.
fn unit(suffix: &str) -> Option<f64> {
    Some(match suffix {
        "radians" | "meters" => 1.0,
        "degrees" => std::f64::consts::PI / 180.0,
        "millimeters" => 0.001,
        "foot" => 0.3048,
        "inches" => 0.0254,
        _ => return None,
    })
}

struct NoNames;

impl Scope for NoNames {
    fn lookup(&mut self, _: &str) -> Result<Option<Value>, String> {
        Ok(None)
    }
    fn lookup_in(&mut self, _: usize, name: &str) -> Result<Option<Value>, String> {
        Err(format!("name '{name}' is not defined"))
    }
    fn xacro_call(&mut self, f: &str, _: &[Value]) -> Result<Value, String> {
        Err(format!("xacro.{f} is not available in a YAML value"))
    }
}

fn tagged(handle: &str, suffix: &str, value: &str) -> Result<Value, String> {
    if handle == "!" {
        let factor = unit(suffix)
            .ok_or_else(|| format!("the YAML tag !{suffix} is not one xacro defines"))?;
        let v = expr::eval(value, &mut NoNames)?;
        let x = v
            .as_f64()
            .ok_or_else(|| format!("!{suffix} {value}: not a number"))?;
        return Ok(Value::Float(x * factor));
    }
    if handle == "tag:yaml.org,2002:" {
        return match suffix {
            "str" => Ok(Value::str(value)),
            "int" => yaml_int(value)
                .map(Value::Int)
                .ok_or_else(|| format!("!!int {value:?}")),
            "float" => yaml_float(value)
                .or_else(|| yaml_int(value).map(|i| i as f64))
                .map(Value::Float)
                .ok_or_else(|| format!("!!float {value:?}")),
            "bool" => match plain(value) {
                b @ Value::Bool(_) => Ok(b),
                _ => Err(format!("!!bool {value:?}")),
            },
            "null" => Ok(Value::None),
            other => Err(format!("the YAML tag !!{other} is not read by load_yaml")),
        };
    }
    Err(format!(
        "the YAML tag {handle}{suffix} is not read by load_yaml"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaml_reads_as_pyyaml_safe_load_reads_it() {
        let v = load(
            "kinematics:\n  shoulder: {x: 0, y: 0.1, z: 1.0e+3}\n  on: yes\n  text: 1e3\n  q: '5'\nlimits:\n  max: !degrees 180\n  mm: !millimeters 5\nbase: &b {a: 1}\nderived:\n  <<: *b\n  c: [1, 2.5, ~]\n",
        )
        .unwrap();
        // the repr CPython prints for yaml.safe_load of the same text (keys in order)
        assert_eq!(
            v.repr(),
            "{'kinematics': {'shoulder': {'x': 0, 'y': 0.1, 'z': 1000.0}, True: True, 'text': '1e3', 'q': '5'}, 'limits': {'max': 3.141592653589793, 'mm': 0.005}, 'base': {'a': 1}, 'derived': {'a': 1, 'c': [1, 2.5, None]}}"
        );
    }
}
