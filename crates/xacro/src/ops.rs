//! Python's operators on [`Value`]s: arithmetic with the int/float split, floor division and
//! modulo with the divisor's sign, string and list concatenation and repetition, `%`
//! formatting, comparisons, indexing and slicing.

use crate::value::{Num, Value};
use std::cmp::Ordering;
use std::rc::Rc;

/// The longest text a value may hold: far beyond any robot description, short of a file
/// that doubles a string until memory is gone.
pub(crate) const MAX_TEXT_BYTES: usize = 16 << 20;
/// The most items a list may hold.
pub(crate) const MAX_ITEMS: usize = 1 << 20;

pub(crate) fn bounded_text(len: usize) -> Result<(), String> {
    if len > MAX_TEXT_BYTES {
        return Err(format!(
            "a string longer than 16 MB ({len} bytes): dhx's xacro stops there"
        ));
    }
    Ok(())
}

pub(crate) fn bounded_items(len: usize) -> Result<(), String> {
    if len > MAX_ITEMS {
        return Err(format!(
            "a list of more than a million items ({len}): dhx's xacro stops there"
        ));
    }
    Ok(())
}

pub(crate) fn binary(op: &str, l: &Value, r: &Value) -> Result<Value, String> {
    if let (Some(a), Some(b)) = (l.number(), r.number()) {
        return arith(op, a, b);
    }
    match (op, l, r) {
        ("+", Value::Str(a), Value::Str(b)) => {
            bounded_text(a.len() + b.len())?;
            Ok(Value::str(&format!("{a}{b}")))
        }
        ("+", Value::List(a), Value::List(b)) => {
            bounded_items(a.len() + b.len())?;
            Ok(Value::List(Rc::new(
                a.iter().chain(b.iter()).cloned().collect(),
            )))
        }
        ("+", Value::Tuple(a), Value::Tuple(b)) => {
            bounded_items(a.len() + b.len())?;
            Ok(Value::Tuple(Rc::new(
                a.iter().chain(b.iter()).cloned().collect(),
            )))
        }
        ("*", Value::Str(s), n) | ("*", n, Value::Str(s))
            if matches!(n.number(), Some(Num::Int(_))) =>
        {
            let Some(Num::Int(k)) = n.number() else {
                unreachable!()
            };
            let k = usize::try_from(k.max(0)).unwrap_or(0);
            bounded_text(s.len().saturating_mul(k))?;
            Ok(Value::str(&s.repeat(k)))
        }
        ("*", Value::List(v), n) | ("*", n, Value::List(v))
            if matches!(n.number(), Some(Num::Int(_))) =>
        {
            let Some(Num::Int(k)) = n.number() else {
                unreachable!()
            };
            let k = usize::try_from(k.max(0)).unwrap_or(0);
            bounded_items(v.len().saturating_mul(k))?;
            let mut out = Vec::with_capacity(v.len() * k);
            for _ in 0..k {
                out.extend(v.iter().cloned());
            }
            Ok(Value::List(Rc::new(out)))
        }
        ("%", Value::Str(fmt), args) => percent_format(fmt, args),
        _ => Err(format!(
            "unsupported operand type(s) for {op}: '{}' and '{}'",
            l.type_name(),
            r.type_name()
        )),
    }
}

