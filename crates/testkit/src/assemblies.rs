//! A fixture generator: plausible robot parts from a DH table, for tests and examples.
//!
//! Every joint is an Insert: a cylinder on the parent part ending where an equal cylinder on
//! the child part begins, both coaxial with the joint axis. Parts also carry distractors that
//! must not win: a link bar between their joints (straight sharp edges), bolt pins on a ring
//! around each joint (small coaxial pairs on other axes), and the last part a flange at the
//! tool point.

use dhx_extract::DhTable;
use dhx_geom::orthonormal_basis;
use dhx_mesh::{Mesh, Part};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_distr::Distribution;

/// A 7-axis arm whose axes 1, 3, 5 and 7 coincide at home (KUKA iiwa 14 proportions): the
/// case where one part shows coaxial features of two joints.
pub fn iiwa() -> DhTable {
    use dhx_extract::JointKind::Revolute as R;
    use std::f64::consts::FRAC_PI_2;
    DhTable::standard(&[
        (R, 0.0, 0.36, 0.0, -FRAC_PI_2),
        (R, 0.0, 0.0, 0.0, FRAC_PI_2),
        (R, 0.0, 0.42, 0.0, FRAC_PI_2),
        (R, 0.0, 0.0, 0.0, -FRAC_PI_2),
        (R, 0.0, 0.4, 0.0, -FRAC_PI_2),
        (R, 0.0, 0.0, 0.0, FRAC_PI_2),
        (R, 0.0, 0.126, 0.0, 0.0),
    ])
}

