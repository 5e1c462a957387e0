//! The names xacro's `eval` sees besides properties: Python builtins it exposes (`len`,
//! `str`, `min`, …; the rest under `python.`), every function and constant of `math`
//! (directly and under `math.`), and `xacro.` (`load_yaml`, `arg`, the message functions),
//! as `xacro.create_global_symbols` lists them.

use crate::ops;
use crate::value::{Num, Value, parse_float, parse_int};
use std::rc::Rc;

const TOP: [&str; 13] = [
    "list", "dict", "map", "len", "str", "float", "int", "bool", "min", "max", "round", "sorted",
    "range",
];
fn math_constant(name: &str) -> Option<f64> {
    Some(match name {
        "pi" => std::f64::consts::PI,
        "e" => std::f64::consts::E,
        "tau" => std::f64::consts::TAU,
        "inf" => f64::INFINITY,
        "nan" => f64::NAN,
        _ => return None,
    })
}

/// Every callable, by its qualified name (a `Value::Func` carries it).
const QUALIFIED: &[&str] = &[
    "python.list",
    "python.dict",
    "python.map",
    "python.len",
    "python.str",
    "python.float",
    "python.int",
    "python.bool",
    "python.min",
    "python.max",
    "python.round",
    "python.abs",
    "python.all",
    "python.any",
    "python.divmod",
    "python.enumerate",
    "python.reversed",
    "python.repr",
    "python.sorted",
    "python.range",
    "python.sum",
    "python.tuple",
    "python.zip",
    "python.set",
    "python.ord",
    "math.acos",
    "math.acosh",
    "math.asin",
    "math.asinh",
    "math.atan",
    "math.atan2",
    "math.atanh",
    "math.ceil",
    "math.copysign",
    "math.cos",
    "math.cosh",
    "math.degrees",
    "math.exp",
    "math.expm1",
    "math.fabs",
    "math.floor",
    "math.fmod",
    "math.hypot",
    "math.isclose",
    "math.isfinite",
    "math.isinf",
    "math.isnan",
    "math.log",
    "math.log10",
    "math.log1p",
    "math.log2",
    "math.pow",
    "math.radians",
    "math.sin",
    "math.sinh",
    "math.sqrt",
    "math.tan",
    "math.tanh",
    "math.trunc",
    "math.cbrt",
    "xacro.load_yaml",
    "xacro.abs_filename",
    "xacro.dotify",
    "xacro.arg",
    "xacro.message",
    "xacro.warning",
    "xacro.error",
    "xacro.print_location",
    "xacro.fatal",
    "xacro.tokenize",
];

fn qualified(prefix: &str, name: &str) -> Option<Value> {
    QUALIFIED
        .iter()
        .find(|q| q.strip_prefix(prefix) == Some(name))
        .map(|q| Value::Func(q))
}

/// A name at the top level of an expression (after properties).
pub(crate) fn global(name: &str) -> Option<Value> {
    match name {
        "math" => return Some(Value::Module("math")),
        "python" => return Some(Value::Module("python")),
        "xacro" => return Some(Value::Module("xacro")),
        // deprecated direct names, still read by the reference
        "load_yaml" | "abs_filename" | "dotify" => return qualified("xacro.", name),
        _ => {}
    }
    if let Some(c) = math_constant(name) {
        return Some(Value::Float(c));
    }
    if TOP.contains(&name) {
        return qualified("python.", name);
    }
    qualified("math.", name)
}

/// `module.name`.
pub(crate) fn member(module: &str, name: &str) -> Option<Value> {
    match module {
        "math" => math_constant(name)
            .map(Value::Float)
            .or_else(|| qualified("math.", name)),
        "python" => match name {
            "True" => Some(Value::Bool(true)),
            "False" => Some(Value::Bool(false)),
            _ => qualified("python.", name),
        },
        "xacro" => qualified("xacro.", name),
        _ => None,
    }
}

/// Whether `ty` values have the method `name` here.
pub(crate) fn is_method(ty: &str, name: &str) -> bool {
    match ty {
        "str" => matches!(
            name,
            "upper"
                | "lower"
                | "strip"
                | "lstrip"
                | "rstrip"
                | "replace"
                | "split"
                | "join"
                | "startswith"
                | "endswith"
                | "format"
                | "find"
                | "count"
                | "title"
                | "capitalize"
                | "isdigit"
        ),
        "dict" => matches!(name, "keys" | "values" | "items" | "get"),
        "list" => matches!(name, "index" | "count"),
        "float" => name == "is_integer",
        _ => false,
    }
}

