//! No algorithm allocates: a counting global allocator sees zero allocations in the hot paths.

use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::*;

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

#[test]
fn hot_paths_do_not_allocate() {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    let model = Model::from_urdf_str(robots::PANDA_URDF, &opts).unwrap();
    let mut ws = Workspace::new(&model);
    let n = model.nv();
    let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.3).collect();
    let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
    let a: Vec<f64> = (0..n).map(|i| 0.2 * i as f64).collect();
    let tcp = model.frame_index("panda_hand_tcp").unwrap();
    let mut plant = Plant::new(
        &model,
        PlantConfig { counts_per_rad: Some(1e5), position_noise: 1e-4, substeps: 4, ..Default::default() },
        &q,
    )
    .unwrap();
    // the URDF's damping plus Coulomb and Stribeck friction: the implicit friction step with Gauss–Seidel
    let mut edit = model.edit();
    for i in 0..n {
        *edit.friction_mut(i) = Friction {
            viscous: 1.0,
            coulomb: 0.5,
            stribeck: (i % 2 == 0).then_some(Stribeck { static_torque: 0.8, velocity: 0.05 }),
            sign: SignModel::Exact,
        };
    }
    let rough = edit.finish().unwrap();
    let mut rough_rk4 = Plant::new(&rough, PlantConfig { substeps: 2, ..Default::default() }, &q).unwrap();
    let mut rough_euler = Plant::new(
        &rough,
        PlantConfig { integrator: rmc_core::plant::Integrator::SemiImplicitEuler, ..Default::default() },
        &q,
    )
    .unwrap();
    let (mut mq, mut mv) = (vec![0.0; n], vec![0.0; n]);
    let checks: Vec<(&str, usize)> = vec![
        ("rnea", allocations(|| rnea(&model, &mut ws, &q, &v, &a).map(|_| ()))),
        ("nle", allocations(|| nle(&model, &mut ws, &q, &v).map(|_| ()))),
        ("gravity", allocations(|| gravity(&model, &mut ws, &q).map(|_| ()))),
        ("crba", allocations(|| crba(&model, &mut ws, &q).map(|_| ()))),
        ("coriolis", allocations(|| coriolis(&model, &mut ws, &q, &v).map(|_| ()))),
        (
            "regressor",
            allocations(|| regressor(&model, &mut ws, &q, &v, &v, &a, FrictionColumns::ViscousCoulomb).map(|_| ())),
        ),
        ("aba", allocations(|| aba(&model, &mut ws, &q, &v, &a).map(|_| ()))),
        ("forward_dynamics", allocations(|| forward_dynamics(&model, &mut ws, &q, &v, &a).map(|_| ()))),
        ("forward_kinematics", allocations(|| forward_kinematics(&model, &mut ws, &q))),
        ("frame_jacobian", allocations(|| frame_jacobian(&model, &mut ws, &q, tcp).map(|_| ()))),
        ("frame_jacobian_dot_qd", allocations(|| frame_jacobian_dot_qd(&model, &mut ws, &q, &v, tcp).map(|_| ()))),
        ("friction_torque", allocations(|| friction_torque(&model, &mut ws, &v).map(|_| ()))),
        ("kinetic_energy", allocations(|| kinetic_energy(&model, &mut ws, &q, &v))),
        ("potential_energy", allocations(|| potential_energy(&model, &mut ws, &q))),
        ("plant.step", allocations(|| plant.step(&a, 1e-3))),
        ("plant.measure_into", allocations(|| plant.measure_into(&mut mq, &mut mv))),
        ("plant.step (friction, rk4)", allocations(|| rough_rk4.step(&a, 1e-3))),
        ("plant.step (friction, euler)", allocations(|| rough_euler.step(&a, 1e-3))),
    ];
    // every call above must also have succeeded
    assert!(rnea(&model, &mut ws, &q, &v, &a).is_ok() && plant.step(&a, 1e-3).is_ok());
    assert!(rough_rk4.step(&a, 1e-3).is_ok() && rough_euler.step(&a, 1e-3).is_ok());
    let allocating: Vec<_> = checks.iter().filter(|(_, c)| *c > 0).collect();
    assert!(allocating.is_empty(), "allocating hot paths: {allocating:?}");
    // the counter works
    assert!(allocations(|| vec![1u8; 16]) >= 1);
}

#[test]
fn the_counter_counts() {
    // the proofs above would pass vacuously if the allocator were not installed
    assert_eq!(allocations(|| vec![1u8; 16]), 1);
    assert_eq!(allocations(|| ()), 0);
}
