//! The master never panics on any frame: random ids (11- and 29-bit), lengths and payloads, on
//! any bus index (also out of range), in the phases booting, enabling, running and stopping;
//! whatever it sends meanwhile stays finite and within the joints' torque limits. (That
//! malformed frames are counted is `faults.rs`'s.)

mod common;

use common::*;
use embedded_can::{ExtendedId, Frame, StandardId};
use proptest::prelude::*;
use rmc_bridge::{BusFrames, Master, Phase, Reference};
use rmc_can::cia402::Rpdo1;
use rmc_can::{BridgeConfig, ClassicFrame};

/// A master at each phase of a Panda run: booting (not started), enabling, running, stopping.
/// (Configuring passes within one step of the rig: the simulated drives answer at once.)
fn masters() -> &'static [Master] {
    static MASTERS: std::sync::OnceLock<Vec<Master>> = std::sync::OnceLock::new();
    MASTERS.get_or_init(|| {
        let model = panda();
        let mut rig = Rig::new(&model, PANDA_BRIDGE, Reference::Hold, sim_options(Some(PANDA_READY.to_vec())));
        rig.log = false;
        let mut out = vec![rig.master.clone()];
        for phase in [Phase::Enabling, Phase::Running] {
            assert!(rig.run_until(10_000, |r| r.master.phase() == phase));
            out.push(rig.master.clone());
        }
        rig.run_cycles(10);
        rig.master.request_stop(rmc_bridge::StopReason::Interrupted);
        assert!(rig.run_until(10_000, |r| r.master.phase() == Phase::Stopping));
        out.push(rig.master.clone());
        out
    })
}

fn frame(extended: bool, id: u32, data: &[u8]) -> ClassicFrame {
    if extended {
        ClassicFrame::new(ExtendedId::new(id & 0x1FFF_FFFF).unwrap(), data).unwrap()
    } else {
        ClassicFrame::new(StandardId::new((id & 0x7FF) as u16).unwrap(), data).unwrap()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_frames_in_any_phase(
        frames in proptest::collection::vec(
            (0usize..6, any::<bool>(), any::<u32>(), proptest::collection::vec(any::<u8>(), 0..=8)),
            1..40,
        ),
        which in 0usize..4,
    ) {
        let cfg = BridgeConfig::from_toml_str(PANDA_BRIDGE).unwrap();
        let mut m = masters()[which].clone();
        let mut out = BusFrames::for_config(&cfg);
        let period = m.period_ns();
        let mut now = m.next_deadline_ns().min(1 << 40);
        for (bus, ext, id, data) in &frames {
            m.on_frame(*bus, &frame(*ext, *id, data), now);
            m.poll(now, &mut out);
            now += period / 3;
            m.poll(now, &mut out);
        }
        // whatever went out: RPDO torques finite and within the limits
        for (bus, f) in out.iter() {
            let id = f.raw_id();
            if (0x201..=0x27F).contains(&id) {
                let node = (id - 0x200) as u8;
                let j = cfg.joints.iter().find(|j| j.node_id == node && cfg.bus(&j.bus).is_some()
                    && cfg.buses.iter().position(|b| b.interface == j.bus) == Some(bus)).unwrap();
                let s = j.cia402_scaling().unwrap();
                let p = Rpdo1::decode(node, f).unwrap();
                let tau = s.permille_to_torque(p.target_torque);
                prop_assert!(tau.is_finite() && tau.abs() <= j.max_torque_nm + s.torque_step_nm());
            }
        }
    }
}
