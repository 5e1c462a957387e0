//! `dhx-batch.toml`: which chain each robot of a batch folder is, so that a batch of mixed
//! robots runs without an expectation written by hand for each ambiguous one (`docs/ci.md`).
//!
//! ```toml
//! tip = "tool0"                      # every robot, unless an entry below matches
//!
//! [[robots]]
//! match = "baxter_description/**"    # a glob over the robot's id (its path in the folder)
//! base = "torso"
//! tip = "right_hand_link"
//! ```

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The file's name, at the root of a searched folder.
pub const CONFIG_FILE: &str = "dhx-batch.toml";

/// Why a batch configuration could not be used.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum BatchError {
    /// `dhx-batch.toml` is unreadable, not TOML, or has a key dhx does not know.
    #[error("{file}: {why}")]
    Config {
        /// The file.
        file: String,
        /// What is wrong (the TOML reader's message names the line and key).
        why: String,
    },
}

/// A batch folder's `dhx-batch.toml`; any other key is an error, so that a typo is not
/// silently ignored.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchConfig {
    /// The base link of every robot no entry matches.
    #[serde(default)]
    pub base: Option<String>,
    /// The tip link of every robot no entry matches.
    #[serde(default)]
    pub tip: Option<String>,
    /// Per group of robots, their chain; the first entry that matches a robot is its.
    #[serde(default)]
    pub robots: Vec<RobotRule>,
}

/// One `[[robots]]` entry.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotRule {
    /// A glob over robot ids: `*` is any run of characters but `/`, `**` any run at all,
    /// `?` one character.
    #[serde(rename = "match")]
    pub pattern: String,
    /// The base link.
    #[serde(default)]
    pub base: Option<String>,
    /// The tip link.
    #[serde(default)]
    pub tip: Option<String>,
}

/// The chain a robot was extracted with and what chose it, as the report shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainUsed {
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
    /// `option` (`--base`/`--tip`), `dhx-batch.toml` or `dhx-batch.toml robots[i]`,
    /// `expectation` (the expected table's chain), or `default` (dhx's rule); where the two
    /// ends came from different places, `base: …, tip: …`.
    pub from: String,
}

/// A chain asked for, end by end: each end a link and what gave it (as
/// [`ChainUsed::from`]), or left to the next source.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChainPick {
    /// The base link and its source, if given.
    pub base: Option<(String, String)>,
    /// The tip link and its source, if given.
    pub tip: Option<(String, String)>,
}

impl ChainPick {
    /// Each end from `self`, else from `other`.
    pub fn or(self, other: ChainPick) -> ChainPick {
        ChainPick {
            base: self.base.or(other.base),
            tip: self.tip.or(other.tip),
        }
    }

    /// What gave the ends, for the report: one source, or each end's.
    pub fn from(&self) -> String {
        let of = |e: &Option<(String, String)>| {
            e.as_ref().map_or("default".to_string(), |(_, f)| f.clone())
        };
        let (b, t) = (of(&self.base), of(&self.tip));
        if b == t {
            b
        } else {
            format!("base: {b}, tip: {t}")
        }
    }
}

impl BatchConfig {
    /// Reads `dir/dhx-batch.toml`, if there is one.
    ///
    /// # Errors
    /// [`BatchError::Config`] naming the file.
    pub fn load(dir: &Path) -> Result<Option<BatchConfig>, BatchError> {
        let path: PathBuf = dir.join(CONFIG_FILE);
        if !path.is_file() {
            return Ok(None);
        }
        let bad = |why: String| BatchError::Config {
            file: path.display().to_string(),
            why,
        };
        let text = dhx_read::read_text(&path).map_err(|e| bad(e.to_string()))?;
        let config: BatchConfig = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
        if let Some(i) = config.robots.iter().position(|r| r.pattern.is_empty()) {
            return Err(bad(format!("robots[{i}]: `match` is empty")));
        }
        Ok(Some(config))
    }

    /// The chain the file gives the robot `id`, end by end: the first matching entry that
    /// gives that end, else the top-level key.
    ///
    /// ```
    /// let config: dhx_batch::BatchConfig = toml::from_str(r#"
    ///     tip = "tool0"
    ///     [[robots]]
    ///     match = "panda/**"
    ///     tip = "panda_hand"
    /// "#).unwrap();
    /// let tip = |id| config.chain_for(id).tip.map(|t| t.0);
    /// assert_eq!(tip("panda/urdf/panda.urdf").as_deref(), Some("panda_hand"));
    /// assert_eq!(tip("ur5.urdf").as_deref(), Some("tool0"));
    /// ```
    pub fn chain_for(&self, id: &str) -> ChainPick {
        let end = |get: fn(&RobotRule) -> &Option<String>, top: &Option<String>| {
            self.robots
                .iter()
                .enumerate()
                .filter(|(_, r)| glob_match(&r.pattern, id))
                .find_map(|(i, r)| {
                    get(r)
                        .clone()
                        .map(|l| (l, format!("{CONFIG_FILE} robots[{i}]")))
                })
                .or_else(|| top.clone().map(|l| (l, CONFIG_FILE.to_string())))
        };
        ChainPick {
            base: end(|r| &r.base, &self.base),
            tip: end(|r| &r.tip, &self.tip),
        }
    }
}

