//! Random arms built in code for property tests.
#![allow(dead_code)]

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use proptest::prelude::*;
use rmc_core::*;

/// Parameters of one random joint + body.
#[derive(Clone, Debug)]
pub struct JointSpec {
    pub prismatic: bool,
    pub axis: [f64; 3],
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    pub mass: f64,
    pub com: [f64; 3],
    pub moments: [f64; 3],
    pub inertia_rpy: [f64; 3],
}

fn arr3(lo: f64, hi: f64) -> impl Strategy<Value = [f64; 3]> {
    [lo..hi, lo..hi, lo..hi]
}

pub fn joint_spec() -> impl Strategy<Value = JointSpec> {
    (
        prop::bool::weighted(0.2),
        arr3(-1.0, 1.0).prop_filter("axis non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.05),
        arr3(-0.4, 0.4),
        arr3(-3.0, 3.0),
        0.2f64..5.0,
        arr3(-0.2, 0.2),
        // principal moments satisfying the triangle inequality: a = y + z, b = x + z, c = x + y
        arr3(0.005, 0.1),
        arr3(-3.0, 3.0),
    )
        .prop_map(|(prismatic, axis, xyz, rpy, mass, com, xyz_m, inertia_rpy)| JointSpec {
            prismatic,
            axis,
            xyz,
            rpy,
            mass,
            com,
            moments: [xyz_m[1] + xyz_m[2], xyz_m[0] + xyz_m[2], xyz_m[0] + xyz_m[1]],
            inertia_rpy,
        })
}

pub fn build_arm(specs: &[JointSpec]) -> Model {
    let mut b = ModelBuilder::new("random");
    for (i, s) in specs.iter().enumerate() {
        let r = Rotation3::from_euler_angles(s.inertia_rpy[0], s.inertia_rpy[1], s.inertia_rpy[2]);
        let i_c = r.matrix() * Matrix3::from_diagonal(&Vector3::from(s.moments)) * r.matrix().transpose();
        let body = Inertia::from_com(s.mass, Vector3::from(s.com), i_c);
        let kind = if s.prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        b = b.joint(&format!("j{i}"), kind, Vector3::from(s.axis), Se3::from_xyz_rpy(s.xyz, s.rpy), body).unwrap();
    }
    b = b.frame("tcp", Se3::from_xyz_rpy([0.05, -0.1, 0.2], [0.1, 0.2, 0.3]));
    b.build().unwrap()
}

/// A random arm with 1..=7 joints and a state (q, v, a) of matching size.
pub fn arm_and_state() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    prop::collection::vec(joint_spec(), 1..=7).prop_flat_map(|specs| {
        let n = specs.len();
        let model = build_arm(&specs);
        (
            Just(model),
            prop::collection::vec(-2.0f64..2.0, n),
            prop::collection::vec(-2.0f64..2.0, n),
            prop::collection::vec(-2.0f64..2.0, n),
        )
    })
}

pub fn max_abs(m: impl IntoIterator<Item = f64>) -> f64 {
    m.into_iter().fold(0.0, |a: f64, b| a.max(b.abs()))
}

pub fn unit(v: [f64; 3]) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::from(v))
}