fn arith(op: &str, a: Num, b: Num) -> Result<Value, String> {
    if let (Num::Int(x), Num::Int(y)) = (a, b) {
        let overflow = || "integer overflow (beyond 64 bits)".to_string();
        return Ok(match op {
            "+" => Value::Int(x.checked_add(y).ok_or_else(overflow)?),
            "-" => Value::Int(x.checked_sub(y).ok_or_else(overflow)?),
            "*" => Value::Int(x.checked_mul(y).ok_or_else(overflow)?),
            "/" if y == 0 => return Err("division by zero".into()),
            "/" => Value::Float(x as f64 / y as f64),
            "//" | "%" if y == 0 => return Err("integer division or modulo by zero".into()),
            "//" => {
                let q = x.checked_div(y).ok_or_else(overflow)?;
                Value::Int(q - i64::from(x % y != 0 && ((x < 0) != (y < 0))))
            }
            "%" => {
                let m = x.checked_rem(y).ok_or_else(overflow)?;
                Value::Int(if m != 0 && ((m < 0) != (y < 0)) {
                    m + y
                } else {
                    m
                })
            }
            "**" if y >= 0 => Value::Int(
                u32::try_from(y)
                    .ok()
                    .and_then(|e| x.checked_pow(e))
                    .ok_or_else(overflow)?,
            ),
            "**" if x == 0 => return Err("0.0 cannot be raised to a negative power".into()),
            "**" => Value::Float((x as f64).powf(y as f64)),
            "&" => Value::Int(x & y),
            "|" => Value::Int(x | y),
            "^" => Value::Int(x ^ y),
            "<<" => Value::Int(
                u32::try_from(y)
                    .ok()
                    .and_then(|s| x.checked_shl(s))
                    .ok_or_else(overflow)?,
            ),
            ">>" => Value::Int(x >> y.clamp(0, 63)),
            _ => return Err(format!("unsupported operator {op} for ints")),
        });
    }
    let (x, y) = (a.f64(), b.f64());
    let result = float_arith(op, x, y)?;
    // Python raises where finite operands give an infinite result (10.0**400)
    if result.is_infinite() && x.is_finite() && y.is_finite() {
        return Err(format!(
            "(34, 'Numerical result out of range') in {x} {op} {y}"
        ));
    }
    Ok(Value::Float(result))
}

fn float_arith(op: &str, x: f64, y: f64) -> Result<f64, String> {
    Ok(match op {
        "+" => x + y,
        "-" => x - y,
        "*" => x * y,
        "/" | "//" | "%" if y == 0.0 => return Err("float division by zero".into()),
        "/" => x / y,
        "//" => (x / y).floor(),
        "%" => {
            let m = x % y;
            if m == 0.0 {
                // a zero remainder takes the divisor's sign, as Python's float_rem does
                0.0f64.copysign(y)
            } else if (m < 0.0) != (y < 0.0) {
                m + y
            } else {
                m
            }
        }
        "**" if x == 0.0 && y < 0.0 => {
            return Err("0.0 cannot be raised to a negative power".into());
        }
        "**" if x < 0.0 && y.fract() != 0.0 => {
            return Err("a negative number to a fractional power is complex".into());
        }
        "**" => x.powf(y),
        _ => return Err(format!("unsupported operand type(s) for {op}: 'float'")),
    })
}

/// `fmt % args` with `%s %r %d %i %f %e %g %%`, widths and precisions.
fn percent_format(fmt: &str, args: &Value) -> Result<Value, String> {
    let args: Vec<Value> = match args {
        Value::Tuple(v) => v.to_vec(),
        other => vec![other.clone()],
    };
    let mut next = args.into_iter();
    let mut out = String::new();
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut spec = String::new();
        let conv = loop {
            match chars.next() {
                Some(ch)
                    if ch.is_ascii_digit() || matches!(ch, '.' | '-' | '+' | ' ' | '0' | '#') =>
                {
                    spec.push(ch);
                }
                Some(ch) => break ch,
                None => return Err("incomplete format".into()),
            }
        };
        if conv == '%' {
            if !spec.is_empty() {
                return Err("unsupported format character '%' after a width or flags".into());
            }
            out.push('%');
            continue;
        }
        let arg = next
            .next()
            .ok_or("not enough arguments for format string")?;
        out.push_str(&format_one(&spec, conv, &arg)?);
    }
    if next.next().is_some() {
        return Err("not all arguments converted during string formatting".into());
    }
    Ok(Value::str(&out))
}

/// The longest precision or width dhx's xacro formats: far beyond any number a robot
/// description writes.
const MAX_FORMAT_DIGITS: usize = 1000;