impl BatchConfig {
    /// The entries that match none of `ids` (a typo in a glob, a robot renamed): each is a
    /// warning, not silence.
    pub fn unmatched<'a>(&self, ids: impl Iterator<Item = &'a str> + Clone) -> Vec<usize> {
        (0..self.robots.len())
            .filter(|&i| {
                !ids.clone()
                    .any(|id| glob_match(&self.robots[i].pattern, id))
            })
            .collect()
    }
}

/// The `dhx-batch.toml` files below `root` but not at it, on the way to the robots found
/// (they are not read: only a searched folder's own is).
pub fn stray_configs<'a>(root: &Path, robots: impl Iterator<Item = &'a Path>) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = Vec::new();
    for path in robots {
        let mut dir = path.parent();
        while let Some(d) = dir {
            if d == root || !d.starts_with(root) {
                break;
            }
            let file = d.join(CONFIG_FILE);
            if file.is_file() && !out.contains(&file) {
                out.push(file);
            }
            dir = d.parent();
        }
    }
    out.sort();
    out
}

/// Whether `text` matches the glob `pattern` (`*` within a path segment, `**` across
/// segments, `**/` also none, `?` one character but `/`). Memoised: quadratic at worst.
pub fn glob_match(pattern: &str, text: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let t: Vec<char> = text.chars().collect();
    let mut memo = vec![None; (p.len() + 1) * (t.len() + 1)];
    glob_at(&p, &t, 0, 0, &mut memo)
}

fn glob_at(p: &[char], t: &[char], i: usize, j: usize, memo: &mut [Option<bool>]) -> bool {
    let key = i * (t.len() + 1) + j;
    if let Some(v) = memo[key] {
        return v;
    }
    let v = match p.get(i) {
        None => j == t.len(),
        Some('*') if p.get(i + 1) == Some(&'*') => {
            let rest = i + 2;
            (p.get(rest) == Some(&'/') && glob_at(p, t, rest + 1, j, memo))
                || (j..=t.len()).any(|k| glob_at(p, t, rest, k, memo))
        }
        Some('*') => {
            let end = t[j..]
                .iter()
                .position(|&c| c == '/')
                .map_or(t.len(), |k| j + k);
            (j..=end).any(|k| glob_at(p, t, i + 1, k, memo))
        }
        Some('?') => j < t.len() && t[j] != '/' && glob_at(p, t, i + 1, j + 1, memo),
        Some(&c) => j < t.len() && t[j] == c && glob_at(p, t, i + 1, j + 1, memo),
    };
    memo[key] = Some(v);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_match_as_documented() {
        for (p, t, want) in [
            ("*.urdf", "ur5.urdf", true),
            ("*.urdf", "ur/ur5.urdf", false),
            ("**/*.urdf", "ur/urdf/ur5.urdf", true),
            ("**/*.urdf", "ur5.urdf", true),
            (
                "ur_description/**",
                "ur_description/urdf/ur5_robot.urdf",
                true,
            ),
            ("ur_description/**", "ur_other/x.urdf", false),
            ("ur?_robot.urdf", "ur5_robot.urdf", true),
            ("ur?_robot.urdf", "ur10_robot.urdf", false),
            ("a/**/b.urdf", "a/b.urdf", true),
            ("a/**/b.urdf", "a/x/y/b.urdf", true),
            ("a/**/b.urdf", "ab.urdf", false),
            ("exact.urdf", "exact.urdf", true),
            ("exact.urdf", "exact.urdfx", false),
        ] {
            assert_eq!(glob_match(p, t), want, "{p} ~ {t}");
        }
    }

    #[test]
    fn unknown_keys_are_errors_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(CONFIG_FILE), "tipp = \"tool0\"\n").unwrap();
        let e = BatchConfig::load(dir.path()).unwrap_err().to_string();
        assert!(e.contains(CONFIG_FILE) && e.contains("tipp"), "{e}");
        assert_eq!(BatchConfig::load(&dir.path().join("none")).unwrap(), None);
    }
}
