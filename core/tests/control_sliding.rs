//! Robust sliding-mode control: the Lyapunov matrix `Q`, the boundary layer's trade-off between the
//! ultimate error bound and chattering, real-time properties and state round trips.
use nalgebra::{DMatrix, Matrix2};
use rmc_core::control::lyapunov::{
    assemble_blocks, error_dynamics, lyapunov_residual, solve_lyapunov, solve_lyapunov_2x2, solve_lyapunov_decoupled,
};
use rmc_core::control::params::ParamSet;
use rmc_core::control::sliding_mode::SlidingMode;
use rmc_core::control::{ControlLaw, Controller, ControllerConfig, LawKind, Setup};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ClosedLoop;
use rmc_core::*;

mod common;
use common::{input, inputs, panda, q_start, sine, wrong_model};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

fn configured(model: &Model, params: &mut ParamSet) -> SlidingMode {
    SlidingMode::configure(&Setup { model, period: 1e-3, trajectory: None, gain_scheduling: false }, params).unwrap()
}

#[test]
fn q_solves_the_lyapunov_equation_and_is_positive_definite() {
    let model = panda();
    let n = model.nv();
    for p_choice in [0.0, 1.0] {
        let mut params = ParamSet::new("sliding_mode", SlidingMode::PARAMS, n);
        params.set("P", &[p_choice]).unwrap();
        let law = configured(&model, &mut params);
        let (h, p, q) = (law.error_dynamics(), law.p_matrix(), law.q_matrix());
        // closed-form 2×2 blocks: the residual is rounding of O(k_p) products, bound 1e-12 relative to ‖P‖
        // (0 seen for the default gains: every product is exact or cancels exactly)
        let res = lyapunov_residual(&h, &p, &q).norm() / p.norm();
        assert!(res <= 1e-12, "P choice {p_choice}: relative residual {res:e}");
        assert_eq!(q, q.transpose(), "Q is symmetric by construction");
        assert!(q.clone().cholesky().is_some(), "Q ≻ 0");
        // the dense solver agrees: two different algorithms, both backward stable; 1e-10 relative leaves
        // room for the conditioning of the 196 × 196 Kronecker system (exact agreement seen)
        let dense = solve_lyapunov(&h, &p).unwrap();
        let diff = (&dense - &q).norm() / q.norm();
        assert!(diff <= 1e-10, "dense vs decoupled: {diff:e}");
        let res_dense = lyapunov_residual(&h, &p, &dense).norm() / p.norm();
        eprintln!(
            "P choice {p_choice}: residual {res:e} (decoupled), {res_dense:e} (dense), dense vs decoupled {diff:e}"
        );
        assert!(res_dense <= 1e-12, "dense relative residual {res_dense:e}");
    }
}

#[test]
fn dense_solver_on_random_hurwitz_matrices() {
    // A = S − (|λ_max(S + Sᵀ)/2| + margin) I is Hurwitz for any S; P = B Bᵀ + I ≻ 0
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for size in [1usize, 2, 3, 5, 8, 14] {
        for _ in 0..4 {
            let s = DMatrix::from_fn(size, size, |_, _| 3.0 * rnd());
            let shift = (&s + s.transpose()).symmetric_eigenvalues().max() * 0.5 + 0.1 + rnd().abs();
            let a = &s - DMatrix::identity(size, size) * shift;
            let b = DMatrix::from_fn(size, size, |_, _| rnd());
            let p = &b * b.transpose() + DMatrix::identity(size, size);
            let q = solve_lyapunov(&a, &p).unwrap();
            // well-conditioned random problems after one refinement step: 1e-12 relative to ‖P‖ (≤ 5e-16 seen)
            let res = lyapunov_residual(&a, &p, &q).norm() / p.norm();
            eprintln!("size {size}: residual {res:e}");
            assert!(res <= 1e-12, "size {size}: residual {res:e}");
            assert_eq!(q, q.transpose());
            assert!(q.clone().cholesky().is_some(), "Q ≻ 0 for Hurwitz A, P ≻ 0");
        }
    }
}

