//! The values of xacro expressions: Python's, because xacro evaluates `${…}` with Python's
//! `eval`. Numbers keep Python's int/float split (`${i+1}` of `i="1"` is `2`, not `2.0`, which
//! matters in link names), and text conversion is Python's `str` (floats in their shortest
//! round-trip form, `1e-05`, `2.0`).

use crate::xml::Element;
use std::fmt::Write as _;
use std::rc::Rc;

/// A Python value, as far as robot descriptions use them.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    None,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(Rc<str>),
    List(Rc<Vec<Value>>),
    Tuple(Rc<Vec<Value>>),
    /// Insertion-ordered, like Python's; YAML mappings are dicts with dotted access.
    Dict(Rc<Vec<(Value, Value)>>),
    /// An XML block: a `*param` of a macro, or a property holding elements.
    Block(Rc<Element>),
    /// The properties of an include's namespace (`<xacro:include ns="arm">`: `${arm.length}`),
    /// by its index among the expansion's namespaces.
    Namespace(usize),
    /// One of Python's, math's or xacro's functions, by its qualified name.
    Func(&'static str),
    /// A module-like name: `math`, `python`, `xacro`.
    Module(&'static str),
    /// A method bound to its receiver (`'a,b'.split`).
    Method(Rc<(Value, String)>),
}

impl Value {
    pub(crate) fn str(s: &str) -> Self {
        Value::Str(Rc::from(s))
    }

    /// Python's truth value.
    pub(crate) fn truthy(&self) -> bool {
        match self {
            Value::None => false,
            Value::Bool(b) => *b,
            Value::Int(i) => *i != 0,
            Value::Float(f) => *f != 0.0,
            Value::Str(s) => !s.is_empty(),
            Value::List(v) | Value::Tuple(v) => !v.is_empty(),
            Value::Dict(d) => !d.is_empty(),
            _ => true,
        }
    }

    /// Python's type name, for messages.
    pub(crate) fn type_name(&self) -> &'static str {
        match self {
            Value::None => "NoneType",
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Float(_) => "float",
            Value::Str(_) => "str",
            Value::List(_) => "list",
            Value::Tuple(_) => "tuple",
            Value::Dict(_) => "dict",
            Value::Block(_) => "XML block",
            Value::Namespace(_) => "namespace",
            Value::Func(_) | Value::Method(_) => "function",
            Value::Module(_) => "module",
        }
    }

    /// The number, for arithmetic (bools are ints in Python).
    pub(crate) fn number(&self) -> Option<Num> {
        match self {
            Value::Bool(b) => Some(Num::Int(i64::from(*b))),
            Value::Int(i) => Some(Num::Int(*i)),
            Value::Float(f) => Some(Num::Float(*f)),
            _ => None,
        }
    }

    /// As a float (`float(x)` for numbers).
    pub(crate) fn as_f64(&self) -> Option<f64> {
        self.number().map(Num::f64)
    }

    /// Python's `str(x)`.
    pub(crate) fn to_text(&self) -> String {
        match self {
            Value::Str(s) => s.to_string(),
            other => other.repr(),
        }
    }

    /// Python's `repr(x)`.
    pub(crate) fn repr(&self) -> String {
        match self {
            Value::None => "None".into(),
            Value::Bool(true) => "True".into(),
            Value::Bool(false) => "False".into(),
            Value::Int(i) => i.to_string(),
            Value::Float(f) => float_repr(*f),
            Value::Str(s) => str_repr(s),
            Value::List(v) => format!("[{}]", join_repr(v)),
            Value::Tuple(v) if v.len() == 1 => format!("({},)", v[0].repr()),
            Value::Tuple(v) => format!("({})", join_repr(v)),
            Value::Dict(d) => {
                let items: Vec<String> = d
                    .iter()
                    .map(|(k, v)| format!("{}: {}", k.repr(), v.repr()))
                    .collect();
                format!("{{{}}}", items.join(", "))
            }
            Value::Block(e) => format!("<xacro block <{}>>", e.name),
            Value::Namespace(_) => "<xacro namespace>".into(),
            Value::Func(name) => format!("<built-in function {name}>"),
            Value::Module(name) => format!("<module '{name}'>"),
            Value::Method(m) => format!("<method {} of {}>", m.1, m.0.type_name()),
        }
    }

    /// Python's `==`.
    pub(crate) fn equals(&self, other: &Value) -> bool {
        if let (Some(a), Some(b)) = (self.number(), other.number()) {
            return a.cmp_exact(b) == Some(std::cmp::Ordering::Equal);
        }
        match (self, other) {
            (Value::None, Value::None) => true,
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::List(a), Value::List(b)) | (Value::Tuple(a), Value::Tuple(b)) => {
                a.len() == b.len() && a.iter().zip(b.iter()).all(|(x, y)| x.equals(y))
            }
            (Value::Dict(a), Value::Dict(b)) => {
                a.len() == b.len()
                    && a.iter()
                        .all(|(k, v)| b.iter().any(|(k2, v2)| k.equals(k2) && v.equals(v2)))
            }
            (Value::Func(a), Value::Func(b)) => a == b,
            _ => false,
        }
    }

    /// Python's `is`, as far as values of an expression can tell: the same object for lists
    /// and dicts, the same type and value for the rest (`1 is 1.0` is false).
    pub(crate) fn is(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::List(a), Value::List(b)) | (Value::Tuple(a), Value::Tuple(b)) => {
                Rc::ptr_eq(a, b)
            }
            (Value::Dict(a), Value::Dict(b)) => Rc::ptr_eq(a, b),
            (Value::None, Value::None) => true,
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Float(a), Value::Float(b)) => a.to_bits() == b.to_bits(),
            (Value::Str(a), Value::Str(b)) => a == b,
            _ => false,
        }
    }

    /// A dict's value under `key`.
    pub(crate) fn dict_get(&self, key: &Value) -> Option<Value> {
        match self {
            Value::Dict(d) => d
                .iter()
                .find(|(k, _)| k.equals(key))
                .map(|(_, v)| v.clone()),
            _ => None,
        }
    }
}

