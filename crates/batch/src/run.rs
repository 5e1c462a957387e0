//! Running many robots in parallel, each independently: one bad file never stops the rest.

use crate::config::{BatchConfig, CONFIG_FILE, ChainPick, ChainUsed};
use crate::diff::{Comparison, Tolerances, Verdict, compare};
use crate::discover::Found;
use dhx_extract::Config;
use dhx_formats::{DhDocument, read_dh};
use dhx_pipeline::{InputKind, PipelineError, SourceOptions, extract_file, input_kind};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `dhx batch` does.
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// The engine's options, the same for every robot.
    pub config: Config,
    /// Folder of expected DH documents (`<id>.dh.json`), if any.
    pub expect: Option<PathBuf>,
    /// Write or refresh the expected documents instead of failing on differences.
    pub update_expect: bool,
    /// Comparison tolerances.
    pub tolerances: Tolerances,
    /// Worker threads (0: one per core).
    pub jobs: usize,
    /// Take URDFs' rounded right angles as written (the user gave an angular tolerance).
    pub written_angles: bool,
    /// `--base`: every URDF's base link.
    pub base: Option<String>,
    /// `--tip`: every URDF's tip link.
    pub tip: Option<String>,
    /// Each searched folder's `dhx-batch.toml`, by folder: the chains of its URDFs.
    pub configs: Vec<(PathBuf, BatchConfig)>,
    /// `--xacro-arg`: every xacro file's arguments.
    pub xacro_args: Vec<(String, String)>,
    /// `--package-path`: where xacro's `$(find pkg)` looks.
    pub package_path: Vec<PathBuf>,
}

/// The result of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Extracted, verified, and equal to its expectation (or none was asked for).
    Pass,
    /// Parameters differ but the kinematics agree: another representation.
    Representation,
    /// The kinematics differ from the expectation.
    Differs,
    /// `--expect` was given but this robot has no expected file.
    Missing,
    /// The expected file was written or refreshed (`--update-expect`).
    Updated,
    /// The file could not be extracted (bad input).
    Error,
    /// The table did not reproduce its source.
    Unverified,
}

impl Status {
    /// Whether this result fails a CI job.
    pub fn fails(self) -> bool {
        !matches!(self, Status::Pass | Status::Updated)
    }
}

/// One robot's entry in the report.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RobotResult {
    /// The robot's id (its path under the searched folder).
    pub id: String,
    /// Its file.
    pub source: String,
    /// What happened.
    pub status: Status,
    /// Why, in words (the error, or what differs).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub message: String,
    /// The expected file compared with or written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected: Option<String>,
    /// The comparison with the expectation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Comparison>,
    /// The chain a URDF was extracted with, and what chose it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<ChainUsed>,
    /// The extracted table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<DhDocument>,
    /// Wall time of this robot (ms).
    pub milliseconds: f64,
}

/// The expected file of a robot.
pub fn expected_path(dir: &Path, id: &str) -> PathBuf {
    dir.join(format!("{id}.dh.json"))
}