#[test]
fn decoupled_blocks_match_the_2x2_solver_and_the_dense_solver() {
    let kp = [625.0, 100.0, 4.0];
    let kd = [50.0, 20.0, 4.0];
    let (pq, pv) = ([625.0, 2.0, 0.3], [1.0, 5.0, 0.7]);
    let blocks = solve_lyapunov_decoupled(&kp, &kd, &pq, &pv).unwrap();
    for i in 0..3 {
        let a = Matrix2::new(0.0, 1.0, -kp[i], -kd[i]);
        let q = solve_lyapunov_2x2(&a, &Matrix2::new(pq[i], 0.0, 0.0, pv[i])).unwrap();
        assert_eq!(q, blocks[i]);
    }
    let p = assemble_blocks(&(0..3).map(|i| Matrix2::new(pq[i], 0.0, 0.0, pv[i])).collect::<Vec<_>>());
    let dense = solve_lyapunov(&error_dynamics(&kp, &kd), &p).unwrap();
    let q = assemble_blocks(&blocks);
    eprintln!("dense vs decoupled {:e}", (&dense - &q).norm() / q.norm());
    // 1e-11 relative: both are backward stable, the dense one through a 36 × 36 LU (exact agreement seen)
    assert!((&dense - &q).norm() <= 1e-11 * q.norm(), "{:e}", (&dense - &q).norm() / q.norm());
    // non-Hurwitz and indefinite inputs are errors, not garbage
    assert!(solve_lyapunov_decoupled(&[-1.0], &[1.0], &[1.0], &[1.0]).is_err());
    assert!(
        solve_lyapunov(&error_dynamics(&[1.0], &[0.0]), &DMatrix::identity(2, 2)).is_err(),
        "K_D = 0 is not Hurwitz"
    );
    assert!(
        solve_lyapunov(&error_dynamics(&[1.0], &[1.0]), &(-DMatrix::<f64>::identity(2, 2))).is_err(),
        "P must be ≻ 0"
    );
}

/// Steady tracking error (max over the last second) and torque total variation `Σ_k ‖τ_{k+1} − τ_k‖₁`
/// of a run with boundary layer `epsilon`.
fn sweep_point(model: &Model, ctrl_model: &Model, epsilon: Option<f64>, rate: f64) -> (f64, f64, f64) {
    let n = model.nv();
    let reference = sine(model, 0.2, 0.5);
    let plant = Plant::new(model, PlantConfig::default(), &q_start(model)).unwrap();
    let mut cfg = ControllerConfig::new(LawKind::SlidingMode, n, rate);
    if let Some(e) = epsilon {
        cfg.params.set("epsilon", &[e]).unwrap();
    }
    let ctrl = Controller::configure(ctrl_model, &cfg).unwrap();
    let eps = ctrl.params().resolved().find(|(s, _)| s.key == "epsilon").and_then(|(_, v)| v).unwrap()[0];
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    let ticks = (4.0 * rate) as u64;
    let (mut steady, mut tv) = (0.0f64, 0.0);
    let mut last: Option<Vec<f64>> = None;
    cl.run(ticks, |r| {
        if r.t >= 3.0 {
            steady = steady.max(r.error);
        }
        if let Some(l) = &last {
            tv += r.tau.iter().zip(l).map(|(a, b)| (a - b).abs()).sum::<f64>();
        }
        last = Some(r.tau.clone());
    })
    .unwrap();
    (eps, steady, tv)
}

