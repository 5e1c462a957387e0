//! Command-line arguments (clap).

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Exact Denavit-Hartenberg parameters of serial manipulators.
#[derive(Parser)]
#[command(name = "dhx", version, about, long_about = None, after_help = AFTER_HELP)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Colour in messages: on a terminal unless NO_COLOR is set (auto), always, or never
    #[arg(
        long,
        global = true,
        value_enum,
        default_value = "auto",
        value_name = "WHEN"
    )]
    pub color: ColorArg,
    /// No warnings on standard error (errors are still printed; the documents keep their
    /// warnings)
    #[arg(long, short = 'q', global = true)]
    pub quiet: bool,
    /// With input `-` (standard input): its kind, where how it starts does not say
    #[arg(long, global = true, value_enum, value_name = "KIND")]
    pub input_kind: Option<InputKindArg>,
    /// Raise (or lower) a bound on how far a scene may expand: `instances=N` (node
    /// instances a glTF or COLLADA scene places, a node shared by several parents once per
    /// path to it; default 1000000) or `vertices=N` (vertices of a glTF or COLLADA scene's
    /// placed meshes, 24 bytes each; default 50000000). Repeatable
    #[arg(long, global = true, value_name = "KIND=N", value_parser = limit)]
    pub limit: Vec<(LimitKind, usize)>,
}

/// What `--limit` bounds.
#[derive(Clone, Copy, Debug)]
pub enum LimitKind {
    /// Node instances of a scene.
    Instances,
    /// Vertices of a scene's placed meshes.
    Vertices,
}

/// `--limit`: `instances=N` or `vertices=N`, N a whole number of at least 1.
fn limit(text: &str) -> Result<(LimitKind, usize), String> {
    let (kind, n) = text
        .split_once('=')
        .ok_or_else(|| format!("{text:?} is not KIND=N (instances=N or vertices=N)"))?;
    let kind = match kind.trim() {
        "instances" => LimitKind::Instances,
        "vertices" => LimitKind::Vertices,
        other => return Err(format!("{other:?} is no limit: instances or vertices")),
    };
    match n.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok((kind, n)),
        _ => Err(format!("{n:?} is not a whole number of at least 1")),
    }
}

/// When messages are coloured.
#[derive(Clone, Copy, ValueEnum)]
pub enum ColorArg {
    /// On a terminal, unless NO_COLOR is set
    Auto,
    /// Always (CLICOLOR_FORCE)
    Always,
    /// Never
    Never,
}

/// What standard input holds.
#[derive(Clone, Copy, ValueEnum)]
pub enum InputKindArg {
    /// A URDF
    Urdf,
    /// A xacro file (its includes relative to the working folder)
    Xacro,
    /// A MuJoCo model
    Mjcf,
    /// An axes JSON file
    Axes,
    /// A traces CSV
    Traces,
    /// A glTF (JSON) assembly
    Gltf,
    /// A GLB assembly
    Glb,
}

impl InputKindArg {
    /// The file name extension dhx reads this kind by.
    pub fn extension(self) -> &'static str {
        match self {
            InputKindArg::Urdf => "urdf",
            InputKindArg::Xacro => "urdf.xacro",
            InputKindArg::Mjcf => "xml",
            InputKindArg::Axes => "json",
            InputKindArg::Traces => "csv",
            InputKindArg::Gltf => "gltf",
            InputKindArg::Glb => "glb",
        }
    }
}

/// What every command reads, the examples, and the exit codes (shown after `--help`).
const AFTER_HELP: &str = "\
Inputs (by file name, else by content):
  URDF         dhx extract robot.urdf --tip tool0
  xacro        dhx extract robot.urdf.xacro --xacro-arg prefix:=left_ --package-path ws/src
  MJCF         dhx extract model.xml --tip hand
  axes JSON    dhx extract robot.axes.json
  traces CSV   dhx extract tracker.csv --prismatic j3 --nominal nominal.dh.json
  CAD folder   dhx extract parts/ --units mm       (STL, OBJ, glTF, COLLADA parts)
  glTF/GLB     dhx extract robot.glb               (a node per part)

Exit codes:
  0  success
  1  an unexpected failure (the output cannot be written)
  2  bad arguments
  3  bad input (the message names the file and the element)
  4  the table failed its own verification (still printed, marked FAILED)
  5  dhx batch: some robot failed or differs from its expectation
  70 an internal error (a bug in dhx: please report it with the input)

More: dhx COMMAND --help; shell completions: dhx completions bash|zsh|fish|elvish|powershell;
the manual page: dhx man > dhx.1";

