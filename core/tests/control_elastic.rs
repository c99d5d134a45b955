//! Elastic joints under the rigid-model computed torque (issue 6): the tracking error grows as the joint
//! stiffness `K` falls, and the degradation sets in as the joints' natural frequency approaches the
//! controller's bandwidth (well-damped transmission), or long before (lightly damped transmission).
//!
//! Setup. The UR5 with every joint elastic (Spong's two-mass model, `rmc_core::plant::elastic`), from a
//! robot file: a 101:1 gear with `I_m` = 3e-5 kg·m² (joints 1–3) and 1e-5 kg·m² (wrist), i.e. rotors
//! `B = k_r² I_m` = 0.306 and 0.102 kg·m², and `joint_stiffness = K`. Joint `i`'s transmission mode has the
//! undamped natural frequency `ω_i = √(K (1/B_i + (M⁻¹)_ii))` at the start (`Plant::natural_frequency`;
//! `(M⁻¹)_ii ≥ 1/M_ii`, the other joints free) and effective mass `m_i = K/ω_i²`; its damper
//! `joint_damping = D_i = 2 ζ_J √(K m_i) = 2 ζ_J K/ω_i` gives it the damping ratio `ζ_J`. The controller is
//! computed torque with its default gains (`ω_n` = 25 rad/s, `ζ` = 1 at 1 kHz) on the rigid model: the same
//! robot file without `joint_stiffness`, the rotor as armature. It measures the link side `q, q̇`. The
//! reference is the default quintic (`DefaultRun::quintic`: 0.5 rad per joint in 2 s, hold 1 s). The plant
//! integrates with RK4 at `h |λ_max| ≤ 0.5` (substeps from `Plant::fastest_mode`); halving `h` changes the
//! rms errors below by < 3e-5 relative (measured at K = 1e4, 1e5, 1e6).
//!
//! Theory (one joint, linearized, continuous time). Link `I`, rotor `B`, `m = IB/(I + B)`, `ω_J² = K/m`,
//! `D = 2 ζ_J m ω_J`, control `τ = (I + B)(K_P q̃ + K_D q̃̇)`, `K_P = ω_n²`, `K_D = 2ζω_n`. In `s/ω_n` with
//! `ν = ω_J/ω_n` the closed loop's characteristic polynomial is
//! `s⁴ + 2ζ_Jν s³ + (ν² + 4ζζ_Jν) s² + 2ν(ζν + ζ_J) s + ν²`, all coefficients positive; its last
//! Hurwitz determinant is `4ν² p(ν)` with
//! `p(ν) = ζζ_J ν³ + ζ²(4ζ_J² − 1) ν² + 2ζζ_J(2ζ_J² − 1) ν − ζ_J²`,
//! which has exactly one positive root `ν*` (one sign change, Descartes): the loop is stable iff
//! `ω_J > ν* ω_n`. For small `ζ_J`, `ν* ≈ ζ/ζ_J`: the link-side velocity feedback feeds the transmission
//! mode a negative damping `≈ K_D/2` that only its own damping `ζ_J ω_J` can beat. `ζ_J = 0` is never
//! stable. Values: `ν*(ζ_J = 1) = 0.325`, `ν*(ζ_J = 0.1) = 9.8`.
//!
//! Measured (this file's tables; `r` = rms error / the rigid plant's 3.911e-6 rad):
//! - `ζ_J = 1`: stable over the whole sweep; `r` = 1.005 at K = 1e6 (`ω_min/ω_n` = 75), 1.25 at
//!   `ω_min/ω_n` = 4.1, 2.3 at 2.4, 6.9 at 1.3, 21 at 0.75, 54 at 0.53 (K = 50).
//! - `ζ_J = 0.1`: like the rigid loop (`r` ≤ 1.02) down to `ω_min/ω_n` = 13 (1.3 ν*), a slowly growing
//!   oscillation at 10.6 (`r` = 19), unstable and saturating at 7.5 (0.77 ν*) and below (rms 0.06–0.18 rad).
//! - `ζ_J = 0` at K = 1e5 (`ω_min/ω_n` = 24): unstable, saturating (rms 1.06 rad).
//!   (Not asserted: undamped, the arm diverged at K = 1e6 too but tracked like the rigid loop at K = 1e7
//!   and 1e8, where every transmission mode is above the loop's Nyquist frequency of 3142 rad/s and the
//!   continuous-time theory no longer applies.)
use rmc_core::control::{Controller, ControllerConfig, LawKind};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::robot_file::RobotFile;
use rmc_core::simulation::{ClosedLoop, Summary};
use rmc_core::trajectory::{DefaultRun, JointTrajectory};
use rmc_core::*;

