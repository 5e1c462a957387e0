//! CAD assemblies generated from DH tables give their joint axes back.

use dhx_cad::{AssemblyConfig, CadError, axes_from_assembly};
use dhx_extract::{DhTable, JointKind, Pose};
use dhx_geom::Line;
use dhx_mesh::{load_folder, load_gltf_assembly};
use dhx_testkit::{FixtureSpec, puma560, robot_parts, to_glb, to_stl};
use nalgebra::{Point3, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A base away from the world origin, turned, so frame 1 is not the world frame.
fn placed(t: DhTable) -> DhTable {
    DhTable {
        base: Pose::translation(0.1, -0.2, 0.0) * Pose::rotation(Vector3::new(0.0, 0.0, 0.4)),
        ..t
    }
}

fn puma() -> DhTable {
    placed(puma560(0.08))
}

fn kr5() -> DhTable {
    use JointKind::Revolute as R;
    placed(DhTable {
        tool: Pose::translation(0.0, 0.0, 0.08),
        ..DhTable::standard(&[
            (R, 0.0, 0.4, 0.18, -FRAC_PI_2),
            (R, 0.0, 0.0, 0.6, 0.0),
            (R, 0.0, 0.0, 0.12, FRAC_PI_2),
            (R, 0.0, -0.62, 0.0, -FRAC_PI_2),
            (R, 0.0, 0.0, 0.0, FRAC_PI_2),
            (R, 0.0, -0.115, 0.0, 0.0),
        ])
    })
}

fn write(truth: &DhTable, spec: &FixtureSpec, scale: f64) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for part in robot_parts(truth, spec) {
        std::fs::write(
            dir.path().join(format!("{}.stl", part.name)),
            to_stl(&part, scale),
        )
        .unwrap();
    }
    dir
}

/// `truth` as a Y-up glTF file holds it: turned −90° about X.
fn y_up(truth: &DhTable) -> DhTable {
    let mut t = truth.clone();
    t.base = Pose::rotation(Vector3::x() * -FRAC_PI_2) * t.base;
    t
}

fn check(truth: &DhTable, spec: &FixtureSpec, scale: f64) {
    let dir = write(truth, spec, scale);
    let asm = load_folder(dir.path(), Some(1.0 / scale)).unwrap();
    check_assembly(truth, spec, &asm);
}

fn check_assembly(truth: &DhTable, spec: &FixtureSpec, asm: &dhx_mesh::Assembly) {
    let found = axes_from_assembly(asm, &AssemblyConfig::default()).unwrap();
    let frames = truth.joint_frames(&vec![0.0; truth.rows.len()]);
    let size = 1.5;
    for (i, (axis, f)) in found.axes.axes.iter().zip(&frames).enumerate() {
        let e = f.rotation * Vector3::z();
        let line = Line::through(Point3::from(f.translation.vector), e).unwrap();
        let d = axis.direction.normalize();
        let angle = d.cross(&e).norm().atan2(d.dot(&e).abs());
        let off = line.distance_to_point(&axis.point.unwrap());
        assert!(
            angle < 1e-6,
            "{} segments, joint {}: direction off by {angle:e}",
            spec.segments,
            i + 1
        );
        assert!(
            off < 1e-6 * size,
            "{} segments, joint {}: position off by {off:e}",
            spec.segments,
            i + 1
        );
        assert!(found.evidence[i].pairs >= 1 && found.evidence[i].flush >= 1);
    }
    // the tool point is the flange centre
    if let dhx_extract::Tool::Point(p) = found.axes.tool {
        let want = truth.fk(&vec![0.0; truth.rows.len()]).translation.vector;
        assert!((p.coords - want).norm() < 1e-6, "tool point {p}");
    } else {
        panic!("no tool point");
    }
    // the last part's FK: the table extracted from the found axes moves points a fifth of
    // the size around the flange as the true table does, at 25 joint positions (each
    // joint's sense as the extracted frame has it against the true one)
    let ext = dhx_extract::extract(&found.axes, &dhx_extract::Config::default()).unwrap();
    let n = truth.rows.len();
    let home = vec![0.0; n];
    let senses: Vec<f64> = ext
        .table
        .joint_frames(&home)
        .iter()
        .zip(&frames)
        .map(|(a, b)| {
            (a.rotation * Vector3::z())
                .dot(&(b.rotation * Vector3::z()))
                .signum()
        })
        .collect();
    let (home_true, home_found) = (truth.fk(&home), ext.table.fk(&home));
    let flange = Point3::from(home_true.translation.vector);
    for k in 0..25 {
        let q: Vec<f64> = (0..n)
            .map(|i| 2.5 * (0.7 * (7 * k + 13 * i + 1) as f64).sin())
            .collect();
        let qf: Vec<f64> = q.iter().zip(&senses).map(|(q, s)| q * s).collect();
        let moved_true = truth.fk(&q) * home_true.inverse();
        let moved_found = ext.table.fk(&qf) * home_found.inverse();
        for d in [Vector3::x(), Vector3::y(), Vector3::z(), -Vector3::x()] {
            let p = flange + d * 0.2 * size;
            let err = (moved_true * p - moved_found * p).norm();
            assert!(
                err < 1e-5 * size,
                "{} segments: the last part is {err:e} off at pose {k}",
                spec.segments
            );
        }
    }
}