fn float_arg(name: &str, v: &Value) -> Result<f64, String> {
    v.as_f64()
        .ok_or_else(|| format!("{name}() needs a number, not {}", v.type_name()))
}

fn arity(name: &str, args: &[Value], n: usize) -> Result<(), String> {
    if args.len() == n {
        Ok(())
    } else {
        Err(format!(
            "{name}() takes {n} argument(s) ({} given)",
            args.len()
        ))
    }
}

fn domain(x: f64) -> Result<Value, String> {
    if x.is_nan() {
        Err("math domain error".into())
    } else {
        Ok(Value::Float(x))
    }
}

/// A math result from finite arguments that is infinite: Python's OverflowError.
fn finite(x: f64, args: &[Value]) -> Result<Value, String> {
    if x.is_infinite() && args.iter().all(|a| a.as_f64().is_some_and(f64::is_finite)) {
        Err("math range error".into())
    } else {
        domain(x)
    }
}

fn to_int(x: f64) -> Result<Value, String> {
    if !x.is_finite() {
        return Err("cannot convert an infinite or NaN float to an integer".into());
    }
    if x.abs() >= 9.2e18 {
        return Err("integer overflow (beyond 64 bits)".into());
    }
    Ok(Value::Int(x as i64))
}

/// Calls a math or python function by its qualified name.
pub(crate) fn call(name: &str, args: &[Value]) -> Result<Value, String> {
    let short = name.rsplit('.').next().unwrap_or(name);
    if name.starts_with("math.") {
        return math(short, args);
    }
    python(short, args)
}

fn math(f: &str, args: &[Value]) -> Result<Value, String> {
    let one = |args: &[Value]| -> Result<f64, String> {
        arity(f, args, 1)?;
        float_arg(f, &args[0])
    };
    let two = |args: &[Value]| -> Result<(f64, f64), String> {
        arity(f, args, 2)?;
        Ok((float_arg(f, &args[0])?, float_arg(f, &args[1])?))
    };
    match f {
        "sin" => domain(one(args)?.sin()),
        "cos" => domain(one(args)?.cos()),
        "tan" => domain(one(args)?.tan()),
        "asin" => domain(one(args)?.asin()),
        "acos" => domain(one(args)?.acos()),
        "atan" => Ok(Value::Float(one(args)?.atan())),
        "sinh" => finite(one(args)?.sinh(), args),
        "cosh" => finite(one(args)?.cosh(), args),
        "tanh" => Ok(Value::Float(one(args)?.tanh())),
        "asinh" => Ok(Value::Float(one(args)?.asinh())),
        "acosh" => domain(one(args)?.acosh()),
        "atanh" => domain(one(args)?.atanh()),
        "atan2" => {
            let (y, x) = two(args)?;
            Ok(Value::Float(y.atan2(x)))
        }
        "hypot" => {
            let s: f64 = args
                .iter()
                .map(|a| float_arg(f, a).map(|x| x * x))
                .sum::<Result<f64, _>>()?;
            Ok(Value::Float(s.sqrt()))
        }
        "sqrt" => {
            let x = one(args)?;
            if x < 0.0 {
                Err("math domain error".into())
            } else {
                Ok(Value::Float(x.sqrt()))
            }
        }
        "cbrt" => Ok(Value::Float(one(args)?.cbrt())),
        "exp" => finite(one(args)?.exp(), args),
        "expm1" => finite(one(args)?.exp_m1(), args),
        "log" => {
            let x = match args {
                [x] | [x, _] => float_arg(f, x)?,
                _ => return Err("log() takes 1 or 2 arguments".into()),
            };
            if x <= 0.0 {
                return Err("math domain error".into());
            }
            match args {
                [_, b] => Ok(Value::Float(x.ln() / float_arg(f, b)?.ln())),
                _ => Ok(Value::Float(x.ln())),
            }
        }
        "log10" | "log2" | "log1p" => {
            let x = one(args)?;
            let v = match f {
                "log10" => x.log10(),
                "log2" => x.log2(),
                _ => x.ln_1p(),
            };
            if v.is_nan() || v.is_infinite() {
                Err("math domain error".into())
            } else {
                Ok(Value::Float(v))
            }
        }
        "pow" => {
            let (x, y) = two(args)?;
            finite(x.powf(y), args)
        }
        "fabs" => Ok(Value::Float(one(args)?.abs())),
        "floor" => match args {
            [v] if matches!(v.number(), Some(Num::Int(_))) => Ok(Value::Int(ops::as_index(v)?)),
            _ => to_int(one(args)?.floor()),
        },
        "ceil" => match args {
            [v] if matches!(v.number(), Some(Num::Int(_))) => Ok(Value::Int(ops::as_index(v)?)),
            _ => to_int(one(args)?.ceil()),
        },
        "trunc" => to_int(one(args)?.trunc()),
        "fmod" => {
            let (x, y) = two(args)?;
            if y == 0.0 {
                Err("math domain error".into())
            } else {
                Ok(Value::Float(x % y))
            }
        }
        "copysign" => {
            let (x, y) = two(args)?;
            Ok(Value::Float(x.copysign(y)))
        }
        "degrees" => Ok(Value::Float(one(args)?.to_degrees())),
        "radians" => Ok(Value::Float(one(args)?.to_radians())),
        "isnan" => Ok(Value::Bool(one(args)?.is_nan())),
        "isinf" => Ok(Value::Bool(one(args)?.is_infinite())),
        "isfinite" => Ok(Value::Bool(one(args)?.is_finite())),
        "isclose" => {
            let (a, b) = two(args)?;
            Ok(Value::Bool(
                a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()),
            ))
        }
        other => Err(format!("math.{other} is not supported by dhx's xacro")),
    }
}

