//! Python's operators on [`Value`]s: arithmetic with the int/float split, floor division and
//! modulo with the divisor's sign, string and list concatenation and repetition, `%`
//! formatting, comparisons, indexing and slicing.

use crate::value::{Num, Value};
use std::cmp::Ordering;
use std::rc::Rc;

pub(crate) fn binary(op: &str, l: &Value, r: &Value) -> Result<Value, String> {
    if let (Some(a), Some(b)) = (l.number(), r.number()) {
        return arith(op, a, b);
    }
    match (op, l, r) {
        ("+", Value::Str(a), Value::Str(b)) => Ok(Value::str(&format!("{a}{b}"))),
        ("+", Value::List(a), Value::List(b)) => Ok(Value::List(Rc::new(
            a.iter().chain(b.iter()).cloned().collect(),
        ))),
        ("+", Value::Tuple(a), Value::Tuple(b)) => Ok(Value::Tuple(Rc::new(
            a.iter().chain(b.iter()).cloned().collect(),
        ))),
        ("*", Value::Str(s), n) | ("*", n, Value::Str(s))
            if matches!(n.number(), Some(Num::Int(_))) =>
        {
            let Some(Num::Int(k)) = n.number() else {
                unreachable!()
            };
            let k = usize::try_from(k.max(0)).unwrap_or(0);
            if s.len().saturating_mul(k) > 1 << 24 {
                return Err("a repeated string longer than 16 MB".into());
            }
            Ok(Value::str(&s.repeat(k)))
        }
        ("*", Value::List(v), n) | ("*", n, Value::List(v))
            if matches!(n.number(), Some(Num::Int(_))) =>
        {
            let Some(Num::Int(k)) = n.number() else {
                unreachable!()
            };
            let k = usize::try_from(k.max(0)).unwrap_or(0);
            if v.len().saturating_mul(k) > 1 << 20 {
                return Err("a repeated list longer than a million items".into());
            }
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
    Ok(Value::Float(match op {
        "+" => x + y,
        "-" => x - y,
        "*" => x * y,
        "/" | "//" | "%" if y == 0.0 => return Err("float division by zero".into()),
        "/" => x / y,
        "//" => (x / y).floor(),
        "%" => {
            let m = x % y;
            if m != 0.0 && (m < 0.0) != (y < 0.0) {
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
    }))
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
                Some(ch) if ch.is_ascii_digit() || matches!(ch, '.' | '-' | '+' | ' ' | '0') => {
                    spec.push(ch);
                }
                Some(ch) => break ch,
                None => return Err("incomplete format".into()),
            }
        };
        if conv == '%' {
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

/// One conversion of `%`-formatting or `format()` (`spec` without the type letter).
pub(crate) fn format_one(spec: &str, conv: char, arg: &Value) -> Result<String, String> {
    let left = spec.contains('-');
    let plus = spec.contains('+');
    let zero = spec.starts_with('0') || spec.trim_start_matches(['-', '+', ' ']).starts_with('0');
    let (width, precision) = match spec.trim_start_matches(['-', '+', ' ']).split_once('.') {
        Some((w, p)) => (w.parse::<usize>().ok(), p.parse::<usize>().ok()),
        None => (
            spec.trim_start_matches(['-', '+', ' ', '0'])
                .parse::<usize>()
                .ok(),
            None,
        ),
    };
    let num = || {
        arg.as_f64()
            .ok_or_else(|| format!("a number is required, not {}", arg.type_name()))
    };
    let mut body = match conv {
        's' => arg.to_text(),
        'r' => arg.repr(),
        'd' | 'i' => match arg.number() {
            Some(Num::Int(i)) => i.to_string(),
            Some(Num::Float(f)) => format!("{}", f.trunc() as i64),
            None => return Err(format!("a number is required, not {}", arg.type_name())),
        },
        'f' | 'F' => format!("{:.*}", precision.unwrap_or(6), num()?),
        'e' | 'E' => {
            let s = python_exp(num()?, precision.unwrap_or(6));
            if conv == 'E' { s.to_uppercase() } else { s }
        }
        'g' | 'G' => python_general(num()?, precision.unwrap_or(6)),
        other => return Err(format!("unsupported format character '{other}'")),
    };
    if plus
        && !body.starts_with('-')
        && matches!(conv, 'd' | 'i' | 'f' | 'F' | 'e' | 'E' | 'g' | 'G')
    {
        body.insert(0, '+');
    }
    if let Some(w) = width {
        let len = body.chars().count();
        if len < w {
            let pad = w - len;
            if left {
                body.extend(std::iter::repeat_n(' ', pad));
            } else if zero && conv != 's' {
                let sign = usize::from(body.starts_with(['-', '+']));
                body.insert_str(sign, &"0".repeat(pad));
            } else {
                body.insert_str(0, &" ".repeat(pad));
            }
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
        "==" | "is" => l.equals(r),
        "!=" | "is not" => !l.equals(r),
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
        return match (a, b) {
            (Num::Int(x), Num::Int(y)) => Some(x.cmp(&y)),
            (x, y) => x.f64().partial_cmp(&y.f64()),
        };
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
