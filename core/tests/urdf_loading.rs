//! URDF loading: merging, locking, base/tip selection, drive data, and clear errors for bad input.

use approx::assert_relative_eq;
use rmc_core::*;

fn panda_opts() -> LoadOptions {
    LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0)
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
    ONE_LINK.replace("MASS", mass).replace("IXX", ixx).replace("TYPE", kind).replace("AXIS", axis)
}

#[test]
fn panda_merges_hand_and_fingers_into_the_last_body() {
    let m = Model::from_urdf_str(robots::PANDA_URDF, &panda_opts()).unwrap();
    assert_eq!(m.nv(), 7);
    assert_eq!(m.tip_link(), "panda_link7");
    let last = &m.body_links()[6];
    for l in ["panda_link7", "panda_link8", "panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"] {
        assert!(last.contains(&l.to_string()), "{l} merged into body 7: {last:?}");
    }
    assert!(m.frame_index("panda_hand_tcp").is_ok());
    assert!(m.frame_index("panda_joint4").is_ok());
    // total mass: links 1..7 + hand + fingers
    assert!(m.total_mass() > 15.0 && m.total_mass() < 25.0, "{}", m.total_mass());
}

#[test]
fn unlocked_fingers_are_an_error_naming_the_joint() {
    match err(robots::PANDA_URDF, &LoadOptions::default()) {
        Error::OffChainJoint { joint, .. } => assert!(joint.starts_with("panda_finger_joint")),
        e => panic!("unexpected {e}"),
    }
    // one finger locked: the chain then ends in the other finger, a mimic joint, which must be locked too
    let e = err(robots::PANDA_URDF, &LoadOptions::default().lock("panda_finger_joint1", 0.0));
    assert!(matches!(e, Error::MimicJoint { ref joint } if joint == "panda_finger_joint2"), "{e}");
    // tip at the hand with only one finger locked: the other finger is off the chain
    let e = err(
        robots::PANDA_URDF,
        &LoadOptions { tip: Some("panda_hand".into()), ..LoadOptions::default().lock("panda_finger_joint1", 0.0) },
    );
    assert!(matches!(e, Error::OffChainJoint { ref joint, .. } if joint == "panda_finger_joint2"), "{e}");
}

#[test]
fn locking_at_a_value_moves_the_merged_mass() {
    let open = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default().lock("panda_finger_joint1", 0.04).lock("panda_finger_joint2", 0.04),
    )
    .unwrap();
    let closed = Model::from_urdf_str(robots::PANDA_URDF, &panda_opts()).unwrap();
    assert_relative_eq!(open.total_mass(), closed.total_mass(), epsilon = 1e-12);
    assert!((open.bodies()[6].i_o - closed.bodies()[6].i_o).norm() > 1e-6);
    let e = err(
        robots::PANDA_URDF,
        &LoadOptions::default().lock("panda_finger_joint1", 0.5).lock("panda_finger_joint2", 0.0),
    );
    assert!(matches!(e, Error::BadLock { ref joint, .. } if joint == "panda_finger_joint1"), "{e}");
    let e = err(robots::PANDA_URDF, &panda_opts().lock("no_such_joint", 0.0));
    assert!(matches!(e, Error::UnknownJoint { ref joint, .. } if joint == "no_such_joint"), "{e}");
    let e = err(robots::PANDA_URDF, &panda_opts().lock("panda_joint8", 0.0));
    assert!(matches!(e, Error::BadLock { ref joint, .. } if joint == "panda_joint8"), "{e}");
}

