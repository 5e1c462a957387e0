//! Round trips: random DH tables → joint axes → dhx → the same kinematics.
//!
//! The original table's forward kinematics is the independent reference: the extracted
//! table must move the tip exactly as the original does at random joint positions, and
//! where the geometry fixes the parameters (generic rows) it must give the same numbers.

use dhx_extract::{
    Config, Convention, DhRow, DhTable, ExtractError, JointAxis, JointKind, NearParallel, Pose,
    RobotAxes, RowRelation, Tool, WarningKind, XRule, extract,
};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn special_or(range: std::ops::Range<f64>, specials: &'static [f64]) -> BoxedStrategy<f64> {
    prop_oneof![
        2 => range.prop_map(|v| v),
        1 => proptest::sample::select(specials),
    ]
    .boxed()
}

const ANGLES: &[f64] = &[0.0, FRAC_PI_2, -FRAC_PI_2, PI];
const LENGTHS: &[f64] = &[0.0];

fn dh_row() -> impl Strategy<Value = DhRow> {
    (
        special_or(-PI..PI, ANGLES),
        special_or(-1.0..1.0, LENGTHS),
        special_or(-1.0..1.0, LENGTHS),
        special_or(-PI..PI, ANGLES),
        prop::bool::weighted(0.2),
    )
        .prop_map(|(theta, d, a, alpha, prismatic)| {
            let kind = if prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            DhRow::new("", kind, theta, d, a, alpha)
        })
}

fn pose() -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-2.0..2.0f64),
    )
        .prop_map(|(t, r)| {
            Pose::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_scaled_axis(Vector3::from(r)).to_rotation_matrix(),
            )
        })
}

fn table(convention: Convention) -> impl Strategy<Value = DhTable> {
    (prop::collection::vec(dh_row(), 1..=7), pose(), pose()).prop_map(
        move |(mut rows, base, tool)| {
            for (i, r) in rows.iter_mut().enumerate() {
                r.name = format!("J{}", i + 1);
            }
            DhTable {
                convention,
                base,
                tool,
                rows,
            }
        },
    )
}

/// Model size: the largest distance of any home frame from the world origin, at least 1.
fn size(t: &DhTable) -> f64 {
    let home = vec![0.0; t.rows.len()];
    t.joint_frames(&home)
        .iter()
        .chain(std::iter::once(&t.fk(&home)))
        .map(|f| f.translation.vector.norm())
        .fold(1.0, f64::max)
}

fn assert_same_motion(orig: &DhTable, got: &DhTable, seed: u64) -> Result<(), TestCaseError> {
    let scale = size(orig);
    let mut s = seed;
    for _ in 0..16 {
        let q: Vec<f64> = orig
            .rows
            .iter()
            .map(|r| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (s >> 11) as f64 / (1u64 << 53) as f64;
                match r.kind {
                    JointKind::Revolute => -PI + 2.0 * PI * u,
                    JointKind::Prismatic => -1.0 + 2.0 * u,
                }
            })
            .collect();
        let (a, b) = (orig.fk(&q), got.fk(&q));
        let dp = (a.translation.vector - b.translation.vector).norm();
        let dr = (a.rotation.matrix() - b.rotation.matrix()).norm();
        prop_assert!(dp <= 1e-9 * scale, "position differs by {dp:e} at {q:?}");
        prop_assert!(dr <= 1e-9, "rotation differs by {dr:e} at {q:?}");
    }
    Ok(())
}

