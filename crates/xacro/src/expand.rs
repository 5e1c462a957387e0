//! The expansion: one pass over the document in order, as xacro's `eval_all` makes it —
//! properties and macros are defined where they are met, macro calls are replaced by their
//! bodies evaluated in a scope opened on the caller's, includes are read in place, and every
//! attribute and text is evaluated.

use crate::builtins;
use crate::error::{XacroError, XacroErrorKind};
use crate::expr::{self, Scope};
use crate::files::Files;
use crate::scope::{Macro, MacroSlot, Macros, Slot, Table, parse_params};
use crate::value::{Value, literal, literal_value, parse_int};
use crate::xml::{Element, Node, Origin};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Bounds no robot description reaches; a runaway or hostile file meets them.
pub(crate) const MAX_ELEMENTS: usize = 1_000_000;
/// Nested macro calls and includes, together (the reference stops near 300, at Python's
/// recursion limit).
pub(crate) const MAX_NESTING: usize = 1000;
/// All the text of an expansion's attributes and texts.
pub(crate) const MAX_OUTPUT_BYTES: usize = 256 << 20;

/// The macros and properties in scope where an element is evaluated.
#[derive(Clone)]
struct Scopes {
    macros: Rc<Macros>,
    symbols: Rc<Table>,
}

pub(crate) struct Expander<'f> {
    pub files: Vec<PathBuf>,
    /// Each file's canonical path (the include-cycle check compares these).
    canonical: Vec<PathBuf>,
    /// Files included so far, by canonical path: their index and tree, read and parsed once
    /// however often a macro includes them.
    included: HashMap<PathBuf, (u32, Rc<Element>)>,
    /// The files being read, innermost last (indices into `files`).
    stack: Vec<u32>,
    pub args: HashMap<String, String>,
    io: &'f dyn Files,
    /// Macro calls being expanded: the macro and where it was called.
    calls: Vec<(String, Origin)>,
    elements: usize,
    /// Bytes of attribute and text values produced so far.
    text_bytes: usize,
    /// The property tables of includes with `ns`, which `Value::Namespace` indexes.
    namespaces: Vec<Rc<Table>>,
    pub warnings: Vec<String>,
}

type R<T> = Result<T, XacroError>;

impl<'f> Expander<'f> {
    pub(crate) fn new(file: PathBuf, args: HashMap<String, String>, io: &'f dyn Files) -> Self {
        let canonical = file.canonicalize().unwrap_or_else(|_| file.clone());
        Self {
            canonical: vec![canonical],
            included: HashMap::new(),
            files: vec![file],
            stack: vec![0],
            args,
            io,
            calls: Vec::new(),
            elements: 0,
            text_bytes: 0,
            namespaces: Vec::new(),
            warnings: Vec::new(),
        }
    }

    fn err(&self, at: Origin, kind: XacroErrorKind) -> XacroError {
        let mut e = XacroError::new(&self.files[at.file as usize], at.line as usize, kind);
        let call = |(name, o): &(String, Origin)| {
            format!(
                "macro {name:?} called at {}:{}",
                self.files[o.file as usize].display(),
                o.line
            )
        };
        // innermost first; a deep recursion shows its ends, not a thousand lines
        let n = self.calls.len();
        e.calls = if n <= 12 {
            self.calls.iter().rev().map(call).collect()
        } else {
            let mut v: Vec<String> = self.calls[n - 8..].iter().rev().map(call).collect();
            v.push(format!("… {} more macro calls …", n - 10));
            v.extend(self.calls[..2].iter().rev().map(call));
            v
        };
        e
    }

    fn directive(&self, e: &Element, message: impl Into<String>) -> XacroError {
        self.err(
            e.origin,
            XacroErrorKind::Directive {
                element: e.name.clone(),
                message: message.into(),
            },
        )
    }