/// The PUMA 560's published standard DH table (`assets/published-dh.json`: Corke, after
/// Armstrong, Khatib and Burdick 1986) with a flange `tool` metres beyond the wrist centre.
pub fn puma560(tool: f64) -> DhTable {
    use dhx_extract::JointKind::Revolute as R;
    use std::f64::consts::FRAC_PI_2;
    DhTable {
        tool: dhx_extract::Pose::translation(0.0, 0.0, tool),
        ..DhTable::standard(&[
            (R, 0.0, 0.67183, 0.0, FRAC_PI_2),
            (R, 0.0, 0.0, 0.4318, 0.0),
            (R, 0.0, 0.15005, 0.0203, -FRAC_PI_2),
            (R, 0.0, 0.4318, 0.0, FRAC_PI_2),
            (R, 0.0, 0.0, 0.0, -FRAC_PI_2),
            (R, 0.0, 0.0, 0.0, 0.0),
        ])
    }
}

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixtureSpec {
    /// Segments per circle (8 to 256).
    pub segments: usize,
    /// Radius of joint i's cylinders: `radius + 0.005 i` (m).
    pub radius: f64,
    /// Length of each joint cylinder (m).
    pub length: f64,
    /// Add bolt pins around every joint.
    pub bolts: bool,
    /// Chamfer the joint cylinders' ends (45°, a tenth of the radius): each end then has two
    /// rims where the faces turn 45°.
    pub chamfer: bool,
    /// Add distractors on other axes: a boss across each link bar and a hexagonal nut (a
    /// hexagon is not a circle) beside each joint.
    pub distractors: bool,
    /// Fillet the joint cylinders' far ends (away from the mating faces): the faces turn in
    /// steps of 30°, so those ends have no sharp rim left.
    pub fillet: bool,
    /// Standard deviation (m) of Gaussian noise added to every vertex (0: exact).
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for FixtureSpec {
    fn default() -> Self {
        Self {
            segments: 32,
            radius: 0.04,
            length: 0.03,
            bolts: true,
            chamfer: false,
            distractors: false,
            fillet: false,
            noise: 0.0,
            seed: 1,
        }
    }
}

/// A closed tube along the axis from `a` to `b`: `rings` of (centre, radius) in order from
/// `a` to `b`, `k` segments each, side bands between consecutive rings, and fans capping the
/// first ring at `a` and the last at `b`. Cylinders, chamfers and fillets differ only in
/// their rings.
fn capped_tube(a: Point3<f64>, b: Point3<f64>, rings: &[(Point3<f64>, f64)], k: usize) -> Mesh {
    let (e1, e2) = orthonormal_basis(&(b - a).normalize());
    let mut positions = Vec::with_capacity(rings.len() * k + 2);
    for (center, radius) in rings {
        for i in 0..k {
            let t = 2.0 * std::f64::consts::PI * i as f64 / k as f64;
            positions.push(center + (e1 * t.cos() + e2 * t.sin()) * *radius);
        }
    }
    positions.push(a);
    positions.push(b);
    let (ku, nr) = (k as u32, rings.len() as u32);
    let (ca, cb) = (nr * ku, nr * ku + 1);
    let mut triangles = Vec::with_capacity(2 * k * rings.len());
    for ring in 0..nr - 1 {
        for i in 0..ku {
            let j = (i + 1) % ku;
            let (a0, a1) = (ring * ku + i, ring * ku + j);
            let (b0, b1) = ((ring + 1) * ku + i, (ring + 1) * ku + j);
            triangles.push([a0, a1, b1]);
            triangles.push([a0, b1, b0]);
        }
    }
    for i in 0..ku {
        let j = (i + 1) % ku;
        triangles.push([ca, j, i]);
        triangles.push([cb, (nr - 1) * ku + i, (nr - 1) * ku + j]);
    }
    Mesh {
        positions,
        triangles,
    }
}

/// A closed cylinder: axis from `a` to `b`, radius `r`, `k` segments, capped by fans.
pub fn cylinder(a: Point3<f64>, b: Point3<f64>, r: f64, k: usize) -> Mesh {
    capped_tube(a, b, &[(a, r), (b, r)], k)
}

/// A closed cylinder from `a` to `b` of radius `r` whose ends are chamfered by `c` (45°):
/// rings of radius r − c at the ends and r a distance c inside them.
pub fn chamfered_cylinder(a: Point3<f64>, b: Point3<f64>, r: f64, c: f64, k: usize) -> Mesh {
    let n = (b - a).normalize();
    capped_tube(
        a,
        b,
        &[(a, r - c), (a + n * c, r), (b - n * c, r), (b, r - c)],
        k,
    )
}

/// A closed cylinder from `a` to `b` of radius `r` whose end at `a` is filleted with radius
/// `f` in three 30° steps (a smooth edge: no face turn reaches 40°); the end at `b` is sharp.
pub fn filleted_cylinder(a: Point3<f64>, b: Point3<f64>, r: f64, f: f64, k: usize) -> Mesh {
    let n = (b - a).normalize();
    // rings from the cap's edge at a, round the fillet to the side, then the sharp rim at b
    let mut rings: Vec<(Point3<f64>, f64)> = (0..=3)
        .rev()
        .map(|s| {
            let phi = std::f64::consts::FRAC_PI_2 * f64::from(s) / 3.0;
            (a + n * (f - f * phi.sin()), r - f + f * phi.cos())
        })
        .collect();
    rings.push((b, r));
    capped_tube(a, b, &rings, k)
}

/// A box around the segment from `a` to `b`, half-width `w`.
fn bar(a: Point3<f64>, b: Point3<f64>, w: f64) -> Mesh {
    let d = b - a;
    if d.norm() < 1e-9 {
        return Mesh::default();
    }
    let (e1, e2) = orthonormal_basis(&d.normalize());
    let mut positions = Vec::new();
    for end in [a, b] {
        for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            positions.push(end + (e1 * s + e2 * t) * w);
        }
    }
    let q = |a: u32, b: u32, c: u32, d: u32| [[a, b, c], [a, c, d]];
    let triangles = [
        q(0, 3, 2, 1),
        q(4, 5, 6, 7),
        q(0, 1, 5, 4),
        q(1, 2, 6, 5),
        q(2, 3, 7, 6),
        q(3, 0, 4, 7),
    ]
    .concat();
    Mesh {
        positions,
        triangles,
    }
}