/// UR5 joints and their rotor inertia `I_m` (kg·m², motor side; gear ratio [`GEAR`]).
const ROTORS: [(&str, f64); 6] = [
    ("shoulder_pan_joint", 3.0e-5),
    ("shoulder_lift_joint", 3.0e-5),
    ("elbow_joint", 3.0e-5),
    ("wrist_1_joint", 1.0e-5),
    ("wrist_2_joint", 1.0e-5),
    ("wrist_3_joint", 1.0e-5),
];
/// Gear ratio `k_r` of every joint.
const GEAR: f64 = 101.0;
/// Control rate (Hz).
const RATE: f64 = 1000.0;
/// Ticks of the default quintic (3 s at 1 kHz).
const TICKS: u64 = 3000;
/// Largest `h |λ|` of the plant's fastest transmission mode (RK4 loses 0.13 % of its amplitude per period).
const H_LAMBDA: f64 = 0.5;

/// The UR5 with the rotors of [`ROTORS`]; `elastic = Some((K, D))`: every joint elastic with stiffness
/// `K` (N·m/rad) and joint `i`'s damping `D[i]` (N·m·s/rad); `None`: rigid, the rotor as armature.
fn ur5(elastic: Option<(f64, &[f64])>) -> Model {
    let mut text = String::new();
    for (i, (name, rotor)) in ROTORS.iter().enumerate() {
        text += &format!("[joints.{name}]\ngear_ratio = {GEAR:e}\nrotor_inertia = {rotor:e}\n");
        if let Some((k, d)) = elastic {
            text += &format!("joint_stiffness = {k:e}\njoint_damping = {:e}\n", d[i]);
        }
    }
    let robot_file = RobotFile::from_toml(&text).unwrap();
    let opts = LoadOptions { robot_file: Some(robot_file), ..Default::default() };
    Model::from_urdf_str(robots::UR5_URDF, &opts).unwrap()
}

/// Computed torque with default gains on the rigid model.
fn computed_torque(rigid: &Model) -> Controller {
    let cfg = ControllerConfig::new(LawKind::ComputedTorque, rigid.nv(), RATE);
    Controller::configure(rigid, &cfg).unwrap()
}

/// The controller's bandwidth `ω_n` (rad/s) and damping ratio `ζ` (the defaults, equal on every joint).
fn bandwidth(ctrl: &Controller) -> (f64, f64) {
    let value = |key: &str| -> f64 {
        let (_, v) = ctrl.params().resolved().find(|(s, _)| s.key == key).unwrap();
        let v = v.unwrap();
        assert!(v.iter().all(|x| *x == v[0]), "{key} differs between joints: {v:?}");
        v[0]
    };
    (value("omega_n"), value("zeta"))
}

/// The closed loop over the default quintic.
fn run(plant: Plant, rigid: &Model, traj: &JointTrajectory) -> Summary {
    let reference = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| traj.sample_into(t, q, qd, qdd);
    let mut cl = ClosedLoop::new(plant, computed_torque(rigid), &reference, 0).unwrap();
    cl.run(TICKS, |_| {}).unwrap()
}

/// One run of a sweep.
struct Row {
    /// Stiffness `K` (N·m/rad).
    k: f64,
    /// Lowest joint natural frequency `min_i ω_i` (rad/s).
    omega_min: f64,
    /// Its ratio to the controller's bandwidth, `ν = ω_min/ω_n`.
    nu: f64,
    /// Plant substeps per control period.
    substeps: u32,
    /// The run.
    s: Summary,
    /// `rms_error` over the rigid plant's.
    ratio: f64,
}

impl Row {
    /// Diverged: the torques saturate and the arm misses the goal's 1e-2 rad.
    fn unstable(&self) -> bool {
        self.s.saturated_steps > 0 && self.s.final_error > 1e-2
    }