/// The extracted table's home axes are the input lines.
fn assert_same_axes(orig: &DhTable, got: &DhTable) -> Result<(), TestCaseError> {
    let scale = size(orig);
    let (a, b) = (orig.axes(), got.axes());
    for (x, y) in a.axes.iter().zip(&b.axes) {
        let (ex, ey) = (x.direction.normalize(), y.direction.normalize());
        prop_assert!((ex - ey).norm() < 1e-9, "{} direction", x.name);
        if x.kind == JointKind::Revolute {
            let off = (y.point.unwrap() - x.point.unwrap()).cross(&ex).norm();
            prop_assert!(off < 1e-9 * scale, "{} is {off:e} off its line", x.name);
        }
    }
    Ok(())
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn standard_tables_round_trip(orig in table(Convention::Standard), seed in any::<u64>()) {
        for x_rule in [XRule::HomeZero, XRule::APositive] {
            let cfg = Config { x_rule, ..Config::default() };
            let got = extract(&orig.axes(), &cfg).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(got.table.rows.len(), orig.rows.len());
            assert_same_motion(&orig, &got.table, seed)?;
            assert_same_axes(&orig, &got.table)?;
        }
    }

    #[test]
    fn modified_tables_round_trip(orig in table(Convention::Modified), seed in any::<u64>()) {
        let cfg = Config { convention: Convention::Modified, ..Config::default() };
        let got = extract(&orig.axes(), &cfg).map_err(|e| TestCaseError::fail(e.to_string()))?;
        assert_same_motion(&orig, &got.table, seed)?;
        assert_same_axes(&orig, &got.table)?;
        // and the standard table of the same axes moves the same way
        let std = extract(&orig.axes(), &Config::default()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        assert_same_motion(&orig, &std.table, seed)?;
    }

    /// Generic rows (skew axes, home angle inside ±80°) are fixed by geometry: the engine must
    /// give back the very numbers, in both conventions.
    #[test]
    fn generic_rows_are_reproduced(
        params in prop::collection::vec((-1.4..1.4f64, -1.0..1.0f64, 0.05..1.0f64, 0.2..2.9f64, any::<bool>()), 2..=7),
    ) {
        for convention in [Convention::Standard, Convention::Modified] {
            let rows: Vec<DhRow> = params.iter().enumerate().map(|(i, &(theta, d, a, alpha, neg))| {
                let s = if neg { -1.0 } else { 1.0 };
                DhRow::new(format!("J{}", i + 1), JointKind::Revolute, theta, d, s * a, s * alpha)
            }).collect();
            // base = identity keeps axis 1 on the world Z through the origin (standard) so
            // frame 1 is the world frame, as in the paper.
            // tool = identity: the tip is the last DH frame, so the tool row is geometry too.
            let orig = DhTable { convention, base: Pose::identity(), tool: Pose::identity(), rows };
            let cfg = Config { convention, ..Config::default() };
            let got = extract(&orig.axes(), &cfg).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let n = orig.rows.len();
            // Standard: every row but the tool row's alpha (Z_{n+1} ∥ Z_n by rule).
            // Modified: rows 2..n (row 1's a_0, alpha_0 belong to the chosen frame 0).
            let range = match convention { Convention::Standard => 0..n, Convention::Modified => 1..n };
            for i in range {
                let (o, g) = (&orig.rows[i], &got.table.rows[i]);
                prop_assert!((wrap(o.theta - g.theta)).abs() < 1e-9, "{convention:?} row {i} theta {} vs {}", o.theta, g.theta);
                prop_assert!((o.d - g.d).abs() < 1e-9, "{convention:?} row {i} d {} vs {}", o.d, g.d);
                if convention == Convention::Modified || i != n - 1 {
                    prop_assert!((o.a - g.a).abs() < 1e-9, "{convention:?} row {i} a {} vs {}", o.a, g.a);
                    prop_assert!((wrap(o.alpha - g.alpha)).abs() < 1e-9, "{convention:?} row {i} alpha");
                }
            }
        }
    }
}

fn row(theta: f64, d: f64, a: f64, alpha: f64) -> DhRow {
    DhRow::new("J", JointKind::Revolute, theta, d, a, alpha)
}

fn std_table(rows: Vec<DhRow>) -> DhTable {
    DhTable {
        convention: Convention::Standard,
        base: Pose::identity(),
        tool: Pose::identity(),
        rows,
    }
}

#[test]
fn antiparallel_axes_give_alpha_pi_not_zero() {
    let orig = std_table(vec![row(0.0, 0.2, 0.5, PI), row(0.0, 0.1, 0.3, 0.0)]);
    let got = extract(&orig.axes(), &Config::default()).unwrap();
    let r = &got.table.rows[0];
    assert_eq!(r.relation, RowRelation::Axes(dhx_geom::Relation::Parallel));
    assert!((r.alpha.abs() - PI).abs() < 1e-12, "alpha = {}", r.alpha);
    assert!((r.a - 0.5).abs() < 1e-12);
}

#[test]
fn collinear_axes_keep_x_and_warn() {
    let orig = std_table(vec![
        row(0.0, 0.3, 0.0, 0.0),
        row(0.0, 0.2, 0.4, FRAC_PI_2),
        row(0.0, 0.0, 0.0, 0.0),
    ]);
    let got = extract(&orig.axes(), &Config::default()).unwrap();
    let r = &got.table.rows[0];
    assert_eq!(r.relation, RowRelation::Axes(dhx_geom::Relation::Collinear));
    assert_eq!((r.a, r.alpha, r.theta), (0.0, 0.0, 0.0));
    assert!((r.d - 0.3).abs() < 1e-12);
    assert!(
        got.warnings
            .iter()
            .any(|w| w.kind == WarningKind::Collinear)
    );
}

#[test]
fn nearly_parallel_axes_warn_and_hayati_is_well_conditioned() {
    // Two vertical axes 0.4 m apart, the second tilted 1e-4 rad towards the first (and a
    // little sideways): plain DH puts their common normal ~4000 m away.
    let axes = RobotAxes {
        axes: vec![
            JointAxis::revolute("J1", Point3::origin(), Vector3::z()),
            JointAxis::revolute(
                "J2",
                Point3::new(0.4, 0.0, 0.0),
                Vector3::new(1e-4, 1e-5, 1.0),
            ),
        ],
        tool: Tool::Point(Point3::new(0.7, 0.0, 0.0)),
    };
    let plain = extract(&axes, &Config::default()).unwrap();
    let w = plain
        .warnings
        .iter()
        .find(|w| w.kind == WarningKind::NearlyParallel)
        .expect("a near-parallel warning");
    assert_eq!(w.joint, Some(0));
    assert!(
        plain.table.rows[0].d.abs() > 1000.0,
        "{}",
        plain.table.rows[0].d
    );
    let cfg = Config {
        near_parallel: NearParallel::Hayati,
        ..Config::default()
    };
    let h = extract(&axes, &cfg).unwrap();
    let r = &h.table.rows[0];
    let beta = r.beta.expect("a Hayati row");
    assert!((beta.abs() - 1e-4).abs() < 1e-6, "beta = {beta}");
    assert_eq!(r.d, 0.0);
    assert!((r.a - 0.4).abs() < 1e-9, "a = {}", r.a);
    assert!(h.table.rows.iter().all(|r| r.d.abs() < 1.0));
    // Both tables move the tool as the axes do (checked inside extract) and as each other.
    for q in [[0.1, -0.7], [3.0, 1.0]] {
        let (a, b) = (plain.table.fk(&q), h.table.fk(&q));
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-9);
    }
    let modified = Config {
        convention: Convention::Modified,
        ..cfg
    };
    assert!(matches!(
        extract(&axes, &modified),
        Err(ExtractError::Unsupported(_))
    ));
}