/// A conversion's flags, width and precision (`spec` is what stands between `%` and the type
/// letter, or after `:` in `format()`).
struct Spec {
    left: bool,
    plus: bool,
    space: bool,
    zero: bool,
    width: usize,
    precision: Option<usize>,
}

fn parse_spec(spec: &str) -> Result<Spec, String> {
    let flags_end = spec
        .find(|c: char| !matches!(c, '-' | '+' | ' ' | '0' | '#'))
        .unwrap_or(spec.len());
    let flags = &spec[..flags_end];
    let rest = &spec[flags_end..];
    let (width, precision) = match rest.split_once('.') {
        Some((w, p)) => (w, Some(p)),
        None => (rest, None),
    };
    let digits = |t: &str| -> Result<usize, String> {
        if t.is_empty() {
            return Ok(0);
        }
        let n: usize = t
            .parse()
            .map_err(|_| format!("unsupported format specification {spec:?}"))?;
        if n > MAX_FORMAT_DIGITS {
            return Err(format!(
                "a width or precision of {n} is more than dhx's xacro formats ({MAX_FORMAT_DIGITS})"
            ));
        }
        Ok(n)
    };
    Ok(Spec {
        left: flags.contains('-'),
        plus: flags.contains('+'),
        space: flags.contains(' '),
        zero: flags.contains('0'),
        width: digits(width)?,
        precision: precision.map(digits).transpose()?,
    })
}

/// One conversion of `%`-formatting or `format()` (`spec` without the type letter), as
/// Python's printf-style formatting does it.
pub(crate) fn format_one(spec: &str, conv: char, arg: &Value) -> Result<String, String> {
    let sp = parse_spec(spec)?;
    let num = || {
        arg.as_f64()
            .ok_or_else(|| format!("a real number is required, not {}", arg.type_name()))
    };
    let int = || -> Result<i64, String> {
        match arg.number() {
            Some(Num::Int(i)) => Ok(i),
            Some(Num::Float(f)) if f.is_finite() && f.abs() < 9.2e18 => Ok(f.trunc() as i64),
            Some(Num::Float(f)) => Err(format!("cannot format {f} as an integer in 64 bits")),
            None => Err(format!("a number is required, not {}", arg.type_name())),
        }
    };
    let special = |x: f64, upper: bool| -> Option<String> {
        let s = if x.is_nan() {
            "nan"
        } else if x == f64::INFINITY {
            "inf"
        } else if x == f64::NEG_INFINITY {
            "-inf"
        } else {
            return None;
        };
        Some(if upper {
            s.to_uppercase()
        } else {
            s.to_string()
        })
    };
    let numeric = !matches!(conv, 's' | 'r' | 'c');
    let mut body = match conv {
        's' | 'r' => {
            let t = if conv == 's' {
                arg.to_text()
            } else {
                arg.repr()
            };
            match sp.precision {
                Some(p) => t.chars().take(p).collect(),
                None => t,
            }
        }
        'c' => match arg {
            Value::Str(s) if s.chars().count() == 1 => s.to_string(),
            _ => char::from_u32(u32::try_from(int()?).map_err(|_| "%c arg not in range")?)
                .ok_or("%c arg not in range")?
                .to_string(),
        },
        'd' | 'i' | 'u' | 'x' | 'X' | 'o' => {
            let i = int()?;
            let magnitude = match conv {
                'x' => format!("{:x}", i.unsigned_abs()),
                'X' => format!("{:X}", i.unsigned_abs()),
                'o' => format!("{:o}", i.unsigned_abs()),
                _ => i.unsigned_abs().to_string(),
            };
            // a precision is the least number of digits
            let padded = match sp.precision {
                Some(p) if magnitude.len() < p => "0".repeat(p - magnitude.len()) + &magnitude,
                _ => magnitude,
            };
            if i < 0 { format!("-{padded}") } else { padded }
        }
        'f' | 'F' => {
            let x = num()?;
            special(x, conv == 'F')
                .unwrap_or_else(|| format!("{:.*}", sp.precision.unwrap_or(6), x))
        }
        'e' | 'E' => {
            let x = num()?;
            special(x, conv == 'E').unwrap_or_else(|| {
                let s = python_exp(x, sp.precision.unwrap_or(6));
                if conv == 'E' { s.to_uppercase() } else { s }
            })
        }
        'g' | 'G' => {
            let x = num()?;
            special(x, conv == 'G').unwrap_or_else(|| {
                let s = python_general(x, sp.precision.unwrap_or(6));
                if conv == 'G' { s.to_uppercase() } else { s }
            })
        }
        other => return Err(format!("unsupported format character '{other}'")),
    };
    if numeric && !body.starts_with('-') {
        if sp.plus {
            body.insert(0, '+');
        } else if sp.space {
            body.insert(0, ' ');
        }
    }
    let len = body.chars().count();
    if len < sp.width {
        let pad = sp.width - len;
        if sp.left {
            body.extend(std::iter::repeat_n(' ', pad));
        } else if sp.zero && numeric && !body.ends_with("inf") && !body.ends_with("nan") {
            let sign = usize::from(body.starts_with(['-', '+', ' ']));
            body.insert_str(sign, &"0".repeat(pad));
        } else {
            body.insert_str(0, &" ".repeat(pad));
        }
    }
    Ok(body)
}

