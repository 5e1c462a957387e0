//! The temporary files and folders a run holds at a moment (an output before its rename,
//! standard input's staged copy, an expectation being updated): what an interrupt handler
//! removes so that an interrupted write leaves no temporary behind. One registry for the
//! binary and the batch runner, which both write through temporaries.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// `path` held until the guard drops (the temporary renamed or removed).
///
/// ```
/// let t = std::env::temp_dir().join("dhx-doc-held.tmp");
/// let held = dhx_pipeline::hold_temporary(&t);
/// assert!(dhx_pipeline::pending_temporaries().contains(&t));
/// drop(held);
/// assert!(!dhx_pipeline::pending_temporaries().contains(&t));
/// ```
pub fn hold_temporary(path: &Path) -> HeldTemporary {
    if let Ok(mut p) = PENDING.lock() {
        p.push(path.to_path_buf());
    }
    HeldTemporary(path.to_path_buf())
}

/// The temporaries held now.
pub fn pending_temporaries() -> Vec<PathBuf> {
    PENDING.lock().map(|p| p.clone()).unwrap_or_default()
}

/// The temporaries held now, after which no other can be held: a thread that tries waits
/// until the process ends (for an interrupt handler that removes these, then exits).
pub fn close_temporaries() -> Vec<PathBuf> {
    match PENDING.lock() {
        Ok(guard) => {
            let held = guard.clone();
            // never unlocked: hold_temporary blocks from here on
            std::mem::forget(guard);
            held
        }
        Err(_) => Vec::new(),
    }
}

/// A temporary held: dropping it lets go.
#[derive(Debug)]
pub struct HeldTemporary(PathBuf);

impl Drop for HeldTemporary {
    fn drop(&mut self) {
        if let Ok(mut p) = PENDING.lock()
            && let Some(i) = p.iter().position(|q| *q == self.0)
        {
            p.swap_remove(i);
        }
    }
}
