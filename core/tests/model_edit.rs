//! Checked modified copies (`Model::edit` → `ModelEdit::finish`): the copy passes exactly the checks a
//! loaded model passes, the original never changes, and loading with a robot file equals editing a model
//! loaded without one.

use proptest::prelude::*;
use rmc_core::*;

fn panda() -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    Model::from_urdf_str(robots::PANDA_URDF, &opts).unwrap()
}

/// One prismatic joint carrying a rotational inertia but no mass: `M(q) = [0]`, so only an armature makes
/// it a valid model.
const MASSLESS_SLIDER: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="0"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j1" type="prismatic"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>"#;

fn load_with(text: &str, robot_toml: &str) -> Result<Model> {
    let rf = RobotFile::from_toml(robot_toml)?;
    Model::from_urdf_str(text, &LoadOptions { robot_file: Some(rf), ..LoadOptions::default() })
}

fn invalid_name(e: Error) -> String {
    match e {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("not InvalidParameter: {other}"),
    }
}

#[test]
fn armature_rescues_a_massless_joint_in_an_edit_as_in_the_loader() {
    assert!(matches!(
        Model::from_urdf_str(MASSLESS_SLIDER, &LoadOptions::default()),
        Err(Error::SingularMassMatrix { ref joint }) if joint == "j1"
    ));
    // the loader with armature from the robot file and an edit of the same model agree
    let loaded = load_with(MASSLESS_SLIDER, "[joints.j1]\narmature = 0.5\n").unwrap();
    let mut edit = loaded.edit();
    edit.drive_mut(0).armature = 0.25;
    let halved = edit.finish().unwrap();
    assert_eq!(halved.joint(0).drive().armature, 0.25);
    assert_eq!(loaded.joint(0).drive().armature, 0.5, "the original is not changed");
    // removing the armature that made M + diag(armature) positive definite is refused, naming the joint
    let mut edit = loaded.edit();
    edit.drive_mut(0).armature = 0.0;
    let e = edit.finish().unwrap_err();
    assert!(matches!(e, Error::SingularMassMatrix { ref joint } if joint == "j1"), "{e}");
}

#[test]
fn an_edit_refuses_what_the_robot_file_refuses_with_the_same_name() {
    let planar = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    type Change = fn(&mut ModelEdit);
    let cases: [(&str, Change); 8] = [
        ("[joints.joint1]\ngear_ratio = 0.0\n", |e| e.drive_mut(0).gear_ratio = 0.0),
        ("[joints.joint1]\narmature = -1.0\n", |e| e.drive_mut(0).armature = -1.0),
        ("[joints.joint2]\nviscous = -0.1\n", |e| e.friction_mut(1).viscous = -0.1),
        ("[joints.joint2]\ncoulomb = inf\n", |e| e.friction_mut(1).coulomb = f64::INFINITY),
        ("[joints.joint1]\nbacklash = 0.01\n", |e| e.drive_mut(0).backlash = 0.01),
        ("[joints.joint1]\njoint_damping = 1.0\n", |e| e.drive_mut(0).joint_damping = 1.0),
        ("[joints.joint2]\njoint_stiffness = 100.0\n", |e| e.drive_mut(1).joint_stiffness = Some(100.0)),
        ("[joints.joint1]\nsign = \"smooth\"\nsmooth_velocity = 0.0\n", |e| {
            e.friction_mut(0).sign = SignModel::Smooth { velocity: 0.0 }
        }),
    ];
    for (toml, change) in cases {
        let from_file = invalid_name(load_with(robots::PLANAR2_URDF, toml).unwrap_err());
        let mut edit = planar.edit();
        change(&mut edit);
        assert_eq!(invalid_name(edit.finish().unwrap_err()), from_file, "{toml}");
    }
}