/// `%.{p}e` as C and Python print it: `1.500000e+00`.
fn python_exp(x: f64, p: usize) -> String {
    let s = format!("{x:.p$e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let e: i32 = e.parse().unwrap_or(0);
            format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
        }
        None => s,
    }
}

/// `%.{p}g`: the shorter of fixed and exponent forms, trailing zeros removed.
fn python_general(x: f64, p: usize) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    if !x.is_finite() {
        return crate::value::float_repr(x);
    }
    let p = p.max(1);
    let exp = format!("{x:.prec$e}", prec = p - 1);
    let e: i32 = exp
        .split_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    let strip = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if e < -4 || e >= p as i32 {
        let s = python_exp(x, p - 1);
        let (m, tail) = s.split_once('e').unwrap_or((&s, ""));
        format!("{}e{tail}", strip(m.to_string()))
    } else {
        let decimals = usize::try_from(p as i32 - 1 - e).unwrap_or(0);
        strip(format!("{x:.decimals$}"))
    }
}

pub(crate) fn compare(op: &str, l: &Value, r: &Value) -> Result<bool, String> {
    Ok(match op {
        "==" => l.equals(r),
        "!=" => !l.equals(r),
        "is" => l.is(r),
        "is not" => !l.is(r),
        "in" => contains(r, l)?,
        "not in" => !contains(r, l)?,
        _ => {
            let ord = order(l, r).ok_or_else(|| {
                format!(
                    "'{op}' not supported between instances of '{}' and '{}'",
                    l.type_name(),
                    r.type_name()
                )
            })?;
            match op {
                "<" => ord == Ordering::Less,
                ">" => ord == Ordering::Greater,
                "<=" => ord != Ordering::Greater,
                ">=" => ord != Ordering::Less,
                _ => return Err(format!("unknown comparison {op}")),
            }
        }
    })
}

/// Python's ordering where it has one (numbers, strings, lists).
pub(crate) fn order(l: &Value, r: &Value) -> Option<Ordering> {
    if let (Some(a), Some(b)) = (l.number(), r.number()) {
        return a.cmp_exact(b);
    }
    match (l, r) {
        (Value::Str(a), Value::Str(b)) => Some(a.cmp(b)),
        (Value::List(a), Value::List(b)) | (Value::Tuple(a), Value::Tuple(b)) => {
            for (x, y) in a.iter().zip(b.iter()) {
                if !x.equals(y) {
                    return order(x, y);
                }
            }
            Some(a.len().cmp(&b.len()))
        }
        _ => None,
    }
}