#[test]
fn exact_tessellations_give_the_axes_to_1e_6() {
    for truth in [puma(), kr5()] {
        for segments in [8, 12, 33, 64, 256] {
            check(
                &truth,
                &FixtureSpec {
                    segments,
                    ..FixtureSpec::default()
                },
                1.0,
            );
        }
    }
}

/// Chamfered joints (rims where faces turn 45°), filleted ones (no rim at the far ends),
/// hexagonal nuts (not circles) and bosses on other axes: the joints are still found, at
/// every tessellation, as part folders and as one GLB.
#[test]
fn chamfers_fillets_and_distractors_do_not_win() {
    for truth in [puma(), kr5()] {
        for segments in [8, 12, 33, 256] {
            for (chamfer, fillet) in [(true, false), (false, true)] {
                let spec = FixtureSpec {
                    segments,
                    chamfer,
                    fillet,
                    distractors: true,
                    ..FixtureSpec::default()
                };
                check(&truth, &spec, 1.0);
                // and the same parts as one GLB
                let dir = tempfile::tempdir().unwrap();
                let path = dir.path().join("robot.glb");
                std::fs::write(&path, to_glb(&robot_parts(&truth, &spec), false)).unwrap();
                check_assembly(&truth, &spec, &load_gltf_assembly(&path, None).unwrap());
            }
        }
    }
}

#[test]
fn millimetre_parts_read_with_their_unit() {
    check(&puma(), &FixtureSpec::default(), 1000.0);
}

#[test]
fn parts_without_shared_circles_are_a_named_error() {
    let truth = puma();
    let dir = write(&truth, &FixtureSpec::default(), 1.0);
    // replace link 3 by a lone box: joints 3 and 4 lose their evidence
    let lone = dhx_mesh::Part {
        name: "03_link3".into(),
        meshes: vec![dhx_testkit::cylinder(
            Point3::new(5.0, 5.0, 5.0),
            Point3::new(5.0, 5.0, 5.1),
            0.3,
            16,
        )],
    };
    std::fs::write(dir.path().join("03_link3.stl"), to_stl(&lone, 1.0)).unwrap();
    let asm = load_folder(dir.path(), None).unwrap();
    let e = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap_err();
    assert!(matches!(e, CadError::NoEvidence { joint: 3, .. }), "{e}");
    assert!(
        e.to_string().contains("\"02_link2\" and \"03_link3\""),
        "{e}"
    );
    std::fs::write(
        dir.path().join("04_link4.stl"),
        b"solid broken\nfacet normal 0 0",
    )
    .unwrap();
    let e = load_folder(dir.path(), None).unwrap_err().to_string();
    assert!(e.contains("04_link4"), "{e}");
}

/// A tube of radius 0.04 parallel to Z through (x, 0), from z = a to b: one mesh of a part.
fn z_tube(x: f64, a: f64, b: f64) -> dhx_mesh::Mesh {
    dhx_testkit::cylinder(Point3::new(x, 0.0, a), Point3::new(x, 0.0, b), 0.04, 64)
}

/// [`z_tube`] as a part of its own.
fn z_tube_part(name: &str, x: f64, a: f64, b: f64) -> dhx_mesh::Part {
    dhx_mesh::Part {
        name: name.into(),
        meshes: vec![z_tube(x, a, b)],
    }
}

