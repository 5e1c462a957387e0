//! A body tree → the robot-description model dhx extracts from ([`UrdfModel`]): a link per
//! body, a joint per MJCF joint, posed so that the model's kinematics are MuJoCo's.
//!
//! MuJoCo moves a body by each of its joints in turn, about (along) the joint's axis through
//! its anchor `pos`, both in the body's frame, by `q − ref`. As URDF joints: a joint's origin
//! is the body's pose (for the first joint) times `Trans(pos)` times the turn by `−ref`; its
//! child frame sits at the anchor, so `Trans(−pos)` begins what follows (the next joint's
//! origin, or a fixed joint to the body's own frame). A body whose last joint is anchored at
//! its origin (most are) is that joint's child directly; a joint with an anchor elsewhere, or
//! a body with several joints, has frames of its own named `BODY#JOINT`; a body without
//! joints hangs on a fixed joint named `BODY#fixed`.

use crate::read::{Body, Geom, JointType, Tree};
use dhx_extract::Pose;
use dhx_urdf::{UrdfInertial, UrdfJoint, UrdfJointKind, UrdfModel, UrdfNote, UrdfVisual};
use nalgebra::{Rotation3, Translation3, Unit};
use std::collections::HashMap;

/// Everything the model is made of, gathered from the tree.
#[derive(Default)]
struct Parts {
    /// Names of bodies and joints as written: the names made here keep clear of them.
    taken: std::collections::HashSet<String>,
    links: Vec<String>,
    link_lines: HashMap<String, usize>,
    joints: Vec<UrdfJoint>,
    visuals: Vec<UrdfVisual>,
    /// What reading the model took (attributes not read).
    notes: Vec<UrdfNote>,
    /// Geoms not drawn.
    visual_notes: Vec<UrdfNote>,
}

impl Parts {
    /// `name`, or `name` with a count after it, unused by any body or joint so far.
    fn fresh(&mut self, name: String) -> String {
        let mut out = name.clone();
        let mut k = 2;
        while self.taken.contains(&out) {
            out = format!("{name}#{k}");
            k += 1;
        }
        self.taken.insert(out.clone());
        out
    }
}

/// The model of `tree`.
pub(crate) fn to_model(tree: Tree) -> Result<UrdfModel, dhx_urdf::UrdfError> {
    let mut parts = Parts::default();
    fn names(b: &Body, out: &mut std::collections::HashSet<String>) {
        out.insert(b.name.clone());
        out.extend(b.joints.iter().map(|j| j.name.clone()));
        b.children.iter().for_each(|c| names(c, out));
    }
    names(&tree.world, &mut parts.taken);
    let (inertials, unknown) = masses(&tree);
    parts.notes.extend(
        tree.unknown
            .into_iter()
            .map(
                |(file, line, element, attribute)| UrdfNote::UnknownAttribute {
                    file,
                    line,
                    element,
                    attribute,
                },
            ),
    );
    parts.links.push(tree.world.name.clone());
    parts
        .link_lines
        .insert(tree.world.name.clone(), tree.world.line);
    visuals(&tree.world, &mut parts);
    for child in &tree.world.children {
        add_body(child, &tree.world.name, &mut parts);
    }
    Ok(
        UrdfModel::new(tree.name, parts.links, parts.joints, &parts.link_lines)?
            .with_notes(parts.notes)
            .with_visuals(parts.visuals, parts.visual_notes)
            .with_bodies(Vec::new(), inertials)
            .with_unknown_masses(unknown),
    )
}

/// Every body's `<inertial>` as its link's, and the bodies whose mass MuJoCo would take from
/// what dhx does not compute (their geoms, or a compiler setting that rewrites masses), each
/// with why.
fn masses(tree: &Tree) -> (Vec<UrdfInertial>, Vec<(String, String)>) {
    fn walk(b: &Body, tree: &Tree, out: &mut (Vec<UrdfInertial>, Vec<(String, String)>)) {
        let from_geoms = match tree.inertiafromgeom.as_str() {
            "true" => b.geom_count > 0,
            "false" => false,
            _ => b.inertial.is_none() && b.geom_count > 0,
        };
        if let Some(setting) = &tree.mass_rewrite {
            out.1.push((
                b.name.clone(),
                format!("the compiler's {setting} rewrites the masses, which dhx does not"),
            ));
        } else if from_geoms {
            out.1.push((
                b.name.clone(),
                format!(
                    "body {:?} (line {}) takes its mass from its geoms, whose masses dhx does not compute (give it an <inertial>)",
                    b.name, b.line
                ),
            ));
        } else if let Some(i) = &b.inertial {
            out.0.push(UrdfInertial {
                link: b.name.clone(),
                origin: i.pose,
                mass: i.mass,
                inertia: i.inertia,
                line: i.line,
                file: None,
            });
        }
        for c in &b.children {
            walk(c, tree, out);
        }
    }
    let mut out = (Vec::new(), Vec::new());
    for c in &tree.world.children {
        walk(c, tree, &mut out);
    }
    out
}