    fn required<'e>(&self, e: &'e Element, attr: &str) -> R<&'e str> {
        e.attr(attr)
            .ok_or_else(|| self.directive(e, format!("the attribute {attr:?} is missing")))
    }

    fn current_file(&self) -> &Path {
        &self.files[*self.stack.last().unwrap_or(&0) as usize]
    }

    /// `name` relative to the folder of the file being read (absolute names as they are).
    fn beside(&self, name: &str) -> PathBuf {
        self.current_file()
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
            .join(name)
    }

    /// The whole document: the root element evaluated in a fresh scope.
    pub(crate) fn document(&mut self, root: &Element) -> R<Element> {
        let sc = Scopes {
            macros: Macros::new(None),
            symbols: Table::new(None, false),
        };
        let mut out = self.open(root, &sc.symbols)?;
        if let Some(ns) = root.attr("xacro:targetNamespace") {
            out.set_attr("xmlns", ns.to_string());
        }
        self.children(root, &mut out, &sc)?;
        Ok(out)
    }

    /// A plain element's copy with its attributes evaluated (and xacro's removed), without
    /// children yet.
    fn open(&mut self, e: &Element, symbols: &Rc<Table>) -> R<Element> {
        self.elements += 1;
        if self.elements > MAX_ELEMENTS {
            return Err(self.err(
                e.origin,
                XacroErrorKind::Limit {
                    message: format!(
                        "the expansion has more than {MAX_ELEMENTS} elements: a macro that never stops, or a file built to exhaust memory"
                    ),
                },
            ));
        }
        let mut attrs = Vec::with_capacity(e.attrs.len());
        for (k, v) in &e.attrs {
            if k.starts_with("xacro:") || k == "xmlns:xacro" {
                continue;
            }
            attrs.push((k.clone(), self.text(v, symbols, e.origin)?));
        }
        Ok(Element {
            name: e.name.clone(),
            attrs,
            children: Vec::new(),
            origin: e.origin,
        })
    }

    /// `e` evaluated as a plain element.
    fn element(&mut self, e: &Element, sc: &Scopes) -> R<Element> {
        let mut out = self.open(e, &sc.symbols)?;
        self.children(e, &mut out, sc)?;
        Ok(out)
    }

    /// Evaluates the children of `e` into `out`.
    fn children(&mut self, e: &Element, out: &mut Element, sc: &Scopes) -> R<()> {
        let symbols = &sc.symbols;
        for child in &e.children {
            match child {
                Node::Text(t, origin) => {
                    let text = self.text(t, symbols, *origin)?;
                    out.children
                        .push(Node::Text(Rc::from(text.as_str()), *origin));
                }
                Node::Element(c) => self.child(c, out, sc)?,
                Node::CData(t) => out.children.push(Node::CData(t.clone())),
            }
        }
        Ok(())
    }

    /// The children of a xacro element (`xacro:if`, a macro's body, an include, a `**`
    /// block) evaluated in its place: their elements and text join `out`, but an
    /// `xacro:attribute` among them sets the xacro element's own attribute, which is dropped
    /// with it, as the reference drops it.
    fn content(&mut self, e: &Element, out: &mut Element, sc: &Scopes) -> R<()> {
        let mut own = self.inside(e, sc)?;
        out.children.append(&mut own.children);
        Ok(())
    }

    /// The children of `e` evaluated into a bare element of its name (no attributes).
    fn inside(&mut self, e: &Element, sc: &Scopes) -> R<Element> {
        let mut own = Element {
            name: e.name.clone(),
            attrs: Vec::new(),
            children: Vec::new(),
            origin: e.origin,
        };
        self.children(e, &mut own, sc)?;
        Ok(own)
    }

    fn child(&mut self, c: &Rc<Element>, out: &mut Element, sc: &Scopes) -> R<()> {
        let (macros, symbols) = (&sc.macros, &sc.symbols);
        let Some(directive) = c.name.strip_prefix("xacro:") else {
            let el = self.element(c, sc)?;
            out.children.push(Node::Element(Rc::new(el)));
            return Ok(());
        };
        match directive {
            "insert_block" => self.insert_block(c, out, sc),
            "include" => self.include(c, out, sc),
            "property" => self.property(c, symbols),
            "macro" => self.define_macro(c, macros),
            "arg" => {
                let name = self.required(c, "name")?;
                let default = self.required(c, "default")?;
                if !self.args.contains_key(name) {
                    let value = self.text(default, symbols, c.origin)?;
                    self.args.insert(name.to_string(), value);
                }
                Ok(())
            }
            "element" => {
                let name = self.text(self.required(c, "xacro:name")?, symbols, c.origin)?;
                if name.is_empty() {
                    return Err(self.directive(c, "xacro:name is empty"));
                }
                let mut renamed = (**c).clone();
                renamed.name = name;
                renamed.attrs.retain(|(k, _)| k != "xacro:name");
                self.child(&Rc::new(renamed), out, sc)
            }
            "attribute" => {
                let name = self.text(self.required(c, "name")?, symbols, c.origin)?;
                let value = self.text(self.required(c, "value")?, symbols, c.origin)?;
                if name.is_empty() {
                    return Err(self.directive(c, "the attribute's name is empty"));
                }
                out.set_attr(&name, value);
                Ok(())
            }
            "if" | "unless" => {
                let cond = self.required(c, "value")?;
                let value = self.eval_text(cond, symbols, c.origin)?;
                let mut keep = self.boolean(&value, cond, c)?;
                if directive == "unless" {
                    keep = !keep;
                }
                if keep {
                    self.content(c, out, sc)?;
                }
                Ok(())
            }
            "call" => {
                let name = self.text(self.required(c, "macro")?, symbols, c.origin)?;
                let mut call = (**c).clone();
                call.name = format!("xacro:{name}");
                call.attrs.retain(|(k, _)| k != "macro");
                self.call(&call, out, sc)
            }
            _ => self.call(c, out, sc),
        }
    }

    /// xacro's `get_boolean_value`.
    fn boolean(&self, value: &Value, written: &str, e: &Element) -> R<bool> {
        let fail = || {
            self.directive(
                e,
                format!(
                    "the condition {written:?} evaluated to {:?}, which is not a boolean expression",
                    value.to_text()
                ),
            )
        };
        match value {
            Value::Str(s) => match &**s {
                "true" | "True" => Ok(true),
                "false" | "False" => Ok(false),
                other => parse_int(other).map(|i| i != 0).ok_or_else(fail),
            },
            other => Ok(other.truthy()),
        }
    }

    fn insert_block(&mut self, c: &Element, out: &mut Element, sc: &Scopes) -> R<()> {
        let symbols = &sc.symbols;
        let name = self.required(c, "name")?;
        let (block, content_only) = match self.lookup_plain(symbols, &format!("**{name}")) {
            Some(Value::Block(b)) => (b, true),
            _ => match self.lookup_plain(symbols, &format!("*{name}")) {
                Some(Value::Block(b)) => (b, false),
                _ => return Err(self.directive(c, format!("the block {name:?} is not defined"))),
            },
        };
        if content_only {
            self.content(&block, out, sc)
        } else {
            let el = self.element(&block, sc)?;
            out.children.push(Node::Element(Rc::new(el)));
            Ok(())
        }
    }

    /// A block-valued symbol (blocks are never lazy).
    fn lookup_plain(&self, symbols: &Rc<Table>, name: &str) -> Option<Value> {
        let holder = symbols.holder(name)?;
        let slot = holder.vars.borrow().get(name).cloned();
        match slot {
            Some(Slot::Value(v)) => Some(v),
            _ => None,
        }
    }

    fn define_macro(&mut self, c: &Rc<Element>, macros: &Rc<Macros>) -> R<()> {
        let mut name = self.required(c, "name")?.to_string();
        if name == "call" {
            return Err(self.directive(c, "a macro may not be named \"call\""));
        }
        if name.contains('.') {
            return Err(self.directive(
                c,
                format!("macro names must not contain '.' (reserved for namespaces): {name}"),
            ));
        }
        if let Some(stripped) = name.strip_prefix("xacro:") {
            name = stripped.to_string();
        }
        let (params, defaults) =
            parse_params(c.attr("params").unwrap_or("")).map_err(|m| self.directive(c, m))?;
        macros.set(
            &name,
            MacroSlot::Macro(Rc::new(Macro {
                params,
                defaults,
                body: c.clone(),
            })),
        );
        Ok(())
    }

    fn property(&mut self, c: &Rc<Element>, table: &Rc<Table>) -> R<()> {
        let name = self.text(self.required(c, "name")?, table, c.origin)?;
        if !is_identifier(&name) {
            return Err(self.directive(
                c,
                format!("property names must be valid Python identifiers: {name:?}"),
            ));
        }
        if name.starts_with("__") {
            return Err(self.directive(
                c,
                format!("property names must not start with '__': {name}"),
            ));
        }
        let remove = match c.attr("remove") {
            Some(r) => {
                let v = self.eval_text(r, table, c.origin)?;
                self.boolean(&v, r, c)?
            }
            None => false,
        };
        let value = c.attr("value");
        let default = c.attr("default");
        if usize::from(value.is_some()) + usize::from(default.is_some()) + usize::from(remove) > 1 {
            return Err(self.directive(
                c,
                format!("value, default and remove exclude each other (property {name:?})"),
            ));
        }
        if remove {
            table.remove(&name);
            return Ok(());
        }
        let scope = c.attr("scope");
        let mut value: Option<Value> = value.map(Value::str);
        if let Some(d) = default {
            if scope.is_some() {
                self.warnings.push(format!(
                    "{}:{}: property {name:?}: a default is only defined in the local scope",
                    self.files[c.origin.file as usize].display(),
                    c.origin.line
                ));
            }
            if table.contains(&name) {
                return Ok(());
            }
            value = Some(Value::str(d));
        }
        let (key, value) = match value {
            Some(v) => (name.clone(), v),
            None => (format!("**{name}"), Value::Block(c.clone())),
        };
        let mut lazy = match c.attr("lazy_eval") {
            Some(l) => {
                let v = self.eval_text(l, table, c.origin)?;
                self.boolean(&v, l, c)?
            }
            None => true,
        };
        let target = match scope {
            Some("global") => {
                lazy = false;
                table.top()
            }
            Some("parent") => match &table.parent {
                Some(p) => {
                    lazy = false;
                    let mut t = p.clone();
                    if !table.namespace {
                        // from a macro, past the namespaces to the caller's scope
                        while t.namespace {
                            match t.parent.clone() {
                                Some(up) => t = up,
                                None => break,
                            }
                        }
                    }
                    t
                }
                None => {
                    self.warnings.push(format!(
                        "{}:{}: property {name:?}: scope=\"parent\" at the top level has no parent scope; ignored",
                        self.files[c.origin.file as usize].display(),
                        c.origin.line
                    ));
                    return Ok(());
                }
            },
            _ => table.clone(),
        };
        let value = match value {
            Value::Str(s) if !lazy => self.eval_text(&s, table, c.origin)?,
            other => other,
        };
        target.set(&key, value, lazy, c.origin);
        Ok(())
    }

    fn include(&mut self, c: &Element, out: &mut Element, sc: &Scopes) -> R<()> {
        let (macros, symbols) = (&sc.macros, &sc.symbols);
        let spec = self.text(self.required(c, "filename")?, symbols, c.origin)?;
        let optional = match c.attr("optional") {
            Some(o) => self.boolean(&Value::str(o), o, c)?,
            None => false,
        };
        let (ns_macros, ns_symbols) = match c.attr("ns") {
            Some(ns) => {
                let ns = self.text(ns, symbols, c.origin)?;
                let m = Macros::new(None);
                let s = Table::new(Some(symbols.clone()), true);
                macros.set(&ns, MacroSlot::Namespace(m.clone()));
                self.namespaces.push(s.clone());
                let id = self.namespaces.len() - 1;
                symbols.set(&ns, Value::Namespace(id), false, c.origin);
                (m, s)
            }
            None => (macros.clone(), symbols.clone()),
        };
        let include_err = |me: &Self, message: String| {
            me.err(
                c.origin,
                XacroErrorKind::Include {
                    filename: spec.clone(),
                    message,
                },
            )
        };
        let path = self.beside(&spec);
        let paths = if spec.contains(['*', '?', '[']) {
            let found = glob(&path);
            if found.is_empty() {
                self.warnings.push(format!(
                    "{}:{}: include {spec:?} matched no files",
                    self.files[c.origin.file as usize].display(),
                    c.origin.line
                ));
            }
            found
        } else {
            vec![path]
        };
        if self.stack.len() + self.calls.len() > MAX_NESTING {
            return Err(self.err(
                c.origin,
                XacroErrorKind::Limit {
                    message: format!("includes and macro calls nest deeper than {MAX_NESTING}"),
                },
            ));
        }
        for path in paths {
            let canonical = path.canonicalize().unwrap_or_else(|_| path.clone());
            if self
                .stack
                .iter()
                .any(|&f| self.canonical[f as usize] == canonical)
            {
                let chain: Vec<String> = self
                    .stack
                    .iter()
                    .map(|&f| self.files[f as usize].display().to_string())
                    .collect();
                return Err(include_err(
                    self,
                    format!(
                        "an include cycle: {} → {}",
                        chain.join(" → "),
                        path.display()
                    ),
                ));
            }
            let (index, root) = match self.included.get(&canonical) {
                Some((index, root)) => (*index, root.clone()),
                None => {
                    let text = match self.io.read(&path) {
                        Ok(t) => t,
                        Err(_) if optional => continue,
                        Err(e) => {
                            return Err(include_err(
                                self,
                                format!("cannot read {}: {e}", path.display()),
                            ));
                        }
                    };
                    let index = u32::try_from(self.files.len()).unwrap_or(u32::MAX);
                    let root = Rc::new(crate::xml::parse(&text, index, &path)?);
                    self.files.push(path.clone());
                    self.canonical.push(canonical.clone());
                    self.included.insert(canonical, (index, root.clone()));
                    (index, root)
                }
            };
            self.stack.push(index);
            let inner = Scopes {
                macros: ns_macros.clone(),
                symbols: ns_symbols.clone(),
            };
            let result = self.content(&root, out, &inner);
            self.stack.pop();
            result?;
            import_namespaces(out, &root);
        }
        Ok(())
    }

    fn call(&mut self, node: &Element, out: &mut Element, sc: &Scopes) -> R<()> {
        let (macros, symbols) = (&sc.macros, &sc.symbols);
        let full = &node.name["xacro:".len()..];
        let macro_err = |me: &Self, message: String| {
            me.err(
                node.origin,
                XacroErrorKind::Macro {
                    name: full.to_string(),
                    message,
                },
            )
        };
        let (m, scope_macros, scope_symbols) = self
            .resolve_macro(full, macros, symbols)
            .map_err(|e| match e {
                Some(e) => e,
                None => macro_err(
                    self,
                    "no macro of this name is defined here (defined later, misspelt, or in an include that was not read?)".into(),
                ),
            })?;
        if self.calls.len() + self.stack.len() > MAX_NESTING {
            return Err(macro_err(
                self,
                format!(
                    "macro calls nest deeper than {MAX_NESTING}: a macro that calls itself without end?"
                ),
            ));
        }
        let local = Table::new(Some(scope_symbols), false);
        let local_macros = Macros::new(Some(scope_macros));
        let mut params: Vec<&str> = m.params.iter().map(String::as_str).collect();
        for (k, v) in &node.attrs {
            let Some(i) = params.iter().position(|p| p == k) else {
                return Err(macro_err(self, format!("it has no parameter {k:?}")));
            };
            params.remove(i);
            let value = self.eval_text(v, symbols, node.origin)?;
            local.set(k, value, false, node.origin);
        }
        // the blocks, evaluated where they are written
        let blocks = self.inside(node, sc)?;
        let mut given = blocks.elements().cloned().collect::<Vec<_>>().into_iter();
        let mut left = Vec::new();
        for p in params {
            if p.starts_with('*') {
                let Some(b) = given.next() else {
                    return Err(macro_err(
                        self,
                        format!("no block is given for the parameter {p}"),
                    ));
                };
                local.set(p, Value::Block(b), false, node.origin);
            } else {
                left.push(p);
            }
        }
        if let Some(extra) = given.next() {
            return Err(macro_err(
                self,
                format!("the block <{}> is not used by the macro", extra.name),
            ));
        }
        let mut missing = Vec::new();
        for p in left {
            match m.defaults.get(p) {
                Some((true, default)) => match self.lookup_value(symbols, p, node.origin)? {
                    Some(v) => local.set(p, v, false, node.origin),
                    None => match default {
                        Some(d) => {
                            let v = self.eval_text(d, symbols, node.origin)?;
                            local.set(p, v, false, node.origin);
                        }
                        None => {
                            return Err(macro_err(
                                self,
                                format!(
                                    "the parameter {p} forwards (:=^) a property the caller does not have"
                                ),
                            ));
                        }
                    },
                },
                Some((false, Some(d))) => {
                    let v = self.eval_text(d, symbols, node.origin)?;
                    local.set(p, v, false, node.origin);
                }
                _ => missing.push(p),
            }
        }
        if !missing.is_empty() {
            return Err(macro_err(
                self,
                format!("parameters without a value: {}", missing.join(", ")),
            ));
        }
        self.calls.push((full.to_string(), node.origin));
        let inner = Scopes {
            macros: local_macros,
            symbols: local,
        };
        let result = self.content(&m.body, out, &inner);
        self.calls.pop();
        result?;
        import_namespaces(out, &m.body);
        Ok(())
    }

    /// The macro `full` (`name` or `ns.name`), with the macro and property scopes its body
    /// opens on. `Err(None)`: not defined.
    #[allow(clippy::type_complexity)]
    fn resolve_macro(
        &mut self,
        full: &str,
        macros: &Rc<Macros>,
        symbols: &Rc<Table>,
    ) -> Result<(Rc<Macro>, Rc<Macros>, Rc<Table>), Option<XacroError>> {
        if let Some(MacroSlot::Macro(m)) = macros.get(full) {
            return Ok((m, macros.clone(), symbols.clone()));
        }
        let mut parts: Vec<&str> = full.split('.').collect();
        let name = parts.pop().unwrap_or(full);
        if parts.is_empty() {
            return Err(None);
        }
        let (mut ms, mut ss) = (macros.clone(), symbols.clone());
        for ns in parts {
            let Some(MacroSlot::Namespace(next)) = ms.get(ns) else {
                return Err(None);
            };
            let Some(Value::Namespace(id)) = self.lookup_plain(&ss, ns) else {
                return Err(None);
            };
            let table = self.namespaces[id].clone();
            ms = next;
            ss = table;
        }
        match ms.get(name) {
            Some(MacroSlot::Macro(m)) => Ok((m, ms, ss)),
            _ => Err(None),
        }
    }

    /// A property's value, evaluating it at first use.
    fn lookup_value(&mut self, table: &Rc<Table>, name: &str, at: Origin) -> R<Option<Value>> {
        let Some(holder) = table.holder(name) else {
            return Ok(None);
        };
        self.resolve(&holder, name, at).map(Some)
    }

    fn resolve(&mut self, holder: &Rc<Table>, name: &str, at: Origin) -> R<Value> {
        let slot = holder.vars.borrow().get(name).cloned();
        match slot {
            Some(Slot::Value(v)) => Ok(v),
            Some(Slot::Lazy(raw, written)) => {
                if holder.resolving.borrow().iter().any(|n| n == name) {
                    let mut chain = holder.resolving.borrow().clone();
                    chain.push(name.to_string());
                    return Err(self.err(
                        written,
                        XacroErrorKind::Expression {
                            expression: name.to_string(),
                            message: format!(
                                "a circular property definition: {}",
                                chain.join(" -> ")
                            ),
                        },
                    ));
                }
                holder.resolving.borrow_mut().push(name.to_string());
                let value = self.eval_text(&raw, holder, written);
                holder.resolving.borrow_mut().retain(|n| n != name);
                let value = literal_value(value?);
                holder
                    .vars
                    .borrow_mut()
                    .insert(name.to_string(), Slot::Value(value.clone()));
                Ok(value)
            }
            None => Err(self.err(
                at,
                XacroErrorKind::Expression {
                    expression: name.to_string(),
                    message: "not defined".into(),
                },
            )),
        }
    }

    /// Text with `${…}` and `$(…)` evaluated, as text.
    pub(crate) fn text(&mut self, s: &str, symbols: &Rc<Table>, at: Origin) -> R<String> {
        let text = if s.contains('$') {
            self.eval_text(s, symbols, at)?.to_text()
        } else {
            s.to_string()
        };
        self.text_bytes += text.len();
        if self.text_bytes > MAX_OUTPUT_BYTES {
            return Err(self.err(
                at,
                XacroErrorKind::Limit {
                    message: format!(
                        "the expansion's text passes {} MB: a file built to exhaust memory",
                        MAX_OUTPUT_BYTES >> 20
                    ),
                },
            ));
        }
        Ok(text)
    }

    /// xacro's `eval_text`: a single `${…}` keeps its type; anything else joins into text.
    pub(crate) fn eval_text(&mut self, s: &str, symbols: &Rc<Table>, text_at: Origin) -> R<Value> {
        let mut parts: Vec<Value> = Vec::new();
        let mut rest = s;
        // the line of what is read now: a text keeps its line breaks (an attribute's became
        // spaces, so it stays on its element's line); counted as the text is consumed
        let (mut counted, mut breaks) = (0usize, 0u32);
        let mut at = text_at;
        while !rest.is_empty() {
            let here = s.len() - rest.len();
            breaks += u32::try_from(s[counted..here].matches('\n').count()).unwrap_or(0);
            counted = here;
            at = Origin {
                file: text_at.file,
                line: text_at.line.saturating_add(breaks),
            };
            if rest.starts_with("$$") {
                // `$$…{` or `$$…(`: one `$` less, the rest as written
                let dollars = rest.len() - rest.trim_start_matches('$').len();
                let after = &rest[dollars..];
                if after.starts_with(['{', '(']) {
                    parts.push(Value::str(&rest[1..=dollars]));
                    rest = &after[1..];
                    continue;
                }
                // the reference's lexer has no reading for `$$` before anything else
                return Err(self.err(
                    at,
                    XacroErrorKind::Expression {
                        expression: rest.chars().take(20).collect(),
                        message: "invalid expression: `$$` not before `{` or `(` (write one `$`)"
                            .into(),
                    },
                ));
            }
            if let Some(body) = rest.strip_prefix("${") {
                let Some(end) = body.find('}') else {
                    return Err(self.err(
                        at,
                        XacroErrorKind::Expression {
                            expression: body.to_string(),
                            message: "the `${` has no closing `}`".into(),
                        },
                    ));
                };
                let inner = &body[..end];
                let source = if inner.contains('$') {
                    self.eval_text(inner, symbols, at)?.to_text()
                } else {
                    inner.to_string()
                };
                let value = self.expression(&source, symbols, at)?;
                parts.push(value);
                rest = &body[end + 1..];
            } else if let Some(body) = rest.strip_prefix("$(") {
                let Some(end) = body.find(')') else {
                    return Err(self.err(
                        at,
                        XacroErrorKind::Substitution {
                            text: body.to_string(),
                            message: "the `$(` has no closing `)`".into(),
                        },
                    ));
                };
                let inner = self.eval_text(&body[..end], symbols, at)?.to_text();
                let value = self.substitution(&inner, at)?;
                parts.push(Value::str(&value));
                rest = &body[end + 1..];
            } else {
                // text up to the next `$` (a `$` not starting `${`/`$(` is text too): past the
                // first character, whatever its width
                let first = rest.chars().next().map_or(1, char::len_utf8);
                let end = rest[first..].find('$').map_or(rest.len(), |i| i + first);
                parts.push(Value::str(&rest[..end]));
                rest = &rest[end..];
            }
        }
        Ok(match parts.len() {
            0 => Value::str(""),
            1 => parts.pop().unwrap_or(Value::None),
            _ => {
                let joined: String = parts.iter().map(Value::to_text).collect();
                crate::ops::bounded_text(joined.len())
                    .map_err(|message| self.err(at, XacroErrorKind::Limit { message }))?;
                Value::str(&joined)
            }
        })
    }

    fn expression(&mut self, source: &str, symbols: &Rc<Table>, at: Origin) -> R<Value> {
        let mut scope = ExprScope {
            ex: self,
            symbols: symbols.clone(),
            at,
            failure: None,
        };
        let result = expr::eval(source, &mut scope);
        let failure = scope.failure.take();
        match (result, failure) {
            (Ok(v), _) => Ok(v),
            // an error from inside (a property's own expression): that one, where it is
            (Err(_), Some(inner)) => Err(inner),
            (Err(message), None) => Err(self.err(
                at,
                XacroErrorKind::Expression {
                    expression: source.to_string(),
                    message,
                },
            )),
        }
    }

    /// One `$(…)`, its inside already evaluated.
    fn substitution(&mut self, inner: &str, at: Origin) -> R<String> {
        let fail = |me: &Self, message: String| {
            me.err(
                at,
                XacroErrorKind::Substitution {
                    text: inner.to_string(),
                    message,
                },
            )
        };
        if let Some(code) = inner.strip_prefix("eval ") {
            let mut scope = ArgScope { ex: self };
            return expr::eval(code, &mut scope)
                .map(|v| v.to_text())
                .map_err(|m| fail(self, m));
        }
        let words: Vec<&str> = inner.split_whitespace().collect();
        match words.as_slice() {
            ["arg", name] => self
                .args
                .get(*name)
                .cloned()
                .ok_or_else(|| fail(self, format!("the argument {name:?} is not defined (no <xacro:arg> before this, and no --xacro-arg {name}:=VALUE)"))),
            ["find", package] => match self.io.find_package(package) {
                Ok(p) => Ok(p.display().to_string()),
                Err(searched) => Err(self.err(
                    at,
                    XacroErrorKind::Package {
                        package: (*package).to_string(),
                        searched,
                    },
                )),
            },
            ["dirname"] => {
                let dir = match self.current_file().parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                Ok(dir.canonicalize().unwrap_or(dir).display().to_string())
            }
            ["env", var] => std::env::var(var)
                .map_err(|_| fail(self, format!("the environment variable {var} is not set"))),
            ["optenv", var, default @ ..] => {
                Ok(std::env::var(var).unwrap_or_else(|_| default.join(" ")))
            }
            ["cwd"] => Ok(std::env::current_dir()
                .map(|d| d.display().to_string())
                .unwrap_or_default()),
            [cmd, ..] if matches!(*cmd, "arg" | "find" | "env" | "optenv" | "dirname") => {
                Err(fail(self, format!("wrong number of arguments for {cmd}")))
            }
            _ => Err(fail(
                self,
                "unknown substitution command: dhx's xacro knows arg, find, env, optenv, dirname, cwd and eval".into(),
            )),
        }
    }

    fn xacro_function(&mut self, f: &str, args: &[Value], at: Origin) -> Result<Value, String> {
        let text_arg = |args: &[Value]| -> Result<String, String> {
            match args {
                [Value::Str(s)] => Ok(s.to_string()),
                [other] => Ok(other.to_text()),
                _ => Err(format!("xacro.{f}() takes one argument")),
            }
        };
        match f {
            "arg" => {
                let name = text_arg(args)?;
                self.args
                    .get(&name)
                    .map(|v| Value::str(v))
                    .ok_or_else(|| format!("the argument {name:?} is not defined"))
            }
            "dirname" => Ok(Value::str(
                &self
                    .substitution("dirname", at)
                    .map_err(|e| e.kind.to_string())?,
            )),
            "abs_filename" => {
                let name = text_arg(args)?;
                Ok(Value::str(&self.beside(&name).display().to_string()))
            }
            "load_yaml" => {
                let name = text_arg(args)?;
                let path = self.beside(&name);
                let text = self
                    .io
                    .read(&path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
                crate::yaml::load(&text).map_err(|e| format!("{}: {e}", path.display()))
            }
            "dotify" => match args {
                [d @ Value::Dict(_)] => Ok(d.clone()),
                _ => Err("xacro.dotify() takes a dict".into()),
            },
            "tokenize" => match args {
                [s] => Ok(builtins::tokenize(&s.to_text(), ",; ")),
                [s, sep] => Ok(builtins::tokenize(&s.to_text(), &sep.to_text())),
                _ => Err("xacro.tokenize() takes one or two arguments".into()),
            },
            "message" | "warning" | "error" | "print_location" => {
                let text: Vec<String> = args.iter().map(Value::to_text).collect();
                if f != "message" && f != "print_location" {
                    self.warnings.push(format!(
                        "{}:{}: xacro.{f}: {}",
                        self.files[at.file as usize].display(),
                        at.line,
                        text.join(" ")
                    ));
                }
                Ok(Value::str(""))
            }
            "fatal" => {
                let text: Vec<String> = args.iter().map(Value::to_text).collect();
                Err(format!("xacro.fatal: {}", text.join(" ")))
            }
            other => Err(format!("xacro.{other} is not supported by dhx's xacro")),
        }
    }
}

