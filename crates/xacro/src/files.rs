//! Where an expansion may read: the model's own folder (its package: the nearest folder
//! above it with a `package.xml`, else the file's folder), the packages `$(find …)` names, and
//! the folders given. Nothing else is opened, whatever an include or `load_yaml` asks for.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// How an expansion reads files and finds packages. [`Disk`] is the confined file system;
/// tests and fuzzing give their own.
pub trait Files: Sync {
    /// The text of `path` (absolute, as the expansion built it).
    ///
    /// # Errors
    /// Why it cannot be read, outside the allowed folders included.
    fn read(&self, path: &Path) -> io::Result<String>;
    /// The folder of package `name`.
    ///
    /// # Errors
    /// Where it was looked for, as a sentence for the message.
    fn find_package(&self, name: &str) -> Result<PathBuf, String>;
}

/// Files for a text that includes nothing: every read is refused and no package is found,
/// without touching the disk (tests, fuzzing, text held in memory).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoFiles;

impl Files for NoFiles {
    fn read(&self, path: &Path) -> io::Result<String> {
        Err(io::Error::new(
            io::ErrorKind::NotFound,
            format!("{}: this expansion reads no files", path.display()),
        ))
    }

    fn find_package(&self, name: &str) -> Result<PathBuf, String> {
        Err(format!("this expansion finds no packages ({name})"))
    }
}

/// The largest file an include or `load_yaml` reads: far beyond any robot description.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// The file system, confined to the model's folder, the given package folders and the
/// packages found.
#[derive(Debug)]
pub struct Disk {
    model_root: PathBuf,
    /// Folders searched for packages: named `name`, holding a folder `name`, or holding a
    /// `package.xml` whose `<name>` is `name` a few levels down.
    search: Vec<PathBuf>,
    /// Packages named explicitly (`NAME=DIR`).
    named: Vec<(String, PathBuf)>,
    allowed: Mutex<Vec<PathBuf>>,
}

impl Disk {
    /// Reads for the xacro file `file`, with the package search path `package_path`
    /// (entries `NAME=DIR` name a package's folder outright).
    pub fn new(file: &Path, package_path: &[PathBuf]) -> Self {
        let dir = file
            .parent()
            .map(Path::to_path_buf)
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or_else(|| PathBuf::from("."));
        let dir = dir.canonicalize().unwrap_or(dir);
        let model_root = dir
            .ancestors()
            .find(|a| a.join("package.xml").is_file())
            .unwrap_or(&dir)
            .to_path_buf();
        let mut search = Vec::new();
        let mut named = Vec::new();
        for entry in package_path {
            let text = entry.to_string_lossy();
            match text.split_once('=') {
                Some((name, folder)) if !name.is_empty() && !name.contains(['/', '\\']) => {
                    let folder = PathBuf::from(folder);
                    named.push((name.to_string(), folder.canonicalize().unwrap_or(folder)));
                }
                _ => search.push(entry.canonicalize().unwrap_or_else(|_| entry.clone())),
            }
        }
        let mut allowed = vec![model_root.clone()];
        allowed.extend(search.iter().cloned());
        allowed.extend(named.iter().map(|(_, f)| f.clone()));
        Self {
            model_root,
            search,
            named,
            allowed: Mutex::new(allowed),
        }
    }

    fn allow(&self, folder: &Path) {
        let mut allowed = self
            .allowed
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if !allowed.iter().any(|a| a == folder) {
            allowed.push(folder.to_path_buf());
        }
    }
}

impl Files for Disk {
    fn read(&self, path: &Path) -> io::Result<String> {
        let real = path.canonicalize()?;
        let inside = self
            .allowed
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .iter()
            .any(|a| real.starts_with(a));
        if !inside {
            return Err(io::Error::new(
                io::ErrorKind::PermissionDenied,
                format!(
                    "it is outside the model's folder ({}) and the package folders: dhx reads only those (add its folder with --package-path)",
                    self.model_root.display()
                ),
            ));
        }
        let meta = std::fs::metadata(&real)?;
        if !meta.is_file() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "not a regular file (a folder, device, FIFO or socket)",
            ));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "{} bytes, more than the {MAX_FILE_BYTES} a description file may have",
                    meta.len()
                ),
            ));
        }
        std::fs::read_to_string(&real)
    }

    fn find_package(&self, name: &str) -> Result<PathBuf, String> {
        if let Some((_, folder)) = self.named.iter().find(|(n, _)| n == name) {
            return Ok(folder.clone());
        }
        // the model's own package, by its package.xml or its folder's name
        if package_name(&self.model_root).as_deref() == Some(name)
            || self.model_root.file_name().is_some_and(|n| n == name)
        {
            return Ok(self.model_root.clone());
        }
        for root in &self.search {
            let candidates = [
                root.file_name()
                    .is_some_and(|n| n == name)
                    .then(|| root.clone()),
                Some(root.join(name)),
            ];
            for c in candidates.into_iter().flatten() {
                if c.is_dir() {
                    let c = c.canonicalize().unwrap_or(c);
                    self.allow(&c);
                    return Ok(c);
                }
            }
            if let Some(found) = crawl(root, name, 4) {
                self.allow(&found);
                return Ok(found);
            }
        }
        let searched: Vec<String> = self
            .search
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        Err(if searched.is_empty() {
            format!(
                "it is not the model's package ({}) and no package folders were given: add the folder holding it with --package-path DIR (or name it: --package-path {name}=DIR)",
                self.model_root.display()
            )
        } else {
            format!(
                "not in the model's package nor under {} (by folder name or package.xml): add its folder with --package-path DIR or {name}=DIR",
                searched.join(", ")
            )
        })
    }
}

/// The `<name>` of the `package.xml` in `folder`.
fn package_name(folder: &Path) -> Option<String> {
    let text = std::fs::read_to_string(folder.join("package.xml")).ok()?;
    let start = text.find("<name>")? + "<name>".len();
    let end = text[start..].find("</name>")? + start;
    Some(text[start..end].trim().to_string())
}

/// A folder at most `depth` levels under `root` whose package.xml names `name` (ROS's
/// package crawl, bounded).
fn crawl(root: &Path, name: &str, depth: usize) -> Option<PathBuf> {
    let mut level = vec![root.to_path_buf()];
    let mut visited = 0usize;
    for _ in 0..=depth {
        let mut next = Vec::new();
        for dir in level {
            if package_name(&dir).as_deref() == Some(name) {
                return Some(dir.canonicalize().unwrap_or(dir));
            }
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for e in entries.flatten() {
                visited += 1;
                if visited > 20_000 {
                    return None;
                }
                let hidden = e.file_name().to_string_lossy().starts_with('.');
                if !hidden && e.file_type().is_ok_and(|t| t.is_dir()) {
                    next.push(e.path());
                }
            }
        }
        level = next;
    }
    None
}