/// An assembly of `parts` built by hand: no manifest, metres.
fn bare(parts: Vec<dhx_mesh::Part>) -> dhx_mesh::Assembly {
    dhx_mesh::Assembly {
        parts,
        manifest: Default::default(),
        scale: 1.0,
    }
}

/// Three tubes end to end: the second Insert lies on the first joint's line, and two revolute
/// joints on one line would turn the middle tube twice. It is taken as the tubes' shape and
/// the joint is named as without evidence, never guessed (a Panda's elbow housings, read as
/// one GLB, gave a vertical J4 on J3's line before).
#[test]
fn an_insert_on_the_previous_joints_line_is_no_joint() {
    let tube = |name: &str, a: f64, b: f64, x: f64| z_tube_part(name, x, a, b);
    let asm = bare;
    let cfg = AssemblyConfig::default();
    let inline = asm(vec![
        tube("base", 0.0, 0.1, 0.0),
        tube("middle", 0.1, 0.2, 0.0),
        tube("top", 0.2, 0.3, 0.0),
    ]);
    let found = dhx_cad::found_axes_from_assembly(&inline, &cfg).unwrap();
    assert!(found.joints[0].is_ok(), "J1 is the first Insert");
    assert!(
        matches!(found.joints[1], Err(CadError::NoEvidence { joint: 2, .. })),
        "{:?}",
        found.joints[1]
    );
    // and its error says why: the circles it shares lie on J1's line
    let why = found.joints[1].as_ref().unwrap_err().to_string();
    assert!(why.contains("lie on joint J1's axis"), "{why}");
    assert!(
        found
            .warnings
            .iter()
            .any(|w| w.to_string().contains("lie on joint J1's axis")),
        "{:?}",
        found.warnings
    );
}

/// A slide and a turn on one line are no conflict (a SCARA's quill): a prismatic Z given by
/// the manifest, then a revolute J2 on its line shown only by features of other radii, keeps
/// its axis (a review's case: the rule for two revolute joints once discarded it).
#[test]
fn a_turn_on_a_slides_line_keeps_its_axis() {
    let p = Point3::new;
    let part = |name: &str, meshes| dhx_mesh::Part {
        name: name.into(),
        meshes,
    };
    let c = dhx_testkit::cylinder;
    let dir = tempfile::tempdir().unwrap();
    let parts = [
        part("00_base", vec![c(p(0., 0., 0.), p(0., 0., 0.1), 0.06, 48)]),
        part(
            "01_quill",
            vec![c(p(0., 0., 0.1), p(0., 0., 0.3), 0.04, 48)],
        ),
        part(
            "02_arm",
            vec![
                c(p(0., 0., 0.3), p(0., 0., 0.33), 0.05, 48),
                c(p(0., 0., 0.32), p(0.3, 0., 0.32), 0.01, 24),
            ],
        ),
    ];
    for part in &parts {
        std::fs::write(
            dir.path().join(format!("{}.stl", part.name)),
            to_stl(part, 1.0),
        )
        .unwrap();
    }
    std::fs::write(
        dir.path().join("assembly.toml"),
        "joints = [{ name = \"Z\", type = \"prismatic\", point = [0, 0, 0.1], direction = [0, 0, 1] }, \"J2\"]\ntool_point = [0.3, 0, 0.32]\n",
    )
    .unwrap();
    let asm = load_folder(dir.path(), None).unwrap();
    let found = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
    let j2 = &found.axes.axes[1];
    assert_eq!(j2.kind, JointKind::Revolute);
    assert!(
        j2.direction.normalize().cross(&Vector3::z()).norm() < 1e-6,
        "{j2:?}"
    );
    let on = j2.point.unwrap();
    assert!((on.x.powi(2) + on.y.powi(2)).sqrt() < 1e-6, "{on:?}");
}