#[test]
fn a_loose_angular_tolerance_treats_nearly_parallel_axes_as_parallel() {
    let orig = std_table(vec![row(0.0, 0.0, 0.4, 1e-7), row(0.0, 0.0, 0.3, 0.0)]);
    let mut cfg = Config::default();
    cfg.tolerance.angular = 1e-6;
    let got = extract(&orig.axes(), &cfg).unwrap();
    assert_eq!(
        got.table.rows[0].relation,
        RowRelation::Axes(dhx_geom::Relation::Parallel)
    );
    assert_eq!(got.table.rows[0].alpha, 0.0);
}

/// An axis known less well (its own bounds, e.g. a poor mesh fit) loosens its own rows only:
/// the pair it belongs to is taken as parallel within the sum of the two bounds, a pair of
/// exact axes as far off parallel is not, and the verification limits grow by the raised
/// rows' share, not by the row count times the worst.
#[test]
fn an_axis_own_tolerance_loosens_its_rows_only() {
    // J2 and J3 are 5e-5 rad off parallel, and so are J4 and J5
    let off = 5e-5;
    let orig = std_table(vec![
        row(0.3, 0.4, 0.0, FRAC_PI_2),
        row(0.2, 0.0, 0.5, off),
        row(-0.4, 0.1, 0.4, FRAC_PI_2),
        row(0.1, 0.2, 0.3, off),
        row(0.0, 0.1, 0.0, 0.0),
    ]);
    let exact = orig.axes();
    let plain = extract(&exact, &Config::default()).unwrap();
    let relation = |x: &dhx_extract::Extraction, i: usize| x.table.rows[i].relation;
    let skew = RowRelation::Axes(dhx_geom::Relation::Skew);
    let parallel = RowRelation::Axes(dhx_geom::Relation::Parallel);
    assert_eq!((relation(&plain, 1), relation(&plain, 3)), (skew, skew));
    // J2's and J3's fits are known to 3e-5 rad and 1e-5 m each: 6e-5 rad for their pair
    let bound = dhx_extract::AxisTolerance {
        angular: 3e-5,
        linear: 1e-5,
    };
    let mut loose = exact.clone();
    for i in [1, 2] {
        loose.axes[i] = loose.axes[i].clone().with_tolerance(bound);
    }
    let got = extract(&loose, &Config::default()).unwrap();
    assert_eq!((relation(&got, 1), relation(&got, 3)), (parallel, skew));
    let model = got.tolerance;
    let rows: Vec<(f64, f64)> = got
        .row_tolerances
        .iter()
        .map(|t| (t.angular, t.linear))
        .collect();
    // row 0 (J1, J2) and row 2 (J3, J4) hold one bound each, row 1 both, the rest none
    assert_eq!(rows[0], (3e-5, 1e-5));
    assert_eq!(rows[1], (6e-5, 2e-5));
    assert_eq!(rows[2], (3e-5, 1e-5));
    assert_eq!(rows[3], (model.angular, model.linear));
    assert_eq!(rows[4], (model.angular, model.linear));
    let v = &got.verification;
    let angular = model.angular * 3.0 + 12e-5;
    assert!(
        (v.angle_tolerance - angular - 6.0 * 1e-12).abs() < 1e-15,
        "{}",
        v.angle_tolerance
    );
    // the table taken as parallel there still moves the tool as the axes do, within the
    // bound: the tip's error is of the order of the rounded angle times the reach
    let poe: Vec<(JointKind, dhx_geom::Line)> = exact
        .axes
        .iter()
        .map(|a| {
            (
                a.kind,
                dhx_geom::Line::through(a.point.unwrap(), a.direction).unwrap(),
            )
        })
        .collect();
    let home = got.table.fk(&[0.0; 5]);
    for k in 0..20 {
        let q: Vec<f64> = (0..5)
            .map(|j| ((k * 5 + j) as f64 * 0.77).sin() * PI)
            .collect();
        let a = got.table.fk(&q);
        let b = dhx_extract::poe_fk(&poe, &q, &home);
        let err = (a.translation.vector - b.translation.vector).norm();
        assert!(
            err < 3.0 * off * 2.0 && err <= v.length_tolerance,
            "pose {k}: {err}"
        );
    }
    // bounds that are not numbers, and bounds so loose that a pair at them would reach the
    // near-parallel threshold or the model's hundredth (a wrong table would pass a
    // verification that loose), are refused, naming the axis
    for (angular, linear) in [
        (f64::NAN, 0.0),
        (-1e-9, 0.0),
        (0.01, 0.0),
        (0.0, 0.05),
        (1e300, 1e300),
    ] {
        let mut bad = exact.clone();
        bad.axes[2] = bad.axes[2]
            .clone()
            .with_tolerance(dhx_extract::AxisTolerance { angular, linear });
        let e = extract(&bad, &Config::default()).map(|_| ()).unwrap_err();
        assert!(
            matches!(&e, ExtractError::ImpreciseAxis { index: 3, .. }),
            "{angular} {linear}: {e}"
        );
    }
    // just within the caps: accepted
    let mut edge = exact.clone();
    let size = dhx_extract::model_size(&edge);
    edge.axes[2] = edge.axes[2]
        .clone()
        .with_tolerance(dhx_extract::AxisTolerance {
            angular: 0.99 * 1f64.to_radians() / 2.0,
            linear: 0.99e-2 * size,
        });
    assert!(extract(&edge, &Config::default()).is_ok());
}

