//! Ctrl-C (and SIGTERM, SIGHUP) while dhx writes: the temporary files and folders it holds
//! (an output not yet renamed into place, standard input's staged copy, `batch`'s
//! expectations being updated, all held through `dhx_pipeline::hold_temporary`) are removed
//! before it exits with 130, so an interrupted write leaves the old file or none, never a
//! stray temporary.

pub use dhx_pipeline::HeldTemporary as Held;
use std::io::Write as _;

/// `path` held until the guard drops, the handler installed first (once: a run that writes
/// no temporary spends no thread on it).
pub fn hold(path: &std::path::Path) -> Held {
    install();
    dhx_pipeline::hold_temporary(path)
}

/// The exit code of an interrupted run (128 + SIGINT, the shells' habit).
const INTERRUPTED: i32 = 130;

/// Installs the handler, once; a platform that refuses one leaves the default (no cleanup).
pub fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(on_signal);
    });
}

/// Removes what is held and exits. No new temporary is held from here on (the registry
/// stays locked until the exit), and a write already under way may create its file after the
/// first sweep: a second sweep after it catches that. The report is written without a panic
/// if standard error is gone (a closed terminal is why SIGHUP came).
fn on_signal() {
    let held = dhx_pipeline::close_temporaries();
    let sweep = || {
        for p in &held {
            if p.is_dir() {
                let _ = std::fs::remove_dir_all(p);
            } else {
                let _ = std::fs::remove_file(p);
            }
        }
    };
    sweep();
    std::thread::sleep(std::time::Duration::from_millis(50));
    sweep();
    let _ = writeln!(
        std::io::stderr(),
        "dhx: interrupted ({} temporary files removed)",
        held.len()
    );
    std::process::exit(INTERRUPTED);
}
