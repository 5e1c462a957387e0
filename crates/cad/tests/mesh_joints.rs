//! Joint axes from meshes that mate the way real exports do (`fixture::mated_parts`): bores
//! meeting shafts and flanges of other radii, smooth housings, open shells, coarse circles,
//! hexagonal nuts, axes that coincide at home, and a joint that shows nothing. Each axis is
//! checked against the DH table that generated the parts.

use dhx_cad::{EvidenceConfig, FeatureKind, MeshJoint, mesh_joints};
use dhx_extract::DhTable;
use dhx_mesh::Part;
use dhx_testkit::{MatedSpec, iiwa, mated_parts, puma560, to_stl};
use nalgebra::{Point3, Vector3};

/// The worst angle (rad) and offset at the contact point (m) of the found axes against the
/// table's, for the joints that have evidence.
fn errors(table: &DhTable, found: &[MeshJoint]) -> (f64, f64) {
    let frames = table.joint_frames(&vec![0.0; table.rows.len()]);
    let mut worst = (0.0f64, 0.0f64);
    for (f, j) in frames.iter().zip(found) {
        let (Some((_, d)), Some(c)) = (j.axis, j.contact) else {
            continue;
        };
        let z = f.rotation * Vector3::z();
        let o = Point3::from(f.translation.vector);
        worst.0 = worst.0.max(d.cross(&z).norm());
        worst.1 = worst.1.max((c - o).cross(&z).norm());
    }
    worst
}

#[test]
fn bores_shafts_and_flanges_of_other_radii_give_every_axis() {
    for (name, table) in [("PUMA 560", puma560(0.1)), ("iiwa", iiwa())] {
        let spec = MatedSpec {
            coarse_joint: Some(2),
            ..MatedSpec::default()
        };
        let parts = mated_parts(&table, &spec);
        let found = mesh_joints(&parts, &EvidenceConfig::default());
        assert_eq!(found.len(), table.rows.len());
        for (k, j) in found.iter().enumerate() {
            assert!(j.axis.is_some(), "{name} joint {}: no axis", k + 1);
            assert!(
                j.confidence > 0.6,
                "{name} joint {}: confidence {}",
                k + 1,
                j.confidence
            );
            assert_eq!(j.equal_pairs, 0, "no two mating radii are equal here");
            assert!(
                j.gap < 1e-9,
                "{name} joint {}: the flange touches the bore",
                k + 1
            );
            let sides = |s| j.features.iter().filter(|f| f.side == s).count();
            assert!(sides(dhx_cad::Side::Parent) > 0 && sides(dhx_cad::Side::Child) > 0);
            // a hexagon (circumradius 0.9 R) is never taken for a circle
            assert!(
                j.features
                    .iter()
                    .all(|f| (f.radius - 0.9 * spec.radius).abs() > 1e-3),
                "{name} joint {}: a hexagon was taken",
                k + 1
            );
        }
        let (angle, offset) = errors(&table, &found);
        assert!(
            angle < 1e-9 && offset < 1e-9,
            "{name}: {angle:e} rad, {offset:e} m"
        );
        // the smooth housings were seen as surface patches
        assert!(
            found
                .iter()
                .flat_map(|j| &j.features)
                .any(|f| f.kind == FeatureKind::Surface)
        );
    }
}

#[test]
fn a_joint_without_features_is_reported_not_guessed() {
    let table = iiwa();
    let parts = mated_parts(
        &table,
        &MatedSpec {
            hidden_joint: Some(3),
            ..MatedSpec::default()
        },
    );
    let found = mesh_joints(&parts, &EvidenceConfig::default());
    let hidden = &found[3];
    assert!(hidden.axis.is_none() && hidden.contact.is_none());
    assert_eq!(hidden.confidence, 0.0);
    assert!(hidden.features.is_empty());
    // its neighbours are not disturbed
    for k in [2, 4] {
        assert!(found[k].axis.is_some(), "joint {}", k + 1);
    }
    let (angle, offset) = errors(&table, &found);
    assert!(angle < 1e-9 && offset < 1e-9, "{angle:e} rad, {offset:e} m");
}