/// One GLB file holding the assembly: a node per part under a grouping root, nested
/// transforms, each part split into several primitives, f32 positions.
#[test]
fn single_file_glb_assemblies_with_nested_transforms() {
    for truth in [puma(), kr5()] {
        for nested in [false, true] {
            let spec = FixtureSpec {
                segments: 24,
                ..FixtureSpec::default()
            };
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("robot.glb");
            std::fs::write(&path, to_glb(&robot_parts(&truth, &spec), nested)).unwrap();
            let asm = load_gltf_assembly(&path, None).unwrap();
            assert_eq!(asm.parts.len(), 7);
            assert_eq!(asm.parts[0].name, "00_base");
            // a nested file is Y-up, as glTF is: the robot stands along the file's +Y
            check_assembly(
                &if nested { y_up(&truth) } else { truth.clone() },
                &spec,
                &asm,
            );
        }
    }
    // a GLB per part in a folder works too
    let truth = puma();
    let spec = FixtureSpec::default();
    let dir = tempfile::tempdir().unwrap();
    for part in robot_parts(&truth, &spec) {
        std::fs::write(
            dir.path().join(format!("{}.glb", part.name)),
            to_glb(std::slice::from_ref(&part), true),
        )
        .unwrap();
    }
    check_assembly(
        &y_up(&truth),
        &spec,
        &load_folder(dir.path(), None).unwrap(),
    );
    // a .gltf whose buffer file is missing is a named error
    let lonely = dir.path().join("lonely.gltf");
    std::fs::write(
        &lonely,
        r#"{"asset": {"version": "2.0"}, "buffers": [{"uri": "gone.bin", "byteLength": 12}]}"#,
    )
    .unwrap();
    let e = dhx_mesh::load_gltf(&lonely, false).unwrap_err().to_string();
    assert!(e.contains("lonely") && e.contains("buffers"), "{e}");
    std::fs::remove_file(&lonely).unwrap();
    // truncated files are named errors
    let bad = dir.path().join("03_link3.glb");
    let bytes = std::fs::read(&bad).unwrap();
    std::fs::write(&bad, &bytes[..bytes.len() / 2]).unwrap();
    let e = load_folder(dir.path(), None).unwrap_err().to_string();
    assert!(e.contains("03_link3"), "{e}");
}

/// With vertex noise, the joint axes are as good as a full geometric least-squares fit of
/// the same edge points started at the truth (within 2x; figures in docs/PERFORMANCE.md).
#[test]
fn noisy_meshes_are_as_good_as_a_full_geometric_fit() {
    let truth = puma();
    let frames = truth.joint_frames(&[0.0; 6]);
    for sigma in [10e-6, 30e-6] {
        let (mut ours, mut reference) = (0.0, 0.0);
        let (mut ours_pos, mut reference_pos) = (0.0, 0.0);
        for seed in 0..10 {
            let spec = FixtureSpec {
                segments: 32,
                noise: sigma,
                seed,
                ..FixtureSpec::default()
            };
            let dir = write(&truth, &spec, 1.0);
            let asm = load_folder(dir.path(), None).unwrap();
            let found = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
            for (i, f) in frames.iter().enumerate() {
                let e = f.rotation * Vector3::z();
                let line = Line::through(Point3::from(f.translation.vector), e).unwrap();
                let err = |p: Point3<f64>, d: Vector3<f64>| {
                    let d = d.normalize();
                    (
                        d.cross(&e).norm().atan2(d.dot(&e).abs()),
                        line.distance_to_point(&p),
                    )
                };
                let ev = &found.evidence[i];
                let (a, p) = err(ev.point, ev.direction);
                ours += a * a;
                ours_pos += p * p;
                // the same edge points, fitted from the true axis
                let pts: Vec<Vec<Point3<f64>>> = ev
                    .circles
                    .0
                    .iter()
                    .map(|&k| found.circles[i][k].edge_points.clone())
                    .chain(
                        ev.circles
                            .1
                            .iter()
                            .map(|&k| found.circles[i + 1][k].edge_points.clone()),
                    )
                    .collect();
                let best =
                    dhx_geom::fit_coaxial_circles(&pts, Point3::from(f.translation.vector), e)
                        .unwrap();
                let (ra, rp) = err(best.point, best.direction);
                reference += ra * ra;
                reference_pos += rp * rp;
            }
        }
        let (ratio, ratio_pos) = ((ours / reference).sqrt(), (ours_pos / reference_pos).sqrt());
        eprintln!(
            "vertex noise {sigma:e} m, 32 segments, 10 trials x 6 joints: RMS axis error {:.3e} rad / {:.3e} m, full geometric fit {:.3e} rad / {:.3e} m, ratio {ratio:.3} / {ratio_pos:.3}",
            (ours / 60.0).sqrt(),
            (ours_pos / 60.0).sqrt(),
            (reference / 60.0).sqrt(),
            (reference_pos / 60.0).sqrt()
        );
        assert!(
            ratio <= 2.0 && ratio_pos <= 2.0,
            "sigma {sigma}: {ratio} / {ratio_pos}"
        );
    }
}