/// The parts (base, link 1, …, link n) of `table`'s robot at its home pose; the tool frame's
/// origin carries a flange. Part i is the child of joint i and the parent of joint i+1.
pub fn robot_parts(table: &DhTable, spec: &FixtureSpec) -> Vec<Part> {
    let n = table.rows.len();
    let home = vec![0.0; n];
    let frames = table.joint_frames(&home);
    let mut parts: Vec<Part> = (0..=n)
        .map(|i| Part {
            name: if i == 0 {
                "00_base".into()
            } else {
                format!("{i:02}_link{i}")
            },
            meshes: Vec::new(),
        })
        .collect();
    let k = spec.segments;
    let tip = table.fk(&home);
    let t = Point3::from(tip.translation.vector);
    for (i, f) in frames.iter().enumerate() {
        let c = Point3::from(f.translation.vector);
        let mut z = f.rotation * Vector3::z();
        // the last joint's child side faces the tool, as a real wrist's flange does
        if i == n - 1 && (t - c).dot(&z) < 0.0 {
            z = -z;
        }
        let r = spec.radius + 0.005 * i as f64;
        let h = spec.length;
        if spec.fillet {
            // far ends filleted, mating faces sharp
            parts[i]
                .meshes
                .push(filleted_cylinder(c - z * h, c, r, 0.2 * r, k));
            parts[i + 1]
                .meshes
                .push(filleted_cylinder(c + z * h, c, r, 0.2 * r, k));
        } else if spec.chamfer {
            parts[i]
                .meshes
                .push(chamfered_cylinder(c - z * h, c, r, 0.1 * r, k));
            parts[i + 1]
                .meshes
                .push(chamfered_cylinder(c, c + z * h, r, 0.1 * r, k));
        } else {
            parts[i].meshes.push(cylinder(c - z * h, c, r, k));
            parts[i + 1].meshes.push(cylinder(c, c + z * h, r, k));
        }
        if spec.distractors {
            // a hexagonal nut beside the joint on the parent, on an axis of its own
            let (e1, _) = orthonormal_basis(&z);
            let p = c + e1 * (2.4 * r) - z * h;
            parts[i]
                .meshes
                .push(cylinder(p, p + z * (0.5 * h), 0.5 * r, 6));
        }
        if spec.bolts {
            let (e1, e2) = orthonormal_basis(&z);
            for b in 0..3 {
                let t = 2.0 * std::f64::consts::PI * b as f64 / 3.0 + 0.3;
                let p = c + (e1 * t.cos() + e2 * t.sin()) * (r * 1.6);
                parts[i]
                    .meshes
                    .push(cylinder(p - z * (0.4 * h), p, 0.2 * r, k.min(16)));
                parts[i + 1]
                    .meshes
                    .push(cylinder(p, p + z * (0.4 * h), 0.2 * r, k.min(16)));
            }
        }
    }
    // link bars between a part's two joints
    for i in 1..n {
        let a = Point3::from(frames[i - 1].translation.vector);
        let b = Point3::from(frames[i].translation.vector);
        parts[i].meshes.push(bar(a, b, 0.4 * spec.radius));
        if spec.distractors && (b - a).norm() > 1e-6 {
            // a boss across the bar's middle, on another axis
            let mid = a + (b - a) * 0.5;
            let (e1, _) = orthonormal_basis(&(b - a).normalize());
            parts[i].meshes.push(cylinder(
                mid - e1 * (0.5 * spec.radius),
                mid + e1 * (0.5 * spec.radius),
                0.7 * spec.radius,
                k,
            ));
        }
    }
    if spec.noise > 0.0 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(spec.seed);
        let normal = rand_distr::Normal::new(0.0, spec.noise).expect("a finite noise");
        for m in parts.iter_mut().flat_map(|p| p.meshes.iter_mut()) {
            for v in &mut m.positions {
                *v += Vector3::new(
                    normal.sample(&mut rng),
                    normal.sample(&mut rng),
                    normal.sample(&mut rng),
                );
            }
        }
    }
    // the flange at the tool point, coaxial with the last axis, facing away from the joint
    let c = Point3::from(frames[n - 1].translation.vector);
    let mut z = frames[n - 1].rotation * Vector3::z();
    if (t - c).dot(&z) < 0.0 {
        z = -z;
    }
    parts[n]
        .meshes
        .push(cylinder(t - z * 0.01, t, spec.radius * 1.5, k));
    parts
}

/// What [`mated_parts`] generates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatedSpec {
    /// Bore radius of every joint (m).
    pub radius: f64,
    /// Bore depth (m).
    pub length: f64,
    /// Segments per circle.
    pub segments: usize,
    /// A joint (0-based) whose circles have 12 segments only.
    pub coarse_joint: Option<usize>,
    /// A joint (0-based) that shows no circular feature at all (a smooth ball on each side).
    pub hidden_joint: Option<usize>,
}