#[derive(Subcommand)]
pub enum Command {
    /// Extract a verified DH table from a URDF, xacro, MJCF, axes JSON, traces CSV or CAD
    /// assembly (part folder or glTF).
    #[command(after_help = AFTER_HELP)]
    Extract(ExtractArgs),
    /// Show a URDF's, xacro file's or MJCF model's tree of links and joints, with the tips a
    /// chain can end at.
    Chains(ChainsArgs),
    /// Write the joint axes of any input (URDF, xacro, MJCF, traces, axes file, CAD assembly)
    /// as an axes JSON file.
    Axes(AxesArgs),
    /// Extract, verify and compare many robots at once (URDF, xacro, MJCF, traces, axes, CAD),
    /// for CI.
    Batch(BatchArgs),
    /// Check a URDF's joint axes against its own visual meshes
    Check(CheckArgs),
    /// Expand a xacro file to URDF (no ROS or Python needed), for reading or for other tools.
    Xacro(XacroCmdArgs),
    /// Print a shell completion script (e.g. `dhx completions bash > /etc/bash_completion.d/dhx`).
    Completions(CompletionsArgs),
    /// Print the manual page (roff), e.g. `dhx man > ~/.local/share/man/man1/dhx.1`.
    Man,
}

#[derive(Args)]
pub struct CompletionsArgs {
    /// The shell
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// How xacro files are expanded (every command reads them).
#[derive(Args, Clone, Default)]
pub struct XacroArgs {
    /// Xacro: set an argument, as `xacro NAME:=VALUE` does (before the file's <xacro:arg>
    /// defaults); repeat for each.
    #[arg(long = "xacro-arg", value_name = "NAME:=VALUE", value_parser = xacro_arg)]
    pub xacro_args: Vec<(String, String)>,
}

fn xacro_arg(s: &str) -> Result<(String, String), String> {
    dhx_xacro::parse_arg(s)
}

#[derive(Args)]
pub struct XacroCmdArgs {
    /// The xacro file
    pub input: PathBuf,
    #[command(flatten)]
    pub xacro: XacroArgs,
    /// Folders searched for `$(find pkg)` packages (besides ROS_PACKAGE_PATH and the
    /// model's own package); `NAME=DIR` names a package's folder outright
    #[arg(long, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
    /// Write to FILE (atomically) instead of standard output
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// The chain of a robot description (URDF, xacro, MJCF), and its xacro arguments: all that
/// `dhx check` takes of the source options (snapping, units and prismatic joints are the
/// other inputs').
#[derive(Args)]
pub struct ChainEnds {
    /// The chain's base link (default: the root link)
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// The chain's tip link (default: the arm's tool frame)
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    #[command(flatten)]
    pub xacro: XacroArgs,
}

#[derive(Args)]
pub struct CheckArgs {
    /// The URDF, xacro file or MJCF model
    pub input: PathBuf,
    #[command(flatten)]
    pub chain: ChainEnds,
    /// Folders searched for `package://` meshes (besides ROS_PACKAGE_PATH and the folders
    /// above the URDF)
    #[arg(long, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
    /// Largest angle between a URDF axis and the meshes' axis
    #[arg(long, value_name = "RAD", default_value_t = 2e-3, value_parser = positive)]
    pub tol_angle: f64,
    /// Largest distance between them at the mating features (raised to 5x the fit residual)
    #[arg(long, value_name = "M", default_value_t = 5e-4, value_parser = positive)]
    pub tol_offset: f64,
    /// Output format
    #[arg(long, short = 'f', value_enum, default_value = "table")]
    pub format: CheckFormatArg,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum CheckFormatArg {
    /// Aligned columns for people
    Table,
    /// JSON for programs (SI units)
    Json,
}

#[derive(Args)]
pub struct AxesArgs {
    /// The input: a URDF, xacro or MJCF file, a traces CSV, an axes JSON file, a CAD part
    /// folder or glTF/GLB assembly, or `-` for standard input.
    pub input: PathBuf,
    #[command(flatten)]
    pub source: SourceArgs,
    /// Write to FILE (atomically) instead of standard output.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// URDF: fit the axes from its visual meshes instead of reading its joints (a joint
    /// without mesh evidence is written with a null axis).
    #[arg(long)]
    pub from_meshes: bool,
    /// Folders searched for `package://` meshes (besides ROS_PACKAGE_PATH and the folders
    /// above the URDF).
    #[arg(long, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
}

#[derive(Args)]
pub struct ChainsArgs {
    /// The URDF, xacro file or MJCF model.
    pub input: PathBuf,
    #[command(flatten)]
    pub xacro: XacroArgs,
    /// Folders searched for xacro's `$(find pkg)` packages (besides ROS_PACKAGE_PATH)
    #[arg(long, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
}

/// How the input is read.
#[derive(Args)]
pub struct SourceArgs {
    #[command(flatten)]
    pub chain: ChainEnds,
    /// URDF: round rpy angles near multiples of 90 deg, axes near coordinate axes and tiny
    /// lengths to exact values, and report how far that moves the robot.
    #[arg(long)]
    pub snap: bool,
    /// With --snap: the largest angle (rad) that is rounded.
    #[arg(long, value_name = "RAD", default_value_t = 2e-3, value_parser = non_negative)]
    pub snap_angle: f64,
    /// With --snap: the largest length (m) that is rounded to zero.
    #[arg(long, value_name = "M", default_value_t = 1e-6, value_parser = non_negative)]
    pub snap_length: f64,
    /// Axes files and traces: the input's length unit (traces: when the header gives none).
    #[arg(long, value_enum)]
    pub units: Option<InputUnitArg>,
    /// Traces: the joints that are prismatic (names, or 1-based numbers), comma-separated.
    #[arg(long, value_name = "J,...", value_delimiter = ',')]
    pub prismatic: Vec<String>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ConventionArg {
    /// Standard (distal) DH: Rz(theta) Tz(d) Tx(a) Rx(alpha).
    Standard,
    /// Modified (proximal, Craig) DH: Rx(alpha) Tx(a) Rz(theta) Tz(d).
    Modified,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum FormatArg {
    /// Aligned text for people (degrees, --length-unit).
    Table,
    /// The DH JSON document (SI).
    Json,
    /// One row per joint (SI).
    Csv,
    /// A Markdown table (degrees, --length-unit).
    Markdown,
    /// The JSON document as YAML (SI).
    Yaml,
    /// The DH model as a URDF (one joint per row about its DH Z axis).
    Urdf,
    /// A Robotics Toolbox for Python DHRobot definition.
    Python,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum LengthArg {
    M,
    Mm,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum InputUnitArg {
    M,
    Mm,
    Cm,
    In,
}

impl InputUnitArg {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            InputUnitArg::M => 1.0,
            InputUnitArg::Mm => 1e-3,
            InputUnitArg::Cm => 1e-2,
            InputUnitArg::In => 0.0254,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum XRuleArg {
    /// Home joint angles in (-90, 90] deg; a may be negative (matches most published tables).
    HomeZero,
    /// The paper's rule: X from axis i to axis i+1, a >= 0.
    APositive,
}

#[derive(Args)]
pub struct ExtractArgs {
    /// The input: a URDF, xacro or MJCF file, measured traces (.csv), an axes JSON file, a CAD
    /// part folder or glTF/GLB assembly, or `-` for standard input (see `dhx --help`).
    pub input: PathBuf,
    /// Compare the table with this nominal DH table (JSON): every parameter's deviation and
    /// the target position error between the two robots.
    #[arg(long, value_name = "DH.json")]
    pub nominal: Option<PathBuf>,
    #[command(flatten)]
    pub source: SourceArgs,
    #[command(flatten)]
    pub engine: EngineArgs,
    /// The output format.
    #[arg(long, short = 'f', value_enum, default_value = "table")]
    pub format: FormatArg,
    /// Write the output to FILE (atomically) instead of standard output.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Length unit of the table and markdown output (machine formats are always metres).
    #[arg(long, value_enum, default_value = "m")]
    pub length_unit: LengthArg,
    /// Also write the model with its DH frames inserted, as glTF (.glb binary or .gltf text)
    #[arg(long, value_name = "FILE.glb", value_parser = gltf_file)]
    pub gltf_out: Option<PathBuf>,
    /// Opacity of the model in the --gltf-out file, in (0, 1]: 0.3 shows the frames inside
    /// the links (the frame markers stay opaque)
    #[arg(long, value_name = "OPACITY", default_value = "1", value_parser = opacity, requires = "gltf_out")]
    pub gltf_opacity: f32,
    /// Folders searched for URDF `package://` meshes (besides ROS_PACKAGE_PATH and the
    /// folders above the URDF)
    #[arg(long, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
}

/// The DH engine's options.
#[derive(Args)]
pub struct EngineArgs {
    /// The DH convention of the table.
    #[arg(long, value_enum, default_value = "standard")]
    pub convention: ConventionArg,
    /// Axes closer than this to parallel (rad) are treated as parallel [default: 1e-9, or a
    /// URDF's rounded right angles (1.5708 for pi/2) and CAD fits' precision where larger].
    /// Given, it is used as it is for a URDF's rounded right angles.
    #[arg(long, value_name = "RAD", value_parser = non_negative)]
    pub angular_tol: Option<f64>,
    /// Distances below this fraction of the model size count as zero.
    #[arg(long, value_name = "FRACTION", default_value_t = 1e-9, value_parser = non_negative)]
    pub rel_tol: f64,
    /// An absolute linear tolerance in metres (replaces --rel-tol).
    #[arg(long, value_name = "M", value_parser = non_negative)]
    pub linear_tol: Option<f64>,
    /// Pairs within this angle (deg, below 60) of parallel, but not parallel, are "nearly
    /// parallel".
    #[arg(long, value_name = "DEG", default_value_t = 1.0, value_parser = near_parallel)]
    pub near_parallel: f64,
    /// Use Hayati's beta for nearly parallel pairs (standard convention).
    #[arg(long)]
    pub hayati: bool,
    /// The rule that fixes each X axis' sense where geometry leaves it free.
    #[arg(long, value_enum, default_value = "home-zero")]
    pub x_rule: XRuleArg,
    /// Random joint positions the verification samples (1 to 1,000,000).
    #[arg(long, value_name = "N", default_value_t = 8, value_parser = samples)]
    pub samples: usize,
}

#[derive(Args)]
pub struct BatchArgs {
    /// Files or folders to search for robots (URDFs, traces CSVs, axes JSON files).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Folder of expected DH tables: `<id>.dh.json` for the robot at `<id>` (its path under
    /// the searched folder).
    #[arg(long, value_name = "DIR")]
    pub expect: Option<PathBuf>,
    /// Write missing expected tables and refresh differing ones (each is reported).
    #[arg(long, requires = "expect")]
    pub update_expect: bool,
    /// Largest length difference (m) that counts as equal.
    #[arg(long, value_name = "M", default_value_t = 1e-9, value_parser = non_negative)]
    pub tol_length: f64,
    /// Largest angle difference (rad) that counts as equal.
    #[arg(long, value_name = "RAD", default_value_t = 1e-9, value_parser = non_negative)]
    pub tol_angle: f64,
    /// Write the JSON report to FILE.
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
    /// Write a JUnit XML report to FILE.
    #[arg(long, value_name = "FILE.xml")]
    pub junit: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, short = 'j', value_name = "N", default_value_t = 0)]
    pub jobs: usize,
    /// One line for every robot, passes included (by default a log gets the failures only)
    #[arg(long, short = 'v')]
    pub verbose: bool,
    /// Run only shard I of N (1-based), for splitting a batch over CI jobs.
    #[arg(long, value_name = "I/N", value_parser = shard)]
    pub shard: Option<(usize, usize)>,
    /// Every URDF's base link (before a folder's dhx-batch.toml and the expectations).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// Every URDF's tip link (before a folder's dhx-batch.toml and the expectations).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    #[command(flatten)]
    pub xacro: XacroArgs,
    /// Folders searched for xacro's `$(find pkg)` packages (besides ROS_PACKAGE_PATH)
    #[arg(long, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
    #[command(flatten)]
    pub engine: EngineArgs,
}

/// An opacity: a number above 0 and at most 1.
fn opacity(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v > 0.0 && v <= 1.0 => Ok(v),
        _ => Err(format!(
            "{s} is no opacity: give a number above 0 and at most 1"
        )),
    }
}

/// A glTF output name: `.glb` or `.gltf` says which of the two to write.
fn gltf_file(s: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(s);
    match path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
    {
        Some(e) if e == "glb" || e == "gltf" => Ok(path),
        _ => Err(format!(
            "{s} is not a glTF file name: end it in .glb (binary) or .gltf (text)"
        )),
    }
}

/// The near-parallel threshold: degrees in [0, 60).
fn near_parallel(s: &str) -> Result<f64, String> {
    let v = non_negative(s)?;
    if v < 60.0 {
        Ok(v)
    } else {
        Err(format!(
            "must be below 60 degrees (pairs that far from parallel are not nearly parallel), got {s}"
        ))
    }
}

/// A tolerance: a finite number, zero or more.
fn non_negative(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be a finite number >= 0, got {s}"))
    }
}

/// A finite number > 0 (a tolerance of zero flags rounding).
fn positive(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be a finite number > 0, got {s}"))
    }
}

/// `I/N` with 1 <= I <= N.
fn shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("{s:?} is not I/N"))?;
    let (i, n): (usize, usize) = (
        i.trim()
            .parse()
            .map_err(|_| format!("{i:?} is not a number"))?,
        n.trim()
            .parse()
            .map_err(|_| format!("{n:?} is not a number"))?,
    );
    if i == 0 || n == 0 || i > n {
        return Err(format!("shard {i}/{n}: I must be between 1 and N"));
    }
    Ok((i, n))
}

/// Most verification samples: a million poses take about a second; beyond that a typo
/// (`--samples 100000000`, 100 s) would only cost time.
const MAX_SAMPLES: usize = 1_000_000;

/// `--samples`: a whole number from 1 to [`MAX_SAMPLES`].
fn samples(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_SAMPLES).contains(&n) => Ok(n),
        _ => Err(format!(
            "{text:?} is not a number of samples from 1 to {MAX_SAMPLES} (a million poses verify in about a second)"
        )),
    }
}