/// A manifest (`assembly.toml`) names the joints, gives a prismatic joint its direction (a
/// slide shows no circles), and can pin a revolute joint to one of several candidate axes.
#[test]
fn the_manifest_names_joints_gives_prismatic_axes_and_pins_ambiguous_ones() {
    use JointKind::{Prismatic as P, Revolute as R};
    let truth = placed(DhTable {
        tool: Pose::translation(0.0, 0.0, 0.1),
        ..DhTable::standard(&[
            (R, 0.0, 0.412, 0.0, -FRAC_PI_2),
            (R, 0.0, 0.154, 0.0, FRAC_PI_2),
            (P, 0.0, 0.5, 0.0, 0.0),
            (R, 0.0, 0.0, 0.0, -FRAC_PI_2),
            (R, 0.0, 0.0, 0.0, FRAC_PI_2),
            (R, 0.0, 0.263, 0.0, 0.0),
        ])
    });
    let spec = FixtureSpec::default();
    let dir = write(&truth, &spec, 1.0);
    let frames = truth.joint_frames(&[0.0; 6]);
    let slide = frames[2].rotation * Vector3::z();
    // joint 5's hint points at one of its bolt pins: the pin's axis must be taken
    let f4 = &frames[4];
    let z4 = f4.rotation * Vector3::z();
    let (e1, e2) = dhx_geom::orthonormal_basis(&z4);
    let r4 = spec.radius + 0.005 * 4.0;
    let t = 0.3f64;
    let pin = Point3::from(f4.translation.vector) + (e1 * t.cos() + e2 * t.sin()) * (r4 * 1.6);
    let toml = format!(
        "joints = [\"waist\", \"shoulder\", {{ name = \"slide\", type = \"prismatic\", direction = [{}, {}, {}] }}, \"wrist1\", {{ name = \"wrist2\", point = [{}, {}, {}], direction = [{}, {}, {}] }}, \"flange\"]\n",
        slide.x, slide.y, slide.z, pin.x, pin.y, pin.z, z4.x, z4.y, z4.z
    );
    std::fs::write(dir.path().join("assembly.toml"), toml).unwrap();
    let asm = load_folder(dir.path(), None).unwrap();
    let found = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
    let names: Vec<&str> = found.axes.axes.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(
        names,
        ["waist", "shoulder", "slide", "wrist1", "wrist2", "flange"]
    );
    assert_eq!(found.axes.axes[2].kind, JointKind::Prismatic);
    assert!((found.axes.axes[2].direction - slide).norm() < 1e-12);
    let pinned = &found.axes.axes[4];
    let pin_line = Line::through(pin, z4).unwrap();
    assert!(
        pin_line.distance_to_point(&pinned.point.unwrap()) < 1e-6,
        "the hint chose the pin"
    );
    // and without the hint the joint itself wins
    std::fs::write(
        dir.path().join("assembly.toml"),
        "joints = [\"a\", \"b\", { type = \"prismatic\", direction = [0, 0, 1] }]\n",
    )
    .unwrap();
    let found = axes_from_assembly(
        &load_folder(dir.path(), None).unwrap(),
        &AssemblyConfig::default(),
    )
    .unwrap();
    let joint5 = Line::through(Point3::from(f4.translation.vector), z4).unwrap();
    assert!(joint5.distance_to_point(&found.axes.axes[4].point.unwrap()) < 1e-6);
    // a prismatic joint without a direction is a named manifest error
    std::fs::write(
        dir.path().join("assembly.toml"),
        "joints = [\"a\", \"b\", { type = \"prismatic\" }]\n",
    )
    .unwrap();
    let e = axes_from_assembly(
        &load_folder(dir.path(), None).unwrap(),
        &AssemblyConfig::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("joint 3") && e.to_string().contains("direction"),
        "{e}"
    );
}

/// An assembly built by hand with fewer than two parts is an error, not a panic (the
/// readers refuse such files, a library caller need not).
#[test]
fn hand_built_assemblies_of_too_few_parts_are_errors() {
    let parts = robot_parts(&puma560(0.1), &FixtureSpec::default());
    for n in [0, 1] {
        let asm = dhx_mesh::Assembly {
            parts: parts[..n].to_vec(),
            manifest: Default::default(),
            scale: 1.0,
        };
        let e = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap_err();
        assert_eq!(e, CadError::TooFewParts { found: n });
    }
}

