//! `${…}` expressions: the part of Python's expression grammar robot descriptions use,
//! parsed and evaluated here. xacro hands the text to Python's `eval` with properties as
//! variables and math's functions as globals; a construct outside this subset (`lambda`,
//! nested comprehensions) is an error naming it, never a silent guess.

use crate::value::{Num, Value};
use std::rc::Rc;

/// What an expression can reach besides its literals: properties, namespaces and xacro's
/// own functions, which touch files and arguments.
pub(crate) trait Scope {
    /// A property (or include namespace) by name; `None` when it is not defined.
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, String>;
    /// A property of an include's namespace (its index).
    fn lookup_in(&mut self, namespace: usize, name: &str) -> Result<Option<Value>, String>;
    /// `xacro.load_yaml`, `xacro.arg`, `xacro.abs_filename`, the message functions.
    fn xacro_call(&mut self, func: &str, args: &[Value]) -> Result<Value, String>;
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Int(i64),
    Float(f64),
    Str(String),
    Name(String),
    Op(&'static str),
}

const OPS: [&str; 30] = [
    "**", "//", "==", "!=", "<=", ">=", "<<", ">>", "+", "-", "*", "/", "%", "(", ")", "[", "]",
    "{", "}", ",", ":", ".", "<", ">", "~", "&", "|", "^", "@", "=",
];

fn lex(src: &str) -> Result<Vec<Tok>, String> {
    let b = src.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = i;
            if c == b'0' && matches!(b.get(i + 1), Some(b'x' | b'X')) {
                i += 2;
                while i < b.len() && (b[i].is_ascii_hexdigit() || b[i] == b'_') {
                    i += 1;
                }
                let digits: String = src[start + 2..i].chars().filter(|c| *c != '_').collect();
                let v = i64::from_str_radix(&digits, 16)
                    .map_err(|_| format!("bad number {:?}", &src[start..i]))?;
                out.push(Tok::Int(v));
                continue;
            }
            let mut float = false;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'_') {
                i += 1;
            }
            if i < b.len() && b[i] == b'.' {
                float = true;
                i += 1;
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'_') {
                    i += 1;
                }
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    float = true;
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text: String = src[start..i].chars().filter(|c| *c != '_').collect();
            if !float && text.len() > 1 && text.starts_with('0') && text.bytes().any(|b| b != b'0')
            {
                return Err(format!(
                    "{text}: leading zeros in a decimal integer literal are not permitted (Python)"
                ));
            }
            if float {
                out.push(Tok::Float(
                    text.parse().map_err(|_| format!("bad number {text:?}"))?,
                ));
            } else {
                match text.parse::<i64>() {
                    Ok(v) => out.push(Tok::Int(v)),
                    // beyond i64: Python keeps it exact; dhx says so rather than round it
                    Err(_) => {
                        return Err(format!(
                            "the integer {text} is beyond 64 bits, which dhx's xacro does not compute with"
                        ));
                    }
                }
            }
        } else if c == b'\'' || c == b'"' {
            let (s, next) = lex_string(src, i, false)?;
            out.push(Tok::Str(s));
            i = next;
        } else if c.is_ascii_alphabetic() || c == b'_' || c >= 0x80 {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] >= 0x80) {
                i += 1;
            }
            let word = &src[start..i];
            // string prefixes: r'..', u'..'
            if matches!(word, "r" | "R" | "u" | "U")
                && i < b.len()
                && (b[i] == b'\'' || b[i] == b'"')
            {
                let (s, next) = lex_string(src, i, word.eq_ignore_ascii_case("r"))?;
                out.push(Tok::Str(s));
                i = next;
                continue;
            }
            out.push(Tok::Name(word.to_string()));
        } else {
            let rest = &src[i..];
            let op = OPS
                .iter()
                .find(|op| rest.starts_with(**op))
                .ok_or_else(|| {
                    format!(
                        "unexpected character {:?}",
                        rest.chars().next().unwrap_or(' ')
                    )
                })?;
            out.push(Tok::Op(op));
            i += op.len();
        }
    }
    Ok(out)
}