/// What `${…}` sees: the properties in scope.
struct ExprScope<'a, 'f> {
    ex: &'a mut Expander<'f>,
    symbols: Rc<Table>,
    at: Origin,
    /// An error with its own place (inside a lazily evaluated property), kept whole.
    failure: Option<XacroError>,
}

impl Scope for ExprScope<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, String> {
        let symbols = self.symbols.clone();
        self.lookup_table(&symbols, name)
    }

    fn lookup_in(&mut self, namespace: usize, name: &str) -> Result<Option<Value>, String> {
        let table = self.ex.namespaces[namespace].clone();
        self.lookup_table(&table, name)
    }

    fn xacro_call(&mut self, func: &str, args: &[Value]) -> Result<Value, String> {
        self.ex.xacro_function(func, args, self.at)
    }
}

impl ExprScope<'_, '_> {
    fn lookup_table(&mut self, table: &Rc<Table>, name: &str) -> Result<Option<Value>, String> {
        match self.ex.lookup_value(table, name, self.at) {
            Ok(v) => Ok(v),
            Err(e) => {
                let message = e.to_string();
                self.failure = Some(e);
                Err(message)
            }
        }
    }
}

/// What `$(eval …)` sees: the substitution arguments, read as numbers or booleans where they
/// are (roslaunch's `convert_value(…, 'auto')`), and `arg()`/`dirname()`.
struct ArgScope<'a, 'f> {
    ex: &'a mut Expander<'f>,
}