/// Two tubes of one radius on one line, apart along it: their rims make a coaxial family
/// (the gap is within what a mate may have), but the parts do not touch, and the joint is
/// warned of; overlapping tubes whose rims are as far apart do touch (their surfaces
/// coincide), and flush ones are the Insert: neither is warned of.
#[test]
fn parts_that_do_not_meet_at_the_mating_point_are_warned_of() {
    let tube = |name: &str, a: f64, b: f64| z_tube_part(name, 0.0, a, b);
    let asm = bare;
    let no_contact = |found: &dhx_cad::CadAxes| {
        found
            .warnings
            .iter()
            .filter_map(|w| match w {
                dhx_cad::CadNote::NoContact { gap, .. } => Some(*gap),
                _ => None,
            })
            .collect::<Vec<_>>()
    };
    let cfg = AssemblyConfig::default();
    let apart = axes_from_assembly(
        &asm(vec![tube("base", 0.0, 0.1), tube("top", 0.13, 0.23)]),
        &cfg,
    )
    .unwrap();
    let gaps = no_contact(&apart);
    assert_eq!(gaps.len(), 1, "{:?}", apart.warnings);
    let gap = gaps[0].expect("both parts have surface near the mating point");
    assert!((gap - 0.03).abs() < 1e-9, "{gap}");
    let overlapping = axes_from_assembly(
        &asm(vec![tube("base", 0.0, 0.1), tube("top", 0.07, 0.17)]),
        &cfg,
    )
    .unwrap();
    assert!(
        no_contact(&overlapping).is_empty(),
        "{:?}",
        overlapping.warnings
    );
    let flush = axes_from_assembly(
        &asm(vec![tube("base", 0.0, 0.1), tube("top", 0.1, 0.2)]),
        &cfg,
    )
    .unwrap();
    assert!(no_contact(&flush).is_empty(), "{:?}", flush.warnings);
}

/// Two revolute joints on parallel axes a millimetre apart are two lines, not one: both are
/// found on their own axes (a review's case: the line rule once took 1e-2 of the part size
/// for "one line" and refused the first joint).
#[test]
fn close_parallel_axes_are_two_joints() {
    let part = |name: &str, meshes| dhx_mesh::Part {
        name: name.into(),
        meshes,
    };
    let asm = dhx_mesh::Assembly {
        parts: vec![
            part("base", vec![z_tube(0.0, 0.0, 0.1)]),
            part(
                "middle",
                vec![z_tube(0.0, 0.1, 0.2), z_tube(0.001, 0.2, 0.3)],
            ),
            part("top", vec![z_tube(0.001, 0.3, 0.4)]),
        ],
        manifest: Default::default(),
        scale: 1.0,
    };
    let found = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
    for (a, x) in found.axes.axes.iter().zip([0.0, 0.001]) {
        let p = a.point.unwrap();
        assert!(a.direction.cross(&Vector3::z()).norm() < 1e-9, "{a:?}");
        assert!((p.x - x).abs() < 1e-9 && p.y.abs() < 1e-9, "{a:?}");
    }
}

/// Two real roll joints on one line: unpinned, the second is refused and named (two revolute
/// joints on one line would turn the middle part twice, unless the manifest says so); with
/// either axis given in the manifest, as the refusal advises, both are found (a review's
/// case: pinning one once lost the other).
#[test]
fn a_manifest_axis_lets_two_rolls_share_a_line() {
    use dhx_mesh::{JointSpec, Manifest, ManifestJoint};
    let parts = || {
        vec![
            dhx_mesh::Part {
                name: "base".into(),
                meshes: vec![z_tube(0.0, 0.0, 0.1)],
            },
            dhx_mesh::Part {
                name: "middle".into(),
                meshes: vec![z_tube(0.0, 0.1, 0.2)],
            },
            dhx_mesh::Part {
                name: "top".into(),
                meshes: vec![z_tube(0.0, 0.2, 0.3)],
            },
        ]
    };
    let pin = |z: f64| {
        ManifestJoint::Spec(JointSpec {
            name: None,
            kind: None,
            point: Some([0.0, 0.0, z]),
            direction: Some([0.0, 0.0, 1.0]),
        })
    };
    let free = || ManifestJoint::Name("J".into());
    for joints in [
        vec![free(), pin(0.2)],
        vec![pin(0.1), free()],
        vec![pin(0.1), pin(0.2)],
    ] {
        let asm = dhx_mesh::Assembly {
            parts: parts(),
            manifest: Manifest {
                joints: Some(joints),
                ..Manifest::default()
            },
            scale: 1.0,
        };
        let found = dhx_cad::found_axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
        for (k, j) in found.joints.iter().enumerate() {
            let (a, _) = j
                .as_ref()
                .unwrap_or_else(|e| panic!("joint {}: {e}", k + 1));
            assert!(a.direction.cross(&Vector3::z()).norm() < 1e-9, "{a:?}");
            assert!(a.point.unwrap().coords.xy().norm() < 1e-9, "{a:?}");
        }
    }
}