fn python(f: &str, args: &[Value]) -> Result<Value, String> {
    match f {
        "len" => {
            arity(f, args, 1)?;
            let n = match &args[0] {
                Value::Str(s) => s.chars().count(),
                Value::List(v) | Value::Tuple(v) => v.len(),
                Value::Dict(d) => d.len(),
                other => {
                    return Err(format!(
                        "object of type '{}' has no len()",
                        other.type_name()
                    ));
                }
            };
            Ok(Value::Int(i64::try_from(n).unwrap_or(i64::MAX)))
        }
        "str" => match args {
            [] => Ok(Value::str("")),
            [v] => Ok(Value::str(&v.to_text())),
            _ => Err("str() takes at most 1 argument here".into()),
        },
        "repr" => {
            arity(f, args, 1)?;
            Ok(Value::str(&args[0].repr()))
        }
        "float" => match args {
            [] => Ok(Value::Float(0.0)),
            [Value::Str(s)] => parse_float(s).map(Value::Float).ok_or_else(|| {
                format!(
                    "could not convert string to float: {}",
                    Value::Str(s.clone()).repr()
                )
            }),
            [v] => Ok(Value::Float(float_arg(f, v)?)),
            _ => Err("float() takes at most 1 argument".into()),
        },
        "int" => match args {
            [] => Ok(Value::Int(0)),
            [Value::Str(s)] => parse_int(s).map(Value::Int).ok_or_else(|| {
                format!(
                    "invalid literal for int() with base 10: {}",
                    Value::Str(s.clone()).repr()
                )
            }),
            [v] => match v.number() {
                Some(Num::Int(i)) => Ok(Value::Int(i)),
                Some(Num::Float(x)) => to_int(x.trunc()),
                None => Err(format!(
                    "int() argument must be a string or a number, not '{}'",
                    v.type_name()
                )),
            },
            _ => Err("int() with a base is not supported by dhx's xacro".into()),
        },
        "bool" => match args {
            [] => Ok(Value::Bool(false)),
            [v] => Ok(Value::Bool(v.truthy())),
            _ => Err("bool() takes at most 1 argument".into()),
        },
        "abs" => {
            arity(f, args, 1)?;
            match args[0].number() {
                Some(Num::Int(i)) => Ok(Value::Int(i.checked_abs().ok_or("integer overflow")?)),
                Some(Num::Float(x)) => Ok(Value::Float(x.abs())),
                None => Err(format!(
                    "bad operand type for abs(): '{}'",
                    args[0].type_name()
                )),
            }
        }
        "min" | "max" => {
            let items = match args {
                [one] => ops::iterate(one)?,
                many => many.to_vec(),
            };
            let mut best: Option<Value> = None;
            for v in items {
                best = Some(match best {
                    None => v,
                    Some(b) => {
                        let ord = ops::order(&v, &b).ok_or_else(|| {
                            format!(
                                "'<' not supported between '{}' and '{}'",
                                v.type_name(),
                                b.type_name()
                            )
                        })?;
                        let better = if f == "min" { ord.is_lt() } else { ord.is_gt() };
                        if better { v } else { b }
                    }
                });
            }
            best.ok_or_else(|| format!("{f}() arg is an empty sequence"))
        }
        "round" => match args {
            [v] => match v.number() {
                Some(Num::Int(i)) => Ok(Value::Int(i)),
                Some(Num::Float(x)) => to_int(x.round_ties_even()),
                None => Err(format!("type {} doesn't define __round__", v.type_name())),
            },
            [v, Value::None] => python("round", std::slice::from_ref(v)),
            [v, n] => {
                let x = float_arg(f, v)?;
                let n = ops::as_index(n)?;
                if let Some(Num::Int(i)) = v.number() {
                    if n >= 0 {
                        return Ok(Value::Int(i));
                    }
                    // an int rounded to tens, hundreds: an int, half to even
                    let scale = 10i64.checked_pow(u32::try_from(-n).unwrap_or(u32::MAX));
                    return Ok(Value::Int(match scale {
                        Some(sc) => {
                            let q = (i as f64 / sc as f64).round_ties_even() as i64;
                            q.checked_mul(sc)
                                .ok_or("integer overflow (beyond 64 bits)")?
                        }
                        None => 0,
                    }));
                }
                if n >= 0 {
                    // the decimal text of the exact binary value, rounded half-even: Python's
                    let digits = usize::try_from(n.min(300)).unwrap_or(0);
                    Ok(Value::Float(format!("{x:.digits$}").parse().unwrap_or(x)))
                } else {
                    let scale = 10f64.powi(i32::try_from(-n).unwrap_or(308));
                    Ok(Value::Float((x / scale).round_ties_even() * scale))
                }
            }
            _ => Err("round() takes 1 or 2 arguments".into()),
        },
        "list" | "tuple" | "set" => {
            let items = match args {
                [] => Vec::new(),
                [v] => ops::iterate(v)?,
                _ => return Err(format!("{f}() takes at most 1 argument")),
            };
            Ok(if f == "tuple" {
                Value::Tuple(Rc::new(items))
            } else {
                Value::List(Rc::new(items))
            })
        }
        "dict" => match args {
            [] => Ok(Value::Dict(Rc::new(Vec::new()))),
            [Value::Dict(d)] => Ok(Value::Dict(d.clone())),
            [v] => {
                let mut d = Vec::new();
                for pair in ops::iterate(v)? {
                    let kv = ops::iterate(&pair)?;
                    let [k, val] = kv.as_slice() else {
                        return Err("dict() items must be pairs".into());
                    };
                    d.push((k.clone(), val.clone()));
                }
                Ok(Value::Dict(Rc::new(d)))
            }
            _ => Err("dict() takes at most 1 argument here".into()),
        },
        "sorted" => {
            arity(f, args, 1)?;
            let mut items = ops::iterate(&args[0])?;
            let mut failed = false;
            items.sort_by(|a, b| {
                ops::order(a, b).unwrap_or_else(|| {
                    failed = true;
                    std::cmp::Ordering::Equal
                })
            });
            if failed {
                return Err("sorted() of values without an order".into());
            }
            Ok(Value::List(Rc::new(items)))
        }
        "reversed" => {
            arity(f, args, 1)?;
            let mut items = ops::iterate(&args[0])?;
            items.reverse();
            Ok(Value::List(Rc::new(items)))
        }
        "range" => {
            let ints: Vec<i64> = args.iter().map(ops::as_index).collect::<Result<_, _>>()?;
            let (start, stop, step) = match ints.as_slice() {
                [n] => (0, *n, 1),
                [a, b] => (*a, *b, 1),
                [a, b, c] => (*a, *b, *c),
                _ => return Err("range() takes 1 to 3 arguments".into()),
            };
            if step == 0 {
                return Err("range() arg 3 must not be zero".into());
            }
            let count = if step > 0 {
                (stop - start).max(0) / step
            } else {
                (start - stop).max(0) / -step
            };
            if count > 1_000_000 {
                return Err("range() of more than a million items".into());
            }
            let mut out = Vec::new();
            let mut i = start;
            while (step > 0 && i < stop) || (step < 0 && i > stop) {
                out.push(Value::Int(i));
                i += step;
            }
            Ok(Value::List(Rc::new(out)))
        }
        "sum" => {
            let (items, start) = match args {
                [v] => (ops::iterate(v)?, Value::Int(0)),
                [v, s] => (ops::iterate(v)?, s.clone()),
                _ => return Err("sum() takes 1 or 2 arguments".into()),
            };
            items
                .iter()
                .try_fold(start, |acc, v| ops::binary("+", &acc, v))
        }
        "all" | "any" => {
            arity(f, args, 1)?;
            let items = ops::iterate(&args[0])?;
            Ok(Value::Bool(if f == "all" {
                items.iter().all(Value::truthy)
            } else {
                items.iter().any(Value::truthy)
            }))
        }
        "divmod" => {
            arity(f, args, 2)?;
            Ok(Value::Tuple(Rc::new(vec![
                ops::binary("//", &args[0], &args[1])?,
                ops::binary("%", &args[0], &args[1])?,
            ])))
        }
        "enumerate" => {
            arity(f, args, 1)?;
            Ok(Value::List(Rc::new(
                ops::iterate(&args[0])?
                    .into_iter()
                    .enumerate()
                    .map(|(i, v)| {
                        Value::Tuple(Rc::new(vec![Value::Int(i64::try_from(i).unwrap_or(0)), v]))
                    })
                    .collect(),
            )))
        }
        "zip" => {
            let lists: Vec<Vec<Value>> = args.iter().map(ops::iterate).collect::<Result<_, _>>()?;
            let n = lists.iter().map(Vec::len).min().unwrap_or(0);
            Ok(Value::List(Rc::new(
                (0..n)
                    .map(|i| Value::Tuple(Rc::new(lists.iter().map(|l| l[i].clone()).collect())))
                    .collect(),
            )))
        }
        "ord" => match args {
            [Value::Str(s)] if s.chars().count() == 1 => Ok(Value::Int(i64::from(u32::from(
                s.chars().next().unwrap_or('\0'),
            )))),
            _ => Err("ord() expected a character".into()),
        },
        other => Err(format!("{other}() is not supported by dhx's xacro")),
    }
}