/// A quoted string at `start`, triple-quoted or not, with Python's escapes (unless raw).
fn lex_string(src: &str, start: usize, raw: bool) -> Result<(String, usize), String> {
    let b = src.as_bytes();
    let q = b[start];
    let triple = b.len() >= start + 3 && b[start + 1] == q && b[start + 2] == q;
    let mut i = start + if triple { 3 } else { 1 };
    let mut out = String::new();
    loop {
        let Some(ch) = src[i..].chars().next() else {
            return Err("a string is not closed".into());
        };
        if ch as u32 == u32::from(q) {
            if !triple {
                return Ok((out, i + 1));
            }
            if b.len() >= i + 3 && b[i + 1] == q && b[i + 2] == q {
                return Ok((out, i + 3));
            }
        }
        if ch == '\\' && !raw {
            let Some(e) = src[i + 1..].chars().next() else {
                return Err("a string is not closed".into());
            };
            i += 1 + e.len_utf8();
            let hex = |n: usize, i: &mut usize| -> Result<char, String> {
                let digits = src.get(*i..*i + n).ok_or("a truncated escape")?;
                let code = u32::from_str_radix(digits, 16)
                    .map_err(|_| format!("a bad escape \\{e}{digits}"))?;
                *i += n;
                char::from_u32(code).ok_or_else(|| format!("a bad escape \\{e}{digits}"))
            };
            match e {
                'n' => out.push('\n'),
                't' => out.push('\t'),
                'r' => out.push('\r'),
                'a' => out.push('\u{7}'),
                'b' => out.push('\u{8}'),
                'f' => out.push('\u{c}'),
                'v' => out.push('\u{b}'),
                '\\' | '\'' | '"' => out.push(e),
                '\n' => {}
                'x' => out.push(hex(2, &mut i)?),
                'u' => out.push(hex(4, &mut i)?),
                'U' => out.push(hex(8, &mut i)?),
                '0'..='7' => {
                    // up to three octal digits, the first already read
                    let mut code = e.to_digit(8).unwrap_or(0);
                    for _ in 0..2 {
                        match b.get(i) {
                            Some(d @ b'0'..=b'7') => {
                                code = code * 8 + u32::from(d - b'0');
                                i += 1;
                            }
                            _ => break,
                        }
                    }
                    out.push(char::from_u32(code).unwrap_or('\u{fffd}'));
                }
                other => {
                    out.push('\\');
                    out.push(other);
                }
            }
            continue;
        }
        out.push(ch);
        i += ch.len_utf8();
    }
}

/// The parsed expression.
#[derive(Debug)]
enum Expr {
    Const(Value),
    Name(String),
    Neg(Box<Expr>),
    Pos(Box<Expr>),
    Not(Box<Expr>),
    Bin(&'static str, Box<Expr>, Box<Expr>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
    Compare(Box<Expr>, Vec<(String, Expr)>),
    IfElse(Box<Expr>, Box<Expr>, Box<Expr>),
    Attr(Box<Expr>, String),
    Index(Box<Expr>, Box<Expr>),
    Slice(Box<Expr>, [Option<Box<Expr>>; 3]),
    Call(Box<Expr>, Vec<Expr>),
    List(Vec<Expr>),
    Tuple(Vec<Expr>),
    Dict(Vec<(Expr, Expr)>),
    /// `[elt for var in iter if cond]`
    Comp {
        elt: Box<Expr>,
        var: String,
        iter: Box<Expr>,
        cond: Option<Box<Expr>>,
    },
}

struct Parser {
    toks: Vec<Tok>,
    pos: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }

