//! `dhx`: exact Denavit–Hartenberg parameters from joint axes.
//!
//! The binary is glue: it parses arguments, calls the libraries and prints. Exit codes:
//! 0 success, 1 an unexpected failure (e.g. the output cannot be written), 2 bad arguments,
//! 3 bad input (the file names the element), 4 the table failed its own verification,
//! 5 a batch in which some robot failed or differs from its expectation.

/// A warning on standard error, unless `--quiet`: `warn!("joint {}: …", name)`.
#[macro_export]
macro_rules! warn {
    ($($t:tt)*) => {
        $crate::output::warn(&format!($($t)*))
    };
}

mod args;
mod axes_cmd;
mod batch_cmd;
mod chains_cmd;
mod check_cmd;
mod extract_cmd;
mod interrupt;
mod output;
mod stdin;
mod xacro_cmd;

use clap::Parser;
use std::process::ExitCode;

/// A failure with the exit code it maps to.
pub struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl Failure {
    /// Bad input: exit code 3.
    pub fn input(error: anyhow::Error) -> Self {
        Self { code: 3, error }
    }
    /// Verification failed: exit code 4.
    pub fn verification(error: anyhow::Error) -> Self {
        Self { code: 4, error }
    }
    /// Options that cannot go together: exit code 2, as clap's own usage errors.
    pub fn usage(error: anyhow::Error) -> Self {
        Self { code: 2, error }
    }
    /// A batch in which some robot failed or differs: exit code 5.
    pub fn batch(error: anyhow::Error) -> Self {
        Self { code: 5, error }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(error: anyhow::Error) -> Self {
        Self { code: 1, error }
    }
}

/// Exit code of a panic: a bug in dhx, or in a dependency on input dhx did not guard
/// (sysexits' EX_SOFTWARE), told apart from every kind of bad input.
const INTERNAL_ERROR: u8 = 70;

/// glibc's malloc gives a worker thread's heap back to the system whenever its top is
/// free and takes it again on the next robot: a 1,000-URDF batch made 1,820 `mprotect`
/// calls, 7% of its system time. A 16 MB pad and a 64 MB trim threshold keep the heap
/// (16 calls). mimalloc did the same, but its arena reservation cost 1 ms at every start
/// (docs/PERFORMANCE.md). Setting those turns off glibc's sliding mmap threshold, which
/// would leave every block over 128 KB to its own `mmap`, faulted in afresh each time: a
/// million triangles searched for edges and surface patches (a mesh's normals, weld and
/// patches, one after another) took 54,465 page faults, 35,931 with the threshold at 2 MB.
/// Not higher: at 4 MB a 10 M-row traces file's blocks stay in the heap once freed, and its
/// peak grew from 2.0 to 2.3 times the file.
fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets glibc's malloc parameters; it is called before any thread
    // is started
    unsafe {
        libc::mallopt(libc::M_TOP_PAD, 16 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 64 << 20);
        libc::mallopt(libc::M_MMAP_THRESHOLD, 2 << 20);
    }
}

fn main() -> ExitCode {
    tune_allocator();
    let cli = args::Cli::parse();
    output::set_color(cli.color);
    // the boundary: a panic anywhere below (worker threads included, which rayon hands back
    // here) is reported as an internal error with its place, and dhx exits with its own code
    // instead of aborting; temporary output files are removed as the stack unwinds
    std::panic::set_hook(Box::new(|info| {
        eprintln!(
            "dhx: internal error (please report it, with the input, at the project's issue tracker): {info}"
        );
    }));
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(f)) => {
            if !output::is_broken_pipe(&f.error) {
                // library errors already say their causes; printing the chain too would repeat them
                output::error(&f.error.to_string());
            }
            ExitCode::from(f.code)
        }
        Err(_) => ExitCode::from(INTERNAL_ERROR),
    }
}

fn run(cli: args::Cli) -> Result<(), Failure> {
    // the one way to reach the panic boundary from outside, for its test: no input of dhx's
    // is known to panic (each found is guarded and kept as a fuzz regression)
    if std::env::var_os("DHX_TEST_INTERNAL_PANIC").is_some() {
        panic!("DHX_TEST_INTERNAL_PANIC is set");
    }
    let kind = cli.input_kind;
    output::set_quiet(cli.quiet);
    let mut limits = dhx_mesh::Limits::default();
    for &(kind, n) in &cli.limit {
        match kind {
            args::LimitKind::Instances => limits.node_instances = n,
            args::LimitKind::Vertices => limits.placed_vertices = n,
        }
    }
    dhx_mesh::set_limits(limits);
    // input `-`: standard input, staged as a file of its kind (kept while the command runs)
    let stage = |input: &mut std::path::PathBuf| -> Result<Option<stdin::Staged>, Failure> {
        let staged = stdin::stage(input, kind)?;
        if let Some(s) = &staged {
            input.clone_from(&s.path);
        }
        Ok(staged)
    };
    match cli.command {
        args::Command::Extract(mut a) => {
            let _staged = stage(&mut a.input)?;
            extract_cmd::run(&a)
        }
        args::Command::Chains(mut a) => {
            let _staged = stage(&mut a.input)?;
            chains_cmd::run(&a)
        }
        args::Command::Axes(mut a) => {
            let _staged = stage(&mut a.input)?;
            axes_cmd::run(&a)
        }
        args::Command::Batch(a) => batch_cmd::run(&a),
        args::Command::Check(mut a) => {
            let _staged = stage(&mut a.input)?;
            check_cmd::run(&a)
        }
        args::Command::Xacro(mut a) => {
            let _staged = stage(&mut a.input)?;
            xacro_cmd::run(&a)
        }
        args::Command::Completions(a) => {
            let mut command = <args::Cli as clap::CommandFactory>::command();
            let mut out = Vec::new();
            clap_complete::generate(a.shell, &mut command, "dhx", &mut out);
            output::print(&String::from_utf8_lossy(&out)).map_err(Failure::from)
        }
        args::Command::Man => {
            let command = <args::Cli as clap::CommandFactory>::command();
            let mut out = Vec::new();
            clap_mangen::Man::new(command)
                .render(&mut out)
                .map_err(|e| Failure::from(anyhow::anyhow!(e)))?;
            output::print(&String::from_utf8_lossy(&out)).map_err(Failure::from)
        }
    }
}