    /// For the table: unstable, degraded (≥ 2× the rigid error) or like the rigid loop.
    fn verdict(&self) -> &'static str {
        if self.unstable() {
            "unstable (saturating)"
        } else if self.ratio >= 2.0 {
            "degraded"
        } else {
            "≈ rigid"
        }
    }
}

/// Runs the rigid plant, then every `K` of `stiffness` with damping ratio `zeta_j`; prints the table.
/// Returns `(rigid rms error, ω_n, ζ, rows)`.
fn sweep(stiffness: &[f64], zeta_j: f64) -> (f64, f64, f64, Vec<Row>) {
    let rigid = ur5(None);
    let n = rigid.nv();
    let (omega_n, zeta) = bandwidth(&computed_torque(&rigid));
    let start = DefaultRun::from_model(&rigid).unwrap();
    let traj = start.quintic();
    let q0 = &start.q_start;
    let base = run(Plant::new(&rigid, PlantConfig::default(), q0).unwrap(), &rigid, &traj);
    let mut rows = Vec::new();
    for &k in stiffness {
        let undamped = Plant::new(&ur5(Some((k, &vec![0.0; n]))), PlantConfig::default(), q0).unwrap();
        let omega: Vec<f64> = (0..n).map(|i| undamped.natural_frequency(i).unwrap()).collect();
        let damping: Vec<f64> = omega.iter().map(|w| 2.0 * zeta_j * k / w).collect();
        let model = ur5(Some((k, &damping)));
        let probe = Plant::new(&model, PlantConfig::default(), q0).unwrap();
        let (_, lambda) = probe.fastest_mode().unwrap();
        let substeps = ((lambda / RATE / H_LAMBDA).ceil() as u32).max(1);
        let plant = Plant::new(&model, PlantConfig { substeps, ..Default::default() }, q0).unwrap();
        let s = run(plant, &rigid, &traj);
        let omega_min = omega.iter().copied().fold(f64::INFINITY, f64::min);
        let ratio = s.rms_error / base.rms_error;
        rows.push(Row { k, omega_min, nu: omega_min / omega_n, substeps, s, ratio });
    }
    eprintln!(
        "\nUR5, computed torque (rigid model, ω_n = {omega_n} rad/s, ζ = {zeta}), default quintic; elastic joints with ζ_J = {zeta_j}, Hurwitz bound ν* = {:.3}",
        hurwitz_bound(zeta, zeta_j)
    );
    eprintln!("| K (N·m/rad) | ω_min (rad/s) | ω_min/ω_n | substeps | rms (rad) | rms/rigid | max (rad) | final (rad) | max τ (N·m) | saturated ticks | verdict |");
    eprintln!("|---|---|---|---|---|---|---|---|---|---|---|");
    eprintln!(
        "| rigid | – | – | 1 | {:.3e} | 1 | {:.3e} | {:.1e} | {:.1} | {} | reference |",
        base.rms_error, base.max_error, base.final_error, base.max_torque, base.saturated_steps
    );
    for r in &rows {
        eprintln!(
            "| {:.0e} | {:.1} | {:.2} | {} | {:.3e} | {:.3} | {:.3e} | {:.1e} | {:.1} | {} | {} |",
            r.k,
            r.omega_min,
            r.nu,
            r.substeps,
            r.s.rms_error,
            r.ratio,
            r.s.max_error,
            r.s.final_error,
            r.s.max_torque,
            r.s.saturated_steps,
            r.verdict()
        );
    }
    (base.rms_error, omega_n, zeta, rows)
}

/// `p(ν)` of the module doc: the last Hurwitz determinant of the one-joint loop over `4ν²`.
fn hurwitz_p(nu: f64, zeta: f64, zeta_j: f64) -> f64 {
    zeta * zeta_j * nu.powi(3)
        + zeta * zeta * (4.0 * zeta_j * zeta_j - 1.0) * nu * nu
        + 2.0 * zeta * zeta_j * (2.0 * zeta_j * zeta_j - 1.0) * nu
        - zeta_j * zeta_j
}