fn write_expected(path: &Path, doc: &DhDocument) -> Result<(), String> {
    // the renamed temporary would replace a link rather than write through it, or a FIFO
    if let Some(what) = dhx_pipeline::unreplaceable(path) {
        return Err(format!(
            "cannot write {}: it is {what}, which dhx does not replace",
            path.display()
        ));
    }
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    let mut text = serde_json::to_string_pretty(doc).map_err(|e| e.to_string())?;
    text.push('\n');
    // the process's own temporary: two runs updating one folder do not share one
    let tmp = path.with_extension(format!("json.dhx-tmp-{}", std::process::id()));
    let _held = dhx_pipeline::hold_temporary(&tmp);
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn describe(c: &Comparison) -> String {
    let list: Vec<String> = c
        .differences
        .iter()
        .take(6)
        .map(|d| {
            format!(
                "{} {}: {} -> {}",
                d.joint, d.parameter, d.expected, d.actual
            )
        })
        .collect();
    let more = c.differences.len().saturating_sub(6);
    let fk = match (c.fk_position, c.fk_rotation) {
        (Some(p), Some(r)) => {
            format!("; forward kinematics differ by up to {p:.3e} m, {r:.3e} rad")
        }
        _ => String::new(),
    };
    let what = match c.verdict {
        Verdict::Same => "same",
        Verdict::Representation => "only the representation differs (same kinematics)",
        Verdict::Kinematics => "the kinematics differ",
    };
    format!(
        "{what}: {}{}{fk}",
        list.join("; "),
        if more > 0 {
            format!("; and {more} more")
        } else {
            String::new()
        }
    )
}

fn one(found: &Found, opts: &BatchOptions) -> RobotResult {
    let start = Instant::now();
    let source = found.path.display().to_string();
    let mut result = RobotResult {
        id: found.id.clone(),
        source: source.clone(),
        status: Status::Error,
        message: String::new(),
        expected: None,
        comparison: None,
        chain: None,
        table: None,
        milliseconds: 0.0,
    };
    let expected_file = opts.expect.as_ref().map(|d| expected_path(d, &found.id));
    // absent is an answer (no expectation yet): the read's own `stat` tells, where an
    // `exists()` first cost a system call a robot and let a FIFO in its place block the batch
    let expected: Option<Result<DhDocument, String>> = expected_file.as_ref().and_then(|p| {
        let text = match dhx_read::read_text(p) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
            read => read,
        };
        Some(
            text.map_err(|e| e.to_string())
                .and_then(|t| read_dh(&t).map_err(|e| e.to_string()))
                // what is compared must be a table: SI units, rigid base and tool, known
                // types and relations (a wrong one is the file's fault, not a difference)
                .and_then(|d| d.table().map(|_| d).map_err(|e| e.to_string()))
                .map_err(|e| format!("{}: {e}", p.display())),
        )
    });
    result.expected = expected_file.as_ref().map(|p| p.display().to_string());
    let mut options = SourceOptions {
        written_angles: opts.written_angles,
        xacro_args: opts.xacro_args.clone(),
        package_path: opts.package_path.clone(),
        ..SourceOptions::default()
    };
    // a URDF's chain: --base/--tip, else its folder's dhx-batch.toml, else the expected
    // table's (extract the same one), else dhx's rule
    // (end by end: a config that gives only the tip leaves the base to the expectation)
    let urdf = input_kind(&found.path, "") == Some(InputKind::Urdf);
    let option = |l: &Option<String>| l.clone().map(|l| (l, "option".to_string()));
    let mut pick = ChainPick {
        base: option(&opts.base),
        tip: option(&opts.tip),
    };
    for (_, c) in opts
        .configs
        .iter()
        .filter(|(root, _)| found.path.starts_with(root))
    {
        pick = pick.or(c.chain_for(&found.id));
    }
    if let Some(Ok(doc)) = &expected
        && let Some(chain) = &doc.chain
    {
        let expected = |l: &str| Some((l.to_string(), "expectation".to_string()));
        pick = pick.or(ChainPick {
            base: expected(&chain.base),
            tip: expected(&chain.tip),
        });
    }
    let from = pick.from();
    if urdf {
        options.base = pick.base.map(|b| b.0);
        options.tip = pick.tip.map(|t| t.0);
    }
    let outcome = extract_file(&found.path, &options, &opts.config);
    let chain_of = |doc: &DhDocument| {
        doc.chain.as_ref().map(|c| ChainUsed {
            base: c.base.clone(),
            tip: c.tip.clone(),
            from: from.clone(),
        })
    };
    let doc = match outcome {
        Ok(o) => {
            result.chain = chain_of(&o.document);
            o.document
        }
        Err(PipelineError::Verification { outcome, .. }) => {
            result.chain = chain_of(&outcome.document);
            result.status = Status::Unverified;
            result.message = outcome.extraction.verification.summary();
            result.table = Some(outcome.document);
            result.milliseconds = start.elapsed().as_secs_f64() * 1e3;
            return result;
        }
        Err(e) => {
            result.message = e.to_string();
            if urdf && from != "default" {
                // a pinned chain that fails says where it was pinned
                result.message += &format!(" (the chain's ends from {from})");
            }
            if let PipelineError::Urdf {
                source: dhx_urdf::UrdfError::AmbiguousTip { .. },
                ..
            } = &e
            {
                result.message += &format!(
                    "; pin the chain with an entry in the batch folder's {CONFIG_FILE} ([[robots]] match = \"{}\", tip = \"LINK\")",
                    found.id
                );
                if let Some(dir) = &opts.expect {
                    result.message += &format!(
                        ", or by writing its expectation: dhx extract {} --tip LINK -f json -o {}",
                        found.path.display(),
                        expected_path(dir, &found.id).display()
                    );
                }
            }
            result.milliseconds = start.elapsed().as_secs_f64() * 1e3;
            return result;
        }
    };
    let (status, message, comparison) = match (&expected_file, expected) {
        (None, _) => (Status::Pass, String::new(), None),
        (Some(_), Some(Err(e))) if !opts.update_expect => (
            Status::Error,
            format!("the expected file is unreadable or not a usable table: {e}"),
            None,
        ),
        (Some(path), exp) => {
            let cmp = match &exp {
                Some(Ok(e)) => Some(compare(e, &doc, &opts.tolerances)),
                _ => None,
            };
            let same = cmp.as_ref().is_some_and(|c| c.verdict == Verdict::Same);
            if same {
                (Status::Pass, String::new(), cmp)
            } else if opts.update_expect {
                match write_expected(path, &doc) {
                    Ok(()) => {
                        let why = match &cmp {
                            Some(c) => format!("refreshed: {}", describe(c)),
                            None => "written (it was missing)".to_string(),
                        };
                        (Status::Updated, why, cmp)
                    }
                    Err(e) => (Status::Error, e, cmp),
                }
            } else {
                match &cmp {
                    None => (
                        Status::Missing,
                        format!(
                            "no expected table {}: run with --update-expect to write it",
                            path.display()
                        ),
                        None,
                    ),
                    Some(c) if c.verdict == Verdict::Representation => {
                        (Status::Representation, describe(c), cmp.clone())
                    }
                    Some(c) => (Status::Differs, describe(c), cmp.clone()),
                }
            }
        }
    };
    result.status = status;
    result.message = message;
    result.comparison = comparison;
    result.table = Some(doc);
    result.milliseconds = start.elapsed().as_secs_f64() * 1e3;
    result
}

/// Runs every robot of `robots` (in parallel), calling `progress` as each finishes; results
/// come back in the order of `robots`.
///
/// # Errors
/// Only if the thread pool cannot be built.
pub fn run_batch(
    robots: &[Found],
    opts: &BatchOptions,
    progress: &(dyn Fn(&RobotResult) + Sync),
) -> Result<Vec<RobotResult>, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()?;
    Ok(pool.install(|| {
        robots
            .par_iter()
            .map(|r| {
                let res = one(r, opts);
                progress(&res);
                res
            })
            .collect()
    }))
}