fn join_repr(v: &[Value]) -> String {
    v.iter().map(Value::repr).collect::<Vec<_>>().join(", ")
}

/// A number of either kind.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Num {
    Int(i64),
    Float(f64),
}

impl Num {
    pub(crate) fn f64(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(f) => f,
        }
    }

    /// Python's comparison of numbers: an int against a float exactly, not through a
    /// rounded float (2**53 + 1 > 2.0**53). `None` when a NaN is involved.
    pub(crate) fn cmp_exact(self, other: Num) -> Option<std::cmp::Ordering> {
        use std::cmp::Ordering;
        let int_float = |i: i64, f: f64| -> Option<Ordering> {
            if f.is_nan() {
                return None;
            }
            // 2^63 and beyond, or below -2^63: past every i64
            if f >= 9_223_372_036_854_775_808.0 {
                return Some(Ordering::Less);
            }
            if f < -9_223_372_036_854_775_808.0 {
                return Some(Ordering::Greater);
            }
            let whole = f.trunc();
            match i.cmp(&(whole as i64)) {
                Ordering::Equal => 0.0f64.partial_cmp(&(f - whole)),
                o => Some(o),
            }
        };
        match (self, other) {
            (Num::Int(x), Num::Int(y)) => Some(x.cmp(&y)),
            (Num::Int(x), Num::Float(y)) => int_float(x, y),
            (Num::Float(x), Num::Int(y)) => int_float(y, x).map(Ordering::reverse),
            (Num::Float(x), Num::Float(y)) => x.partial_cmp(&y),
        }
    }
}

/// Python's `repr(float)`: the shortest text that reads back to the same number, positional
/// for exponents −4 ≤ e < 16 and with a `.0` when whole, else `1e-05` / `1.5e+16`.
///
/// ```text
/// 0.1 → "0.1", 2.0 → "2.0", 1e-5 → "1e-05", 1e16 → "1e+16", -0.0 → "-0.0"
/// ```
pub(crate) fn float_repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    // Rust's `{:e}` is the shortest round-trip form: "1.5707963267948966e0", "-1e-5"
    let sci = format!("{x:e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let mut out = String::from(sign);
    if (-4..16).contains(&exp) {
        if exp >= 0 {
            let int_len = exp as usize + 1;
            if digits.len() <= int_len {
                out.push_str(&digits);
                out.extend(std::iter::repeat_n('0', int_len - digits.len()));
                out.push_str(".0");
            } else {
                out.push_str(&digits[..int_len]);
                out.push('.');
                out.push_str(&digits[int_len..]);
            }
        } else {
            out.push_str("0.");
            out.extend(std::iter::repeat_n('0', (-exp - 1) as usize));
            out.push_str(&digits);
        }
    } else {
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        let _ = write!(out, "e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs());
    }
    out
}

/// Python's `repr(str)`: single quotes unless the text holds one and no double quote.
fn str_repr(s: &str) -> String {
    let quote = if s.contains('\'') && !s.contains('"') {
        '"'
    } else {
        '\''
    };
    let mut out = String::with_capacity(s.len() + 2);
    out.push(quote);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c == quote => {
                out.push('\\');
                out.push(c);
            }
            c => out.push(c),
        }
    }
    out.push(quote);
    out
}

