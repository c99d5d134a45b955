//! URDF loading: merging, locking, base/tip selection, drive data, and clear errors for bad input.

use approx::assert_relative_eq;
use rmc_core::*;

fn panda_opts() -> LoadOptions {
    LoadOptions::default()
        .lock("panda_finger_joint1", 0.0)
        .lock("panda_finger_joint2", 0.0)
}

fn err(text: &str, opts: &LoadOptions) -> Error {
    Model::from_urdf_str(text, opts).expect_err("must fail")
}

const ONE_LINK: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="MASS"/>
    <inertia ixx="IXX" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j1" type="TYPE"><parent link="base"/><child link="l1"/><axis xyz="AXIS"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>"#;

fn one_link(mass: &str, ixx: &str, kind: &str, axis: &str) -> String {
    ONE_LINK
        .replace("MASS", mass)
        .replace("IXX", ixx)
        .replace("TYPE", kind)
        .replace("AXIS", axis)
}

#[test]
fn panda_merges_hand_and_fingers_into_the_last_body() {
    let m = Model::from_urdf_str(robots::PANDA_URDF, &panda_opts()).unwrap();
    assert_eq!(m.nv(), 7);
    assert_eq!(m.tip_link, "panda_link7");
    let last = &m.body_links[6];
    for l in [
        "panda_link7",
        "panda_link8",
        "panda_hand",
        "panda_hand_tcp",
        "panda_leftfinger",
        "panda_rightfinger",
    ] {
        assert!(
            last.contains(&l.to_string()),
            "{l} merged into body 7: {last:?}"
        );
    }
    assert!(m.frame_index("panda_hand_tcp").is_ok());
    assert!(m.frame_index("panda_joint4").is_ok());
    // total mass: links 1..7 + hand + fingers
    assert!(
        m.total_mass() > 15.0 && m.total_mass() < 25.0,
        "{}",
        m.total_mass()
    );
}

#[test]
fn unlocked_fingers_are_an_error_naming_the_joint() {
    match err(robots::PANDA_URDF, &LoadOptions::default()) {
        Error::OffChainJoint { joint, .. } => assert!(joint.starts_with("panda_finger_joint")),
        e => panic!("unexpected {e}"),
    }
    // one finger locked: the chain then ends in the other finger, a mimic joint, which must be locked too
    let e = err(
        robots::PANDA_URDF,
        &LoadOptions::default().lock("panda_finger_joint1", 0.0),
    );
    assert!(
        matches!(e, Error::MimicJoint { ref joint } if joint == "panda_finger_joint2"),
        "{e}"
    );
    // tip at the hand with only one finger locked: the other finger is off the chain
    let e = err(
        robots::PANDA_URDF,
        &LoadOptions {
            tip: Some("panda_hand".into()),
            ..LoadOptions::default().lock("panda_finger_joint1", 0.0)
        },
    );
    assert!(
        matches!(e, Error::OffChainJoint { ref joint, .. } if joint == "panda_finger_joint2"),
        "{e}"
    );
}

#[test]
fn locking_at_a_value_moves_the_merged_mass() {
    let open = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default()
            .lock("panda_finger_joint1", 0.04)
            .lock("panda_finger_joint2", 0.04),
    )
    .unwrap();
    let closed = Model::from_urdf_str(robots::PANDA_URDF, &panda_opts()).unwrap();
    assert_relative_eq!(open.total_mass(), closed.total_mass(), epsilon = 1e-12);
    assert!((open.bodies[6].i_o - closed.bodies[6].i_o).norm() > 1e-6);
    let e = err(
        robots::PANDA_URDF,
        &LoadOptions::default()
            .lock("panda_finger_joint1", 0.5)
            .lock("panda_finger_joint2", 0.0),
    );
    assert!(
        matches!(e, Error::BadLock { ref joint, .. } if joint == "panda_finger_joint1"),
        "{e}"
    );
    let e = err(robots::PANDA_URDF, &panda_opts().lock("no_such_joint", 0.0));
    assert!(
        matches!(e, Error::UnknownJoint { ref joint, .. } if joint == "no_such_joint"),
        "{e}"
    );
    let e = err(robots::PANDA_URDF, &panda_opts().lock("panda_joint8", 0.0));
    assert!(
        matches!(e, Error::BadLock { ref joint, .. } if joint == "panda_joint8"),
        "{e}"
    );
}

