//! The generic chain against closed forms, the textbook D-H product (of every bundled arm, to
//! 1e-14), the paper's home pose of the JACO2, the other convention, and central differences of
//! its own forward kinematics; the general chain's checks of its joints.

// Tests index matrices by row and column as the formulas do, and fail loudly on None/Err.
#![allow(clippy::needless_range_loop, clippy::expect_used, clippy::unwrap_used)]

use std::f64::consts::{FRAC_PI_2, PI};

use generated_kin::chain::{Frames, JointFrame, link_matrix, matrix_to_pose, pose_to_matrix};
use generated_kin::rng::XorShift;
use generated_kin::{
    ArmChain, ArmTable, Chain, ChainError, ChainJoint, Convention, DynChain, JointKind,
    JointLimits, Kinematics, Link, Pose,
};
use nalgebra::{Matrix4, Vector3};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn rev(alpha: f64, a: f64, d: f64, theta: f64) -> Link {
    Link {
        kind: JointKind::Revolute,
        alpha,
        a,
        d,
        theta,
        reversed: false,
    }
}

fn pri(alpha: f64, a: f64, d: f64, theta: f64) -> Link {
    Link {
        kind: JointKind::Prismatic,
        alpha,
        a,
        d,
        theta,
        reversed: false,
    }
}

fn table<const N: usize>(
    name: &'static str,
    convention: Convention,
    links: [Link; N],
    base: Pose<f64>,
    tool: Pose<f64>,
) -> ArmTable<N> {
    ArmTable {
        name,
        convention,
        joint_names: [""; N],
        links,
        limits: [None; N],
        base,
        tool,
    }
}

/// The JACO2 7-DOF of DESIGN.md: standard D-H, base Ry(pi), tool Rz(pi/2).
fn jaco2() -> ArmTable<7> {
    let alpha = [
        FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, PI,
    ];
    let d = [-0.2755, 0.0, -0.41, -0.0098, -0.3111, 0.0, -0.2638];
    let deg = PI / 180.0;
    let mut limits = [None; 7];
    limits[1] = Some(JointLimits {
        lower: 49.0 * deg,
        upper: 311.0 * deg,
    });
    limits[3] = Some(JointLimits {
        lower: 32.0 * deg,
        upper: 328.0 * deg,
    });
    limits[5] = Some(JointLimits {
        lower: 65.0 * deg,
        upper: 295.0 * deg,
    });
    ArmTable {
        name: "jaco2",
        convention: Convention::Standard,
        joint_names: ["j1", "j2", "j3", "j4", "j5", "j6", "j7"],
        links: std::array::from_fn(|i| rev(alpha[i], 0.0, d[i], 0.0)),
        limits,
        base: Pose {
            rotation: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
            translation: [0.0; 3],
        },
        tool: Pose {
            rotation: [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            translation: [0.0; 3],
        },
    }
}

/// The same arm written in modified D-H: row 1 gets `alpha_0 = a_0 = 0`, row `i` the
/// `alpha_{i-1}, a_{i-1}` of standard row `i - 1`, and the last row's `Tx(a_N) Rx(alpha_N)`
/// moves into the tool transform.
fn to_modified<const N: usize>(std: &ArmTable<N>) -> ArmTable<N> {
    let mut links = std.links;
    for i in 0..N {
        let (alpha, a) = if i == 0 {
            (0.0, 0.0)
        } else {
            (std.links[i - 1].alpha, std.links[i - 1].a)
        };
        links[i].alpha = alpha;
        links[i].a = a;
    }
    let last = std.links[N - 1];
    let (s, c) = last.alpha.sin_cos();
    let tx_rx = Pose {
        rotation: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        translation: [last.a, 0.0, 0.0],
    };
    ArmTable {
        convention: Convention::Modified,
        links,
        tool: tx_rx.compose(&std.tool),
        ..*std
    }
}

/// A random table: mixed joint kinds, all parameters and offsets non-zero, random base and
/// tool transforms.
fn random_table<const N: usize>(rng: &mut XorShift, convention: Convention) -> ArmTable<N> {
    let links = std::array::from_fn(|_| {
        let kind = if rng.uniform(0.0, 1.0) < 0.3 {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        Link {
            kind,
            alpha: rng.uniform(-PI, PI),
            a: rng.uniform(-0.5, 0.5),
            d: rng.uniform(-0.5, 0.5),
            theta: rng.uniform(-PI, PI),
            reversed: false,
        }
    });
    let base = Pose::from_euler_xyz(rng.uniform_array(-PI, PI), rng.uniform_array(-1.0, 1.0));
    let tool = Pose::from_euler_xyz(rng.uniform_array(-PI, PI), rng.uniform_array(-0.3, 0.3));
    table("random", convention, links, base, tool)
}

fn random_q<const N: usize>(rng: &mut XorShift, table: &ArmTable<N>) -> [f64; N] {
    std::array::from_fn(|i| match table.links[i].kind {
        JointKind::Revolute => rng.uniform(-2.0 * PI, 2.0 * PI),
        JointKind::Prismatic => rng.uniform(-1.0, 1.0),
    })
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (tol {tol}, diff {:e})",
        (got - want).abs()
    );
}

fn assert_pose_close(what: &str, got: &Pose<f64>, want: &Pose<f64>, tol: f64) {
    for r in 0..3 {
        for c in 0..3 {
            assert_close(
                &format!("{what} R[{r}][{c}]"),
                got.rotation[r][c],
                want.rotation[r][c],
                tol,
            );
        }
        assert_close(
            &format!("{what} p[{r}]"),
            got.translation[r],
            want.translation[r],
            tol,
        );
    }
}

fn assert_orthonormal(what: &str, pose: &Pose<f64>) {
    let r = &pose.rotation;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| r[i][k] * r[j][k]).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert_close(&format!("{what} (R R^T)[{i}][{j}]"), dot, want, 1e-12);
        }
    }
    let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    assert_close(&format!("{what} det R"), det, 1.0, 1e-12);
}