#[test]
fn base_and_tip_select_a_sub_chain() {
    // UR5 from base_link to wrist_1_link with the wrist locked
    let opts = LoadOptions {
        base: Some("base_link".into()),
        tip: Some("wrist_1_link".into()),
        ..LoadOptions::default().lock("wrist_2_joint", 0.3).lock("wrist_3_joint", -0.2)
    };
    let m = Model::from_urdf_str(robots::UR5_URDF, &opts).unwrap();
    assert_eq!(m.joint_names(), ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint"]);
    // without locks the wrist joints are off the chain
    let opts = LoadOptions { tip: Some("wrist_1_link".into()), ..LoadOptions::default() };
    assert!(matches!(err(robots::UR5_URDF, &opts), Error::OffChainJoint { ref joint, .. } if joint == "wrist_2_joint"));
    let opts =
        LoadOptions { base: Some("wrist_1_link".into()), tip: Some("base_link".into()), ..LoadOptions::default() };
    assert!(matches!(err(robots::UR5_URDF, &opts), Error::TipNotBelowBase { .. }));
    let opts = LoadOptions { base: Some("nowhere".into()), ..LoadOptions::default() };
    assert!(matches!(err(robots::UR5_URDF, &opts), Error::UnknownLink { ref link } if link == "nowhere"));
    // the same dynamics from `world` and from `base_link` (world_joint is the identity in this URDF)
    let a = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap();
    let b = Model::from_urdf_str(
        robots::UR5_URDF,
        &LoadOptions { base: Some("base_link".into()), ..LoadOptions::default() },
    )
    .unwrap();
    let q = [0.1, -0.5, 0.7, 0.2, -0.3, 0.4];
    let (mut wa, mut wb) = (Workspace::new(&a), Workspace::new(&b));
    assert_relative_eq!(gravity(&a, &mut wa, &q).unwrap(), gravity(&b, &mut wb, &q).unwrap(), epsilon = 1e-12);
}

#[test]
fn joint_types_and_axes() {
    let m = Model::from_urdf_str(&one_link("2", "0.1", "prismatic", "0 0 2"), &LoadOptions::default()).unwrap();
    assert_eq!(m.joints()[0].kind(), JointKind::Prismatic);
    assert_relative_eq!(*m.joints()[0].axis(), nalgebra::Vector3::z(), epsilon = 1e-15);
    let mut ws = Workspace::new(&m);
    // holding 2 kg against gravity along +z: 19.62 N
    assert_relative_eq!(gravity(&m, &mut ws, &[0.0]).unwrap()[0], 2.0 * 9.81, epsilon = 1e-12);
    let m = Model::from_urdf_str(&one_link("2", "0.1", "continuous", "1 1 0"), &LoadOptions::default()).unwrap();
    assert!(m.joints()[0].continuous() && m.joints()[0].limits().lower.is_infinite());
    assert!(matches!(err(&one_link("2", "0.1", "revolute", "0 0 0"), &LoadOptions::default()), Error::ZeroAxis { .. }));
    assert!(matches!(
        err(&one_link("2", "0.1", "floating", "0 0 1"), &LoadOptions::default()),
        Error::UnsupportedJointType { .. } | Error::NoMovableJoint { .. }
    ));
}

#[test]
fn bad_inertials_are_named() {
    let e = err(&one_link("-1", "0.1", "revolute", "0 0 1"), &LoadOptions::default());
    assert!(matches!(e, Error::NonPositiveMass { ref link, mass } if link == "l1" && mass == -1.0), "{e}");
    // a negative principal moment is refused with or without strict_inertia
    for strict_inertia in [false, true] {
        let e =
            err(&one_link("1", "-0.1", "revolute", "0 0 1"), &LoadOptions { strict_inertia, ..LoadOptions::default() });
        assert!(
            matches!(e, Error::InvalidInertia { ref link, ref reason } if link == "l1" && reason.contains("≥ 0")),
            "{e}"
        );
    }
    let e = err(&one_link("1", "nan", "revolute", "0 0 1"), &LoadOptions::default());
    assert!(matches!(e, Error::InvalidInertia { .. } | Error::Urdf { .. }), "{e}");
    // no inertial at the end of the chain
    let no_inertial = r#"<robot name="r"><link name="base"/><link name="l1"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    assert!(matches!(err(no_inertial, &LoadOptions::default()), Error::MissingInertial { ref link } if link == "l1"));
}

/// A pybullet/Gazebo-style arm: the world-fixed link `world_base` and the `plate` fixed to it carry
/// `BASE_MASS` / `PLATE_MASS` with inertias (`PLATE_IXX` may break the triangle inequality); two moving links.
const FIXED_BASE_ARM: &str = r#"<robot name="fixed_base">
  <link name="world_base"><inertial><origin xyz="-0.1 0 0.07"/><mass value="BASE_MASS"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="BASE_IZZ"/></inertial></link>
  <link name="plate"><inertial><mass value="PLATE_MASS"/>
    <inertia ixx="PLATE_IXX" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="plate_joint" type="fixed"><parent link="world_base"/><child link="plate"/><origin xyz="0 0 0.1"/></joint>
  <link name="l1"><inertial><origin xyz="0.2 0 0.05"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="plate"/><child link="l1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="2"/></joint>
  <link name="l2"><inertial><origin xyz="0.15 0 0"/><mass value="1"/>
    <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/></joint>
</robot>"#;

fn fixed_base_arm(base_mass: &str, base_izz: &str, plate_mass: &str, plate_ixx: &str) -> String {
    FIXED_BASE_ARM
        .replace("BASE_MASS", base_mass)
        .replace("BASE_IZZ", base_izz)
        .replace("PLATE_MASS", plate_mass)
        .replace("PLATE_IXX", plate_ixx)
}

#[test]
fn links_fixed_to_the_base_may_have_any_finite_inertial() {
    // reference: no inertial on the base nor the plate
    let reference = Model::from_urdf_str(&fixed_base_arm("0", "0", "0", "0"), &LoadOptions::default()).unwrap();
    let cases = [
        ("pybullet: mass 0 with an inertia", fixed_base_arm("0", "0.03", "0", "0")),
        ("negative base mass, triangle-violating plate", fixed_base_arm("-3", "5", "0", "0.5")),
        ("massive base and plate", fixed_base_arm("50", "0.03", "2", "0.15")),
    ];
    let q = [0.7, -1.3];
    for (name, text) in &cases {
        let (m, warnings) =
            Model::from_urdf_str_with_warnings(text, &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
        // what never moves does not enter the dynamics: bit for bit the same bodies, M and g
        assert_eq!(m.bodies(), reference.bodies(), "{name}");
        let (mut wa, mut wb) = (Workspace::new(&m), Workspace::new(&reference));
        assert_eq!(crba(&m, &mut wa, &q).unwrap(), crba(&reference, &mut wb, &q).unwrap(), "{name}");
        assert_eq!(gravity(&m, &mut wa, &q).unwrap(), gravity(&reference, &mut wb, &q).unwrap(), "{name}");
    }
    // the finiteness check stays
    for text in [fixed_base_arm("0", "inf", "0", "0"), fixed_base_arm("0", "0", "nan", "0")] {
        let e = err(&text, &LoadOptions::default());
        assert!(matches!(e, Error::InvalidInertia { .. } | Error::Urdf { .. }), "{e}");
    }
}

#[test]
fn links_above_the_base_are_not_read() {
    // `rail` (negative mass) is moved by a prismatic joint from `world`; cutting at `mount` leaves it above
    let text = r#"<robot name="above">
      <link name="world"/>
      <link name="rail"><inertial><mass value="-1"/><inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <joint name="rail_joint" type="prismatic"><parent link="world"/><child link="rail"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
      <link name="mount"/>
      <joint name="mount_joint" type="fixed"><parent link="rail"/><child link="mount"/></joint>
      <link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="mount"/><child link="l1"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
    </robot>"#;
    let e = err(text, &LoadOptions { tip: Some("l1".into()), ..LoadOptions::default() });
    assert!(matches!(e, Error::NonPositiveMass { ref link, .. } if link == "rail"), "{e}");
    for base in ["mount", "rail"] {
        let m = Model::from_urdf_str(text, &LoadOptions { base: Some(base.into()), ..LoadOptions::default() }).unwrap();
        assert_eq!(m.joint_names(), ["j1"], "base {base}");
        assert_eq!(m.total_mass(), 1.0, "base {base}");
    }
}

#[test]
fn zero_mass_with_rotational_inertia_moves_in_the_chain() {
    // l1: mass 0, I = diag(0.1, 0.1, 0.1) about its (irrelevant) COM; a revolute joint about z sees 0.1 kg·m²
    let m = Model::from_urdf_str(&one_link("0", "0.1", "revolute", "0 0 1"), &LoadOptions::default()).unwrap();
    let mut ws = Workspace::new(&m);
    // tolerance: a few rounding steps of the frame transforms on 0.1
    assert_relative_eq!(crba(&m, &mut ws, &[0.4]).unwrap()[(0, 0)], 0.1, max_relative = 1e-14);
    assert_eq!(gravity(&m, &mut ws, &[0.4]).unwrap()[0], 0.0, "no mass, no gravity torque");
    assert_eq!(m.total_mass(), 0.0);
}

#[test]
fn singular_mass_matrices_name_the_joint() {
    // a prismatic joint carrying an inertia but no mass
    let massless_slider = one_link("0", "0.1", "prismatic", "0 0 1");
    let e = err(&massless_slider, &LoadOptions::default());
    assert!(matches!(e, Error::SingularMassMatrix { ref joint } if joint == "j1"), "{e}");
    // the armature from the robot file is part of the check: M + diag(armature) = [0.5] is positive definite
    let rf = RobotFile::from_toml("[joints.j1]\narmature = 0.5\n").unwrap();
    let m = Model::from_urdf_str(&massless_slider, &LoadOptions { robot_file: Some(rf), ..LoadOptions::default() })
        .unwrap();
    assert_eq!(m.joints()[0].drive().armature, 0.5);
    // same for the chain end with no inertial at all (otherwise MissingInertial, see bad_inertials_are_named)
    let no_inertial = r#"<robot name="r"><link name="base"/><link name="l1"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let rf = RobotFile::from_toml("[joints.j1]\narmature = 0.01\n").unwrap();
    assert!(Model::from_urdf_str(no_inertial, &LoadOptions { robot_file: Some(rf), ..LoadOptions::default() }).is_ok());

    // L2: a point mass on the axis of j2 (no inertia about it); L1_J2: j2 coaxial with j1, l1 without inertial
    let two = |l2_inertial: &str, j2_origin: &str| {
        format!(
            r#"<robot name="r"><link name="base"/>
          <link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
            <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
          <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
          <link name="l2">{l2_inertial}</link>
          <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="{j2_origin}"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
        )
    };
    let point_mass_on_axis = two(
        r#"<inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>"#,
        "0.3 0 0",
    );
    let e = err(&point_mass_on_axis, &LoadOptions::default());
    assert!(matches!(e, Error::SingularMassMatrix { ref joint } if joint == "j2"), "{e}");
    // a rod along z has no inertia about z either
    let rod_on_axis = two(
        r#"<inertial><mass value="1"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0"/></inertial>"#,
        "0.3 0 0",
    );
    let e = err(&rod_on_axis, &LoadOptions::default());
    assert!(matches!(e, Error::SingularMassMatrix { ref joint } if joint == "j2"), "{e}");
    // the same body off the axis is fine
    let off_axis = two(
        r#"<inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>"#,
        "0.3 0 0",
    );
    assert!(Model::from_urdf_str(&off_axis, &LoadOptions::default()).is_ok());
    // two coaxial joints with nothing between them: j2's column repeats j1's (j1 moves l1 and l2 alike)
    let coaxial = two(r#"<inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#, "0 0 0")
        .replace(r#"<link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
            <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#, r#"<link name="l1"/>"#);
    assert!(coaxial.contains(r#"<link name="l1"/>"#));
    let e = err(&coaxial, &LoadOptions::default());
    assert!(matches!(e, Error::SingularMassMatrix { ref joint } if joint == "j2"), "{e}");
}

#[test]
fn triangle_inequality_violations_warn_or_are_refused_under_strict_inertia() {
    // 0.5 > 0.1 + 0.1
    let text = one_link("1", "0.5", "revolute", "0 0 1");
    let (m, warnings) = Model::from_urdf_str_with_warnings(&text, &LoadOptions::default()).unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    match &warnings[0] {
        LoadWarning::TriangleInequality { link, moments } => {
            assert_eq!(link, "l1");
            // tolerance: the symmetric eigensolver on a diagonal matrix is exact to rounding
            for (got, want) in moments.iter().zip([0.1, 0.1, 0.5]) {
                assert_relative_eq!(*got, want, max_relative = 1e-14);
            }
        }
        w => panic!("unexpected {w}"),
    }
    let shown = warnings[0].to_string();
    assert!(shown.contains("`l1`") && shown.contains("triangle") && shown.contains("5.000000e-1"), "{shown}");
    assert_eq!(m, Model::from_urdf_str(&text, &LoadOptions::default()).unwrap(), "the plain API loads the same model");
    let strict = LoadOptions { strict_inertia: true, ..LoadOptions::default() };
    let e = err(&text, &strict);
    assert!(
        matches!(e, Error::InvalidInertia { ref link, ref reason } if link == "l1" && reason.contains("triangle")),
        "{e}"
    );
    // equality (a flat plate, 0.2 = 0.1 + 0.1) is a rigid body: no warning
    let (_, warnings) =
        Model::from_urdf_str_with_warnings(&one_link("1", "0.2", "revolute", "0 0 1"), &strict).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");

    // TALOS' gripper_left_motor_single_link (example-robot-data talos_reduced.urdf), a CAD export 2.5 % off
    let talos = r#"<robot name="r"><link name="base"/>
      <link name="gripper_left_motor_single_link"><inertial><origin xyz="0.02589 -0.01284 -0.00640"/><mass value="0.14765"/>
        <inertia ixx="0.00011500000" ixy="0.00005200000" ixz="0.00002500000" iyy="0.00015300000" iyz="0.00003400000" izz="0.00019000000"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="gripper_left_motor_single_link"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let (_, warnings) = Model::from_urdf_str_with_warnings(talos, &LoadOptions::default()).unwrap();
    assert_talos_gripper_warning(&warnings);
    let e = err(talos, &strict);
    assert!(matches!(e, Error::InvalidInertia { ref link, .. } if link == "gripper_left_motor_single_link"), "{e}");
}

/// The one warning TALOS' left gripper gives; moments from the closed-form 3×3 eigenvalues of its inertia.
fn assert_talos_gripper_warning(warnings: &[LoadWarning]) {
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let LoadWarning::TriangleInequality { link, moments } = &warnings[0] else { panic!("unexpected {}", warnings[0]) };
    assert_eq!(link, "gripper_left_motor_single_link");
    // tolerance: two solvers agree to ~1e-12 relative; 1e-9 leaves room
    for (got, want) in moments.iter().zip([7.862699018447227e-05, 1.47497311230445e-4, 2.3187569858508275e-4]) {
        assert_relative_eq!(*got, want, max_relative = 1e-9);
    }
}

#[test]
fn malformed_urdf_is_a_clear_error() {
    assert!(matches!(err("<robot name='x'><link name='a'>", &LoadOptions::default()), Error::Urdf { .. }));
    assert!(matches!(err("not xml at all", &LoadOptions::default()), Error::Urdf { .. }));
    let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
    assert!(matches!(err(two_roots, &LoadOptions::default()), Error::Structure { .. }));
    let dangling = r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>"#;
    assert!(matches!(err(dangling, &LoadOptions::default()), Error::UnknownLink { ref link } if link == "zz"));
    let dup = r#"<robot name="r"><link name="a"/><link name="a"/></robot>"#;
    assert!(matches!(err(dup, &LoadOptions::default()), Error::DuplicateName { kind: "link", .. }));
    let e = Model::from_urdf_file(std::path::Path::new("/no/such/file.urdf"), &LoadOptions::default()).unwrap_err();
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
    let m = Model::from_urdf_str(robots::PANDA_URDF, &LoadOptions { robot_file: Some(rf), ..panda_opts() }).unwrap();
    assert_relative_eq!(m.joints()[0].drive().armature, 100.0 * 100.0 * 1.0e-5, epsilon = 1e-15);
    assert_eq!(m.joints()[0].friction().viscous, 0.5);
    assert_eq!(m.joints()[0].friction().sign, SignModel::Smooth { velocity: 0.01 });
    assert_eq!(m.joints()[6].drive().armature, 0.02);
    assert!(m.joints()[6].friction().stribeck.is_some());
    // defaults from the URDF: damping is viscous friction
    assert_eq!(m.joints()[3].friction().viscous, 0.003);
    let e = RobotFile::from_toml("[joints.panda_joint1]\ngear_ratoi = 3.0\n").unwrap_err();
    assert!(matches!(e, Error::RobotFile { ref message } if message.contains("gear_ratoi")), "{e}");
    let e = RobotFile::from_toml("[joint.panda_joint1]\n").unwrap_err();
    assert!(matches!(e, Error::RobotFile { .. }));
    let rf = RobotFile::from_toml("[joints.panda_joint9]\ngear_ratio = 3.0\n").unwrap();
    let e =
        Model::from_urdf_str(robots::PANDA_URDF, &LoadOptions { robot_file: Some(rf), ..panda_opts() }).unwrap_err();
    assert!(matches!(e, Error::UnknownJoint { ref joint, .. } if joint == "panda_joint9"), "{e}");
    let rf = RobotFile::from_toml("[joints.panda_joint1]\ngear_ratio = -3.0\n").unwrap();
    let e =
        Model::from_urdf_str(robots::PANDA_URDF, &LoadOptions { robot_file: Some(rf), ..panda_opts() }).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { ref name, .. } if name == "joints.panda_joint1.gear_ratio"), "{e}");
}

#[test]
fn bad_algorithm_inputs_are_errors_not_panics() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let mut ws = Workspace::new(&m);
    assert!(matches!(
        rnea(&m, &mut ws, &[0.0], &[0.0, 0.0], &[0.0, 0.0]),
        Err(Error::SizeMismatch { what: "q", expected: 2, actual: 1 })
    ));
    let other = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap();
    assert!(matches!(crba(&other, &mut ws, &[0.0; 6]), Err(Error::SizeMismatch { .. })));
    assert!(matches!(frame_jacobian(&m, &mut ws, &[0.0; 2], 99), Err(Error::UnknownFrame { .. })));
}

/// A third-party arm bundled in `tests/data/urdf/` (sources and licences in the README there) and the
/// options that cut it to a serial chain.
struct Bundled {
    file: &'static str,
    base: Option<&'static str>,
    tip: Option<&'static str>,
    locks: &'static [&'static str],
    dof: usize,
    /// Links expected to give a triangle-inequality warning.
    warned: &'static [&'static str],
}

/// The table of tests/data/urdf/README.md; every lock is at 0.
const BUNDLED: &[Bundled] = &[
    Bundled { file: "kuka_iiwa.urdf", base: None, tip: None, locks: &[], dof: 7, warned: &[] },
    Bundled { file: "kinova_j2s6s200.urdf", base: None, tip: None, locks: &[], dof: 6, warned: &[] },
    Bundled { file: "ur10.urdf", base: None, tip: None, locks: &[], dof: 6, warned: &[] },
];

fn bundled_path(file: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/urdf").join(file)
}

fn bundled_opts(b: &Bundled) -> LoadOptions {
    let mut opts =
        LoadOptions { base: b.base.map(String::from), tip: b.tip.map(String::from), ..LoadOptions::default() };
    for l in b.locks {
        opts = opts.lock(l, 0.0);
    }
    opts
}

#[test]
fn bundled_arms_load_with_an_spd_mass_matrix_and_gravity_equal_to_rnea() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(6);
    for b in BUNDLED {
        let (m, warnings) = Model::from_urdf_file_with_warnings(&bundled_path(b.file), &bundled_opts(b))
            .unwrap_or_else(|e| panic!("{}: {e}", b.file));
        assert_eq!(m.nv(), b.dof, "{}", b.file);
        let warned: Vec<&str> = warnings
            .iter()
            .map(|w| match w {
                LoadWarning::TriangleInequality { link, .. } => link.as_str(),
                other => panic!("{}: unexpected {other}", b.file),
            })
            .collect();
        assert_eq!(warned, b.warned, "{}", b.file);
        let mut ws = Workspace::new(&m);
        for sample in 0..20 {
            let q: Vec<f64> = m
                .joints()
                .iter()
                .map(|j| {
                    let (lo, hi) = if j.limits().lower.is_finite() {
                        (j.limits().lower, j.limits().upper)
                    } else {
                        (-std::f64::consts::PI, std::f64::consts::PI)
                    };
                    if sample == 0 {
                        0.0f64.clamp(lo, hi)
                    } else {
                        rng.gen_range(lo..hi)
                    }
                })
                .collect();
            let mq = crba(&m, &mut ws, &q).unwrap().clone();
            let scale = mq.amax();
            // symmetric to rounding (both triangles are written from one product), positive definite with
            // a smallest eigenvalue well above rounding of the largest entry
            assert!((&mq - mq.transpose()).amax() <= 1e-14 * scale, "{}: M not symmetric", b.file);
            let eig = nalgebra::SymmetricEigen::new(mq.clone()).eigenvalues;
            assert!(eig.min() > 1e-9 * scale, "{} at {q:?}: eigenvalues {eig}", b.file);
            assert!(mq.clone().cholesky().is_some(), "{}", b.file);
            let zeros = vec![0.0; m.nv()];
            let tau = rnea(&m, &mut ws, &q, &zeros, &zeros).unwrap().clone();
            let g = gravity(&m, &mut ws, &q).unwrap().clone();
            // two algorithms (RNEA with q̇ = q̈ = 0, composite centres of mass): rounding of the largest torque
            let g_scale = g.amax().max(1e-3);
            assert!((&tau - &g).amax() <= 1e-12 * g_scale, "{}: rnea(q,0,0) {tau} != g(q) {g}", b.file);
            // each column of M is rnea(q, 0, e_i) − g(q)
            for i in 0..m.nv() {
                let mut e = zeros.clone();
                e[i] = 1.0;
                let col = rnea(&m, &mut ws, &q, &zeros, &e).unwrap() - &g;
                assert!((col - mq.column(i)).amax() <= 1e-12 * scale.max(g_scale), "{} column {i}", b.file);
            }
        }
    }
}