/// Python's `int(text)`: an optional sign, decimal digits, surrounding whitespace; `_` only
/// between digits.
pub(crate) fn parse_int(text: &str) -> Option<i64> {
    let t = text.trim();
    let (neg, body) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    if body.is_empty() || !body.bytes().all(|b| b.is_ascii_digit() || b == b'_') {
        return None;
    }
    if body.starts_with('_') || body.ends_with('_') || body.contains("__") {
        return None;
    }
    let digits: String = body.chars().filter(|c| *c != '_').collect();
    let v: i64 = digits.parse().ok()?;
    Some(if neg { -v } else { v })
}

/// Whether `text` is an integer literal (of any size).
fn is_integer_text(text: &str) -> bool {
    let t = text.trim();
    let body = t.strip_prefix(['-', '+']).unwrap_or(t);
    !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit())
}

/// Python's `float(text)`: decimal and exponent forms, `inf`, `infinity`, `nan` in any case,
/// surrounding whitespace.
pub(crate) fn parse_float(text: &str) -> Option<f64> {
    let t = text.trim();
    let body = t.trim_start_matches(['+', '-']);
    if t.len() - body.len() > 1 {
        return None;
    }
    let lower = body.to_ascii_lowercase();
    let neg = t.starts_with('-');
    let special = match lower.as_str() {
        "inf" | "infinity" => Some(f64::INFINITY),
        "nan" => Some(f64::NAN),
        _ => None,
    };
    if let Some(v) = special {
        return Some(if neg { -v } else { v });
    }
    // Rust accepts "inf"/"nan" spellings Python does not ("infinity" handled above), and
    // nothing Python refuses among digit forms except `_`, which Python takes between digits
    if body.is_empty()
        || !body
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-' | b'_'))
    {
        return None;
    }
    let cleaned: String = t.chars().filter(|c| *c != '_').collect();
    cleaned.parse().ok()
}

/// xacro's reading of a property's or parameter's text (`Table._eval_literal`): `'quoted'`
/// loses its quotes; text with `_` stays text; else an int, a float, or a boolean
/// (`true`/`True`/`false`/`False`), else the text itself.
pub(crate) fn literal(text: &str) -> Value {
    if text.len() >= 2 && text.starts_with('\'') && text.ends_with('\'') {
        return Value::str(&text[1..text.len() - 1]);
    }
    if text.contains('_') {
        return Value::str(text);
    }
    if let Some(i) = parse_int(text) {
        return Value::Int(i);
    }
    if is_integer_text(text) {
        // beyond 64 bits: Python would keep the exact integer; dhx keeps the text, which
        // prints as the reference prints it and is an error, not a rounded float, in arithmetic
        return Value::str(text);
    }
    if let Some(f) = parse_float(text) {
        return Value::Float(f);
    }
    match text {
        "true" | "True" => Value::Bool(true),
        "false" | "False" => Value::Bool(false),
        _ => Value::str(text),
    }
}

/// [`literal`] applied to text values; other values as they are.
pub(crate) fn literal_value(v: Value) -> Value {
    match v {
        Value::Str(s) => literal(&s),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn floats_print_as_python_prints_them() {
        for (x, py) in [
            (0.1, "0.1"),
            (2.0, "2.0"),
            (1e-5, "1e-05"),
            (1e16, "1e+16"),
            (1.5e16, "1.5e+16"),
            (123456789012345.0, "123456789012345.0"),
            (-0.0, "-0.0"),
            (0.0001, "0.0001"),
            (std::f64::consts::FRAC_PI_2, "1.5707963267948966"),
            (-1.25e-7, "-1.25e-07"),
            (1e22, "1e+22"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(float_repr(x), py, "{x}");
        }
    }

    proptest! {
        /// Whatever the number, the text reads back to it (Python's promise for repr).
        #[test]
        fn float_repr_reads_back(x in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL) {
            let text = float_repr(x);
            prop_assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits());
            prop_assert!(text.contains('.') || text.contains('e'));
        }
    }

    #[test]
    fn literals_are_read_as_xacro_reads_them() {
        assert!(matches!(literal("1"), Value::Int(1)));
        assert!(matches!(literal(" -3 "), Value::Int(-3)));
        assert!(matches!(literal("1.0"), Value::Float(f) if f == 1.0));
        assert!(matches!(literal("1e-3"), Value::Float(f) if f == 1e-3));
        assert!(matches!(literal("True"), Value::Bool(true)));
        assert!(matches!(literal("1_000"), Value::Str(_)));
        assert!(matches!(literal("'0.5'"), Value::Str(s) if &*s == "0.5"));
        assert!(matches!(literal("0 0 1"), Value::Str(_)));
        // beyond 64 bits: text, printed as written, never a rounded float
        assert!(
            matches!(literal("12345678901234567890"), Value::Str(s) if &*s == "12345678901234567890")
        );
    }
}