impl Scope for ArgScope<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, String> {
        match name {
            "arg" => return Ok(Some(Value::Func("xacro.arg"))),
            "dirname" => return Ok(Some(Value::Func("xacro.dirname"))),
            _ => {}
        }
        Ok(self.ex.args.get(name).map(|v| match v.as_str() {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            other => match literal(other) {
                Value::Bool(_) => Value::str(other),
                v => v,
            },
        }))
    }

    fn lookup_in(&mut self, _: usize, name: &str) -> Result<Option<Value>, String> {
        Err(format!("name '{name}' is not defined"))
    }

    fn xacro_call(&mut self, func: &str, args: &[Value]) -> Result<Value, String> {
        match func {
            "arg" => {
                let name = args.first().map(Value::to_text).unwrap_or_default();
                self.lookup(&name)?
                    .ok_or_else(|| format!("the argument {name:?} is not defined"))
            }
            "dirname" => self
                .ex
                .xacro_function("dirname", args, Origin { file: 0, line: 0 }),
            other => Err(format!("{other}() is not available in $(eval)")),
        }
    }
}

/// Python's `str.isidentifier()` and not a keyword.
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let head_ok = chars.next().is_some_and(|c| c.is_alphabetic() || c == '_');
    head_ok
        && chars.all(|c| c.is_alphanumeric() || c == '_')
        && !matches!(
            name,
            "and"
                | "as"
                | "assert"
                | "async"
                | "await"
                | "break"
                | "class"
                | "continue"
                | "def"
                | "del"
                | "elif"
                | "else"
                | "except"
                | "finally"
                | "for"
                | "from"
                | "global"
                | "if"
                | "import"
                | "in"
                | "is"
                | "lambda"
                | "nonlocal"
                | "not"
                | "or"
                | "pass"
                | "raise"
                | "return"
                | "try"
                | "while"
                | "with"
                | "yield"
                | "True"
                | "False"
                | "None"
        )
}

