//! The table as a Robotics Toolbox for Python `DHRobot` definition that runs as written.

use crate::{DhDocument, FormatError};
use std::fmt::Write as _;

/// A Python float literal that reads back to the same f64.
fn num(v: f64) -> String {
    let s = format!("{:?}", v + 0.0);
    if s.contains(['.', 'e', 'E', 'i', 'N']) {
        s
    } else {
        format!("{s}.0")
    }
}

fn matrix(m: &[[f64; 4]; 4]) -> String {
    let rows: Vec<String> = m
        .iter()
        .map(|r| {
            format!(
                "[{}]",
                r.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", ")
            )
        })
        .collect();
    format!("np.array([{}])", rows.join(", "))
}

/// Python source defining `robot`, a `roboticstoolbox.DHRobot` (standard) or one of
/// `RevoluteMDH`/`PrismaticMDH` links (modified), with the base, tool, joint names and limits.
/// `theta` (revolute) or `d` (prismatic) at the home pose becomes the toolbox's `offset`, so
/// the toolbox's q is the source's q.
///
/// # Errors
/// [`FormatError::Unsupported`] for Hayati rows, which the toolbox's links cannot express.
pub fn render_python(doc: &DhDocument) -> Result<String, FormatError> {
    // arithmetic noise written as zero (values the source holds are kept)
    let doc = &doc.denoised();
    let modified = doc.convention == "modified";
    let suffix = if modified { "MDH" } else { "DH" };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {} as a Robotics Toolbox for Python model, written by dhx from {}.\n# {} DH; metres and radians; q is the source's joint position.\nimport numpy as np\nfrom roboticstoolbox import DHRobot, Revolute{suffix}, Prismatic{suffix}\nfrom spatialmath import SE3\n",
        doc.robot, doc.source, doc.convention
    );
    out += "links = [\n";
    for j in &doc.joints {
        if j.beta.is_some() {
            return Err(FormatError::Unsupported(format!(
                "joint {:?} is a Hayati row (beta): the toolbox's DH links cannot express it; extract without --hayati",
                j.name
            )));
        }
        let flip = if j.sign < 0 { ", flip=True" } else { "" };
        let qlim = j
            .limits
            .map(|[lo, hi]| format!(", qlim=[{}, {}]", num(lo), num(hi)))
            .unwrap_or_default();
        let link = if j.kind == "prismatic" {
            format!(
                "Prismatic{suffix}(theta={}, a={}, alpha={}, offset={}{qlim}{flip}, name={:?})",
                num(j.theta),
                num(j.a),
                num(j.alpha),
                num(j.d),
                j.name
            )
        } else {
            format!(
                "Revolute{suffix}(d={}, a={}, alpha={}, offset={}{qlim}{flip}, name={:?})",
                num(j.d),
                num(j.a),
                num(j.alpha),
                num(j.theta),
                j.name
            )
        };
        let _ = writeln!(out, "    {link},");
    }
    out += "]\n";
    let _ = writeln!(
        out,
        "robot = DHRobot(\n    links,\n    name={:?},\n    base=SE3({}, check=False),\n    tool=SE3({}, check=False),\n)\n\nif __name__ == \"__main__\":\n    print(robot)",
        doc.robot,
        matrix(&doc.base),
        matrix(&doc.tool)
    );
    Ok(out)
}
