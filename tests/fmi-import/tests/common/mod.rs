//! Shared by the integration tests and the bench: an FMU loaded with the `fmi` crate, variables by name.

#![allow(dead_code)]

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use std::path::Path;

/// An imported FMU (extracted to a temporary directory by the fmi crate).
pub struct Fmu {
    /// The import.
    pub import: Fmi2Import,
}

impl Fmu {
    /// Imports the FMU at `path`.
    pub fn load(path: &Path) -> Fmu {
        let import: Fmi2Import =
            fmi::import::from_path(path).unwrap_or_else(|e| panic!("import {}: {e}", path.display()));
        Fmu { import }
    }

    /// The value reference of `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.import
            .model_description()
            .model_variable_by_name(name)
            .unwrap_or_else(|e| panic!("no variable {name}: {e}"))
            .value_reference
    }

    /// `prefix[1]` .. `prefix[n]`.
    pub fn vrs(&self, prefix: &str, n: usize) -> Vec<u32> {
        (1..=n).map(|i| self.vr(&format!("{prefix}[{i}]"))).collect()
    }

    /// Joints: the number of `tau[i]`.
    pub fn n(&self) -> usize {
        self.import.model_description().get_model_variables().filter(|v| v.name.starts_with("tau[")).count()
    }

    /// DefaultExperiment stepSize (T_c for the controller).
    pub fn step_size(&self) -> f64 {
        self.import.model_description().default_experiment.as_ref().and_then(|d| d.step_size).expect("stepSize")
    }

    /// The value of Enumeration item `item` of the variable `var`: its 1-based position in the
    /// modelDescription's `<Item>` list of the variable's declared type (FMI 2.0 §2.2.3; the fmi crate's
    /// schema does not parse the items, so they are read from the XML text).
    pub fn enum_value(&self, type_name: &str, item: &str) -> i32 {
        let xml = std::fs::read_to_string(self.import.archive_path().join("modelDescription.xml")).expect("xml");
        let start = xml.find(&format!("name=\"{type_name}\"")).unwrap_or_else(|| panic!("no type {type_name}"));
        let block = &xml[start..start + xml[start..].find("</SimpleType>").expect("end of type")];
        for it in block.split("<Item ").skip(1) {
            let name = it.split("name=\"").nth(1).and_then(|s| s.split('"').next()).unwrap_or("");
            if name == item {
                let value = it.split("value=\"").nth(1).and_then(|s| s.split('"').next()).expect("value");
                return value.parse().expect("integer value");
            }
        }
        panic!("{type_name} has no item {item}")
    }

    /// A co-simulation instance.
    pub fn instance(&self, name: &str) -> InstanceCS {
        self.import.instantiate_cs(name, false, true).unwrap_or_else(|e| panic!("instantiate {name}: {e}"))
    }
}

/// setupExperiment(t0 = 0), the Integer and Real parameters, initialization mode in and out.
pub fn init(inst: &mut InstanceCS, ints: &[(u32, i32)], reals: &[(u32, f64)]) {
    inst.setup_experiment(None, 0.0, None).expect("setup");
    for &(vr, v) in ints {
        inst.set_integer(&[vr], &[v]).expect("set integer parameter");
    }
    for &(vr, v) in reals {
        inst.set_real(&[vr], &[v]).expect("set real parameter");
    }
    inst.enter_initialization_mode().expect("enter init");
    inst.exit_initialization_mode().expect("exit init");
}

/// One communication step of the loop in the order: plant q, qd → controller q, qd → tau →
/// plant tau → step both from `t` by `h`. Returns nothing; the buffers hold what was exchanged.
pub struct Loop {
    /// Controller q then qd inputs.
    pub c_in: Vec<u32>,
    /// Controller tau outputs.
    pub c_tau: Vec<u32>,
    /// Plant q then qd outputs.
    pub p_out: Vec<u32>,
    /// Plant tau inputs.
    pub p_tau: Vec<u32>,
    /// Last plant outputs (q then qd).
    pub y: Vec<f64>,
    /// Last torque.
    pub tau: Vec<f64>,
}

impl Loop {
    /// For the controller FMU `c` and plant FMU `p` of an `n`-joint arm.
    pub fn new(c: &Fmu, p: &Fmu, n: usize) -> Loop {
        let c_in = [c.vrs("q", n), c.vrs("qd", n)].concat();
        let p_out = [p.vrs("q", n), p.vrs("qd", n)].concat();
        Loop { c_in, c_tau: c.vrs("tau", n), p_out, p_tau: p.vrs("tau", n), y: vec![0.0; 2 * n], tau: vec![0.0; n] }
    }

    /// One step.
    pub fn step(&mut self, ctrl: &mut InstanceCS, plant: &mut InstanceCS, t: f64, h: f64) {
        plant.get_real(&self.p_out, &mut self.y).expect("plant q");
        ctrl.set_real(&self.c_in, &self.y).expect("controller inputs");
        ctrl.get_real(&self.c_tau, &mut self.tau).expect("tau");
        plant.set_real(&self.p_tau, &self.tau).expect("plant tau");
        ctrl.do_step(t, h, true).expect("controller step");
        plant.do_step(t, h, true).expect("plant step");
    }
}