/// `xmlns:*` declarations of an included root or a macro lifted onto the element that
/// receives their content.
fn import_namespaces(out: &mut Element, from: &Element) {
    for (k, v) in &from.attrs {
        if k.starts_with("xmlns:") && k != "xmlns:xacro" && out.attr(k).is_none() {
            out.attrs.push((k.clone(), v.clone()));
        }
    }
}

/// Files matching a pattern whose last component may hold `*`, `?` and `[…]`, sorted.
fn glob(pattern: &Path) -> Vec<PathBuf> {
    let (Some(dir), Some(name)) = (pattern.parent(), pattern.file_name()) else {
        return Vec::new();
    };
    // a file name alone: the working folder
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let name = name.to_string_lossy();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| wildcard(&name, &e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    found.sort();
    found
}

fn wildcard(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    fn go(p: &[char], n: &[char]) -> bool {
        match p.first() {
            None => n.is_empty(),
            Some('*') => (0..=n.len()).any(|k| go(&p[1..], &n[k..])),
            Some('?') => !n.is_empty() && go(&p[1..], &n[1..]),
            Some('[') => match p.iter().position(|c| *c == ']') {
                Some(close) if !n.is_empty() => {
                    p[1..close].contains(&n[0]) && go(&p[close + 1..], &n[1..])
                }
                _ => false,
            },
            Some(c) => n.first() == Some(c) && go(&p[1..], &n[1..]),
        }
    }
    go(&p, &n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::NoFiles;

    /// Text between and after `$`s is copied whole, whatever its characters (a fuzzed file
    /// with `$` before a two-byte character once cut it inside the character).
    #[test]
    fn text_around_dollars_keeps_every_character() {
        let mut ex = Expander::new(PathBuf::from("t.xacro"), HashMap::new(), &NoFiles);
        let table = Table::new(None, false);
        let at = Origin { file: 0, line: 1 };
        for (text, want) in [
            ("$܈x", "$܈x"),
            ("a$é$", "a$é$"),
            ("ü$€${1}ß", "ü$€1ß"),
            ("$", "$"),
            ("$$${1}", "$${1}"),
        ] {
            let got = ex.eval_text(text, &table, at).unwrap().to_text();
            assert_eq!(got, want, "{text:?}");
        }
        // `$$` before anything but `{` or `(` is no expression, as in the reference
        assert!(ex.eval_text("a$$b", &table, at).is_err());
    }
}