impl Default for MatedSpec {
    fn default() -> Self {
        Self {
            radius: 0.04,
            length: 0.05,
            segments: 48,
            coarse_joint: None,
            hidden_joint: None,
        }
    }
}

/// An open tube (no caps: its rims are boundary edges) from `a` to `b`.
fn open_tube(a: Point3<f64>, b: Point3<f64>, r: f64, k: usize) -> Mesh {
    let mut m = capped_tube(a, b, &[(a, r), (b, r)], k);
    // the caps are the fans around the last two vertices
    let centres = [m.positions.len() as u32 - 2, m.positions.len() as u32 - 1];
    m.triangles
        .retain(|t| !t.iter().any(|i| centres.contains(i)));
    m
}

/// Parts that mate the way real exports do, not by equal radii: at each joint the parent
/// has an open bore (radius R, its own shell) and a smooth housing (1.8 R) behind it; the
/// child a shaft (0.7 R) inside the bore, a flange (1.25 R) flush against the bore's rim,
/// and a hexagonal nut on the same axis (a hexagon is not a circle). Parts are several
/// shells; link bars join a part's joints. With axes that coincide at home (a 7-axis arm's
/// 1, 3, 5, 7), a part shows coaxial features of two joints that do not touch.
pub fn mated_parts(table: &DhTable, spec: &MatedSpec) -> Vec<Part> {
    let n = table.rows.len();
    let home = vec![0.0; n];
    let frames = table.joint_frames(&home);
    let mut parts: Vec<Part> = (0..=n)
        .map(|i| Part {
            name: format!("body{i}"),
            meshes: Vec::new(),
        })
        .collect();
    let (r, h) = (spec.radius, spec.length);
    for (i, f) in frames.iter().enumerate() {
        let c = Point3::from(f.translation.vector);
        let z = f.rotation * Vector3::z();
        if spec.hidden_joint == Some(i) {
            for part in [i, i + 1] {
                let mut ball = dhx_mesh::primitives::sphere_mesh(1.2 * r, spec.segments);
                for p in &mut ball.positions {
                    *p += c.coords;
                }
                parts[part].meshes.push(ball);
            }
            continue;
        }
        let k = if spec.coarse_joint == Some(i) {
            12
        } else {
            spec.segments
        };
        parts[i].meshes.push(open_tube(c - z * h, c, r, k));
        parts[i].meshes.push(cylinder(
            c - z * (1.5 * h),
            c - z * (1.1 * h),
            1.8 * r,
            64.max(k),
        ));
        parts[i + 1]
            .meshes
            .push(cylinder(c - z * (0.8 * h), c + z * h, 0.7 * r, k));
        parts[i + 1]
            .meshes
            .push(cylinder(c, c + z * (0.15 * h), 1.25 * r, k));
        parts[i + 1]
            .meshes
            .push(cylinder(c + z * (0.15 * h), c + z * (0.3 * h), 0.9 * r, 6));
    }
    for i in 1..n {
        let a = Point3::from(frames[i - 1].translation.vector);
        let b = Point3::from(frames[i].translation.vector);
        parts[i].meshes.push(bar(a, b, 0.3 * r));
    }
    parts
}

/// The part as binary STL bytes (f32 coordinates, as real exporters write), lengths
/// multiplied by `scale` (1000 for millimetres).
pub fn to_stl(part: &Part, scale: f64) -> Vec<u8> {
    let tris: Vec<stl_io::Triangle> = part
        .meshes
        .iter()
        .flat_map(|m| {
            m.triangles.iter().map(move |t| {
                let v = t.map(|i| {
                    let p = m.positions[i as usize] * scale;
                    stl_io::Vector::new([p.x as f32, p.y as f32, p.z as f32])
                });
                let nrm = (Vector3::new(
                    f64::from(v[1].0[0] - v[0].0[0]),
                    f64::from(v[1].0[1] - v[0].0[1]),
                    f64::from(v[1].0[2] - v[0].0[2]),
                ))
                .cross(&Vector3::new(
                    f64::from(v[2].0[0] - v[0].0[0]),
                    f64::from(v[2].0[1] - v[0].0[1]),
                    f64::from(v[2].0[2] - v[0].0[2]),
                ))
                .try_normalize(0.0)
                .unwrap_or_else(Vector3::z);
                stl_io::Triangle {
                    normal: stl_io::Vector::new([nrm.x as f32, nrm.y as f32, nrm.z as f32]),
                    vertices: v,
                }
            })
        })
        .collect();
    let mut out = Vec::new();
    stl_io::write_stl(&mut out, tris.iter()).expect("writing to memory does not fail");
    out
}

