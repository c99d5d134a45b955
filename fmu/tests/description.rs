//! The description side of the FMUs: properties of the variable table for the bundled Panda.

use rmc_core::{LoadOptions, Model};
use rmc_fmu::settings::{FmuKind, Lock, Settings};
use rmc_fmu::variables::VariableTable;

const PANDA: &str = rmc_core::robots::PANDA_URDF;

fn panda_settings(kind: FmuKind) -> Settings {
    let mut s = Settings::new(kind, "panda.urdf", PANDA.as_bytes());
    s.arm.locks = vec![
        Lock { joint: "panda_finger_joint1".into(), value: 0.0 },
        Lock { joint: "panda_finger_joint2".into(), value: 0.0 },
    ];
    s
}

fn panda() -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    Model::from_urdf_str(PANDA, &opts).unwrap()
}

#[test]
fn smoke() {
    let m = panda();
    let t = std::time::Instant::now();
    let c = VariableTable::controller(&m, &panda_settings(FmuKind::Controller), None).unwrap();
    eprintln!("controller {} vars in {:?} guid {}", c.vars().len(), t.elapsed(), c.guid());
    for v in c.vars().iter().take(0) {
        eprintln!("{} {:?} {:?} {:?} {:?}", v.name, v.ty, v.start, v.unit, v.declared_type);
    }
    let p = VariableTable::plant(&m, &panda_settings(FmuKind::Plant)).unwrap();
    eprintln!("plant {} vars guid {}", p.vars().len(), p.guid());
    std::fs::write("/tmp/rmc_controller.xml", rmc_fmu::description::model_description(&c).unwrap()).unwrap();
    std::fs::write("/tmp/rmc_plant.xml", rmc_fmu::description::model_description(&p).unwrap()).unwrap();
}