#[test]
fn f32_millimetre_exports_keep_the_axes_to_their_precision() {
    let table = iiwa();
    let parts = mated_parts(&table, &MatedSpec::default());
    // through binary STL in millimetres (f32), read back in metres
    let dir = tempfile::tempdir().unwrap();
    let read: Vec<Part> = parts
        .iter()
        .map(|p| {
            let path = dir.path().join(format!("{}.stl", p.name));
            std::fs::write(&path, to_stl(p, 1000.0)).unwrap();
            dhx_mesh::load_part(&path, 1e-3).unwrap()
        })
        .collect();
    let found = mesh_joints(&read, &EvidenceConfig::default());
    assert!(found.iter().all(|j| j.axis.is_some()));
    let (angle, offset) = errors(&table, &found);
    // f32 millimetres carry about 1e-7 of a 1 m model
    assert!(angle < 1e-6 && offset < 1e-6, "{angle:e} rad, {offset:e} m");
}

#[test]
fn part_folders_that_mate_by_other_radii_give_their_axes() {
    let table = puma560(0.1);
    let parts = mated_parts(&table, &MatedSpec::default());
    let dir = tempfile::tempdir().unwrap();
    for p in &parts {
        std::fs::write(dir.path().join(format!("{}.stl", p.name)), to_stl(p, 1.0)).unwrap();
    }
    let asm = dhx_mesh::load_folder(dir.path(), None).unwrap();
    let found = dhx_cad::axes_from_assembly(&asm, &dhx_cad::AssemblyConfig::default()).unwrap();
    let frames = table.joint_frames(&[0.0; 6]);
    for (k, (a, f)) in found.axes.axes.iter().zip(&frames).enumerate() {
        let z = f.rotation * Vector3::z();
        let o = Point3::from(f.translation.vector);
        let p = a.point.unwrap();
        assert!(a.direction.cross(&z).norm() < 1e-6, "joint {}", k + 1);
        assert!((p - o).cross(&z).norm() < 1e-6, "joint {}", k + 1);
        // the sense runs from the parent's features to the child's, as the Insert's does
        assert!(a.direction.dot(&z) > 0.0, "joint {}: sense", k + 1);
    }
    assert!(
        found
            .warnings
            .iter()
            .filter(|w| matches!(w, dhx_cad::CadNote::OtherRadii { .. })
                && w.to_string().contains("no equal-radius pair"))
            .count()
            == 6,
        "{:?}",
        found.warnings
    );
}

/// Two parts whose equal bearing circles touch along the axis, the child's `shift` (m)
/// across it: a base drum (r 40 mm) and a turret drum on top of it.
fn drums(shift: f64) -> Vec<Part> {
    use dhx_testkit::cylinder;
    let r = 0.04;
    let base = cylinder(
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(0.0, 0.0, 0.1),
        r,
        64,
    );
    let x = Vector3::x() * shift;
    let top = cylinder(
        Point3::new(0.0, 0.0, 0.1) + x,
        Point3::new(0.0, 0.0, 0.2) + x,
        r,
        64,
    );
    vec![
        Part {
            name: "base".into(),
            meshes: vec![base],
        },
        Part {
            name: "turret".into(),
            meshes: vec![top],
        },
    ]
}

