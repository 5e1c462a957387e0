//! MJCF `<default>` classes: each class holds attribute values per element kind (`joint`,
//! `geom`, `mesh`, …) and inherits what it does not set from the class it is nested in, up to
//! `main`, the unnamed top class.

use std::collections::HashMap;

/// The name of the top default class.
pub(crate) const MAIN: &str = "main";

#[derive(Debug, Default)]
struct Class {
    parent: Option<String>,
    /// element kind → attribute → value
    values: HashMap<String, HashMap<String, String>>,
}

/// Every default class of a model.
#[derive(Debug, Default)]
pub(crate) struct Defaults {
    classes: HashMap<String, Class>,
}

impl Defaults {
    /// Declares `class` nested in `parent` (`None` for `main`); `false` if it exists already.
    pub fn declare(&mut self, class: &str, parent: Option<&str>) -> bool {
        if self.classes.contains_key(class) {
            return false;
        }
        self.classes.insert(
            class.to_string(),
            Class {
                parent: parent.map(str::to_string),
                values: HashMap::new(),
            },
        );
        true
    }

    /// Sets what `class` gives attribute `attribute` of element kind `kind`.
    pub fn set(&mut self, class: &str, kind: &str, attribute: &str, value: &str) {
        if let Some(c) = self.classes.get_mut(class) {
            c.values
                .entry(kind.to_string())
                .or_default()
                .insert(attribute.to_string(), value.to_string());
        }
    }

    /// Whether `class` is declared.
    pub fn has(&self, class: &str) -> bool {
        self.classes.contains_key(class)
    }

    /// The value `class` (or the classes it is nested in) gives `attribute` of `kind`.
    pub fn get(&self, class: &str, kind: &str, attribute: &str) -> Option<&str> {
        let mut at = self.classes.get(class);
        // classes nest as a tree (a class is declared once, inside one parent): the walk up
        // ends, but a bound keeps a bug from spinning
        for _ in 0..=self.classes.len() {
            let c = at?;
            if let Some(v) = c.values.get(kind).and_then(|m| m.get(attribute)) {
                return Some(v);
            }
            at = c.parent.as_deref().and_then(|p| self.classes.get(p));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_inherit_from_the_class_they_are_nested_in() {
        let mut d = Defaults::default();
        assert!(d.declare(MAIN, None));
        assert!(d.declare("arm", Some(MAIN)));
        assert!(d.declare("wrist", Some("arm")));
        assert!(!d.declare("arm", Some(MAIN)));
        d.set(MAIN, "joint", "axis", "0 1 0");
        d.set("arm", "joint", "range", "-1 1");
        d.set("wrist", "joint", "axis", "1 0 0");
        assert_eq!(d.get("wrist", "joint", "axis"), Some("1 0 0"));
        assert_eq!(d.get("wrist", "joint", "range"), Some("-1 1"));
        assert_eq!(d.get("arm", "joint", "axis"), Some("0 1 0"));
        assert_eq!(d.get(MAIN, "joint", "range"), None);
        assert_eq!(d.get("arm", "geom", "axis"), None);
        assert_eq!(d.get("nope", "joint", "axis"), None);
    }
}
