//! SocketCAN smoke tests against the kernel's virtual CAN driver (vcan), using `socketcan`
//! directly: no rmc code involved, so a failure here means the bus/harness is broken, not the
//! bridge.
//!
//! Ignored by default. `tests/vcan/run-suite.sh` runs every `vcan_*` test binary
//! with `--ignored` where vcan0..vcan3 are up (a QEMU guest if the host kernel has no vcan).
//! On a host with vcan: `cargo test -p rmc-can --test vcan_smoke -- --ignored`.
//!
//! Interfaces: `RMC_VCAN_IFACE` (default vcan0), `RMC_VCAN_IFACE2` (default vcan1),
//! `RMC_VCAN_IFACES` (default "vcan0 vcan1 vcan2 vcan3").
//!
//! The tests may run in parallel on a shared bus: each uses its own CAN ids and installs exact
//! filters (or skips foreign ids) so they do not see each other's traffic. Waiting is bounded by a
//! number of poll attempts, never asserted in milliseconds (the TCG guest is slow and jittery).
#![cfg(target_os = "linux")]

use std::io::ErrorKind;
use std::time::Duration;

use socketcan::id::{CAN_EFF_FLAG, CAN_EFF_MASK, CAN_RTR_FLAG, CAN_SFF_MASK};
use socketcan::{CanFilter, CanFrame, CanSocket, EmbeddedFrame, ExtendedId, Frame, Socket, SocketOptions, StandardId};

const IGNORE_MSG: &str = "needs vcan; run by tests/vcan/run-suite.sh";
/// One poll of a receive loop.
const POLL: Duration = Duration::from_millis(200);
/// Upper bound on polls while waiting for an expected frame (~10 s on an idle host).
const MAX_ATTEMPTS: u32 = 50;
/// Polls that must all come back empty to conclude "nothing more is queued". Only used after a
/// positive frame sent *later* has already arrived, so it does not depend on timing.
const QUIET_POLLS: u32 = 2;
/// Upper bound on foreign frames skipped by `recv_matching` (other tests share the bus).
const MAX_FOREIGN: u32 = 10_000;

fn env_or(var: &str, default: &str) -> String {
    std::env::var(var).ok().filter(|s| !s.is_empty()).unwrap_or_else(|| default.to_owned())
}
fn bus_a() -> String {
    env_or("RMC_VCAN_IFACE", "vcan0")
}
fn bus_b() -> String {
    env_or("RMC_VCAN_IFACE2", "vcan1")
}

fn open(iface: &str) -> CanSocket {
    CanSocket::open(iface).unwrap_or_else(|e| panic!("cannot open a raw CAN socket on {iface}: {e} ({IGNORE_MSG})"))
}

/// Accept exactly one standard (11-bit) data-frame id.
fn exact_std(id: u16) -> CanFilter {
    CanFilter::new(u32::from(id), CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG)
}

fn std_frame(id: u16, data: &[u8]) -> CanFrame {
    CanFrame::new(StandardId::new(id).expect("valid 11-bit id"), data).expect("valid frame")
}

fn send(sock: &CanSocket, frame: &CanFrame, iface: &str) {
    sock.write_frame(frame).unwrap_or_else(|e| panic!("write_frame {:#x} on {iface}: {e}", frame.raw_id()));
}

/// Next frame queued for `sock`, polling at most `attempts` times; `None` if none arrived.
fn try_recv(sock: &CanSocket, attempts: u32) -> Option<CanFrame> {
    for _ in 0..attempts {
        match sock.read_frame_timeout(POLL) {
            Ok(f) => return Some(f),
            Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted) => {}
            Err(e) => panic!("read_frame: {e}"),
        }
    }
    None
}

fn recv(sock: &CanSocket, what: &str) -> CanFrame {
    try_recv(sock, MAX_ATTEMPTS).unwrap_or_else(|| panic!("{what}: no frame after {MAX_ATTEMPTS} polls of {POLL:?}"))
}

/// First frame for which `want` holds, skipping (and counting) others.
fn recv_matching(sock: &CanSocket, what: &str, want: impl Fn(&CanFrame) -> bool) -> CanFrame {
    let mut foreign = 0u32;
    let mut empty_polls = 0u32;
    while empty_polls < MAX_ATTEMPTS && foreign < MAX_FOREIGN {
        match try_recv(sock, 1) {
            Some(f) if want(&f) => return f,
            Some(_) => foreign += 1,
            None => empty_polls += 1,
        }
    }
    panic!("{what}: no matching frame ({empty_polls} empty polls, {foreign} other frames skipped)")
}

fn assert_quiet(sock: &CanSocket, what: &str) {
    if let Some(f) = try_recv(sock, QUIET_POLLS) {
        panic!("{what}: expected no frame, got id {:#x} data {:02x?}", f.raw_id(), f.data());
    }
}

