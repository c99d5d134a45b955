//! Encodes one frame of every kind a bridge configuration uses and prints them as JSON, with
//! the physical (joint-side) values each frame was made from, for cross-checking the DBC file
//! with an independent decoder (`tests/python/test_dbc.py` uses cantools).
//!
//! ```text
//! cargo run -p rmc-can --example encode_frames -- CONFIG.toml [--dbc OUT.dbc] [--bus IFACE]
//! ```
//!
//! The configuration is validated against its own joint names (there is no URDF here) and the
//! bus-load limit. `--dbc` also writes the DBC file (of all buses, or of `--bus`).
//!
//! Output: `{"frames": [{"message", "id", "bus", "data" (hex), "signals": {name: value}}]}`.

use std::io::Write as _;
use std::process::ExitCode;

use embedded_can::Frame;
use rmc_can::cia402::{
    Controlword, DriveState, Emcy, Heartbeat, Nmt, NmtCommand, NodeState, ObjectAddress, Rpdo1, SdoData, SdoRequest,
    SdoResponse, Statusword, Sync, Tpdo1, Tpdo2,
};
use rmc_can::dbc::{self, sanitize};
use rmc_can::mit::MitReply;
use rmc_can::{BridgeConfig, ClassicFrame, JointConfig, JointProtocol};
use serde_json::{json, Map, Value};

struct Out {
    frames: Vec<Value>,
}

impl Out {
    fn push(&mut self, message: &str, bus: &str, frame: &ClassicFrame, signals: Value) {
        let data: String = frame.data().iter().map(|b| format!("{b:02X}")).collect();
        self.frames.push(json!({
            "message": message,
            "id": frame.raw_id(),
            "bus": bus,
            "data": data,
            "signals": signals,
        }));
    }
}

/// A spread of fractions so that joints get different, signed values.
fn frac(k: usize, salt: usize) -> f64 {
    const F: [f64; 7] = [0.37, -0.61, 0.83, -0.29, 0.55, -0.77, 0.12];
    F[(k + salt) % F.len()]
}

fn cia402(out: &mut Out, k: usize, j: &JointConfig) -> rmc_can::Result<()> {
    let Some(s) = j.cia402_scaling() else {
        return Ok(());
    };
    let n = j.node_id;
    let jn = sanitize(&j.name);
    let bus = j.bus.as_str();

    let tau = frac(k, 0) * j.max_torque_nm;
    let f: ClassicFrame =
        Rpdo1 { controlword: Controlword::ENABLE_OPERATION, target_torque: s.torque_to_permille(tau)? }.encode(n)?;
    out.push(&format!("{jn}_RPDO1"), bus, &f, json!({"Controlword": 15, "TargetTorque": tau}));

    let tau2 = frac(k, 1) * j.max_torque_nm;
    let sw = Statusword::typical(DriveState::OperationEnabled);
    let f: ClassicFrame = Tpdo1 { statusword: sw, torque_actual: s.torque_to_permille(tau2)? }.encode(n)?;
    out.push(&format!("{jn}_TPDO1"), bus, &f, json!({"Statusword": sw.0, "TorqueActual": tau2}));

    let q = 2.5 * frac(k, 2);
    let qd = 1.5 * frac(k, 3);
    let f: ClassicFrame =
        Tpdo2 { position_actual: s.rad_to_counts(q)?, velocity_actual: s.rad_s_to_velocity_counts(qd)? }.encode(n)?;
    out.push(&format!("{jn}_TPDO2"), bus, &f, json!({"PositionActual": q, "VelocityActual": qd}));

    let vendor = [1, 2, 3, 4, 5];
    let f: ClassicFrame = Emcy { node_id: n, error_code: Emcy::OVER_CURRENT, error_register: 0x03, vendor }.encode()?;
    let vendor_value: u64 = vendor.iter().enumerate().map(|(i, &b)| u64::from(b) << (8 * i)).sum();
    out.push(
        &format!("{jn}_EMCY"),
        bus,
        &f,
        json!({"ErrorCode": 0x2310, "ErrorRegister": 3, "VendorError": vendor_value}),
    );

    let f: ClassicFrame = Heartbeat { node_id: n, state: NodeState::Operational }.encode()?;
    out.push(&format!("{jn}_Heartbeat"), bus, &f, json!({"NMTState": 5}));

    let f: ClassicFrame =
        SdoRequest::Write { address: ObjectAddress::new(0x6060, 0), data: SdoData::i8(10) }.encode(n)?;
    out.push(&format!("{jn}_SDO_Req"), bus, &f, json!({"Command": 0x2F, "Index": 0x6060, "Subindex": 0, "Data": 10}));

    let f: ClassicFrame =
        SdoResponse::ReadReply { address: ObjectAddress::new(0x6041, 0), data: SdoData::u16(sw.0) }.encode(n)?;
    out.push(
        &format!("{jn}_SDO_Resp"),
        bus,
        &f,
        json!({"Command": 0x4B, "Index": 0x6041, "Subindex": 0, "Data": sw.0}),
    );
    Ok(())
}

