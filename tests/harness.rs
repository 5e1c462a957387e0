//! Running the `dhx` binary and reading what it writes.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// The repository root (assets are found from here).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `dhx` with the repository root as working directory.
pub fn dhx() -> Command {
    let mut c = Command::cargo_bin("dhx").expect("the dhx binary is built");
    c.current_dir(root());
    c
}

/// What one run gave.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `dhx` with `args`.
pub fn run(args: &[&str]) -> Run {
    let out = dhx().args(args).output().expect("dhx runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Writes `text` into a fresh temporary folder as `name`; returns the folder and the path.
pub fn temp_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("write the fixture");
    (dir, path)
}

/// Seeded joint positions in [−π, π).
pub fn joint_samples(n: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed;
    (0..count)
        .map(|_| {
            (0..n)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let u = (s >> 11) as f64 / (1u64 << 53) as f64;
                    std::f64::consts::PI * (2.0 * u - 1.0)
                })
                .collect()
        })
        .collect()
}

/// A twist compared up to the sense of the axes: `alpha` folded into [0, π/2].
pub fn fold_twist(a: f64) -> f64 {
    let a = a.rem_euclid(std::f64::consts::PI);
    a.min(std::f64::consts::PI - a)
}

/// How far a found axis (direction, point) is from a true one: the angle between the lines
/// (rad, either sense) and the distance of the found point from the true line.
pub fn axis_error(
    e: nalgebra::Vector3<f64>,
    p: nalgebra::Vector3<f64>,
    truth_e: nalgebra::Vector3<f64>,
    truth_p: nalgebra::Vector3<f64>,
) -> (f64, f64) {
    let (e, te) = (e.normalize(), truth_e.normalize());
    let off = p - truth_p;
    (
        e.cross(&te).norm().atan2(e.dot(&te).abs()),
        (off - te * off.dot(&te)).norm(),
    )
}

/// Makes a FIFO at `path` (a hostile input: opening it blocks, reading it never ends).
#[cfg(unix)]
pub fn mkfifo(path: &Path) {
    let made = std::process::Command::new("mkfifo").arg(path).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo {}", path.display());
}

/// Whether `path` itself is a symbolic link (not followed).
pub fn is_symlink(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
}