fn assert_std_data(f: &CanFrame, id: u16, data: &[u8], what: &str) {
    assert!(!f.is_extended(), "{what}: expected a standard frame, got {f:?}");
    assert!(!f.is_remote_frame(), "{what}: expected a data frame, got {f:?}");
    assert_eq!(f.raw_id(), u32::from(id), "{what}: id");
    assert_eq!(f.dlc(), data.len(), "{what}: dlc");
    assert_eq!(f.data(), data, "{what}: data");
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn standard_frame_0x123_travels_between_two_sockets() {
    let iface = bus_a();
    let tx = open(&iface);
    // Default filter: accept everything.
    let rx = open(&iface);
    // Raw sockets do not receive their own frames by default (CAN_RAW_RECV_OWN_MSGS off).
    tx.set_filters(&[exact_std(0x123)]).unwrap();

    let data = [0xde, 0xad, 0xbe, 0xef, 0x01, 0x23, 0x45, 0x67];
    send(&tx, &std_frame(0x123, &data), &iface);

    let got = recv_matching(&rx, "rx on the same bus", |f| !f.is_extended() && f.raw_id() == 0x123);
    assert_std_data(&got, 0x123, &data, "rx on the same bus");
    assert_quiet(&tx, "sender (own frame must not loop back to it)");
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn extended_frame_keeps_29_bit_id_and_short_payload() {
    let iface = bus_a();
    let tx = open(&iface);
    let rx = open(&iface);
    let id = 0x1ab_cde0_u32;
    rx.set_filters(&[CanFilter::new(id | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG)]).unwrap();

    let frame = CanFrame::new(ExtendedId::new(id).unwrap(), &[0x5a, 0xa5, 0x00]).unwrap();
    send(&tx, &frame, &iface);

    let got = recv(&rx, "extended frame");
    assert!(got.is_extended(), "expected an extended frame, got {got:?}");
    assert!(got.id_word() & CAN_EFF_FLAG != 0, "EFF flag set in the id word");
    assert_eq!(got.raw_id(), id);
    assert_eq!(got.data(), &[0x5a, 0xa5, 0x00]);
    assert_quiet(&rx, "extended-frame receiver");
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn receiver_filter_drops_non_matching_ids() {
    let iface = bus_a();
    let tx = open(&iface);
    let rx = open(&iface);
    rx.set_filters(&[exact_std(0x2a1)]).unwrap();
    // Control receiver: 0x2a0..=0x2a3 standard data frames, to prove the decoys were on the bus.
    let control = open(&iface);
    control.set_filters(&[CanFilter::new(0x2a0, 0x7fc | CAN_EFF_FLAG | CAN_RTR_FLAG)]).unwrap();

    // Decoys first: a neighbour id, another neighbour, same low bits with a different high bit,
    // the same numeric id as an extended frame, and a remote frame for the id.
    send(&tx, &std_frame(0x2a0, &[0xd0]), &iface);
    send(&tx, &std_frame(0x2a2, &[0xd2]), &iface);
    send(&tx, &std_frame(0x6a1, &[0xd6]), &iface);
    send(&tx, &CanFrame::new(ExtendedId::new(0x2a1).unwrap(), &[0xde]).unwrap(), &iface);
    send(&tx, &CanFrame::new_remote(StandardId::new(0x2a1).unwrap(), 1).unwrap(), &iface);
    // Then the one frame the filter accepts.
    send(&tx, &std_frame(0x2a1, &[0x11, 0x22]), &iface);

    // Frames are queued in order, so anything the filter let through would arrive first.
    let got = recv(&rx, "filtered receiver");
    assert_std_data(&got, 0x2a1, &[0x11, 0x22], "filtered receiver's first frame");
    assert_quiet(&rx, "filtered receiver after the matching frame");

    let seen: Vec<(u32, Vec<u8>)> = (0..3)
        .map(|i| {
            let f = recv(&control, &format!("control receiver frame {i}"));
            (f.raw_id(), f.data().to_vec())
        })
        .collect();
    assert_eq!(
        seen,
        vec![(0x2a0, vec![0xd0]), (0x2a2, vec![0xd2]), (0x2a1, vec![0x11, 0x22])],
        "control receiver sees the decoys in order"
    );
    assert_quiet(&control, "control receiver");
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn frame_sent_on_vcan1_does_not_appear_on_vcan0() {
    let (a, b) = (bus_a(), bus_b());
    assert_ne!(a, b, "RMC_VCAN_IFACE and RMC_VCAN_IFACE2 must differ");
    let (tx_a, rx_a) = (open(&a), open(&a));
    let (tx_b, rx_b) = (open(&b), open(&b));
    rx_a.set_filters(&[exact_std(0x3b5)]).unwrap();
    rx_b.set_filters(&[exact_std(0x3b5)]).unwrap();

    send(&tx_b, &std_frame(0x3b5, &[0xb1]), &b);
    let got_b = recv(&rx_b, &format!("rx on {b}"));
    assert_std_data(&got_b, 0x3b5, &[0xb1], &format!("rx on {b}"));

    // Had the vcan1 frame leaked onto vcan0 it would be queued ahead of this one.
    send(&tx_a, &std_frame(0x3b5, &[0xa0]), &a);
    let got_a = recv(&rx_a, &format!("rx on {a}"));
    assert_std_data(&got_a, 0x3b5, &[0xa0], &format!("first frame on {a}"));
    assert_quiet(&rx_a, &format!("rx on {a}"));
    assert_quiet(&rx_b, &format!("rx on {b} (must not see {a}'s frame)"));
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn every_configured_bus_carries_frames() {
    let ifaces = env_or("RMC_VCAN_IFACES", "vcan0 vcan1 vcan2 vcan3");
    let ifaces: Vec<&str> = ifaces.split_whitespace().collect();
    assert!(!ifaces.is_empty(), "RMC_VCAN_IFACES is empty");
    let socks: Vec<(CanSocket, CanSocket)> = ifaces
        .iter()
        .enumerate()
        .map(|(i, iface)| {
            let rx = open(iface);
            rx.set_filters(&[exact_std(0x4c0 + i as u16)]).unwrap();
            (open(iface), rx)
        })
        .collect();
    for (i, (iface, (tx, _))) in ifaces.iter().zip(&socks).enumerate() {
        send(tx, &std_frame(0x4c0 + i as u16, &[i as u8; 4]), iface);
    }
    for (i, (iface, (_, rx))) in ifaces.iter().zip(&socks).enumerate() {
        let got = recv(rx, &format!("rx on {iface}"));
        assert_std_data(&got, 0x4c0 + i as u16, &[i as u8; 4], &format!("rx on {iface}"));
    }
}