#[test]
fn base_and_tip_select_a_sub_chain() {
    // UR5 from base_link to wrist_1_link with the wrist locked
    let opts = LoadOptions {
        base: Some("base_link".into()),
        tip: Some("wrist_1_link".into()),
        ..LoadOptions::default()
            .lock("wrist_2_joint", 0.3)
            .lock("wrist_3_joint", -0.2)
    };
    let m = Model::from_urdf_str(robots::UR5_URDF, &opts).unwrap();
    assert_eq!(
        m.joint_names(),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint"
        ]
    );
    // without locks the wrist joints are off the chain
    let opts = LoadOptions {
        tip: Some("wrist_1_link".into()),
        ..LoadOptions::default()
    };
    assert!(
        matches!(err(robots::UR5_URDF, &opts), Error::OffChainJoint { ref joint, .. } if joint == "wrist_2_joint")
    );
    let opts = LoadOptions {
        base: Some("wrist_1_link".into()),
        tip: Some("base_link".into()),
        ..LoadOptions::default()
    };
    assert!(matches!(
        err(robots::UR5_URDF, &opts),
        Error::TipNotBelowBase { .. }
    ));
    let opts = LoadOptions {
        base: Some("nowhere".into()),
        ..LoadOptions::default()
    };
    assert!(
        matches!(err(robots::UR5_URDF, &opts), Error::UnknownLink { ref link } if link == "nowhere")
    );
    // the same dynamics from `world` and from `base_link` (world_joint is the identity in this URDF)
    let a = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap();
    let b = Model::from_urdf_str(
        robots::UR5_URDF,
        &LoadOptions {
            base: Some("base_link".into()),
            ..LoadOptions::default()
        },
    )
    .unwrap();
    let q = [0.1, -0.5, 0.7, 0.2, -0.3, 0.4];
    let (mut wa, mut wb) = (Workspace::new(&a), Workspace::new(&b));
    assert_relative_eq!(
        gravity(&a, &mut wa, &q).unwrap(),
        gravity(&b, &mut wb, &q).unwrap(),
        epsilon = 1e-12
    );
}

#[test]
fn joint_types_and_axes() {
    let m = Model::from_urdf_str(
        &one_link("2", "0.1", "prismatic", "0 0 2"),
        &LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(m.joints[0].kind, JointKind::Prismatic);
    assert_relative_eq!(m.joints[0].axis, nalgebra::Vector3::z(), epsilon = 1e-15);
    let mut ws = Workspace::new(&m);
    // holding 2 kg against gravity along +z: 19.62 N
    assert_relative_eq!(
        gravity(&m, &mut ws, &[0.0]).unwrap()[0],
        2.0 * 9.81,
        epsilon = 1e-12
    );
    let m = Model::from_urdf_str(
        &one_link("2", "0.1", "continuous", "1 1 0"),
        &LoadOptions::default(),
    )
    .unwrap();
    assert!(m.joints[0].continuous && m.joints[0].limits.lower.is_infinite());
    assert!(matches!(
        err(
            &one_link("2", "0.1", "revolute", "0 0 0"),
            &LoadOptions::default()
        ),
        Error::ZeroAxis { .. }
    ));
    assert!(matches!(
        err(
            &one_link("2", "0.1", "floating", "0 0 1"),
            &LoadOptions::default()
        ),
        Error::UnsupportedJointType { .. } | Error::NoMovableJoint { .. }
    ));
}

#[test]
fn bad_inertials_are_named() {
    let e = err(
        &one_link("-1", "0.1", "revolute", "0 0 1"),
        &LoadOptions::default(),
    );
    assert!(
        matches!(e, Error::NonPositiveMass { ref link, mass } if link == "l1" && mass == -1.0),
        "{e}"
    );
    let e = err(
        &one_link("0", "0.1", "revolute", "0 0 1"),
        &LoadOptions::default(),
    );
    assert!(
        matches!(e, Error::NonPositiveMass { ref link, .. } if link == "l1"),
        "{e}"
    );
    // 0.5 > 0.1 + 0.1 violates the triangle inequality
    let e = err(
        &one_link("1", "0.5", "revolute", "0 0 1"),
        &LoadOptions::default(),
    );
    assert!(
        matches!(e, Error::InvalidInertia { ref link, ref reason } if link == "l1" && reason.contains("triangle")),
        "{e}"
    );
    let e = err(
        &one_link("1", "-0.1", "revolute", "0 0 1"),
        &LoadOptions::default(),
    );
    assert!(matches!(e, Error::InvalidInertia { .. }), "{e}");
    let e = err(
        &one_link("1", "nan", "revolute", "0 0 1"),
        &LoadOptions::default(),
    );
    assert!(
        matches!(e, Error::InvalidInertia { .. } | Error::Urdf { .. }),
        "{e}"
    );
    // no inertial at the end of the chain
    let no_inertial = r#"<robot name="r"><link name="base"/><link name="l1"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    assert!(
        matches!(err(no_inertial, &LoadOptions::default()), Error::MissingInertial { ref link } if link == "l1")
    );
}