/// A base tube and a last part of the given meshes: the tool point the assembly gives and
/// its warnings.
fn tool_of(last: Vec<dhx_mesh::Mesh>) -> (Point3<f64>, Vec<dhx_cad::CadNote>) {
    let asm = dhx_mesh::Assembly {
        parts: vec![
            dhx_mesh::Part {
                name: "base".into(),
                meshes: vec![z_tube(0.0, 0.0, 0.1)],
            },
            dhx_mesh::Part {
                name: "tool".into(),
                meshes: last,
            },
        ],
        manifest: Default::default(),
        scale: 1.0,
    };
    let found = axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
    let dhx_extract::Tool::Point(p) = found.axes.tool else {
        panic!("{:?}", found.axes.tool)
    };
    (p, found.warnings)
}

/// The last joint's own hub is no flange: its far rim is short of the part's far end, and
/// without a circle there the tool point is the axis level with that end (a review's case:
/// the hub's far rim was taken, 20 mm short).
#[test]
fn the_last_joints_own_hub_rim_is_no_flange() {
    // the hub, and a can off the axis reaching farther
    let can = dhx_testkit::cylinder(
        Point3::new(0.15, 0.0, 0.17),
        Point3::new(0.15, 0.0, 0.2),
        0.02,
        32,
    );
    let (p, warnings) = tool_of(vec![z_tube(0.0, 0.1, 0.18), can]);
    assert!((p - Point3::new(0.0, 0.0, 0.2)).norm() < 1e-9, "{p}");
    assert!(
        warnings
            .iter()
            .any(|w| matches!(w, dhx_cad::CadNote::FlangeOnAxis { .. })),
        "{warnings:?}"
    );
}

/// A flange of the hub's own radius beyond a narrower neck is the flange: the tool point is
/// its centre at the part's far end, not the neck's rim short of it (a review's case, which
/// the build before the one engine got wrong as well).
#[test]
fn a_flange_of_the_hubs_radius_beyond_a_neck_is_the_flange() {
    let tube = |a: f64, b: f64, r: f64| {
        dhx_testkit::cylinder(Point3::new(0.0, 0.0, a), Point3::new(0.0, 0.0, b), r, 64)
    };
    let (p, warnings) = tool_of(vec![
        tube(0.1, 0.14, 0.04),
        tube(0.14, 0.19, 0.025),
        tube(0.19, 0.2, 0.04),
    ]);
    assert!((p - Point3::new(0.0, 0.0, 0.2)).norm() < 1e-9, "{p}");
    assert!(
        warnings.iter().any(|w| matches!(
            w,
            dhx_cad::CadNote::FlangeToolPoint { radius, .. } if (radius - 0.04).abs() < 1e-9
        )),
        "{warnings:?}"
    );
}

/// Two parts in metres joined by one revolute joint whose manifest gives `point` and
/// `direction`.
fn one_joint_assembly(
    parts: Vec<dhx_mesh::Part>,
    name: &str,
    point: [f64; 3],
    direction: [f64; 3],
) -> dhx_mesh::Assembly {
    use dhx_mesh::{JointSpec, Manifest, ManifestJoint};
    dhx_mesh::Assembly {
        parts,
        manifest: Manifest {
            joints: Some(vec![ManifestJoint::Spec(JointSpec {
                name: Some(name.into()),
                kind: None,
                point: Some(point),
                direction: Some(direction),
            })]),
            ..Manifest::default()
        },
        scale: 1.0,
    }
}