#[test]
fn the_massless_pybullet_base_of_the_iiwa_is_ignored() {
    // pybullet's lbr_iiwa_link_0 has mass 0 with inertia (0.05, 0.06, 0.03): fixed to the world, irrelevant
    let iiwa = &BUNDLED[0];
    let text = std::fs::read_to_string(bundled_path(iiwa.file)).unwrap();
    assert!(
        text.contains(r#"<mass value="0.0"/>"#) && text.contains(r#"ixx="0.05""#),
        "the file still has the pybullet base"
    );
    let m = Model::from_urdf_str(&text, &bundled_opts(iiwa)).unwrap();
    assert_eq!(m.base_link(), "lbr_iiwa_link_0");
    // links 1..7: 4 + 4 + 3 + 2.7 + 1.7 + 1.8 + 0.3 kg, summed in f64
    assert_relative_eq!(m.total_mass(), 17.5, max_relative = 1e-15);
}

/// The message of a URDF error (panics on any other error).
fn urdf_message(e: Error) -> String {
    match e {
        Error::Urdf { message } => message,
        other => panic!("expected Error::Urdf, got {other}"),
    }
}

#[test]
fn a_truncated_or_malformed_file_names_the_file_the_line_and_what_was_expected() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/ur5.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    let dir = std::env::temp_dir().join(format!("rmc-urdf-syntax-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let load = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        (p.display().to_string(), urdf_message(Model::from_urdf_file(&p, &LoadOptions::default()).unwrap_err()))
    };
    // every cut of the file at a line end after `<robot>` is an error that says the file may be truncated:
    // at the end, naming the open tag, or (inside a comment) where the unclosed markup starts
    let robot = text.find("<robot").unwrap();
    let ends: Vec<usize> = text.match_indices('\n').map(|(i, _)| i).filter(|&i| i > robot).collect();
    let mut at_the_end = 0;
    for &cut in ends.iter().step_by(7).take_while(|&&c| c + 20 < text.len()) {
        let (file, m) = load("cut.urdf", &text[..cut]);
        assert!(m.starts_with(&format!("{file}: line ")) && m.ends_with("is the file truncated?"), "cut at {cut}: {m}");
        if m.contains("unexpected end of file") {
            let last_line = text[..cut].lines().count();
            assert!(m.starts_with(&format!("{file}: line {last_line}, column ")), "cut at {cut}: {m}");
            assert!(m.contains("expected `</") && m.contains("opened at line "), "{m}");
            at_the_end += 1;
        } else {
            assert!(m.contains("not found before end of input"), "{m}");
        }
    }
    assert!(at_the_end > 10, "{at_the_end} cuts reported at the end");
    // a cut inside an attribute value: the tag where it starts
    let at = text.find(r#"<limit effort="150.0""#).unwrap();
    let line = text[..at].lines().count();
    let column = at - text[..at].rfind('\n').unwrap();
    let (file, m) = load("cut.urdf", &text[..at + 17]);
    assert_eq!(
        m,
        format!(
            "{file}: line {line}, column {column}: syntax error: attribute value not closed: `\"` not found before end \
             of input; is the file truncated?"
        )
    );
    // a bad attribute value, where the attribute is
    let (file, m) = load("bad.urdf", &text.replacen(r#"effort="150.0""#, r#"effort="15O""#, 1));
    assert_eq!(m, format!("{file}: line {line}, column {}: `<limit effort=\"15O\">`: expected a number", column + 7));
    let (file, m) = load("bad.urdf", &text.replacen(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 1"/>"#, 1));
    assert!(
        m.starts_with(&format!("{file}: line "))
            && m.ends_with("`<axis xyz=\"0 1\">`: expected 3 numbers separated by spaces"),
        "{m}"
    );
    let (_, m) = load("bad.urdf", &text.replacen(r#"type="revolute""#, r#"type="revolut""#, 1));
    assert!(m.ends_with("`<joint type=\"revolut\">`: expected one of revolute, continuous, prismatic, fixed, floating, planar, spherical"), "{m}");
    // a mismatched end tag
    let (_, m) = load("bad.urdf", &text.replacen("</link>", "</joint>", 1));
    assert!(m.contains("expected `</link>`, but `</joint>` was found"), "{m}");
    std::fs::remove_dir_all(&dir).ok();
}