fn contains(container: &Value, item: &Value) -> Result<bool, String> {
    match container {
        Value::Str(s) => match item {
            Value::Str(i) => Ok(s.contains(&**i)),
            _ => Err("'in <string>' requires string as left operand".into()),
        },
        Value::List(v) | Value::Tuple(v) => Ok(v.iter().any(|x| x.equals(item))),
        Value::Dict(d) => Ok(d.iter().any(|(k, _)| k.equals(item))),
        other => Err(format!(
            "argument of type '{}' is not iterable",
            other.type_name()
        )),
    }
}

pub(crate) fn as_index(v: &Value) -> Result<i64, String> {
    match v.number() {
        Some(Num::Int(i)) => Ok(i),
        _ => Err(format!("indices must be integers, not {}", v.type_name())),
    }
}

fn position(i: i64, len: usize) -> Option<usize> {
    let len = i64::try_from(len).ok()?;
    let k = if i < 0 { i + len } else { i };
    (0..len)
        .contains(&k)
        .then(|| usize::try_from(k).ok())
        .flatten()
}

pub(crate) fn index(v: &Value, i: &Value) -> Result<Value, String> {
    match v {
        Value::List(items) | Value::Tuple(items) => {
            let k = position(as_index(i)?, items.len()).ok_or("list index out of range")?;
            Ok(items[k].clone())
        }
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            let k = position(as_index(i)?, chars.len()).ok_or("string index out of range")?;
            Ok(Value::str(&chars[k].to_string()))
        }
        Value::Dict(_) => v
            .dict_get(i)
            .ok_or_else(|| format!("key {} is not in the dictionary", i.repr())),
        other => Err(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        )),
    }
}

pub(crate) fn slice(v: &Value, [start, stop, step]: [Option<i64>; 3]) -> Result<Value, String> {
    let step = step.unwrap_or(1);
    if step == 0 {
        return Err("slice step cannot be zero".into());
    }
    let pick = |len: usize| -> Vec<usize> {
        let n = i64::try_from(len).unwrap_or(i64::MAX);
        let clamp = |b: i64, lo: i64, hi: i64| {
            let b = if b < 0 { b + n } else { b };
            b.clamp(lo, hi)
        };
        let mut out = Vec::new();
        if step > 0 {
            let (mut i, end) = (
                clamp(start.unwrap_or(0), 0, n),
                clamp(stop.unwrap_or(n), 0, n),
            );
            while i < end {
                out.push(usize::try_from(i).unwrap_or(0));
                i += step;
            }
        } else {
            let mut i = start.map_or(n - 1, |s| clamp(s, -1, n - 1));
            let end = stop.map_or(-1, |s| clamp(s, -1, n - 1));
            while i > end {
                out.push(usize::try_from(i).unwrap_or(0));
                i += step;
            }
        }
        out
    };
    match v {
        Value::List(items) => Ok(Value::List(Rc::new(
            pick(items.len())
                .into_iter()
                .map(|k| items[k].clone())
                .collect(),
        ))),
        Value::Tuple(items) => Ok(Value::Tuple(Rc::new(
            pick(items.len())
                .into_iter()
                .map(|k| items[k].clone())
                .collect(),
        ))),
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            Ok(Value::str(
                &pick(chars.len())
                    .into_iter()
                    .map(|k| chars[k])
                    .collect::<String>(),
            ))
        }
        other => Err(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        )),
    }
}

/// The items a `for` or `list()` would see.
pub(crate) fn iterate(v: &Value) -> Result<Vec<Value>, String> {
    match v {
        Value::List(items) | Value::Tuple(items) => Ok(items.to_vec()),
        Value::Str(s) => Ok(s.chars().map(|c| Value::str(&c.to_string())).collect()),
        Value::Dict(d) => Ok(d.iter().map(|(k, _)| k.clone()).collect()),
        other => Err(format!("'{}' object is not iterable", other.type_name())),
    }
}