#[test]
fn tool_point_on_the_last_axis_warns() {
    let mut axes = std_table(vec![row(0.0, 0.3, 0.2, FRAC_PI_2)]).axes();
    axes.tool = Tool::Point(Point3::new(0.0, 0.0, 0.9));
    let got = extract(&axes, &Config::default()).unwrap();
    assert!(
        got.warnings
            .iter()
            .any(|w| w.kind == WarningKind::ToolOnAxis)
    );
    assert!((got.table.rows[0].d - 0.9).abs() < 1e-12);
    axes.tool = Tool::None;
    let got = extract(&axes, &Config::default()).unwrap();
    assert!(got.warnings.iter().any(|w| w.kind == WarningKind::NoTool));
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let good = std_table(vec![row(0.0, 0.3, 0.2, FRAC_PI_2), row(0.0, 0.0, 0.1, 0.0)]).axes();
    let mut bad = good.clone();
    bad.axes[1].direction = Vector3::zeros();
    assert!(matches!(
        extract(&bad, &Config::default()),
        Err(ExtractError::BadAxis { index: 2, .. })
    ));
    let mut bad = good.clone();
    bad.axes[0].point = Some(Point3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        extract(&bad, &Config::default()),
        Err(ExtractError::BadAxis { index: 1, .. })
    ));
    let mut bad = good.clone();
    bad.axes[0].point = None;
    assert!(matches!(
        extract(&bad, &Config::default()),
        Err(ExtractError::MissingPoint { index: 1, .. })
    ));
    let mut bad = good.clone();
    bad.axes[1].point = Some(Point3::new(1e9, 0.0, 0.0));
    assert!(matches!(
        extract(&bad, &Config::default()),
        Err(ExtractError::TooFar { .. })
    ));
    let mut bad = good.clone();
    bad.axes.clear();
    assert!(matches!(
        extract(&bad, &Config::default()),
        Err(ExtractError::NoAxes)
    ));
}