/// Roll, pitch and yaw of `r` (`R = Rz(yaw) Ry(pitch) Rx(roll)`), exact to rounding
/// everywhere: yaw and pitch by arctangents, then roll from what is left of `R` once they
/// are taken out (at pitch ±90°, where an arcsine loses half the digits and yaw and roll are
/// one freedom, a yaw a little off leaves a roll that makes up for it).
fn rpy(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    let pitch = (-m[(2, 0)]).atan2(m[(0, 0)].hypot(m[(1, 0)]));
    let rest = (Rotation3::from_euler_angles(0.0, pitch, yaw).inverse() * r).into_inner();
    [rest[(2, 1)].atan2(rest[(2, 2)]), pitch, yaw]
}

/// A joint at `origin`, exactly, with its numbers in URDF's form (`xyz`, roll, pitch, yaw).
fn urdf_joint(
    name: String,
    kind: UrdfJointKind,
    parent: &str,
    child: &str,
    origin: &Pose,
) -> UrdfJoint {
    let t = origin.translation.vector;
    UrdfJoint {
        name,
        kind,
        parent: parent.to_string(),
        child: child.to_string(),
        xyz: [t.x, t.y, t.z],
        rpy: rpy(&origin.rotation),
        axis: [1.0, 0.0, 0.0],
        limits: None,
        drive: None,
        mimic: None,
        line: None,
        exact_origin: Some(*origin),
        friction: None,
    }
}

fn add_body(body: &Body, parent: &str, parts: &mut Parts) {
    // from the frame the last joint left (the parent body's own, to begin with) to this
    // body's frame
    let mut pending = body.pose;
    let mut at = parent.to_string();
    for (k, j) in body.joints.iter().enumerate() {
        let last = k + 1 == body.joints.len();
        let anchored_at_origin = j.pos.norm() == 0.0;
        let child = if last && anchored_at_origin {
            body.name.clone()
        } else {
            parts.fresh(format!("{}#{}", body.name, j.name))
        };
        let anchor = Pose::from_parts(Translation3::from(j.pos), Rotation3::identity());
        let kind = match j.kind {
            JointType::Hinge if j.range.is_some() => UrdfJointKind::Revolute,
            JointType::Hinge => UrdfJointKind::Continuous,
            JointType::Slide => UrdfJointKind::Prismatic,
            JointType::Ball => UrdfJointKind::Spherical,
            JointType::Free => UrdfJointKind::Floating,
        };
        // the model is written at q = ref: its pose at q = 0 is the turn (slide) by −ref
        let unwind = match j.kind {
            JointType::Hinge if j.reference != 0.0 => Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&Unit::new_normalize(j.axis), -j.reference),
            ),
            JointType::Slide if j.reference != 0.0 => {
                let v = j.axis.normalize() * -j.reference;
                Pose::translation(v.x, v.y, v.z)
            }
            _ => Pose::identity(),
        };
        let origin = pending * anchor * unwind;
        let mut joint = urdf_joint(j.name.clone(), kind, &at, &child, &origin);
        joint.axis = [j.axis.x, j.axis.y, j.axis.z];
        joint.limits = match j.kind {
            JointType::Hinge | JointType::Slide => j.range,
            _ => None,
        };
        joint.line = Some(j.line);
        let [damping, friction, armature] = j.dynamics;
        joint.friction = (j.dynamics != [0.0; 3]).then_some(dhx_urdf::JointDynamics {
            damping,
            friction,
            armature,
        });
        parts.joints.push(joint);
        if child != body.name {
            parts.links.push(child.clone());
            parts.link_lines.insert(child.clone(), j.line);
        }
        pending = anchor.inverse();
        at = child;
    }
    if at != body.name {
        let fixed_name = parts.fresh(format!("{}#fixed", body.name));
        let fixed = urdf_joint(fixed_name, UrdfJointKind::Fixed, &at, &body.name, &pending);
        parts.joints.push(UrdfJoint {
            line: Some(body.line),
            ..fixed
        });
    }
    parts.links.push(body.name.clone());
    parts.link_lines.insert(body.name.clone(), body.line);
    visuals(body, parts);
    for child in &body.children {
        add_body(child, &body.name, parts);
    }
}

fn visuals(body: &Body, parts: &mut Parts) {
    for Geom { line, pose, shape } in &body.geoms {
        let geometry = match shape {
            Ok(g) => g.clone(),
            Err(why) => {
                parts.visual_notes.push(UrdfNote::VisualUnreadable {
                    link: body.name.clone(),
                    line: *line,
                    why: why.clone(),
                });
                continue;
            }
        };
        parts.visuals.push(UrdfVisual {
            link: body.name.clone(),
            name: None,
            origin: *pose,
            geometry,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::rpy;
    use nalgebra::Rotation3;

    proptest::proptest! {
        /// rpy gives back the rotation to rounding, at and near pitch ±90° too.
        #[test]
        fn rpy_gives_back_the_rotation(
            r in -3.2f64..3.2,
            p in -1.6f64..1.6,
            y in -3.2f64..3.2,
            lock in proptest::option::of(-1e-9f64..1e-9),
        ) {
            let p = match lock {
                Some(off) => std::f64::consts::FRAC_PI_2.copysign(p) + off,
                None => p,
            };
            let want = Rotation3::from_euler_angles(r, p, y);
            let [a, b, c] = rpy(&want);
            let got = Rotation3::from_euler_angles(a, b, c);
            proptest::prop_assert!((got.matrix() - want.matrix()).norm() < 1e-14);
        }
    }
}