/// The ultimate bound shrinks with `ε` (the layer is a high-gain feedback `ρ z/ε`), until the sampled loop
/// cannot follow that gain: beyond `T ρ₀ Q₂₂ / ε ≈ 2` the switch toggles every tick, the error sits on a
/// floor set by the sample time and the torque chatters.
#[test]
fn boundary_layer_trades_error_against_chattering() {
    let model = panda();
    let ctrl_model = wrong_model(&model, 0.2);
    // ε relative to the default (T ρ₀ Q₂₂ / ε = 0.25): ≥ 0.2 keeps the sampled gain ≤ 1.25, ≤ 0.1 makes it ≥ 2.5
    let smooth = [1e2, 1e1, 3.0, 1.0, 0.6, 0.4, 0.3, 0.2];
    let chattering = [1e-1, 1e-2, 1e-3];
    let mut floors = Vec::new();
    for rate in [1000.0, 2000.0] {
        let (eps0, _, _) = sweep_point(&model, &ctrl_model, None, rate);
        let run = |fs: &[f64]| -> Vec<(f64, f64, f64)> {
            fs.iter().map(|f| sweep_point(&model, &ctrl_model, Some(eps0 * f), rate)).collect()
        };
        let (a, b) = (run(&smooth), run(&chattering));
        for (e, err, tv) in a.iter().chain(&b) {
            eprintln!("{rate} Hz, epsilon {e:.2e}: steady error {err:.3e} rad, torque total variation {tv:.1} N·m");
        }
        let tv_smooth = a[0].2;
        for w in a.windows(2) {
            // strictly smaller steady error for every smaller ε while the layer is smooth
            assert!(w[1].1 < w[0].1, "{rate} Hz: error must shrink with ε: {:?} → {:?}", w[0], w[1]);
        }
        // two decades of ε inside the smooth range buy at least 10× (≈ 30× seen)
        assert!(a[a.len() - 1].1 < 0.1 * a[0].1, "{rate} Hz: {a:?}");
        for p in &a {
            // no chattering: the torque's variation is the trajectory's own (within 2 %; ≤ 1.7 % seen)
            assert!(p.2 <= 1.02 * tv_smooth, "{rate} Hz: chattering at ε = {:e}: {p:?}", p.0);
        }
        let floor = b.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        for p in &b {
            // discrete chattering: ≥ 100× the smooth variation (≈ 200–1000× seen) …
            assert!(p.2 >= 100.0 * tv_smooth, "{rate} Hz: expected chattering at ε = {:e}: {p:?}", p.0);
            // … and the error stops shrinking: two more decades of ε buy less than 2×
            assert!(p.1 >= 0.5 * b[0].1, "{rate} Hz: below the floor? {p:?} vs {:?}", b[0]);
        }
        floors.push(floor);
    }
    // the floor is set by the sample time: ∝ T (halving T halves it; 0.496 seen)
    let ratio = floors[1] / floors[0];
    assert!((0.35..=0.65).contains(&ratio), "floor at 2 kHz / floor at 1 kHz = {ratio}");
}

#[test]
fn output_and_commit_do_not_allocate() {
    let model = panda();
    let mut ctrl = Controller::configure(
        &wrong_model(&model, 0.2),
        &ControllerConfig::new(LawKind::SlidingMode, model.nv(), 1000.0),
    )
    .unwrap();
    let xs: Vec<[Vec<f64>; 5]> = (0..200).map(|k| inputs(&model, k)).collect();
    ctrl.activate(&input(&xs[0])).unwrap();
    let count = allocations(|| {
        for x in &xs {
            ctrl.output(&input(x)).unwrap();
            ctrl.commit(&input(x)).unwrap();
            ctrl.step(&input(x)).unwrap();
        }
    });
    assert_eq!(count, 0, "sliding-mode output/commit/step allocated");
}

#[test]
fn state_round_trip_continues_bit_for_bit() {
    let model = panda();
    let cfg = ControllerConfig::new(LawKind::SlidingMode, model.nv(), 1000.0);
    let mut a = Controller::configure(&model, &cfg).unwrap();
    let xs: Vec<[Vec<f64>; 5]> = (0..100).map(|k| inputs(&model, k)).collect();
    a.activate(&input(&xs[0])).unwrap();
    for x in &xs[..50] {
        a.step(&input(x)).unwrap();
    }
    let bytes = bincode::serde::encode_to_vec(a.state(), bincode::config::standard()).unwrap();
    let (state, _): (rmc_core::control::ControllerState, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    assert_eq!(&state, a.state());
    let mut b = Controller::configure(&model, &cfg).unwrap();
    b.restore(state).unwrap();
    for x in &xs[50..] {
        let ta = a.step(&input(x)).unwrap().tau.clone();
        let tb = b.step(&input(x)).unwrap().tau.clone();
        assert!(ta.iter().zip(tb.iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "{ta} vs {tb}");
    }
    assert_eq!(a.state(), b.state());
}