/// `ν*`: the one-joint loop is stable iff `ω_J/ω_n > ν*` (bisection on the only positive root of `p`);
/// infinite for `ζ_J = 0`.
fn hurwitz_bound(zeta: f64, zeta_j: f64) -> f64 {
    if zeta_j == 0.0 {
        return f64::INFINITY;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while hurwitz_p(hi, zeta, zeta_j) <= 0.0 {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if hurwitz_p(mid, zeta, zeta_j) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Largest real part of the roots of the one-joint loop's characteristic polynomial (in units of `ω_n`),
/// from the eigenvalues of its companion matrix.
fn largest_real_part(nu: f64, zeta: f64, zeta_j: f64) -> f64 {
    let a3 = 2.0 * zeta_j * nu;
    let a2 = nu * nu + 4.0 * zeta * zeta_j * nu;
    let a1 = 2.0 * nu * (zeta * nu + zeta_j);
    let a0 = nu * nu;
    #[rustfmt::skip]
    let companion = nalgebra::Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -a0, -a1, -a2, -a3,
    );
    companion.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn hurwitz_bound_matches_the_roots_of_the_one_joint_loop() {
    // The bound from the closed-form determinant separates stable from unstable roots of the same
    // polynomial: 1 % either side of ν*, the largest real part changes sign (the roots move by O(1 %) of
    // ω_n there, far above the eigenvalue solver's ~1e-12). ζ_J = 0: the s³ coefficient vanishes and some
    // root has Re ≥ 0 at every ν (a Hurwitz polynomial has all coefficients positive).
    for zeta_j in [0.05, 0.1, 0.3, 0.5, 0.8, 1.0, 2.0] {
        let nu = hurwitz_bound(1.0, zeta_j);
        assert!(largest_real_part(1.01 * nu, 1.0, zeta_j) < 0.0, "ζ_J = {zeta_j}, ν* = {nu}");
        assert!(largest_real_part(0.99 * nu, 1.0, zeta_j) > 0.0, "ζ_J = {zeta_j}, ν* = {nu}");
        // small ζ_J: ν* → ζ/ζ_J (within 10 % for ζ_J ≤ 0.1)
        if zeta_j <= 0.1 {
            assert!((nu * zeta_j - 1.0).abs() < 0.1, "ζ_J = {zeta_j}: ν* = {nu}");
        }
    }
    assert!((hurwitz_bound(1.0, 1.0) - 0.325).abs() < 1e-3);
    for nu in [0.1, 1.0, 10.0, 100.0, 1000.0] {
        assert!(largest_real_part(nu, 1.0, 0.0) >= -1e-9, "ζ_J = 0, ν = {nu}");
    }
}

#[test]
fn computed_torque_error_grows_as_the_joints_soften() {
    // ζ_J = 1 (a well-damped transmission): ν* = 0.325 lies below the whole sweep (ω_min/ω_n ≥ 0.53), so
    // every run is stable and the error shows how the rigid model's mismatch grows with 1/K.
    let zeta_j = 1.0;
    let stiffness = [1e6, 1e5, 1e4, 3e3, 1e3, 300.0, 100.0, 50.0];
    let (rigid, omega_n, zeta, rows) = sweep(&stiffness, zeta_j);
    assert_eq!(omega_n, 25.0, "default bandwidth at 1 kHz (capped at OMEGA_MAX)");
    assert!(rows.iter().all(|r| r.nu > hurwitz_bound(zeta, zeta_j)));
    assert!(rigid < 1e-5, "the rigid plant with the exact model tracks to the sample-and-hold error: {rigid}");
    // (1) The trend. Monotonic: every softer K tracks worse (the smallest step, 1e6 → 1e5, is +0.4 %, over 100×
    // the integration error, < 3e-5 relative).
    for w in rows.windows(2) {
        assert!(
            w[1].s.rms_error > w[0].s.rms_error,
            "K {:.0e} → {:.0e}: rms {:.4e} → {:.4e}",
            w[0].k,
            w[1].k,
            w[0].s.rms_error,
            w[1].s.rms_error
        );
    }
    // The stiffest (ω_min = 75 ω_n) is the rigid plant within 2 %: within the loop's band the spring is
    // rigid and the rotor is the armature the model has; the excess shrinks as K grows (measured
    // +0.54 % at K = 1e6, +0.12 % at 1e7).
    let stiffest = &rows[0];
    assert!(stiffest.nu > 50.0, "{}", stiffest.nu);
    assert!((stiffest.ratio - 1.0).abs() < 0.02, "K = {:.0e}: {} × rigid", stiffest.k, stiffest.ratio);
    // The softest (ω_min ≈ ω_n/2) is clearly degraded: ≥ 10× the rigid error (measured 54×), yet bounded:
    // no torque saturates and the arm still settles on the goal (the damped transmission keeps it stable).
    let softest = rows.last().unwrap();
    assert!(softest.nu < 1.0);
    assert!(softest.ratio >= 10.0, "K = {:.0e}: {} × rigid", softest.k, softest.ratio);
    assert!(rows.iter().all(|r| r.s.saturated_steps == 0 && r.s.final_error < 1e-3));
    // (2) Where it sets in: indistinguishable from the rigid loop (< 1.5×, measured ≤ 1.25×) while
    // ω_min ≥ 4 ω_n; ≥ 5× (measured 6.9×, 21×, 54×) once ω_min ≤ 1.5 ω_n; ≥ 10× once ω_min ≤ ω_n.
    for r in &rows {
        if r.nu >= 4.0 {
            assert!(r.ratio < 1.5, "ω_min/ω_n = {:.2}: {} × rigid", r.nu, r.ratio);
        }
        if r.nu <= 1.5 {
            assert!(r.ratio >= 5.0, "ω_min/ω_n = {:.2}: {} × rigid", r.nu, r.ratio);
        }
        if r.nu <= 1.0 {
            assert!(r.ratio >= 10.0, "ω_min/ω_n = {:.2}: {} × rigid", r.nu, r.ratio);
        }
    }
    // the onset (error doubled) lies between ω_n and 4 ω_n
    let onset = rows.iter().find(|r| r.ratio >= 2.0).unwrap();
    assert!(onset.nu > 1.0 && onset.nu < 4.0, "onset at ω_min/ω_n = {:.2} (K = {:.0e})", onset.nu, onset.k);
}

#[test]
fn lightly_damped_joints_go_unstable_near_the_hurwitz_bound() {
    // ζ_J = 0.1: the one-joint theory puts the stability bound at ν* = 9.8, i.e. ω_J ≈ 10 ω_n, long before
    // the natural frequency reaches the bandwidth. The arm (coupled, sampled at 1 kHz, gravity) follows
    // it: like the rigid loop (< 1.1×, measured ≤ 1.02×) at ω_min ≥ 1.25 ν* ω_n, diverged (saturating,
    // missing the goal, ≥ 1000× the rigid error; measured 1.5e4× and more) at ω_min ≤ 0.8 ν* ω_n.
    let zeta_j = 0.1;
    let stiffness = [1e5, 3e4, 2e4, 1e4, 3e3];
    let (_, omega_n, zeta, rows) = sweep(&stiffness, zeta_j);
    let bound = hurwitz_bound(zeta, zeta_j);
    assert!(bound > 9.0 && bound < 10.0, "ν* = {bound}");
    for w in rows.windows(2) {
        assert!(w[1].s.rms_error > w[0].s.rms_error, "K {:.0e} → {:.0e}", w[0].k, w[1].k);
    }
    for r in &rows {
        if r.nu >= 1.25 * bound {
            assert!(r.ratio < 1.1 && !r.unstable(), "ω_min/ω_n = {:.2}: {} × rigid", r.nu, r.ratio);
        }
        if r.nu <= 0.8 * bound {
            assert!(r.unstable() && r.ratio >= 1e3, "ω_min/ω_n = {:.2}: {} × rigid, {:?}", r.nu, r.ratio, r.s);
        }
    }
    assert!(rows.iter().any(|r| r.nu >= 1.25 * bound) && rows.iter().any(|r| r.nu <= 0.8 * bound));
    // the boundary is at ≈ 10 ω_n, far above the bandwidth
    assert!(bound * omega_n > 200.0);
    // ζ_J = 0: never stable in theory; in the arm at ω_min = 24 ω_n it diverges too.
    let (_, _, _, undamped) = sweep(&[1e5], 0.0);
    assert!(undamped[0].nu > 20.0 && undamped[0].unstable(), "{:?}", undamped[0].s);
}