    fn is_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Tok::Op(o)) if *o == op)
    }

    fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Some(Tok::Name(n)) if n == w)
    }

    fn eat_op(&mut self, op: &str) -> bool {
        let hit = self.is_op(op);
        if hit {
            self.pos += 1;
        }
        hit
    }

    fn eat_word(&mut self, w: &str) -> bool {
        let hit = self.is_word(w);
        if hit {
            self.pos += 1;
        }
        hit
    }

    fn expect_op(&mut self, op: &str) -> Result<(), String> {
        if self.eat_op(op) {
            Ok(())
        } else {
            Err(format!("expected `{op}`{}", self.here()))
        }
    }

    fn here(&self) -> String {
        match self.peek() {
            None => " at the end".into(),
            Some(t) => format!(" before {}", show(t)),
        }
    }

    /// `test` with an optional tuple: `a, b`.
    fn tuple_or_test(&mut self) -> Result<Expr, String> {
        let first = self.test()?;
        if !self.is_op(",") {
            return Ok(first);
        }
        let mut items = vec![first];
        while self.eat_op(",") {
            if self.peek().is_none() || self.is_op(")") {
                break;
            }
            items.push(self.test()?);
        }
        Ok(Expr::Tuple(items))
    }

    fn test(&mut self) -> Result<Expr, String> {
        if self.is_word("lambda") {
            return Err("`lambda` is not supported by dhx's xacro".into());
        }
        let e = self.or_test()?;
        if self.eat_word("if") {
            let cond = self.or_test()?;
            if !self.eat_word("else") {
                return Err(format!("expected `else`{}", self.here()));
            }
            let other = self.test()?;
            return Ok(Expr::IfElse(Box::new(cond), Box::new(e), Box::new(other)));
        }
        Ok(e)
    }

    fn or_test(&mut self) -> Result<Expr, String> {
        let mut e = self.and_test()?;
        while self.eat_word("or") {
            e = Expr::Or(Box::new(e), Box::new(self.and_test()?));
        }
        Ok(e)
    }

    fn and_test(&mut self) -> Result<Expr, String> {
        let mut e = self.not_test()?;
        while self.eat_word("and") {
            e = Expr::And(Box::new(e), Box::new(self.not_test()?));
        }
        Ok(e)
    }

    fn not_test(&mut self) -> Result<Expr, String> {
        if self.eat_word("not") {
            return Ok(Expr::Not(Box::new(self.not_test()?)));
        }
        self.comparison()
    }

    fn comparison(&mut self) -> Result<Expr, String> {
        let first = self.bitor()?;
        let mut rest = Vec::new();
        loop {
            let op = match self.peek() {
                Some(Tok::Op(o)) if matches!(*o, "<" | ">" | "==" | "!=" | "<=" | ">=") => {
                    let o = (*o).to_string();
                    self.pos += 1;
                    o
                }
                Some(Tok::Name(n)) if n == "in" => {
                    self.pos += 1;
                    "in".into()
                }
                Some(Tok::Name(n)) if n == "not" => {
                    if matches!(self.toks.get(self.pos + 1), Some(Tok::Name(m)) if m == "in") {
                        self.pos += 2;
                        "not in".into()
                    } else {
                        break;
                    }
                }
                Some(Tok::Name(n)) if n == "is" => {
                    self.pos += 1;
                    if self.eat_word("not") {
                        "is not".into()
                    } else {
                        "is".into()
                    }
                }
                _ => break,
            };
            rest.push((op, self.bitor()?));
        }
        Ok(if rest.is_empty() {
            first
        } else {
            Expr::Compare(Box::new(first), rest)
        })
    }

    fn bitor(&mut self) -> Result<Expr, String> {
        let mut e = self.bitxor()?;
        while self.eat_op("|") {
            e = Expr::Bin("|", Box::new(e), Box::new(self.bitxor()?));
        }
        Ok(e)
    }

    fn bitxor(&mut self) -> Result<Expr, String> {
        let mut e = self.bitand()?;
        while self.eat_op("^") {
            e = Expr::Bin("^", Box::new(e), Box::new(self.bitand()?));
        }
        Ok(e)
    }

    fn bitand(&mut self) -> Result<Expr, String> {
        let mut e = self.shift()?;
        while self.eat_op("&") {
            e = Expr::Bin("&", Box::new(e), Box::new(self.shift()?));
        }
        Ok(e)
    }

    fn shift(&mut self) -> Result<Expr, String> {
        let mut e = self.arith()?;
        loop {
            let op = if self.eat_op("<<") {
                "<<"
            } else if self.eat_op(">>") {
                ">>"
            } else {
                return Ok(e);
            };
            e = Expr::Bin(op, Box::new(e), Box::new(self.arith()?));
        }
    }

    fn arith(&mut self) -> Result<Expr, String> {
        let mut e = self.term()?;
        loop {
            let op = if self.eat_op("+") {
                "+"
            } else if self.eat_op("-") {
                "-"
            } else {
                return Ok(e);
            };
            e = Expr::Bin(op, Box::new(e), Box::new(self.term()?));
        }
    }

    fn term(&mut self) -> Result<Expr, String> {
        let mut e = self.factor()?;
        loop {
            let op = match self.peek() {
                Some(Tok::Op(o)) if matches!(*o, "*" | "/" | "//" | "%" | "@") => *o,
                _ => return Ok(e),
            };
            self.pos += 1;
            e = Expr::Bin(op, Box::new(e), Box::new(self.factor()?));
        }
    }

    fn factor(&mut self) -> Result<Expr, String> {
        if self.eat_op("-") {
            return Ok(Expr::Neg(Box::new(self.factor()?)));
        }
        if self.eat_op("+") {
            return Ok(Expr::Pos(Box::new(self.factor()?)));
        }
        if self.eat_op("~") {
            return Err("`~` is not supported by dhx's xacro".into());
        }
        self.power()
    }

    fn power(&mut self) -> Result<Expr, String> {
        let base = self.trailers()?;
        if self.eat_op("**") {
            // right-associative, and tighter than a unary minus on its left: -2**2 == -4
            let exp = self.factor()?;
            return Ok(Expr::Bin("**", Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn trailers(&mut self) -> Result<Expr, String> {
        let mut e = self.atom()?;
        loop {
            if self.eat_op(".") {
                match self.peek().cloned() {
                    Some(Tok::Name(n)) => {
                        self.pos += 1;
                        e = Expr::Attr(Box::new(e), n);
                    }
                    _ => return Err(format!("expected a name after `.`{}", self.here())),
                }
            } else if self.eat_op("(") {
                let mut args = Vec::new();
                while !self.eat_op(")") {
                    if matches!(self.peek(), Some(Tok::Name(_)))
                        && matches!(self.toks.get(self.pos + 1), Some(Tok::Op("=")))
                    {
                        return Err("keyword arguments are not supported by dhx's xacro".into());
                    }
                    if self.is_op("*") || self.is_op("**") {
                        return Err("argument unpacking is not supported by dhx's xacro".into());
                    }
                    args.push(self.test()?);
                    if !self.eat_op(",") {
                        self.expect_op(")")?;
                        break;
                    }
                }
                e = Expr::Call(Box::new(e), args);
            } else if self.eat_op("[") {
                let mut parts: [Option<Box<Expr>>; 3] = [None, None, None];
                let mut slice = false;
                let mut k = 0;
                loop {
                    if self.is_op("]") {
                        break;
                    }
                    if self.eat_op(":") {
                        slice = true;
                        k += 1;
                        if k > 2 {
                            return Err("a slice has at most three parts".into());
                        }
                        continue;
                    }
                    if parts[k].is_some() {
                        return Err(format!("expected `]`{}", self.here()));
                    }
                    parts[k] = Some(Box::new(self.tuple_or_test()?));
                }
                self.expect_op("]")?;
                e = if slice {
                    Expr::Slice(Box::new(e), parts)
                } else {
                    let [Some(index), None, None] = parts else {
                        return Err("an empty index `[]`".into());
                    };
                    Expr::Index(Box::new(e), index)
                };
            } else {
                return Ok(e);
            }
        }
    }

    fn atom(&mut self) -> Result<Expr, String> {
        let Some(tok) = self.peek().cloned() else {
            return Err("the expression ends where a value is expected".into());
        };
        self.pos += 1;
        Ok(match tok {
            Tok::Int(i) => Expr::Const(Value::Int(i)),
            Tok::Float(f) => Expr::Const(Value::Float(f)),
            Tok::Str(mut s) => {
                // adjacent literals join: 'a' 'b'
                while let Some(Tok::Str(t)) = self.peek() {
                    s.push_str(t);
                    self.pos += 1;
                }
                Expr::Const(Value::str(&s))
            }
            Tok::Name(n) => match n.as_str() {
                "True" => Expr::Const(Value::Bool(true)),
                "False" => Expr::Const(Value::Bool(false)),
                "None" => Expr::Const(Value::None),
                "and" | "or" | "not" | "in" | "is" | "if" | "else" | "for" | "lambda" => {
                    return Err(format!("`{n}` where a value is expected"));
                }
                _ => Expr::Name(n),
            },
            Tok::Op("(") => {
                if self.eat_op(")") {
                    return Ok(Expr::Tuple(Vec::new()));
                }
                let e = self.tuple_or_test()?;
                if self.is_word("for") {
                    return Err("generator expressions are not supported by dhx's xacro".into());
                }
                self.expect_op(")")?;
                e
            }
            Tok::Op("[") => {
                let mut items = Vec::new();
                if self.eat_op("]") {
                    return Ok(Expr::List(items));
                }
                let first = self.test()?;
                if self.eat_word("for") {
                    let var = match self.peek().cloned() {
                        Some(Tok::Name(v)) => {
                            self.pos += 1;
                            v
                        }
                        _ => return Err("a comprehension's loop takes one name".into()),
                    };
                    if !self.eat_word("in") {
                        return Err(format!("expected `in`{}", self.here()));
                    }
                    let iter = self.or_test()?;
                    let cond = if self.eat_word("if") {
                        Some(Box::new(self.or_test()?))
                    } else {
                        None
                    };
                    if self.is_word("for") {
                        return Err("nested comprehensions are not supported by dhx's xacro".into());
                    }
                    self.expect_op("]")?;
                    return Ok(Expr::Comp {
                        elt: Box::new(first),
                        var,
                        iter: Box::new(iter),
                        cond,
                    });
                }
                items.push(first);
                while self.eat_op(",") {
                    if self.is_op("]") {
                        break;
                    }
                    items.push(self.test()?);
                }
                self.expect_op("]")?;
                Expr::List(items)
            }
            Tok::Op("{") => {
                let mut items = Vec::new();
                while !self.eat_op("}") {
                    let k = self.test()?;
                    self.expect_op(":")?;
                    let v = self.test()?;
                    items.push((k, v));
                    if !self.eat_op(",") {
                        self.expect_op("}")?;
                        break;
                    }
                }
                Expr::Dict(items)
            }
            other => return Err(format!("unexpected {}", show(&other))),
        })
    }
}

fn show(t: &Tok) -> String {
    match t {
        Tok::Int(i) => i.to_string(),
        Tok::Float(f) => f.to_string(),
        Tok::Str(s) => format!("{s:?}"),
        Tok::Name(n) => format!("`{n}`"),
        Tok::Op(o) => format!("`{o}`"),
    }
}

/// Parses and evaluates one expression, as Python's `eval` would.
pub(crate) fn eval(src: &str, scope: &mut dyn Scope) -> Result<Value, String> {
    if src.contains("__") {
        // xacro refuses dunder names (its guard against escaping the sandbox)
        if lex(src)?
            .iter()
            .any(|t| matches!(t, Tok::Name(n) if n.starts_with("__")))
        {
            return Err("names starting with `__` are not allowed".into());
        }
    }
    let toks = lex(src)?;
    if toks.is_empty() {
        return Err("an empty expression".into());
    }
    let mut p = Parser { toks, pos: 0 };
    let e = p.tuple_or_test()?;
    if p.pos < p.toks.len() {
        return Err(format!("unexpected {}", show(&p.toks[p.pos])));
    }
    let mut ev = Eval {
        scope,
        locals: Vec::new(),
    };
    ev.eval(&e)
}

struct Eval<'s> {
    scope: &'s mut dyn Scope,
    /// Comprehension variables, innermost last.
    locals: Vec<(String, Value)>,
}

impl Eval<'_> {
    fn eval(&mut self, e: &Expr) -> Result<Value, String> {
        Ok(match e {
            Expr::Const(v) => v.clone(),
            Expr::Name(n) => self.name(n)?,
            Expr::Neg(x) => match self.eval(x)?.number() {
                Some(Num::Int(i)) => Value::Int(i.checked_neg().ok_or("integer overflow")?),
                Some(Num::Float(f)) => Value::Float(-f),
                None => {
                    return Err(format!(
                        "bad operand type for unary -: {}",
                        self.eval(x)?.type_name()
                    ));
                }
            },
            Expr::Pos(x) => {
                let v = self.eval(x)?;
                match v.number() {
                    Some(Num::Int(i)) => Value::Int(i),
                    Some(Num::Float(f)) => Value::Float(f),
                    None => return Err(format!("bad operand type for unary +: {}", v.type_name())),
                }
            }
            Expr::Not(x) => Value::Bool(!self.eval(x)?.truthy()),
            Expr::And(a, b) => {
                let l = self.eval(a)?;
                if l.truthy() { self.eval(b)? } else { l }
            }
            Expr::Or(a, b) => {
                let l = self.eval(a)?;
                if l.truthy() { l } else { self.eval(b)? }
            }
            Expr::IfElse(c, t, f) => {
                if self.eval(c)?.truthy() {
                    self.eval(t)?
                } else {
                    self.eval(f)?
                }
            }
            Expr::Bin(op, a, b) => {
                let (l, r) = (self.eval(a)?, self.eval(b)?);
                crate::ops::binary(op, &l, &r)?
            }
            Expr::Compare(first, rest) => {
                let mut left = self.eval(first)?;
                for (op, e) in rest {
                    let right = self.eval(e)?;
                    if !crate::ops::compare(op, &left, &right)? {
                        return Ok(Value::Bool(false));
                    }
                    left = right;
                }
                Value::Bool(true)
            }
            Expr::Attr(x, name) => {
                let v = self.eval(x)?;
                self.attr(v, name)?
            }
            Expr::Index(x, i) => {
                let (v, i) = (self.eval(x)?, self.eval(i)?);
                match (&v, &i) {
                    // an include's namespace reads as a dict of its properties
                    (Value::Namespace(t), Value::Str(name)) => self
                        .scope
                        .lookup_in(*t, name)?
                        .ok_or_else(|| format!("name '{name}' is not defined in the namespace"))?,
                    _ => crate::ops::index(&v, &i)?,
                }
            }
            Expr::Slice(x, parts) => {
                let v = self.eval(x)?;
                let mut bounds = [None, None, None];
                for (k, p) in parts.iter().enumerate() {
                    if let Some(p) = p {
                        bounds[k] = match self.eval(p)? {
                            Value::None => None,
                            b => Some(crate::ops::as_index(&b)?),
                        };
                    }
                }
                crate::ops::slice(&v, bounds)?
            }
            Expr::Call(f, args) => {
                let f = self.eval(f)?;
                let args = args
                    .iter()
                    .map(|a| self.eval(a))
                    .collect::<Result<Vec<_>, _>>()?;
                self.call(&f, &args)?
            }
            Expr::List(items) => Value::List(Rc::new(
                items
                    .iter()
                    .map(|i| self.eval(i))
                    .collect::<Result<_, _>>()?,
            )),
            Expr::Tuple(items) => Value::Tuple(Rc::new(
                items
                    .iter()
                    .map(|i| self.eval(i))
                    .collect::<Result<_, _>>()?,
            )),
            Expr::Dict(items) => {
                let mut d: Vec<(Value, Value)> = Vec::with_capacity(items.len());
                for (k, v) in items {
                    let (k, v) = (self.eval(k)?, self.eval(v)?);
                    match d.iter_mut().find(|(k2, _)| k2.equals(&k)) {
                        Some(slot) => slot.1 = v,
                        None => d.push((k, v)),
                    }
                }
                Value::Dict(Rc::new(d))
            }
            Expr::Comp {
                elt,
                var,
                iter,
                cond,
            } => {
                let items = crate::ops::iterate(&self.eval(iter)?)?;
                let mut out = Vec::new();
                for item in items {
                    self.locals.push((var.clone(), item));
                    let keep = match cond {
                        Some(c) => self.eval(c).map(|v| v.truthy()),
                        None => Ok(true),
                    };
                    let value = match keep {
                        Ok(true) => self.eval(elt).map(Some),
                        Ok(false) => Ok(None),
                        Err(e) => Err(e),
                    };
                    self.locals.pop();
                    if let Some(v) = value? {
                        out.push(v);
                    }
                }
                Value::List(Rc::new(out))
            }
        })
    }

    fn name(&mut self, n: &str) -> Result<Value, String> {
        if let Some((_, v)) = self.locals.iter().rev().find(|(k, _)| k == n) {
            return Ok(v.clone());
        }
        if let Some(v) = self.scope.lookup(n)? {
            return Ok(v);
        }
        crate::builtins::global(n).ok_or_else(|| format!("name '{n}' is not defined"))
    }

    fn attr(&mut self, v: Value, name: &str) -> Result<Value, String> {
        match &v {
            Value::Namespace(t) => self
                .scope
                .lookup_in(*t, name)?
                .ok_or_else(|| format!("name '{name}' is not defined in the namespace")),
            Value::Module(m) => crate::builtins::member(m, name)
                .ok_or_else(|| format!("module '{m}' has no attribute '{name}' (in dhx's xacro)")),
            // YAML dicts (xacro.dotify) read keys as attributes
            Value::Dict(_) if !crate::builtins::is_method("dict", name) => v
                .dict_get(&Value::str(name))
                .ok_or_else(|| format!("the yaml dictionary has no key '{name}'")),
            Value::Str(_) | Value::List(_) | Value::Dict(_) | Value::Float(_) | Value::Int(_)
                if crate::builtins::is_method(v.type_name(), name) =>
            {
                Ok(Value::Method(Rc::new((v.clone(), name.to_string()))))
            }
            _ => Err(format!(
                "'{}' object has no attribute '{name}'",
                v.type_name()
            )),
        }
    }

    fn call(&mut self, f: &Value, args: &[Value]) -> Result<Value, String> {
        match f {
            Value::Func(name) => {
                if let Some(x) = name.strip_prefix("xacro.") {
                    return self.scope.xacro_call(x, args);
                }
                if *name == "map" {
                    let [func, seq] = args else {
                        return Err("map() takes a function and one iterable here".into());
                    };
                    let items = crate::ops::iterate(seq)?;
                    let out = items
                        .into_iter()
                        .map(|i| self.call(func, &[i]))
                        .collect::<Result<_, _>>()?;
                    return Ok(Value::List(Rc::new(out)));
                }
                crate::builtins::call(name, args)
            }
            Value::Method(m) => crate::builtins::method(&m.0, &m.1, args),
            other => Err(format!("'{}' object is not callable", other.type_name())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Props(Vec<(&'static str, Value)>);

    impl Scope for Props {
        fn lookup(&mut self, name: &str) -> Result<Option<Value>, String> {
            Ok(self
                .0
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.clone()))
        }
        fn lookup_in(&mut self, _: usize, _: &str) -> Result<Option<Value>, String> {
            Ok(None)
        }
        fn xacro_call(&mut self, f: &str, _: &[Value]) -> Result<Value, String> {
            Err(format!("no {f} here"))
        }
    }

    fn check(src: &str, python: &str) {
        let mut p = Props(vec![
            ("i", Value::Int(1)),
            ("w", Value::Float(0.5)),
            ("prefix", Value::str("left_")),
            (
                "arms",
                Value::List(Rc::new(vec![Value::Int(1), Value::Int(2)])),
            ),
        ]);
        let v = eval(src, &mut p).unwrap_or_else(|e| panic!("{src}: {e}"));
        assert_eq!(v.to_text(), python, "{src}");
    }

    /// Expected texts are what CPython 3.11 prints for `str(eval(src))` with the same
    /// variables.
    #[test]
    fn expressions_evaluate_as_python_does() {
        check("i+1", "2");
        check("i/2", "0.5");
        check("7//2", "3");
        check("-7//2", "-4");
        check("-7 % 3", "2");
        check("7.5 % -2", "-0.5");
        check("-2**2", "-4");
        check("2**-1", "0.5");
        check("2**3**2", "512");
        check("w*2", "1.0");
        check("pi/2", "1.5707963267948966");
        check("-pi", "-3.141592653589793");
        check("radians(90)", "1.5707963267948966");
        check("math.sqrt(2)", "1.4142135623730951");
        check("prefix + 'link'", "left_link");
        check("'%s_joint' % prefix", "left__joint");
        check("1 if i == 1 else 2", "1");
        check("i < 2 < 3", "True");
        check("not i", "False");
        check("i and 'yes'", "yes");
        check("0 or 'no'", "no");
        check("[x*2 for x in arms if x > 1]", "[4]");
        check("len(arms)", "2");
        check("arms[-1]", "2");
        check("{'a': 1}['a']", "1");
        check("'abc'[1:]", "bc");
        check("str(1.0)", "1.0");
        check("int('3')", "3");
        check("float('1e-3')", "0.001");
        check("round(2.5)", "2");
        check("round(0.125, 2)", "0.12");
        check("max(1, 2.5)", "2.5");
        check("'a' in 'cat'", "True");
        check("3 not in arms", "True");
        check("1e16", "1e+16");
        check("0.1+0.2", "0.30000000000000004");
        check("True + 1", "2");
        check("(1, 2)", "(1, 2)");
        check("'{}-{}'.format(i, w)", "1-0.5");
        check("'A,B'.lower().split(',')", "['a', 'b']");
        check("python.abs(-3)", "3");
        check("floor(2.7)", "2");
        check("atan2(1, 1)*4", "3.141592653589793");
        // found by the differential review against the reference (CPython 3.11's output)
        check("1 is 1.0", "False");
        check("[] is not []", "True");
        check("2**53 + 1 > 2.0**53", "True");
        check("9007199254740993 == 9007199254740992.0", "False");
        check(r"'\x41\101\u00e9'", "AAé");
        check("'%.3d' % 5", "005");
        check("'%5.3d' % 7", "  007");
        check("'%5.2s|' % 'abc'", "   ab|");
        check("'%.3s' % 1.23456", "1.2");
        check("'% d' % 5", " 5");
        check("'%.f' % 2.5", "2");
        check("'%f' % nan", "nan");
        check("'%F' % inf", "INF");
        check("'%G' % 1e-20", "1E-20");
        check("'%x' % 255", "ff");
        check("round(1234, -2)", "1200");
        check("round(2.5, None)", "2");
        check("-0.0 % 1", "0.0");
        check("0.0 % -1", "-0.0");
        check("{'p': 1}['p']", "1");
    }

    #[test]
    fn errors_name_what_is_wrong() {
        let mut p = Props(vec![]);
        for (src, says) in [
            ("width*2", "name 'width' is not defined"),
            ("1 +", "value is expected"),
            ("'a' + 1", "unsupported"),
            ("1/0", "division by zero"),
            ("lambda x: x", "lambda"),
            ("__import__('os')", "__"),
            ("abs(-1)", "name 'abs' is not defined"),
            ("12345678901234567890", "beyond 64 bits"),
            ("017", "leading zeros"),
            ("10.0**400", "out of range"),
            ("exp(1000)", "math range error"),
            ("0**-1", "negative power"),
            ("'%.65536f' % 1", "more than dhx's xacro formats"),
            ("'%5%' % ()", "unsupported format character"),
            ("'%d' % 1e20", "64 bits"),
        ] {
            let e = eval(src, &mut p).unwrap_err();
            assert!(e.contains(says), "{src}: {e}");
        }
    }
}