/// Central differences of `fk`: position rows directly, angular rows from the skew-symmetric
/// part of `dR R^T`.
fn numeric_jacobian<const N: usize>(
    fk: impl Fn(&[f64; N]) -> Pose<f64>,
    q: &[f64; N],
    h: f64,
) -> [[f64; N]; 6] {
    let mut jac = [[0.0; N]; 6];
    for j in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[j] += h;
        qm[j] -= h;
        let (tp, tm) = (fk(&qp), fk(&qm));
        let t0 = fk(q);
        for r in 0..3 {
            jac[r][j] = (tp.translation[r] - tm.translation[r]) / (2.0 * h);
        }
        // W = dR/dq R^T, skew-symmetric: w = [W21, W02, W10] (symmetrised).
        let mut w = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                w[r][c] = (0..3)
                    .map(|k| {
                        (tp.rotation[r][k] - tm.rotation[r][k]) / (2.0 * h) * t0.rotation[c][k]
                    })
                    .sum();
            }
        }
        jac[3][j] = 0.5 * (w[2][1] - w[1][2]);
        jac[4][j] = 0.5 * (w[0][2] - w[2][0]);
        jac[5][j] = 0.5 * (w[1][0] - w[0][1]);
    }
    jac
}

fn assert_jacobian_close<const N: usize>(
    what: &str,
    got: &[[f64; N]; 6],
    want: &[[f64; N]; 6],
    tol: f64,
) {
    for r in 0..6 {
        for c in 0..N {
            assert_close(&format!("{what} J[{r}][{c}]"), got[r][c], want[r][c], tol);
        }
    }
}

fn check_against_differences<const N: usize>(what: &str, table: &ArmTable<N>, rng: &mut XorShift) {
    let chain = Chain::new(table);
    for k in 0..300 {
        let q = random_q(rng, table);
        let (pose, jac) = chain.fk_jacobian(&q);
        assert_orthonormal(&format!("{what} #{k}"), &pose);
        assert_eq!(pose, chain.fk(&q));
        assert_eq!(jac, chain.jacobian(&q));
        let num = numeric_jacobian(|q| chain.fk(q), &q, 1e-5);
        assert_jacobian_close(&format!("{what} #{k} q={q:?}"), &jac, &num, 1e-6);
    }
}

