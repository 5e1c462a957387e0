//! The chain's mass properties in DH links: every URDF link's `<inertial>` welded into the
//! DH link that carries it, expressed in that link's DH frame.
//!
//! Links joined to a chain link by fixed joints belong to its body, as for the visuals
//! ([`chain_body_of`]); links behind a movable joint outside the chain (a gripper's fingers)
//! are held at their home position and belong to the body they hang from, as in a model
//! reduced to the chain with every other joint locked at zero (Pinocchio's
//! `buildReducedModel` at the neutral configuration). The base body's mass is not carried:
//! a fixed-base robot's dynamics never see it.

use crate::chain::Chain;
use crate::model::UrdfModel;
use crate::note::UrdfNote;
use crate::visuals::chain_body_of;
use dhx_extract::Pose;
use dhx_geom::RigidInertia;
use std::collections::HashMap;

/// Relative slack of the physical-tensor check: rounding of inertias written with six
/// digits stays inside it, a tensor that breaks the triangle inequality does not.
const PHYSICAL_SLACK: f64 = 1e-6;

/// The mass properties of each DH link of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainDynamics {
    /// Link 1..n (the body moved by movable joint i), in the frame of
    /// [`DhTable::link_frames`](dhx_extract::DhTable::link_frames).
    pub links: Vec<RigidInertia>,
    /// For each DH link, the URDF links whose inertials it holds.
    pub sources: Vec<Vec<String>>,
    /// Inertias no body can have (a principal moment negative, or above the sum of the
    /// others), named; they are carried as written.
    pub notes: Vec<UrdfNote>,
}

/// The body (0 = base, k = moved by movable joint k) of every link of the base's tree with
/// the joints outside the chain held still: [`chain_body_of`], and any other link joins the
/// body of the nearest link above it that has one.
pub(crate) fn held_body_of(model: &UrdfModel, chain: &Chain) -> HashMap<String, usize> {
    let mut body_of = chain_body_of(model, chain);
    for link in model.links() {
        if body_of.contains_key(link) {
            continue;
        }
        let mut path = vec![link.as_str()];
        let mut at = link.as_str();
        let body = loop {
            match model.parent_of(at) {
                Some(j) => {
                    if let Some(&b) = body_of.get(&j.parent) {
                        break Some(b);
                    }
                    at = &j.parent;
                    path.push(at);
                }
                None => break None,
            }
        };
        if let Some(b) = body {
            for l in path {
                body_of.insert(l.to_string(), b);
            }
        }
    }
    body_of
}

/// Every link's pose at the home position in the chain base's frame, the chain's links where
/// the chain puts them (after `--snap`, its rounded joints) and every other link rigid to the
/// nearest chain link above it, as the model has it there: a body stays rigid to its link.
pub(crate) fn held_home_poses(model: &UrdfModel, chain: &Chain) -> HashMap<String, Pose> {
    let mut home = model.home_poses(&chain.base);
    let mut on_chain: HashMap<String, Pose> = HashMap::new();
    let mut t = chain.base_pose().inverse();
    on_chain.insert(chain.root().to_string(), t);
    for j in &chain.joints {
        t *= j.origin();
        on_chain.insert(j.child.clone(), t);
    }
    let links: Vec<String> = home.keys().cloned().collect();
    let mut moved = HashMap::new();
    for link in links {
        let mut at = link.as_str();
        let anchor = loop {
            if on_chain.contains_key(at) {
                break Some(at);
            }
            match model.parent_of(at) {
                Some(j) => at = &j.parent,
                None => break None,
            }
        };
        if let Some(a) = anchor
            && let (Some(chain_pose), Some(model_pose), Some(pose)) =
                (on_chain.get(a), home.get(a), home.get(&link))
        {
            moved.insert(link.clone(), chain_pose * model_pose.inverse() * pose);
        }
    }
    home.extend(moved);
    home
}