/// A manifest's axis is the caller's choice among the features' axes: one that none of them
/// is near (a direction at right angles, a point far off the line) is said, with the angle
/// and the distance, and the features' axis is taken; one within the hint's limits is not.
#[test]
fn a_manifest_axis_far_from_the_features_is_said() {
    let away = |point: [f64; 3], direction: [f64; 3]| {
        let parts = vec![
            z_tube_part("base", 0.0, 0.0, 0.1),
            z_tube_part("top", 0.0, 0.1, 0.2),
        ];
        let asm = one_joint_assembly(parts, "roll", point, direction);
        let found = dhx_cad::found_axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
        let (a, _) = found.joints[0].as_ref().unwrap();
        assert!(a.direction.cross(&Vector3::z()).norm() < 1e-9, "{a:?}");
        assert!(a.point.unwrap().coords.xy().norm() < 1e-9, "{a:?}");
        let notes: Vec<(f64, f64, String)> = found
            .warnings
            .iter()
            .filter_map(|w| match w {
                dhx_cad::CadNote::ManifestAxisAway { angle, offset, .. } => {
                    Some((*angle, *offset, w.to_string()))
                }
                _ => None,
            })
            .collect();
        assert!(notes.len() <= 1, "{notes:?}");
        notes.into_iter().next()
    };
    assert_eq!(away([0.0, 0.0, 0.1], [0.0, 0.0, 1.0]), None);
    assert_eq!(away([0.0, 0.0, 0.1], [0.0, 0.05, -1.0]), None);
    let (angle, offset, text) = away([0.0, 0.0, 0.1], [1.0, 0.0, 0.0]).unwrap();
    assert!(
        (angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
        "{angle}"
    );
    assert!(offset < 1e-12, "{offset}");
    assert!(
        text.contains("roll") && text.contains("90.00 deg"),
        "{text}"
    );
    // the tube's median size is about 0.1 m: a point 0.5 m off the line is far
    let (angle, offset, _) = away([0.5, 0.0, 0.1], [0.0, 0.0, 1.0]).unwrap();
    assert!(
        angle < 1e-12 && (offset - 0.5).abs() < 1e-9,
        "{angle} {offset}"
    );
}

/// Two square plates joined by an 8 mm pin, far below bearing size (3% of 0.57 m): a
/// manifest axis on the pin is confirmed by it, and one off the pin (a point 60 mm away, a
/// direction at right angles: past the hint limits) still finds the pin, with the warning
/// that says how far the manifest was. Only bearing-sized circles and those near the pinned
/// line are compared first; nothing there, every pair is.
#[test]
fn a_small_pin_is_found_however_far_off_its_manifest_axis() {
    use dhx_testkit::cylinder;
    let p = |x: f64, z: f64| Point3::new(x, 0.0, z);
    let square = |z0: f64, z1: f64| cylinder(p(0.0, z0), p(0.0, z1), 0.2, 4);
    let pin = |z0: f64, z1: f64| cylinder(p(0.1, z0), p(0.1, z1), 0.004, 32);
    let found = |point: [f64; 3], direction: [f64; 3]| {
        let parts = vec![
            dhx_mesh::Part {
                name: "base".into(),
                meshes: vec![square(0.0, 0.05), pin(0.05, 0.07)],
            },
            dhx_mesh::Part {
                name: "top".into(),
                meshes: vec![pin(0.07, 0.09), square(0.09, 0.14)],
            },
        ];
        let asm = one_joint_assembly(parts, "J", point, direction);
        let found = dhx_cad::found_axes_from_assembly(&asm, &AssemblyConfig::default()).unwrap();
        let (a, e) = found.joints[0].as_ref().unwrap();
        assert!(e.pairs > 0, "the pin's circles are the evidence: {a:?}");
        assert!(a.direction.cross(&Vector3::z()).norm() < 1e-9, "{a:?}");
        let q = a.point.unwrap();
        assert!((q.x - 0.1).abs() < 1e-9 && q.y.abs() < 1e-9, "{a:?}");
        found
            .warnings
            .iter()
            .any(|w| matches!(w, dhx_cad::CadNote::ManifestAxisAway { .. }))
    };
    assert!(
        !found([0.1, 0.0, 0.07], [0.0, 0.0, 1.0]),
        "on the pin: no warning"
    );
    assert!(found([0.04, 0.0, 0.07], [0.0, 0.0, 1.0]), "60 mm off");
    assert!(found([0.1, 0.0, 0.07], [1.0, 0.0, 0.0]), "at right angles");
}