#[test]
fn an_edit_refuses_bad_limits_and_gravity() {
    let planar = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let mut edit = planar.edit();
    edit.set_gravity(nalgebra::Vector3::new(0.0, f64::NAN, -9.81));
    assert_eq!(invalid_name(edit.finish().unwrap_err()), "gravity", "as the loader names it");
    let mut edit = planar.edit();
    let limits = edit.limits_mut(1);
    limits.lower = 1.0;
    limits.upper = 1.0;
    assert_eq!(invalid_name(edit.finish().unwrap_err()), "joints.joint2.limits.upper");
    let mut edit = planar.edit();
    edit.limits_mut(0).effort = 0.0;
    assert_eq!(invalid_name(edit.finish().unwrap_err()), "joints.joint1.limits.effort");
    // "none" is ±∞, as the loader gives it for a continuous joint
    let mut edit = planar.edit();
    *edit.limits_mut(0) =
        JointLimits { lower: f64::NEG_INFINITY, upper: f64::INFINITY, velocity: f64::INFINITY, effort: f64::INFINITY };
    assert!(edit.finish().is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Loading the Panda with a robot file equals loading it without one and editing in the same drive
    /// and friction (exactly: the same values are stored, nothing else differs), and the copy's
    /// `M(q) + diag(armature)` is what the algorithms see: `kinetic_energy = ½ q̇ᵀ (M + diag(armature)) q̇`
    /// (tolerance 1e-12 relative: two summation orders of the same products).
    #[test]
    fn loading_with_a_robot_file_equals_editing(
        joint in 0usize..7,
        gear_ratio in 1.0f64..200.0,
        rotor_inertia in 0.0f64..1e-4,
        viscous in 0.0f64..2.0,
        coulomb in 0.0f64..2.0,
        qd in proptest::collection::vec(-2.0f64..2.0, 7),
    ) {
        let name = format!("panda_joint{}", joint + 1);
        let toml = format!(
            "[joints.{name}]\ngear_ratio = {gear_ratio:?}\nrotor_inertia = {rotor_inertia:?}\nviscous = {viscous:?}\ncoulomb = {coulomb:?}\n"
        );
        let rf = RobotFile::from_toml(&toml).unwrap();
        let opts = LoadOptions { robot_file: Some(rf), ..LoadOptions::default() }
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0);
        let loaded = Model::from_urdf_str(robots::PANDA_URDF, &opts).unwrap();

        let base = panda();
        let mut edit = base.edit();
        *edit.drive_mut(joint) = Drive {
            gear_ratio,
            rotor_inertia,
            armature: gear_ratio * gear_ratio * rotor_inertia,
            ..Drive::default()
        };
        let friction = edit.friction_mut(joint);
        friction.viscous = viscous;
        friction.coulomb = coulomb;
        let edited = edit.finish().unwrap();
        prop_assert_eq!(&edited, &loaded);
        prop_assert_eq!(&base, &panda(), "the original is not changed");

        let q = [0.3, -0.5, 0.2, -1.8, 0.4, 1.2, -0.3];
        let mut ws = Workspace::new(&edited);
        let m = crba(&edited, &mut ws, &q).unwrap().clone();
        let v = nalgebra::DVector::from_column_slice(&qd);
        let arm = nalgebra::DVector::from_iterator(7, edited.joints().iter().map(|j| j.drive().armature));
        let expected = 0.5 * (v.dot(&(&m * &v)) + v.component_mul(&v).dot(&arm));
        let t = kinetic_energy(&edited, &mut ws, &q, &qd).unwrap();
        prop_assert!((t - expected).abs() <= 1e-12 * expected.abs().max(1e-12), "{t} vs {expected}");
    }

    /// Any non-negative armature keeps a valid model valid (adding a positive semi-definite diagonal to a
    /// positive definite M), and any negative value of a field the robot file wants ≥ 0 is refused by name.
    #[test]
    fn armature_and_friction_ranges(joint in 0usize..7, value in 0.0f64..10.0, negative in -10.0f64..-1e-9) {
        let base = panda();
        let mut edit = base.edit();
        edit.drive_mut(joint).armature = value;
        edit.friction_mut(joint).coulomb = value;
        let ok = edit.finish().unwrap();
        prop_assert_eq!(ok.joint(joint).drive().armature, value);
        let name = format!("panda_joint{}", joint + 1);
        for (key, change) in [
            ("armature", (|e: &mut ModelEdit, j, v| e.drive_mut(j).armature = v) as fn(&mut ModelEdit, usize, f64)),
            ("rotor_inertia", |e, j, v| e.drive_mut(j).rotor_inertia = v),
            ("viscous", |e, j, v| e.friction_mut(j).viscous = v),
            ("coulomb", |e, j, v| e.friction_mut(j).coulomb = v),
        ] {
            let mut edit = base.edit();
            change(&mut edit, joint, negative);
            prop_assert_eq!(invalid_name(edit.finish().unwrap_err()), format!("joints.{name}.{key}"));
        }
    }
}
