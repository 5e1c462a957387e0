//! `dhx batch`: many robots, compared with their expectations, reported for CI.

use crate::Failure;
use crate::args::BatchArgs;
use crate::extract_cmd::config;
use crate::output;
use anyhow::anyhow;
use dhx_batch::{BatchOptions, BatchReport, RobotResult, Status, Tolerances};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

fn status_word(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Representation => "REPRESENTATION",
        Status::Differs => "DIFFERS",
        Status::Missing => "MISSING",
        Status::Updated => "updated",
        Status::Error => "ERROR",
        Status::Unverified => "UNVERIFIED",
    }
}

/// One robot on one line, for logs: its verdict, id, time and why (the message's lines
/// joined).
fn log_line(r: &RobotResult) -> String {
    let mut s = verdict(r);
    if !r.message.is_empty() {
        let why: Vec<&str> = r
            .message
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        s += &format!(": {}", why.join("; "));
    }
    s
}

/// Why a batch failed, by verdict (only the verdicts that occurred), and what to do about
/// missing expectations.
fn failure_summary(s: &dhx_batch::Summary) -> String {
    let failing = s.differs + s.representation + s.error + s.unverified + s.missing;
    let parts: Vec<String> = [
        (s.differs, "differ"),
        (s.representation, "differ in representation only"),
        (s.error, "errors"),
        (s.unverified, "failed their verification"),
        (
            s.missing,
            "only missing an expectation (--update-expect writes them)",
        ),
    ]
    .iter()
    .filter(|(n, _)| *n > 0)
    .map(|(n, what)| format!("{n} {what}"))
    .collect();
    format!(
        "{failing} of {} robots did not pass: {}",
        s.total,
        parts.join(", ")
    )
}

/// A robot's verdict, id and time.
fn verdict(r: &RobotResult) -> String {
    let color = match r.status {
        Status::Pass | Status::Updated => anstyle::AnsiColor::Green,
        Status::Missing | Status::Representation => anstyle::AnsiColor::Yellow,
        _ => anstyle::AnsiColor::Red,
    };
    let s = output::style(color);
    format!(
        "{s}{:<14}{s:#} {} ({:.1} ms)",
        status_word(r.status),
        shown_id(&r.id),
        r.milliseconds
    )
}

/// A robot's id as a log line shows it: one with a control character (a file named with a
/// line break or a terminal escape) quoted and escaped, so it can neither break the line nor
/// drive the terminal.
fn shown_id(id: &str) -> std::borrow::Cow<'_, str> {
    if id.chars().any(char::is_control) {
        format!("{id:?}").into()
    } else {
        id.into()
    }
}

/// A robot on a terminal: the verdict, and why on the lines below.
fn line(r: &RobotResult) -> String {
    let mut s = verdict(r);
    if !r.message.is_empty() {
        s += &format!("\n               {}", r.message);
    }
    s
}

pub fn run(a: &BatchArgs) -> Result<(), Failure> {
    let start = Instant::now();
    let mut robots = dhx_batch::discover(&a.paths);
    if robots.is_empty() {
        return Err(Failure::input(anyhow!(
            "no robots found under {} (URDF, named xacro, MJCF, traces CSV, axes JSON, glTF files and CAD part folders)",
            a.paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    if let Some(w) = robots.windows(2).find(|w| w[0].id == w[1].id) {
        return Err(Failure::input(anyhow!(
            "{} and {} would share the id {:?} (and one expected file): search them in separate calls",
            w[0].path.display(),
            w[1].path.display(),
            w[0].id
        )));
    }
    // an empty shard (more shards than robots) passes: it has nothing to check
    if let Some((i, n)) = a.shard {
        robots = robots
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % n == i - 1)
            .map(|(_, r)| r)
            .collect();
    }
    // each searched folder's dhx-batch.toml
    let mut configs = Vec::new();
    for p in a.paths.iter().filter(|p| p.is_dir()) {
        if let Some(c) = dhx_batch::BatchConfig::load(p).map_err(|e| Failure::input(anyhow!(e)))? {
            configs.push((p.clone(), c));
        }
    }
    // what the files say that nothing uses is a warning, not silence (a shard sees only
    // some of the robots an entry is for)
    for (root, c) in configs.iter().filter(|_| a.shard.is_none()) {
        let under: Vec<&dhx_batch::Found> =
            robots.iter().filter(|r| r.path.starts_with(root)).collect();
        for i in c.unmatched(under.iter().map(|r| r.id.as_str())) {
            crate::warn!(
                "{}: robots[{i}] (match = {:?}) matches no robot",
                root.join(dhx_batch::CONFIG_FILE).display(),
                c.robots[i].pattern
            );
        }
    }
    for root in a.paths.iter().filter(|p| p.is_dir()) {
        for stray in dhx_batch::stray_configs(root, robots.iter().map(|r| r.path.as_path())) {
            crate::warn!(
                "{} is not read: only the {} at the top of a searched folder ({}) is",
                stray.display(),
                dhx_batch::CONFIG_FILE,
                root.display()
            );
        }
    }
    if a.update_expect {
        // the expectations are written through temporaries, which an interrupt removes
        crate::interrupt::install();
    }
    let opts = BatchOptions {
        base: a.base.clone(),
        tip: a.tip.clone(),
        configs,
        config: config(&a.engine),
        written_angles: a.engine.angular_tol.is_some(),
        expect: a.expect.clone(),
        update_expect: a.update_expect,
        tolerances: Tolerances {
            length: a.tol_length,
            angle: a.tol_angle,
        },
        jobs: a.jobs,
        xacro_args: a.xacro.xacro_args.clone(),
        package_path: a.package_path.clone(),
    };
    // A bar on a terminal; plain lines in CI logs.
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(robots.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} robots {elapsed}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    // on a terminal, failures as they come; in a log (or with --verbose), one line a robot
    // after the run, in the robots' order, so that two runs' logs compare line by line
    let progress = |r: &RobotResult| {
        if let Some(b) = &bar {
            if !a.verbose && (r.status.fails() || r.status == Status::Updated) {
                b.println(line(r));
            }
            b.inc(1);
        }
    };
    let results = dhx_batch::run_batch(&robots, &opts, &progress)
        .map_err(|e| Failure::from(anyhow!("cannot start the worker threads: {e}")))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let report = BatchReport::new(results, start.elapsed().as_secs_f64());
    if bar.is_none() || a.verbose {
        let mut order: Vec<&RobotResult> = report.robots.iter().collect();
        order.sort_by(|x, y| x.id.cmp(&y.id));
        for r in order {
            if a.verbose || r.status.fails() || r.status == Status::Updated {
                anstream::eprintln!("{}", log_line(r));
            }
        }
    }
    if let Some(path) = &a.report {
        output::write_atomic(path, &report.to_json())?;
    }
    if let Some(path) = &a.junit {
        output::write_atomic(path, &report.to_junit())?;
    }
    let s = &report.summary;
    let summary = format!(
        "dhx batch: {} robots in {:.3} s: {} pass, {} differ, {} differ in representation only, {} missing an expectation, {} updated, {} errors, {} unverified",
        s.total,
        report.seconds,
        s.pass,
        s.differs,
        s.representation,
        s.missing,
        s.updated,
        s.error,
        s.unverified
    );
    output::print(&format!("{summary}\n"))?;
    if report.failed() {
        return Err(Failure::batch(anyhow!("{}", failure_summary(s))));
    }
    Ok(())
}