/// A shaft and its bore drawn a millimetre apart are a finding, not "no evidence" and not an
/// axis: the split is reported with its distance; closer than a family tolerates they are
/// one family, and farther than a tenth of the radius they are no mate at all.
#[test]
fn mating_circles_that_miss_each_other_are_reported_as_a_split() {
    let cfg = EvidenceConfig::default();
    let z = Some((Some(Point3::new(0.0, 0.0, 0.1)), Vector3::z()));
    let split = dhx_cad::mesh_joints_near(&drums(1e-3), &cfg, &[z]);
    assert!(split[0].axis.is_none(), "{:?}", split[0].axis);
    let s = split[0].split.as_ref().expect("a split");
    assert!((s.offset - 1e-3).abs() < 1e-9, "offset {}", s.offset);
    assert!(
        s.gap < 1e-9 && s.angle < 1e-9,
        "gap {} angle {}",
        s.gap,
        s.angle
    );
    assert!((s.parent.radius - 0.04).abs() < 1e-6 && (s.child.radius - 0.04).abs() < 1e-6);
    assert_eq!(
        (s.parent.part.as_str(), s.child.part.as_str()),
        ("base", "turret")
    );
    // the child's circle is the shifted one
    assert!((s.child.center.x - 1e-3).abs() < 1e-9 && s.parent.center.x.abs() < 1e-9);

    // a few hundredths of a millimetre: one family, with an axis between them
    let close = dhx_cad::mesh_joints_near(&drums(2e-5), &cfg, &[z]);
    assert!(close[0].axis.is_some() && close[0].split.is_none());

    // 10 mm on a 40 mm radius (more than a tenth of it): not one shaft and its bore
    let apart = dhx_cad::mesh_joints_near(&drums(1e-2), &cfg, &[z]);
    assert!(apart[0].axis.is_none() && apart[0].split.is_none());

    // an expected axis 50 mm away (beyond 0.1 of the parts' size) is not this mate's
    let far = Some((Some(Point3::new(0.05, 0.0, 0.1)), Vector3::z()));
    let elsewhere = dhx_cad::mesh_joints_near(&drums(1e-3), &cfg, &[far]);
    assert!(elsewhere[0].split.is_none());
    // nor is a slide's direction, which has no line for the circles to be near
    let slide = dhx_cad::mesh_joints_near(&drums(1e-3), &cfg, &[Some((None, Vector3::z()))]);
    assert!(slide[0].split.is_none());
}

/// Two links that share only a pin's axis: a screw hole's 2 mm circles on 0.2 m links are no
/// bearing (they share their axis by chance as often as by design), a 10 mm shaft's are.
#[test]
fn screw_holes_are_no_bearing() {
    use dhx_testkit::cylinder;
    let links = |r: f64| {
        let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        vec![
            Part {
                name: "upper".into(),
                meshes: vec![
                    cylinder(p(-0.1, 0.0, 0.0), p(0.1, 0.0, 0.0), 0.04, 64),
                    cylinder(p(0.05, 0.0, 0.04), p(0.05, 0.0, 0.05), r, 32),
                ],
            },
            Part {
                name: "lower".into(),
                meshes: vec![
                    cylinder(p(0.05, 0.0, 0.05), p(0.05, 0.0, 0.06), r, 32),
                    cylinder(p(-0.1, 0.3, 0.1), p(0.1, 0.3, 0.1), 0.04, 64),
                ],
            },
        ]
    };
    let cfg = EvidenceConfig::default();
    let hint = [Some((Some(Point3::new(0.05, 0.0, 0.05)), Vector3::z()))];
    let screw = dhx_cad::mesh_joints_near(&links(0.002), &cfg, &hint);
    assert!(screw[0].axis.is_none(), "a 2 mm hole taken for a bearing");
    // it is the bearing size that refuses them: the holes are coaxial and touch
    let any = EvidenceConfig {
        min_bearing: 0.0,
        ..cfg
    };
    assert!(
        dhx_cad::mesh_joints_near(&links(0.002), &any, &hint)[0]
            .axis
            .is_some()
    );
    let shaft = dhx_cad::mesh_joints_near(&links(0.01), &cfg, &hint);
    let (p, d) = shaft[0].axis.expect("a 10 mm shaft is a bearing");
    assert!(d.cross(&Vector3::z()).norm() < 1e-9);
    assert!(
        (p - Point3::new(0.05, 0.0, 0.05))
            .cross(&Vector3::z())
            .norm()
            < 1e-9
    );
}