fn mit(out: &mut Out, k: usize, j: &JointConfig) -> rmc_can::Result<()> {
    let (Some(s), JointProtocol::Mit(p)) = (j.mit_scaling(), j.protocol) else {
        return Ok(());
    };
    let jn = sanitize(&j.name);
    let bus = j.bus.as_str();
    let g = j.gear_ratio;
    // Values well inside the motor's ranges after the joint → motor mapping.
    let q = 0.3 * frac(k, 0) * p.p_max / g;
    let qd = 0.25 * frac(k, 1) * p.v_max / g;
    let kp = 0.2 * p.kp_max * g * g;
    let kd = 0.3 * p.kd_max * g * g;
    let tau = 0.5 * frac(k, 2) * j.max_torque_nm.min(p.t_max * g);
    let cmd = s.command(q, qd, kp, kd, tau)?;
    let f: ClassicFrame = cmd.encode(j.node_id, &s.ranges)?;
    out.push(
        &format!("{jn}_MIT_Cmd"),
        bus,
        &f,
        json!({"Position": q, "Velocity": qd, "Kp": kp, "Kd": kd, "Torque": tau}),
    );

    let q2 = 0.4 * frac(k, 3) * p.p_max / g;
    let qd2 = 0.35 * frac(k, 4) * p.v_max / g;
    let tau2 = 0.6 * frac(k, 5) * p.t_max_reply * g;
    let reply = MitReply { temperature: Some(35), error: Some(0), ..s.reply(j.node_id, q2, qd2, tau2)? };
    let f: ClassicFrame = reply.encode(p.master_id, &s.ranges)?;
    let mut sig = Map::new();
    sig.insert("MotorId".into(), json!(j.node_id));
    sig.insert(format!("{jn}_Position"), json!(q2));
    sig.insert(format!("{jn}_Velocity"), json!(qd2));
    sig.insert(format!("{jn}_Torque"), json!(tau2));
    sig.insert(format!("{jn}_Temperature"), json!(35));
    sig.insert(format!("{jn}_Error"), json!(0));
    out.push(&format!("MIT_Reply_{:03X}", p.master_id), bus, &f, Value::Object(sig));
    Ok(())
}

fn run(args: &[String]) -> Result<(), String> {
    let mut config = None;
    let mut dbc_path = None;
    let mut only_bus = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--dbc" => dbc_path = Some(it.next().ok_or("--dbc needs a path")?.clone()),
            "--bus" => only_bus = Some(it.next().ok_or("--bus needs an interface")?.clone()),
            "-h" | "--help" => return Err("usage: encode_frames CONFIG.toml [--dbc OUT.dbc] [--bus IFACE]".into()),
            _ if config.is_none() => config = Some(a.clone()),
            _ => return Err(format!("unexpected argument `{a}`")),
        }
    }
    let path = config.ok_or("usage: encode_frames CONFIG.toml [--dbc OUT.dbc] [--bus IFACE]")?;
    let cfg = BridgeConfig::from_file(&path).map_err(|e| format!("{path}: {e}"))?;
    let own: Vec<String> = cfg.joints.iter().map(|j| j.name.clone()).collect();
    cfg.validate(&own).map_err(|e| format!("{path}: {e}"))?;

    let mut out = Out { frames: Vec::new() };
    let cia_bus = cfg
        .joints
        .iter()
        .find(|j| matches!(j.protocol, JointProtocol::Cia402(_)) && only_bus.as_ref().is_none_or(|b| *b == j.bus))
        .map(|j| j.bus.clone());
    if let Some(bus) = cia_bus {
        let f: ClassicFrame = Nmt { command: NmtCommand::Start, node_id: 0 }.encode().map_err(text)?;
        out.push("NMT", &bus, &f, json!({"Command": 1, "NodeId": 0}));
        let f: ClassicFrame = Sync::default().encode().map_err(text)?;
        out.push("SYNC", &bus, &f, json!({}));
        let f: ClassicFrame =
            Heartbeat { node_id: cfg.master.node_id, state: NodeState::Operational }.encode().map_err(text)?;
        out.push("Master_Heartbeat", &bus, &f, json!({"NMTState": 5}));
    }
    for (k, j) in cfg.joints.iter().enumerate() {
        if only_bus.as_ref().is_some_and(|b| *b != j.bus) {
            continue;
        }
        cia402(&mut out, k, j).map_err(text)?;
        mit(&mut out, k, j).map_err(text)?;
    }
    if let Some(p) = dbc_path {
        let text = match &only_bus {
            Some(b) => dbc::generate_for_bus(&cfg, b),
            None => dbc::generate(&cfg),
        }
        .map_err(text)?;
        std::fs::write(&p, text).map_err(|err| format!("{p}: {err}"))?;
    }
    let text = serde_json::to_string_pretty(&json!({"frames": out.frames})).map_err(|err| err.to_string())?;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{text}").map_err(|err| format!("stdout: {err}"))?;
    Ok(())
}

/// An error's message.
fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("encode_frames: {msg}");
            ExitCode::FAILURE
        }
    }
}