/// A table checked against kinematics that are not its own fails, with the table attached.
#[test]
fn a_wrong_source_fails_verification() {
    let orig = std_table(vec![row(0.0, 0.3, 0.2, FRAC_PI_2), row(0.0, 0.0, 0.1, 0.0)]);
    let x = extract(&orig.axes(), &Config::default()).unwrap();
    // the source's second link 1 mm longer
    let wrong = |q: &[f64]| {
        let mut t = orig.clone();
        t.rows[1].a += 1e-3;
        t.fk(q)
    };
    match x.clone().check_source(&wrong, 20) {
        Err(ExtractError::VerificationFailed(bad)) => {
            let s = bad.verification.source.unwrap();
            assert!(s.position > 5e-4 && s.position < 2e-3, "{}", s.position);
        }
        other => panic!(
            "expected a verification failure, got {:?}",
            other.map(|_| ())
        ),
    }
    assert!(x.check_source(&|q: &[f64]| orig.fk(q), 20).is_ok());
}

/// A NaN anywhere in a residual fails verification instead of vanishing in a maximum.
#[test]
fn nan_residuals_fail() {
    let orig = std_table(vec![row(0.0, 0.3, 0.2, FRAC_PI_2)]);
    let x = extract(&orig.axes(), &Config::default()).unwrap();
    let nan = |_: &[f64]| Pose::translation(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        x.check_source(&nan, 3),
        Err(ExtractError::VerificationFailed(_))
    ));
}

/// A configuration built by hand with a NaN, infinite or negative tolerance is an error
/// naming the field, not a table whose every comparison went one way.
#[test]
fn hand_built_configurations_are_checked() {
    let robot = DhTable::standard(&[
        (JointKind::Revolute, 0.0, 0.3, 0.2, FRAC_PI_2),
        (JointKind::Revolute, 0.0, 0.0, 0.4, 0.0),
    ])
    .axes();
    assert!(extract(&robot, &Config::default()).is_ok());
    type Edit = fn(&mut Config);
    let bad: [(&str, Edit); 5] = [
        ("angular tolerance", |c| c.tolerance.angular = f64::NAN),
        ("relative tolerance", |c| c.tolerance.relative = -1e-9),
        ("absolute tolerance", |c| {
            c.tolerance.absolute = Some(f64::INFINITY)
        }),
        ("near-parallel threshold", |c| {
            c.tolerance.near_parallel = 2.0
        }),
        ("near-parallel threshold", |c| {
            c.tolerance.near_parallel = f64::NAN
        }),
    ];
    for (what, edit) in bad {
        let mut cfg = Config::default();
        edit(&mut cfg);
        match extract(&robot, &cfg) {
            Err(e @ ExtractError::BadConfig { .. }) => {
                assert!(e.to_string().contains(what), "{e}")
            }
            other => panic!("{what}: {other:?}"),
        }
    }
}