/// `receiver.name(args)`.
pub(crate) fn method(recv: &Value, name: &str, args: &[Value]) -> Result<Value, String> {
    let text = |v: &Value| -> Result<String, String> {
        match v {
            Value::Str(s) => Ok(s.to_string()),
            other => Err(format!("expected a str, not {}", other.type_name())),
        }
    };
    match recv {
        Value::Str(s) => {
            let s: &str = s;
            Ok(match (name, args) {
                ("upper", []) => Value::str(&s.to_uppercase()),
                ("lower", []) => Value::str(&s.to_lowercase()),
                ("strip", []) => Value::str(s.trim()),
                ("lstrip", []) => Value::str(s.trim_start()),
                ("rstrip", []) => Value::str(s.trim_end()),
                ("strip", [c]) => {
                    Value::str(s.trim_matches(|ch| text(c).unwrap_or_default().contains(ch)))
                }
                ("title", []) => Value::str(&title(s)),
                ("capitalize", []) => {
                    let mut c = s.chars();
                    Value::str(&match c.next() {
                        Some(f) => f
                            .to_uppercase()
                            .chain(c.flat_map(char::to_lowercase))
                            .collect::<String>(),
                        None => String::new(),
                    })
                }
                ("isdigit", []) => {
                    Value::Bool(!s.is_empty() && s.chars().all(|c| c.is_ascii_digit()))
                }
                ("replace", [a, b]) => Value::str(&s.replace(&text(a)?, &text(b)?)),
                ("split", []) => {
                    Value::List(Rc::new(s.split_whitespace().map(Value::str).collect()))
                }
                ("split", [sep]) => {
                    let sep = text(sep)?;
                    if sep.is_empty() {
                        return Err("empty separator".into());
                    }
                    Value::List(Rc::new(s.split(sep.as_str()).map(Value::str).collect()))
                }
                ("join", [items]) => {
                    let parts: Vec<String> = ops::iterate(items)?
                        .iter()
                        .map(text)
                        .collect::<Result<_, _>>()?;
                    Value::str(&parts.join(s))
                }
                ("startswith", [p]) => Value::Bool(s.starts_with(&text(p)?)),
                ("endswith", [p]) => Value::Bool(s.ends_with(&text(p)?)),
                ("find", [p]) => Value::Int(
                    s.find(&text(p)?)
                        .map_or(-1, |b| i64::try_from(s[..b].chars().count()).unwrap_or(-1)),
                ),
                ("count", [p]) => {
                    Value::Int(i64::try_from(s.matches(&text(p)?).count()).unwrap_or(0))
                }
                ("format", args) => Value::str(&brace_format(s, args)?),
                _ => {
                    return Err(format!(
                        "str.{name}() with {} argument(s) is not supported by dhx's xacro",
                        args.len()
                    ));
                }
            })
        }
        Value::Dict(d) => Ok(match (name, args) {
            ("keys", []) => Value::List(Rc::new(d.iter().map(|(k, _)| k.clone()).collect())),
            ("values", []) => Value::List(Rc::new(d.iter().map(|(_, v)| v.clone()).collect())),
            ("items", []) => Value::List(Rc::new(
                d.iter()
                    .map(|(k, v)| Value::Tuple(Rc::new(vec![k.clone(), v.clone()])))
                    .collect(),
            )),
            ("get", [k]) => recv.dict_get(k).unwrap_or(Value::None),
            ("get", [k, default]) => recv.dict_get(k).unwrap_or_else(|| default.clone()),
            _ => {
                return Err(format!(
                    "dict.{name}() with {} argument(s) is not supported",
                    args.len()
                ));
            }
        }),
        Value::List(v) => Ok(match (name, args) {
            ("index", [x]) => Value::Int(
                v.iter()
                    .position(|i| i.equals(x))
                    .and_then(|p| i64::try_from(p).ok())
                    .ok_or_else(|| format!("{} is not in list", x.repr()))?,
            ),
            ("count", [x]) => {
                Value::Int(i64::try_from(v.iter().filter(|i| i.equals(x)).count()).unwrap_or(0))
            }
            _ => {
                return Err(format!(
                    "list.{name}() with {} argument(s) is not supported",
                    args.len()
                ));
            }
        }),
        Value::Float(x) if name == "is_integer" && args.is_empty() => {
            Ok(Value::Bool(x.fract() == 0.0))
        }
        other => Err(format!(
            "'{}' object has no method '{name}'",
            other.type_name()
        )),
    }
}