// ---------------------------------------------------------------------------------------------
// The reference arm
// ---------------------------------------------------------------------------------------------

#[test]
fn jaco2_home_pose_matches_the_paper() {
    let chain = Chain::new(&jaco2());
    let deg = PI / 180.0;
    let q = [283.24, 162.71, 0.0, 43.58, 265.23, 257.52, 288.14].map(|x| x * deg);
    let pose = chain.fk(&q);
    let want_p = [0.2113, -0.2656, 0.5065];
    let want_e = [1.6477, 1.1081, 0.1282];
    let e = pose.euler_xyz();
    for i in 0..3 {
        assert_close(&format!("p[{i}]"), pose.translation[i], want_p[i], 5e-5);
        assert_close(&format!("euler[{i}]"), e[i], want_e[i], 5e-5);
    }
    assert_orthonormal("jaco2 home", &pose);
    assert_eq!(chain.name(), "jaco2");
    assert_eq!(chain.limits(), jaco2().limits);
}

#[test]
fn jaco2_written_in_modified_dh_gives_the_same_pose_and_jacobian() {
    let std_table = jaco2();
    let (std_chain, mod_chain) = (Chain::new(&std_table), Chain::new(&to_modified(&std_table)));
    let mut rng = XorShift::new(0x1234_5678_9abc_def1);
    for _ in 0..200 {
        let q = random_q(&mut rng, &std_table);
        let (ps, js) = std_chain.fk_jacobian(&q);
        let (pm, jm) = mod_chain.fk_jacobian(&q);
        assert_pose_close("std vs mod", &pm, &ps, 1e-12);
        assert_jacobian_close("std vs mod", &jm, &js, 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Closed forms
// ---------------------------------------------------------------------------------------------

const L1: f64 = 0.7;
const L2: f64 = 0.4;

fn planar_2r_standard() -> ArmTable<2> {
    let links = [rev(0.0, L1, 0.0, 0.0), rev(0.0, L2, 0.0, 0.0)];
    table(
        "2r",
        Convention::Standard,
        links,
        Pose::identity(),
        Pose::identity(),
    )
}

/// The same 2R arm in modified D-H: `a_0 = 0` in row 1, `a_1 = L1` in row 2, `L2` in the
/// tool transform.
fn planar_2r_modified() -> ArmTable<2> {
    let links = [rev(0.0, 0.0, 0.0, 0.0), rev(0.0, L1, 0.0, 0.0)];
    let tool = Pose {
        translation: [L2, 0.0, 0.0],
        ..Pose::identity()
    };
    table("2r", Convention::Modified, links, Pose::identity(), tool)
}

#[test]
fn planar_2r_closed_form() {
    let mut rng = XorShift::new(7);
    for t in [planar_2r_standard(), planar_2r_modified()] {
        let chain = Chain::new(&t);
        for _ in 0..100 {
            let q = rng.uniform_array::<2>(-PI, PI);
            let (s1, c1) = q[0].sin_cos();
            let (s12, c12) = (q[0] + q[1]).sin_cos();
            let want = Pose {
                rotation: [[c12, -s12, 0.0], [s12, c12, 0.0], [0.0, 0.0, 1.0]],
                translation: [L1 * c1 + L2 * c12, L1 * s1 + L2 * s12, 0.0],
            };
            let want_j = [
                [-L1 * s1 - L2 * s12, -L2 * s12],
                [L1 * c1 + L2 * c12, L2 * c12],
                [0.0, 0.0],
                [0.0, 0.0],
                [0.0, 0.0],
                [1.0, 1.0],
            ];
            let (pose, jac) = chain.fk_jacobian(&q);
            assert_pose_close(&format!("2r {:?}", t.convention), &pose, &want, 1e-14);
            assert_jacobian_close(&format!("2r {:?}", t.convention), &jac, &want_j, 1e-14);
        }
    }
}

/// Revolute about the base z, then a prismatic joint along the horizontal direction
/// `[-sin q1, cos q1, 0]` at height 0.5: `p = [0, 0, 0.5] + (q2 + 0.1) [-s1, c1, 0]`.
#[test]
fn revolute_prismatic_closed_form() {
    let links = [rev(-FRAC_PI_2, 0.0, 0.5, 0.0), pri(0.0, 0.0, 0.1, 0.0)];
    let t = table(
        "rp",
        Convention::Standard,
        links,
        Pose::identity(),
        Pose::identity(),
    );
    let chain = Chain::new(&t);
    let mut rng = XorShift::new(99);
    for _ in 0..100 {
        let q = [rng.uniform(-PI, PI), rng.uniform(-1.0, 1.0)];
        let (s1, c1) = q[0].sin_cos();
        let r = q[1] + 0.1;
        let (pose, jac) = chain.fk_jacobian(&q);
        let want_p = [-r * s1, r * c1, 0.5];
        for i in 0..3 {
            assert_close("rp p", pose.translation[i], want_p[i], 1e-14);
        }
        let want_j = [
            [-r * c1, -s1],
            [-r * s1, c1],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [1.0, 0.0],
        ];
        assert_jacobian_close("rp", &jac, &want_j, 1e-14);
    }
}

#[test]
fn link_matrices_are_the_textbook_products() {
    let rz = |t: f64| {
        let (s, c) = t.sin_cos();
        Matrix4::new(c, -s, 0., 0., s, c, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.)
    };
    let rx = |t: f64| {
        let (s, c) = t.sin_cos();
        Matrix4::new(1., 0., 0., 0., 0., c, -s, 0., 0., s, c, 0., 0., 0., 0., 1.)
    };
    let tz = |d: f64| {
        Matrix4::new(
            1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., d, 0., 0., 0., 1.,
        )
    };
    let tx = |a: f64| {
        Matrix4::new(
            1., 0., 0., a, 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
        )
    };
    let mut rng = XorShift::new(5);
    for _ in 0..50 {
        let [alpha, a, d, theta, q] = rng.uniform_array(-2.0, 2.0);
        for kind in [JointKind::Revolute, JointKind::Prismatic] {
            let link = Link {
                kind,
                alpha,
                a,
                d,
                theta,
                reversed: false,
            };
            let (th, dd) = match kind {
                JointKind::Revolute => (theta + q, d),
                JointKind::Prismatic => (theta, d + q),
            };
            let std = rz(th) * tz(dd) * tx(a) * rx(alpha);
            let modi = rx(alpha) * tx(a) * rz(th) * tz(dd);
            let got_s = link_matrix(Convention::Standard, &link, q);
            let got_m = link_matrix(Convention::Modified, &link, q);
            assert!((got_s - std).abs().max() < 1e-14, "{got_s} vs {std}");
            assert!((got_m - modi).abs().max() < 1e-14, "{got_m} vs {modi}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The Jacobian against central differences
// ---------------------------------------------------------------------------------------------

#[test]
fn jaco2_jacobian_matches_central_differences() {
    check_against_differences("jaco2", &jaco2(), &mut XorShift::new(0xdead_beef));
    check_against_differences(
        "jaco2 mod",
        &to_modified(&jaco2()),
        &mut XorShift::new(0xfeed),
    );
}

#[test]
fn random_tables_jacobian_matches_central_differences() {
    let mut rng = XorShift::new(0x0123_4567_89ab_cdef);
    for convention in [Convention::Standard, Convention::Modified] {
        for k in 0..4 {
            let t: ArmTable<6> = random_table(&mut rng, convention);
            check_against_differences(&format!("random {convention:?} {k}"), &t, &mut rng);
        }
    }
}

#[test]
fn random_standard_and_modified_tables_agree() {
    let mut rng = XorShift::new(31337);
    for _ in 0..20 {
        let std_table: ArmTable<5> = random_table(&mut rng, Convention::Standard);
        let mod_table = to_modified(&std_table);
        let (cs, cm) = (Chain::new(&std_table), Chain::new(&mod_table));
        for _ in 0..20 {
            let q = random_q(&mut rng, &std_table);
            let (ps, js) = cs.fk_jacobian(&q);
            let (pm, jm) = cm.fk_jacobian(&q);
            assert_pose_close("random std vs mod", &pm, &ps, 1e-12);
            assert_jacobian_close("random std vs mod", &jm, &js, 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Frames
// ---------------------------------------------------------------------------------------------

/// `base * T_1 * ... * T_k` for `k` in `0..=N` (the D-H frames), and the tool pose.
fn dh_frames<const N: usize>(t: &ArmTable<N>, q: &[f64; N]) -> (Vec<Matrix4<f64>>, Matrix4<f64>) {
    let mut m = pose_to_matrix(&t.base);
    let mut frames = vec![m];
    for i in 0..N {
        m *= link_matrix(t.convention, &t.links[i], q[i]);
        frames.push(m);
    }
    (frames, m * pose_to_matrix(&t.tool))
}

/// The textbook Jacobian of a D-H table from its frames: joint `j` turns about (slides along)
/// `±z` of frame `j` (standard) or `j + 1` (modified), through its origin.
fn dh_jacobian<const N: usize>(t: &ArmTable<N>, q: &[f64; N]) -> [[f64; N]; 6] {
    let (frames, tool) = dh_frames(t, q);
    let p = tool.fixed_view::<3, 1>(0, 3).into_owned();
    let mut jac = [[0.0; N]; 6];
    for j in 0..N {
        let f = match t.convention {
            Convention::Standard => frames[j],
            Convention::Modified => frames[j + 1],
        };
        let sign = if t.links[j].reversed { -1.0 } else { 1.0 };
        let z = f.fixed_view::<3, 1>(0, 2).into_owned() * sign;
        let o = f.fixed_view::<3, 1>(0, 3).into_owned();
        let (v, w) = match t.links[j].kind {
            JointKind::Revolute => (z.cross(&(p - o)), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        for r in 0..3 {
            jac[r][j] = v[r];
            jac[r + 3][j] = w[r];
        }
    }
    jac
}

#[test]
fn frames_are_the_joints_frames_after_their_motions() {
    for t in [jaco2(), to_modified(&jaco2())] {
        let chain = Chain::new(&t);
        let mut rng = XorShift::new(11);
        let q = random_q(&mut rng, &t);
        let frames: Frames<[JointFrame; 7]> = chain.frames(&q);
        let (dh, tool) = dh_frames(&t, &q);
        let close = |a: &Matrix4<f64>, b: &Matrix4<f64>| (a - b).abs().max() < 1e-14;
        assert_eq!(frames.frame(0), Some(&dh[0]));
        for k in 1..=7 {
            let f = frames.frame(k).expect("a joint's frame");
            let want = match t.convention {
                // Joint k's frame is D-H frame k - 1 turned about its z by joint k's angle.
                Convention::Standard => {
                    let theta = q[k - 1] + t.links[k - 1].theta;
                    dh[k - 1] * pose_to_matrix(&Pose::from_euler_xyz([0.0, 0.0, theta], [0.0; 3]))
                }
                Convention::Modified => dh[k],
            };
            assert!(
                close(f, &want),
                "{:?} frame {k}: {f} vs {want}",
                t.convention
            );
            // The joint's axis: z through the origin of the D-H frame the convention names.
            let (o, z) = frames.joint_axis(k - 1).expect("joint exists");
            let d = match t.convention {
                Convention::Standard => dh[k - 1],
                Convention::Modified => dh[k],
            };
            let origin = d.fixed_view::<3, 1>(0, 3).into_owned();
            let axis = d.fixed_view::<3, 1>(0, 2).into_owned();
            assert!((o - origin).norm() < 1e-14 && (z - axis).norm() < 1e-14);
        }
        assert_eq!(frames.frame(8), None);
        assert_eq!(frames.joint_axis(7), None);
        assert!(close(&frames.tool, &tool));
        assert_eq!(frames.tool_pose(), chain.fk(&q));
    }
    let t = jaco2();
    assert_eq!(matrix_to_pose(&pose_to_matrix(&t.tool)), t.tool);
}

/// The general chain of every bundled arm (its `CHAIN`, emitted from the exact model, and its
/// table's lowering at run time) equals the textbook D-H product and Jacobian to 1e-14.
#[test]
fn the_general_chain_is_the_dh_product_of_every_bundled_arm() {
    fn check<const N: usize>(name: &str, table: &ArmTable<N>, chain: &ArmChain<N>) {
        let lowered = table.chain();
        for (a, b) in lowered.joints.iter().zip(&chain.joints) {
            let diff = a
                .fixed
                .to_row_major()
                .iter()
                .zip(b.fixed.to_row_major())
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                diff < 1e-15,
                "{name}: CHAIN and TABLE.chain() differ by {diff:e}"
            );
            assert_eq!(
                (a.kind, a.axis, a.reversed, a.limits),
                (b.kind, b.axis, b.reversed, b.limits)
            );
        }
        let mut rng = XorShift::new(5);
        for generic in [Chain::from_chain(chain), Chain::new(table)] {
            for _ in 0..100 {
                let q = random_q(&mut rng, table);
                let (_, tool) = dh_frames(table, &q);
                assert_pose_close(name, &generic.fk(&q), &matrix_to_pose(&tool), 1e-14);
                assert_jacobian_close(name, &generic.jacobian(&q), &dh_jacobian(table, &q), 1e-14);
            }
        }
    }
    macro_rules! each {
        ($($arm:ident, $dof:tt, $name:literal, $file:literal;)*) => {
            $(check($name, &generated_kin::arms::$arm::TABLE, &generated_kin::arms::$arm::CHAIN);)*
        };
    }
    generated_kin::bundled_arms!(each);
}

/// A chain no D-H table writes (axes along x and y, one of them reversed, a slide along y,
/// translations in all three coordinates) against its product computed by hand and its
/// Jacobian against central differences.
#[test]
fn a_general_chain_with_x_and_y_axes() {
    let fixed = |euler: [f64; 3], p: [f64; 3]| Pose::from_euler_xyz(euler, p);
    let joint = |kind, fixed, axis, reversed, offset| ChainJoint {
        kind,
        fixed,
        axis,
        reversed,
        offset,
        limits: None,
    };
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let arm = ArmChain {
        name: "general",
        joint_names: ["a", "b", "c", "d"],
        base: fixed([0.1, 0.0, 0.3], [0.0, 0.0, 0.2]),
        joints: [
            joint(
                JointKind::Revolute,
                fixed([0.0; 3], [0.0; 3]),
                [1.0, 0.0, 0.0],
                false,
                0.2,
            ),
            joint(
                JointKind::Revolute,
                fixed([0.0, FRAC_PI_2, 0.0], [0.1, 0.2, 0.3]),
                [0.0, 1.0, 0.0],
                true,
                -0.4,
            ),
            joint(
                JointKind::Prismatic,
                fixed([0.3, 0.0, 0.0], [0.0, 0.4, 0.0]),
                [0.0, 1.0, 0.0],
                false,
                0.05,
            ),
            joint(
                JointKind::Revolute,
                fixed([0.0, 0.0, 0.5], [0.2, 0.0, 0.1]),
                [s, 0.0, s],
                false,
                0.0,
            ),
        ],
        tool: fixed([0.0, 0.0, 0.0], [0.0, 0.0, 0.1]),
    };
    let chain = Chain::from_chain(&arm);
    let q = [0.7, -0.3, 0.12, 1.9];
    // By hand: each joint's motion about (along) its axis, Rodrigues' formula written out.
    let mut want = pose_to_matrix(&arm.base);
    for (j, &qi) in arm.joints.iter().zip(&q) {
        let amount = j.motion(qi);
        let u = Vector3::from(j.axis);
        let motion = match j.kind {
            JointKind::Revolute => {
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(u), amount)
                    .to_homogeneous()
            }
            JointKind::Prismatic => nalgebra::Translation3::from(u * amount).to_homogeneous(),
        };
        want = want * pose_to_matrix(&j.fixed) * motion;
    }
    want *= pose_to_matrix(&arm.tool);
    assert_pose_close("general", &chain.fk(&q), &matrix_to_pose(&want), 1e-14);
    let numeric = numeric_jacobian(|q| chain.fk(q), &q, 1e-6);
    assert_jacobian_close("general", &chain.jacobian(&q), &numeric, 1e-7);
    // The run-time chain is the same.
    let dynamic = DynChain::from_chain(&arm).expect("a finite chain");
    assert_eq!(dynamic.fk(&q), Ok(chain.fk(&q)));
}

#[test]
fn dyn_chain_rejects_bad_joints() {
    let t = jaco2().chain();
    let from = |joints: Vec<ChainJoint>| {
        DynChain::from_joints("x".into(), joints, Pose::identity(), Pose::identity())
    };
    assert_eq!(from(vec![]), Err(ChainError::NoJoints));
    let mut joints = t.joints.to_vec();
    joints[2].fixed.translation[1] = f64::NAN;
    assert!(matches!(
        from(joints),
        Err(ChainError::NonFiniteJointData {
            index: 2,
            field: "fixed",
            ..
        })
    ));
    let mut joints = t.joints.to_vec();
    joints[4].offset = f64::INFINITY;
    assert!(matches!(
        from(joints),
        Err(ChainError::NonFiniteJointData {
            index: 4,
            field: "offset",
            ..
        })
    ));
    let mut joints = t.joints.to_vec();
    joints[1].axis = [0.0, 0.0, 0.0];
    assert_eq!(
        from(joints),
        Err(ChainError::AxisNotUnit {
            index: 1,
            norm: 0.0
        })
    );
    let mut joints = t.joints.to_vec();
    joints[6].limits = Some(JointLimits {
        lower: 2.0,
        upper: 1.0,
    });
    assert!(matches!(
        from(joints),
        Err(ChainError::InvertedLimits { index: 6, .. })
    ));
    // An axis within 1e-9 of unit length is made unit.
    let mut joints = t.joints.to_vec();
    joints[0].axis = [0.0, 0.0, 1.0 + 1e-12];
    let chain = from(joints).expect("nearly unit");
    assert_eq!(chain.joints()[0].axis, [0.0, 0.0, 1.0]);
}

// ---------------------------------------------------------------------------------------------
// DynChain
// ---------------------------------------------------------------------------------------------

fn dyn_of<const N: usize>(t: &ArmTable<N>) -> DynChain {
    DynChain::new(
        t.name.to_string(),
        t.convention,
        t.links.to_vec(),
        t.limits.to_vec(),
        t.base,
        t.tool,
    )
    .expect("a finite table is accepted")
}

#[test]
fn dyn_chain_agrees_with_chain() {
    let mut rng = XorShift::new(2024);
    let mut tables: Vec<ArmTable<7>> = vec![jaco2(), to_modified(&jaco2())];
    tables.push(random_table(&mut rng, Convention::Standard));
    tables.push(random_table(&mut rng, Convention::Modified));
    for t in &tables {
        let (chain, dynchain) = (Chain::new(t), dyn_of(t));
        assert_eq!(DynChain::from_table(t), Ok(dynchain.clone()));
        assert_eq!(dynchain.dof(), 7);
        assert_eq!(dynchain.name(), chain.name());
        assert_eq!(dynchain.limits(), &chain.limits());
        assert_eq!(dynchain.joints(), chain.joints());
        for _ in 0..50 {
            let q = random_q(&mut rng, t);
            let pose = chain.fk(&q);
            let jac = chain.jacobian(&q);
            assert_eq!(dynchain.fk(&q), Ok(pose));
            let dj = dynchain.jacobian(&q).expect("valid q");
            assert_eq!(dj.shape(), (6, 7));
            for r in 0..6 {
                for c in 0..7 {
                    assert_eq!(dj[(r, c)], jac[r][c]);
                }
            }
            let (p2, j2) = dynchain.fk_jacobian(&q).expect("valid q");
            assert_eq!((p2, j2), (pose, dj));
            let frames = dynchain.frames(&q).expect("valid q");
            assert_eq!(frames.joints.as_slice(), chain.frames(&q).joints.as_slice());
        }
    }
}

#[test]
fn dyn_chain_rejects_bad_joint_vectors() {
    let c = dyn_of(&jaco2());
    let q = [0.1; 7];
    assert_eq!(
        c.fk(&q[..6]),
        Err(ChainError::JointCount {
            expected: 7,
            got: 6
        })
    );
    assert_eq!(
        c.jacobian(&[0.0; 8]).map(|_| ()),
        Err(ChainError::JointCount {
            expected: 7,
            got: 8
        })
    );
    let mut bad = q;
    bad[4] = f64::NAN;
    match c.fk(&bad) {
        Err(ChainError::NonFiniteJoint { index: 4, value }) => assert!(value.is_nan()),
        other => panic!("expected NonFiniteJoint at 4, got {other:?}"),
    }
    bad[4] = 0.0;
    bad[2] = f64::NEG_INFINITY;
    assert!(matches!(
        c.jacobian(&bad),
        Err(ChainError::NonFiniteJoint { index: 2, .. })
    ));
    assert!(matches!(
        c.fk_jacobian(&bad),
        Err(ChainError::NonFiniteJoint { index: 2, .. })
    ));
    assert!(matches!(
        c.frames(&[]),
        Err(ChainError::JointCount {
            expected: 7,
            got: 0
        })
    ));
    let msg = ChainError::JointCount {
        expected: 7,
        got: 6,
    }
    .to_string();
    assert!(msg.contains('7') && msg.contains('6'), "{msg}");
}

#[test]
fn dyn_chain_rejects_bad_tables() {
    let t = jaco2();
    let new = |links: Vec<Link>, limits: Vec<Option<JointLimits>>, base, tool| {
        DynChain::new("x".into(), Convention::Standard, links, limits, base, tool)
    };
    let id = Pose::identity();
    assert_eq!(new(vec![], vec![], id, id), Err(ChainError::NoLinks));
    assert_eq!(
        new(t.links.to_vec(), vec![None; 6], id, id),
        Err(ChainError::LimitsLength {
            links: 7,
            limits: 6
        })
    );
    let mut links = t.links.to_vec();
    links[3].a = f64::INFINITY;
    assert_eq!(
        new(links, vec![None; 7], id, id),
        Err(ChainError::NonFiniteLink {
            index: 3,
            field: "a",
            value: f64::INFINITY
        })
    );
    let mut limits = vec![None; 7];
    limits[5] = Some(JointLimits {
        lower: 0.0,
        upper: f64::NAN,
    });
    assert!(matches!(
        new(t.links.to_vec(), limits.clone(), id, id),
        Err(ChainError::NonFiniteLimit {
            index: 5,
            field: "upper",
            ..
        })
    ));
    limits[5] = Some(JointLimits {
        lower: 1.0,
        upper: -1.0,
    });
    assert_eq!(
        new(t.links.to_vec(), limits, id, id),
        Err(ChainError::InvertedLimits {
            index: 5,
            lower: 1.0,
            upper: -1.0
        })
    );
    let mut tool = id;
    tool.translation[1] = f64::NAN;
    assert!(matches!(
        new(t.links.to_vec(), vec![None; 7], id, tool),
        Err(ChainError::NonFiniteTransform {
            which: "tool",
            entry: 10,
            ..
        })
    ));
    let err: Box<dyn std::error::Error> = Box::new(ChainError::NoLinks);
    assert!(!err.to_string().is_empty());
}

#[test]
fn extreme_finite_inputs_do_not_panic() {
    let mut rng = XorShift::new(77);
    let t: ArmTable<6> = random_table(&mut rng, Convention::Modified);
    let (chain, dynchain) = (Chain::new(&t), dyn_of(&t));
    for q in [
        [0.0; 6],
        [1e10; 6],
        [-1e12; 6],
        [f64::MIN_POSITIVE; 6],
        [1e100; 6],
    ] {
        let (pose, _) = chain.fk_jacobian(&q);
        assert!(dynchain.fk_jacobian(&q).is_ok());
        if q[0].abs() < 1e11 {
            assert!(pose.rotation.iter().flatten().all(|x| x.is_finite()));
        }
    }
    // A zero-joint chain is just base * tool.
    let empty = Chain::new(&table::<0>(
        "none",
        Convention::Standard,
        [],
        t.base,
        t.tool,
    ));
    assert_pose_close("empty", &empty.fk(&[]), &t.base.compose(&t.tool), 1e-15);
    assert_eq!(empty.jacobian(&[]), [[0.0; 0]; 6]);
}
