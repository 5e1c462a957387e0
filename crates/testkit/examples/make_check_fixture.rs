//! Writes `assets/check/mated_arm/`: a 4-axis URDF whose links carry STL visual meshes that
//! mate the way real exports do (`fixture::mated_parts`), and a copy in which joint 2's axis
//! is moved 2 mm sideways while every mesh stays where it was, for `dhx check`'s tests.
//!
//! `cargo run -p dhx-testkit --example make_check_fixture -- assets/check/mated_arm`

use dhx_extract::{DhTable, JointKind::Revolute as R, Pose};
use dhx_testkit::{MatedSpec, mated_parts, to_stl};
use nalgebra::{Translation3, Vector3};
use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;
use std::path::Path;

fn origin(p: &Pose) -> String {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    let f = |v: f64| format!("{}", v + 0.0);
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        f(t.x),
        f(t.y),
        f(t.z),
        f(r),
        f(pi),
        f(y)
    )
}

/// The URDF text: link k's frame is joint k's frame at home, shifted by `shift` (joint,
/// offset in that joint's frame) for the one joint moved off its meshes.
fn urdf(links: &[Pose], tool: &Pose, shift: Option<(usize, Vector3<f64>)>) -> String {
    let n = links.len() - 1;
    let moved = |k: usize| match shift {
        Some((j, d)) if j == k => links[k] * Translation3::from(d),
        _ => links[k],
    };
    let mut s = String::from("<robot name=\"mated_arm\">\n");
    for (k, link) in links.iter().enumerate() {
        // the mesh stays in the joint frame as generated: undo the shift of the link frame
        let visual = moved(k).inverse() * link;
        let _ = writeln!(
            s,
            "  <link name=\"body{k}\"><visual>{}<geometry><mesh filename=\"meshes/body{k}.stl\"/></geometry></visual></link>",
            origin(&visual)
        );
    }
    s.push_str("  <link name=\"tool\"/>\n");
    for k in 1..=n {
        let _ = writeln!(
            s,
            "  <joint name=\"j{k}\" type=\"revolute\"><parent link=\"body{}\"/><child link=\"body{k}\"/>{}<axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>",
            k - 1,
            origin(&(moved(k - 1).inverse() * moved(k)))
        );
    }
    let _ = writeln!(
        s,
        "  <joint name=\"tool_joint\" type=\"fixed\"><parent link=\"body{n}\"/><child link=\"tool\"/>{}</joint>",
        origin(&(moved(n).inverse() * tool))
    );
    s.push_str("</robot>\n");
    s
}

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "assets/check/mated_arm".into());
    let out = Path::new(&out);
    std::fs::create_dir_all(out.join("meshes"))?;
    // skew, parallel and intersecting pairs (the PUMA 560's first four joints)
    let table = DhTable {
        tool: Pose::translation(0.0, 0.0, 0.1),
        ..DhTable::standard(&[
            (R, 0.0, 0.67183, 0.0, FRAC_PI_2),
            (R, 0.0, 0.0, 0.4318, 0.0),
            (R, 0.0, 0.15005, 0.0203, -FRAC_PI_2),
            (R, 0.0, 0.4318, 0.0, 0.0),
        ])
    };
    let q = vec![0.0; table.rows.len()];
    // link 0 is the base (world); link k carries joint k's frame
    let mut links = vec![Pose::identity()];
    links.extend(table.joint_frames(&q));
    let spec = MatedSpec {
        segments: 32,
        ..MatedSpec::default()
    };
    let bodies = mated_parts(&table, &spec);
    for (k, body) in bodies.iter().enumerate() {
        // vertices in the link's own frame, as a URDF's meshes are
        let inv = links[k].inverse();
        let local = dhx_mesh::Part {
            name: body.name.clone(),
            meshes: body
                .meshes
                .iter()
                .map(|m| dhx_mesh::Mesh {
                    positions: m.positions.iter().map(|p| inv * p).collect(),
                    triangles: m.triangles.clone(),
                })
                .collect(),
        };
        std::fs::write(out.join(format!("meshes/body{k}.stl")), to_stl(&local, 1.0))?;
    }
    let tool = table.fk(&q);
    std::fs::write(out.join("mated_arm.urdf"), urdf(&links, &tool, None))?;
    // joint 2 moved 2 mm along its frame's X (across its axis)
    std::fs::write(
        out.join("mated_arm_j2_moved_2mm.urdf"),
        urdf(&links, &tool, Some((2, Vector3::new(0.002, 0.0, 0.0)))),
    )?;
    println!("wrote {}", out.display());
    Ok(())
}