fn title(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut prev_letter = false;
    for c in s.chars() {
        if c.is_alphabetic() {
            if prev_letter {
                out.extend(c.to_lowercase());
            } else {
                out.extend(c.to_uppercase());
            }
            prev_letter = true;
        } else {
            out.push(c);
            prev_letter = false;
        }
    }
    out
}

/// `'{} {0} {:.3f}'.format(…)`: positional fields with an optional spec.
fn brace_format(fmt: &str, args: &[Value]) -> Result<String, String> {
    let mut out = String::new();
    let mut auto = 0usize;
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '{' if chars.peek() == Some(&'{') => {
                chars.next();
                out.push('{');
            }
            '}' if chars.peek() == Some(&'}') => {
                chars.next();
                out.push('}');
            }
            '{' => {
                let mut field = String::new();
                loop {
                    match chars.next() {
                        Some('}') => break,
                        Some(ch) => field.push(ch),
                        None => return Err("unmatched '{' in format string".into()),
                    }
                }
                let (key, spec) = field.split_once(':').unwrap_or((&field, ""));
                let index = if key.is_empty() {
                    auto += 1;
                    auto - 1
                } else {
                    key.parse::<usize>().map_err(|_| {
                        format!("format field {{{key}}} is not supported by dhx's xacro")
                    })?
                };
                let arg = args
                    .get(index)
                    .ok_or_else(|| format!("format index {index} out of range"))?;
                if spec.is_empty() {
                    out.push_str(&arg.to_text());
                } else {
                    let conv = spec
                        .chars()
                        .last()
                        .filter(char::is_ascii_alphabetic)
                        .unwrap_or('s');
                    let body = spec.strip_suffix(conv).unwrap_or(spec);
                    out.push_str(&ops::format_one(body, conv, arg)?);
                }
            }
            c => out.push(c),
        }
    }
    Ok(out)
}

/// xacro.tokenize(text, sep=',; '): the non-empty pieces between separators.
pub(crate) fn tokenize(s: &str, sep: &str) -> Value {
    Value::List(Rc::new(
        s.split(|c| sep.contains(c))
            .filter(|p| !p.is_empty())
            .map(Value::str)
            .collect(),
    ))
}
