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
/// the toolbox's q is the source's q. Where the document has them, each link carries the
/// speed and torque limits (`qdlim`, `tlim`), its mass properties (`m`, `r`, `I` in the
/// link's frame) and the joint's damping, Coulomb friction and armature (`B`, `Tc`, `Jm`
/// with gearing 1), so `robot.rne` and `robot.inertia` work as written.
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
        // after offset: the limits, the sense, then speed, torque and mass properties
        let mut extra = format!("{qlim}{flip}");
        if let Some(v) = j.velocity {
            let _ = write!(extra, ", qdlim={}", num(v));
        }
        if let Some(e) = j.effort {
            let _ = write!(extra, ", tlim={}", num(e));
        }
        if let Some(m) = &j.inertial {
            let [x, y, z] = m.com;
            let rows: Vec<String> = m
                .inertia
                .iter()
                .map(|r| format!("[{}, {}, {}]", num(r[0]), num(r[1]), num(r[2])))
                .collect();
            let _ = write!(
                extra,
                ",\n        m={}, r=[{}, {}, {}], I=np.array([{}]), Jm={}, G=1.0, B={}, Tc=[{}, {}]",
                num(m.mass),
                num(x),
                num(y),
                num(z),
                rows.join(", "),
                num(j.armature.unwrap_or(0.0)),
                num(j.damping.unwrap_or(0.0)),
                num(j.friction.unwrap_or(0.0)),
                num(-j.friction.unwrap_or(0.0)),
            );
        }
        let link = if j.kind == "prismatic" {
            format!(
                "Prismatic{suffix}(theta={}, a={}, alpha={}, offset={}{extra}, name={:?})",
                num(j.theta),
                num(j.a),
                num(j.alpha),
                num(j.d),
                j.name
            )
        } else {
            format!(
                "Revolute{suffix}(d={}, a={}, alpha={}, offset={}{extra}, name={:?})",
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
    // with masses, gravity as the source has it in the base frame
    let gravity = doc
        .chain
        .as_ref()
        .and_then(|c| c.gravity)
        .filter(|_| doc.joints.iter().any(|j| j.inertial.is_some()))
        .map(|[x, y, z]| {
            format!(
                "    # the source root's -Z, in the base link's frame\n    gravity=[{}, {}, {}],\n",
                num(x),
                num(y),
                num(z)
            )
        })
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "robot = DHRobot(\n    links,\n    name={:?},\n    base=SE3({}, check=False),\n    tool=SE3({}, check=False),\n{gravity})\n\nif __name__ == \"__main__\":\n    print(robot)",
        doc.robot,
        matrix(&doc.base),
        matrix(&doc.tool)
    );
    if modified
        && doc
            .joints
            .iter()
            .any(|j| j.kind == "prismatic" && j.inertial.is_some())
    {
        // robot.inertia and the others call robot.rne, so they follow
        out.insert_str(
            out.rfind("\n\nif __name__").unwrap_or(out.len()),
            "\n# The toolbox's compiled rne (frne) gives wrong torques for a modified-DH prismatic\n# link with mass (roboticstoolbox-python 1.5.0, against Pinocchio and the toolbox's\n# own rne_python); its Python Newton-Euler is right.\nrobot.rne = robot.rne_python",
        );
    }
    Ok(out)
}