/// The parts as one GLB assembly, written by `dhx-annotate`'s glTF writer: a node per part
/// (named after it) under a grouping root, each part's shells as separate primitives, f32
/// positions. With `nested`, the root and every part node carry a rigid transform (the
/// vertices are stored in the node's own frame), as real exporters nest them, and the
/// root also turns the parts' Z-up frame to glTF's +Y up (−90° about X), as exporters from
/// Z-up CAD do: the file stands upright in any viewer.
pub fn to_glb(parts: &[Part], nested: bool) -> Vec<u8> {
    use nalgebra::{Translation3, UnitQuaternion};
    let pose = |k: usize| {
        if nested {
            dhx_extract::Pose::from_parts(
                Translation3::new(0.1 * k as f64, -0.05 * k as f64, 0.02),
                UnitQuaternion::from_scaled_axis(Vector3::new(
                    0.3,
                    -0.2 * k as f64,
                    0.1 + 0.05 * k as f64,
                ))
                .to_rotation_matrix(),
            )
        } else {
            dhx_extract::Pose::identity()
        }
    };
    let root = pose(7);
    let placed: Vec<dhx_annotate::PlacedPart> = parts
        .iter()
        .enumerate()
        .map(|(k, part)| {
            let to_local = (root * pose(k)).inverse();
            dhx_annotate::PlacedPart {
                part: Part {
                    name: part.name.clone(),
                    meshes: part
                        .meshes
                        .iter()
                        .map(|m| Mesh {
                            positions: m.positions.iter().map(|p| to_local * p).collect(),
                            triangles: m.triangles.clone(),
                        })
                        .collect(),
                },
                pose: pose(k),
            }
        })
        .collect();
    let y_up = if nested {
        dhx_extract::Pose::rotation(Vector3::x() * -std::f64::consts::FRAC_PI_2)
    } else {
        dhx_extract::Pose::identity()
    };
    dhx_annotate::assembly_glb(&placed, "robot", &(y_up * root)).expect("plain parts serialise")
}

/// Two square plates of side `side` (m) stacked along z, bolted: each part is a central
/// bearing shaft (radius `side`/10, its end meeting the other's at z = `side`/20) and a
/// `grid` × `grid` pattern of bolt stubs (radius `side`/(8·`grid`)) outside it, whose ends
/// meet across the plates too. Every bolt is a coaxial family of small circles on both
/// parts: a flange's hole pattern, the part that gives a joint thousands of circles. Returns
/// the parts and each bolt's (x, y).
pub fn perforated_plates(grid: usize, side: f64) -> (Vec<Part>, Vec<(f64, f64)>) {
    let t = side / 20.0;
    let shaft = side / 10.0;
    let pitch = side / grid.max(1) as f64;
    let bolts: Vec<(f64, f64)> = (0..grid * grid)
        .map(|i| {
            let at = |k: usize| (k as f64 + 0.5) * pitch - side / 2.0;
            (at(i % grid), at(i / grid))
        })
        .filter(|&(x, y)| x.hypot(y) > shaft + pitch)
        .collect();
    let plate = |name: &str, z0: f64, z1: f64| Part {
        name: name.into(),
        meshes: std::iter::once(cylinder(
            Point3::new(0.0, 0.0, z0),
            Point3::new(0.0, 0.0, z1),
            shaft,
            96,
        ))
        .chain(bolts.iter().map(|&(x, y)| {
            cylinder(
                Point3::new(x, y, z0),
                Point3::new(x, y, z1),
                pitch / 8.0,
                24,
            )
        }))
        .collect(),
    };
    (
        vec![plate("lower", 0.0, t), plate("upper", t, 2.0 * t)],
        bolts,
    )
}