#[test]
fn malformed_urdf_is_a_clear_error() {
    assert!(matches!(
        err("<robot name='x'><link name='a'>", &LoadOptions::default()),
        Error::Urdf { .. }
    ));
    assert!(matches!(
        err("not xml at all", &LoadOptions::default()),
        Error::Urdf { .. }
    ));
    let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
    assert!(matches!(
        err(two_roots, &LoadOptions::default()),
        Error::Structure { .. }
    ));
    let dangling = r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>"#;
    assert!(
        matches!(err(dangling, &LoadOptions::default()), Error::UnknownLink { ref link } if link == "zz")
    );
    let dup = r#"<robot name="r"><link name="a"/><link name="a"/></robot>"#;
    assert!(matches!(
        err(dup, &LoadOptions::default()),
        Error::DuplicateName { kind: "link", .. }
    ));
    let e = Model::from_urdf_file(
        std::path::Path::new("/no/such/file.urdf"),
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, Error::Io { .. }));
}

#[test]
fn robot_file_sets_drive_data_and_rejects_unknown_keys() {
    let rf = RobotFile::from_toml(
        r#"
        [joints.panda_joint1]
        gear_ratio = 100.0
        rotor_inertia = 1.0e-5
        viscous = 0.5
        coulomb = 0.8
        sign = "smooth"
        smooth_velocity = 0.01
        [joints.panda_joint7]
        armature = 0.02
        stribeck_torque = 1.0
        stribeck_velocity = 0.05
    "#,
    )
    .unwrap();
    let m = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions {
            robot_file: Some(rf),
            ..panda_opts()
        },
    )
    .unwrap();
    assert_relative_eq!(
        m.joints[0].drive.armature,
        100.0 * 100.0 * 1.0e-5,
        epsilon = 1e-15
    );
    assert_eq!(m.joints[0].friction.viscous, 0.5);
    assert_eq!(
        m.joints[0].friction.sign,
        SignModel::Smooth { velocity: 0.01 }
    );
    assert_eq!(m.joints[6].drive.armature, 0.02);
    assert!(m.joints[6].friction.stribeck.is_some());
    // defaults from the URDF: damping is viscous friction
    assert_eq!(m.joints[3].friction.viscous, 0.003);
    let e = RobotFile::from_toml("[joints.panda_joint1]\ngear_ratoi = 3.0\n").unwrap_err();
    assert!(
        matches!(e, Error::RobotFile { ref message } if message.contains("gear_ratoi")),
        "{e}"
    );
    let e = RobotFile::from_toml("[joint.panda_joint1]\n").unwrap_err();
    assert!(matches!(e, Error::RobotFile { .. }));
    let rf = RobotFile::from_toml("[joints.panda_joint9]\ngear_ratio = 3.0\n").unwrap();
    let e = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions {
            robot_file: Some(rf),
            ..panda_opts()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::UnknownJoint { ref joint, .. } if joint == "panda_joint9"),
        "{e}"
    );
    let rf = RobotFile::from_toml("[joints.panda_joint1]\ngear_ratio = -3.0\n").unwrap();
    let e = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions {
            robot_file: Some(rf),
            ..panda_opts()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { ref name, .. } if name == "joints.panda_joint1.gear_ratio"),
        "{e}"
    );
}

#[test]
fn bad_algorithm_inputs_are_errors_not_panics() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let mut ws = Workspace::new(&m);
    assert!(matches!(
        rnea(&m, &mut ws, &[0.0], &[0.0, 0.0], &[0.0, 0.0]),
        Err(Error::SizeMismatch {
            what: "q",
            expected: 2,
            actual: 1
        })
    ));
    let other = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap();
    assert!(matches!(
        crba(&other, &mut ws, &[0.0; 6]),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(matches!(
        frame_jacobian(&m, &mut ws, &[0.0; 2], 99),
        Err(Error::UnknownFrame { .. })
    ));
}