/// Smooth-shaded housings: drums whose mating ends are filleted (no sharp circle where they
/// meet; their far rims are too far apart to mate). Only their cylindrical surfaces show the
/// joint, around an expected axis (fitted freely, so an expected axis 2 mm off still gives
/// the drums' own) or, without one, around each axis the parts' own features propose.
#[test]
fn smooth_housings_show_their_axis_around_an_expected_one() {
    use dhx_testkit::filleted_cylinder;
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    let parts = vec![
        Part {
            name: "drum".into(),
            meshes: vec![filleted_cylinder(
                p(0.0, 0.0, 0.1),
                p(0.0, 0.0, 0.0),
                0.04,
                0.005,
                64,
            )],
        },
        Part {
            name: "turret".into(),
            meshes: vec![filleted_cylinder(
                p(0.0, 0.0, 0.1),
                p(0.0, 0.0, 0.2),
                0.04,
                0.005,
                64,
            )],
        },
    ];
    let cfg = EvidenceConfig::default();
    for hint in [
        None,
        Some((Some(p(0.0, 0.0, 0.1)), Vector3::z())),
        Some((Some(p(2e-3, 0.0, 0.1)), Vector3::z())),
    ] {
        let j = &dhx_cad::mesh_joints_near(&parts, &cfg, &[hint])[0];
        let (o, d) = j.axis.expect("the housings' axis");
        assert!(d.cross(&Vector3::z()).norm() < 1e-9, "{d:?}");
        assert!(
            (o - p(0.0, 0.0, 0.0)).cross(&Vector3::z()).norm() < 1e-9,
            "{o:?}"
        );
        assert!(j.features.iter().all(|f| f.kind == FeatureKind::Surface));
        assert!(j.features.iter().all(|f| (f.radius - 0.04).abs() < 1e-9));
    }
}

/// The same filleted drums as an assembly: they share no sharp circle, and the assembly
/// path, searching sharp edges first, finds the housings around the axis their rims propose
/// as `dhx check` does (one engine).
#[test]
fn an_assembly_of_smooth_housings_gives_their_axis() {
    use dhx_testkit::filleted_cylinder;
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    let drum = |name: &str, a: f64, b: f64| Part {
        name: name.into(),
        meshes: vec![filleted_cylinder(
            p(0.0, 0.0, a),
            p(0.0, 0.0, b),
            0.04,
            0.005,
            64,
        )],
    };
    let asm = dhx_mesh::Assembly {
        parts: vec![drum("drum", 0.1, 0.0), drum("turret", 0.1, 0.2)],
        manifest: Default::default(),
        scale: 1.0,
    };
    let found = dhx_cad::axes_from_assembly(&asm, &dhx_cad::AssemblyConfig::default()).unwrap();
    let a = &found.axes.axes[0];
    assert!(a.direction.cross(&Vector3::z()).norm() < 1e-9, "{a:?}");
    assert!(a.point.unwrap().coords.xy().norm() < 1e-9, "{a:?}");
    assert!(found.evidence[0].pairs > 0 && found.evidence[0].circles.0.is_empty());
}

/// A joint pinned to one bolt of two perforated plates (a manifest's axis through it) takes
/// that bolt's line; unpinned, the bearing. The bolts far from the pinned line are compared
/// only with bearing-sized circles, as for every joint (all pairs of 972 bolts' 3,892 circles
/// took 152 ms against 19 ms, growing with the square; `cargo bench -p dhx-cad --bench
/// mesh_joints -- pinned`).
#[test]
fn a_joint_pinned_among_perforated_plates_takes_its_bolt() {
    let (parts, bolts) = dhx_testkit::perforated_plates(12, 0.4);
    assert!(bolts.len() > 100);
    let cfg = EvidenceConfig::default();
    let features = dhx_cad::edge_features(&parts, &cfg);
    assert!(features.circles().iter().map(Vec::len).sum::<usize>() > 4 * bolts.len());
    let z = Vector3::z();
    for &(x, y) in [bolts[0], bolts[bolts.len() / 2], bolts[bolts.len() - 1]].iter() {
        let prior = dhx_cad::JointPrior {
            pinned: Some((Point3::new(x, y, 0.0), z)),
            revolute: true,
            ..Default::default()
        };
        let found = dhx_cad::chain_joints(&features, &parts, &cfg, &[prior]);
        let (p, d) = found[0].axis.expect("the pinned bolt's axis");
        assert!(d.cross(&z).norm() < 1e-9, "{d:?}");
        assert!(
            (p.coords.xy() - nalgebra::Vector2::new(x, y)).norm() < 1e-9,
            "{p:?} {x} {y}"
        );
    }
    let free = dhx_cad::JointPrior {
        revolute: true,
        ..Default::default()
    };
    let found = dhx_cad::chain_joints(&features, &parts, &cfg, &[free]);
    let (p, d) = found[0].axis.expect("the bearing");
    assert!(
        d.cross(&z).norm() < 1e-9 && p.coords.xy().norm() < 1e-9,
        "{p:?}"
    );
}