/// The chain's mass properties in DH links, given `frames`, the pose of each DH link's
/// frame at the home position in the chain's base-link frame (`DhTable::link_frames` at
/// q = 0, one per movable joint). `None` when no link moved by the chain has an
/// `<inertial>` (a kinematic-only URDF), or when one of them could not be read (its
/// [`UrdfNote::InertialUnreadable`] is among the model's reading notes): dynamics missing a
/// link's mass would be wrong, not approximate.
///
/// # Errors
/// [`UrdfNote::MassesNotFinite`] when the welded masses or inertias overflow f64;
/// [`UrdfNote::MassUnknown`] when the chain moves a link whose mass dhx cannot know
/// ([`UrdfModel::unknown_masses`]).
///
/// # Panics
/// If `frames` does not have one pose per movable joint of `chain`.
pub fn chain_dynamics(
    model: &UrdfModel,
    chain: &Chain,
    frames: &[Pose],
) -> Result<Option<ChainDynamics>, UrdfNote> {
    let n = chain.movable().count();
    assert_eq!(frames.len(), n, "one DH link frame per movable joint");
    // a kinematic-only model (most of a batch) costs no walk of its tree
    if model.inertials().is_empty() && model.unknown_masses().is_empty() {
        return Ok(None);
    }
    let body_of = held_body_of(model, chain);
    let moved = |link: &str| body_of.get(link).is_some_and(|&b| b > 0);
    let unreadable = model
        .reading_notes()
        .iter()
        .any(|note| matches!(note, UrdfNote::InertialUnreadable { link, .. } if moved(link)));
    if let Some((_, why)) = model.unknown_masses().iter().find(|(l, _)| moved(l)) {
        return Err(UrdfNote::MassUnknown { why: why.clone() });
    }
    if unreadable || !model.inertials().iter().any(|i| moved(&i.link)) {
        return Ok(None);
    }
    let home = held_home_poses(model, chain);
    let inverse: Vec<Pose> = frames.iter().map(Pose::inverse).collect();
    let mut links = vec![RigidInertia::zero(); n];
    let mut sources = vec![Vec::new(); n];
    let mut notes = Vec::new();
    for inertial in model.inertials() {
        let (Some(&b), Some(pose)) = (body_of.get(&inertial.link), home.get(&inertial.link)) else {
            continue;
        };
        if b == 0 {
            continue;
        }
        let body = inertial.in_link();
        if !body.is_physical(PHYSICAL_SLACK) {
            let note = UrdfNote::InertiaNotPhysical {
                link: inertial.link.clone(),
                line: inertial.line,
            };
            notes.push(match &inertial.file {
                Some(file) => UrdfNote::InFile {
                    file: file.clone(),
                    note: Box::new(note),
                },
                None => note,
            });
        }
        links[b - 1] = links[b - 1] + body.transformed(&(inverse[b - 1] * pose));
        sources[b - 1].push(inertial.link.clone());
    }
    let finite = |b: &RigidInertia| {
        b.mass.is_finite()
            && b.com.iter().all(|v| v.is_finite())
            && b.inertia.iter().all(|v| v.is_finite())
    };
    if let Some(k) = links.iter().position(|b| !finite(b)) {
        return Err(UrdfNote::MassesNotFinite {
            links: sources[k].clone(),
        });
    }
    Ok(Some(ChainDynamics {
        links,
        sources,
        notes,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{read_urdf, select_chain};

    /// A one-joint arm: link `l1` (2 kg, off-centre, its inertial turned 90° about X), a
    /// flange fixed to it (1 kg point), and a finger behind a prismatic joint outside the
    /// chain (0.5 kg point).
    fn arm(l1_mass: &str) -> String {
        format!(
            r#"<robot name="a">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0.02 0" rpy="1.5707963267948966 0 0"/>
    <mass value="{l1_mass}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="flange"><inertial><origin xyz="0 0 0"/><mass value="1"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="finger"><inertial><origin xyz="0.05 0 0"/><mass value="0.5"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/></joint>
  <joint name="f" type="fixed"><parent link="l1"/><child link="flange"/><origin xyz="0.3 0 0"/></joint>
  <joint name="g" type="prismatic"><parent link="flange"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
</robot>"#
        )
    }

    #[test]
    fn welded_and_held_links_add_up_by_hand() {
        let model = read_urdf(&arm("2"), "a.urdf").unwrap();
        let chain = select_chain(&model, Some("base"), Some("flange")).unwrap();
        // the DH link frame: at the joint, turned 90° about Z
        let frame = Pose::from_parts(
            nalgebra::Translation3::new(0.0, 0.0, 0.2),
            nalgebra::Rotation3::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        );
        let d = chain_dynamics(&model, &chain, &[frame]).unwrap().unwrap();
        assert_eq!(d.sources, vec![vec!["l1", "flange", "finger"]]);
        let body = d.links[0];
        // by hand, in l1's frame: masses at x = 0.1, 0.3, 0.35 (y = 0.02, 0, 0)
        let (m, cx, cy) = (3.5, (0.2 + 0.3 + 0.175) / 3.5, 0.04 / 3.5);
        assert!((body.mass - m).abs() < 1e-15);
        // the frame is l1's turned +90° about Z: x_frame = y_l1, y_frame = −x_l1
        assert!((body.com - nalgebra::Vector3::new(cy, -cx, 0.0)).norm() < 1e-15);
        // about the centre, along Z (the rotated inertial's izz is its iyy, 0.02): the
        // parallel-axis terms summed point by point
        let izz = 0.02
            + 2.0 * ((0.1 - cx).powi(2) + (0.02 - cy).powi(2))
            + 1.0 * ((0.3 - cx).powi(2) + cy.powi(2))
            + 0.5 * ((0.35 - cx).powi(2) + cy.powi(2));
        assert!(
            (body.inertia[(2, 2)] - izz).abs() < 1e-15,
            "{}",
            body.inertia
        );
        // the X and Y moments swap with the frame's turn; the 90° about X made l1's
        // y-moment (0.02) its z-moment and its z-moment (0.03) its y-moment
        let ixx_l1 = 0.01 + 2.0 * (0.02 - cy).powi(2) + cy.powi(2) + 0.5 * cy.powi(2);
        assert!((body.inertia[(1, 1)] - ixx_l1).abs() < 1e-15);
        assert!(d.notes.is_empty());
    }

    #[test]
    fn an_unreadable_inertial_means_no_dynamics_and_says_so() {
        let model = read_urdf(&arm("-2"), "a.urdf").unwrap();
        let chain = select_chain(&model, Some("base"), Some("flange")).unwrap();
        assert!(
            chain_dynamics(&model, &chain, &[Pose::identity()])
                .unwrap()
                .is_none()
        );
        let note = model
            .reading_notes()
            .iter()
            .map(ToString::to_string)
            .collect::<String>();
        assert!(
            note.contains("link \"l1\"") && note.contains("-2"),
            "{note}"
        );
    }

    #[test]
    fn a_kinematic_urdf_has_no_dynamics() {
        let text = arm("2")
            .replace("<inertial>", "<!--")
            .replace("</inertial>", "-->");
        let model = read_urdf(&text, "a.urdf").unwrap();
        let chain = select_chain(&model, Some("base"), Some("flange")).unwrap();
        assert!(
            chain_dynamics(&model, &chain, &[Pose::identity()])
                .unwrap()
                .is_none()
        );
    }
}
