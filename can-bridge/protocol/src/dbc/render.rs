//! Writing [`Message`]s as DBC text (Vector CANdb++ format, ASCII).

use std::fmt::Write as _;

use super::{sanitize, Message, Mux, Signal, MASTER_NODE};
use crate::config::BridgeConfig;
use crate::layout::ByteOrder;

fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

fn quote(s: &str) -> String {
    s.replace('"', "'")
}

fn phys_range(s: &Signal) -> (f64, f64) {
    let f = &s.field;
    let (lo, hi) = if f.signed {
        (-(2f64.powi(f.length as i32 - 1)), 2f64.powi(f.length as i32 - 1) - 1.0)
    } else {
        (0.0, 2f64.powi(f.length as i32) - 1.0)
    };
    let a = lo * s.factor + s.offset;
    let b = hi * s.factor + s.offset;
    (a.min(b), a.max(b))
}

/// The DBC text of `msgs` (the messages of `cfg`, of all buses or one: `scope`).
pub(super) fn render(cfg: &BridgeConfig, msgs: &[Message], scope: &str) -> String {
    const NS: &[&str] = &[
        "NS_DESC_",
        "CM_",
        "BA_DEF_",
        "BA_",
        "VAL_",
        "CAT_DEF_",
        "CAT_",
        "FILTER",
        "BA_DEF_DEF_",
        "EV_DATA_",
        "ENVVAR_DATA_",
        "SGTYPE_",
        "SGTYPE_VAL_",
        "BA_DEF_SGTYPE_",
        "BA_SGTYPE_",
        "SIG_TYPE_REF_",
        "VAL_TABLE_",
        "SIG_GROUP_",
        "SIG_VALTYPE_",
        "SIGTYPE_VALTYPE_",
        "BO_TX_BU_",
        "BA_DEF_REL_",
        "BA_REL_",
        "BU_SG_REL_",
        "BU_EV_REL_",
        "BU_BO_REL_",
        "SG_MUL_VAL_",
    ];
    let mut o = String::new();
    o.push_str("VERSION \"\"\n\n\nNS_ :\n");
    for n in NS {
        let _ = writeln!(o, "\t{n}");
    }
    o.push_str("\nBS_:\n\n");
    let mut nodes = vec![MASTER_NODE.to_string()];
    for j in &cfg.joints {
        let n = sanitize(&j.name);
        if msgs.iter().any(|m| {
            m.sender == n || m.other_senders.contains(&n) || m.signals.iter().any(|s| s.receivers.contains(&n))
        }) && !nodes.contains(&n)
        {
            nodes.push(n);
        }
    }
    let _ = writeln!(o, "BU_: {}\n\n", nodes.join(" "));
    for m in msgs {
        let _ = writeln!(o, "BO_ {} {}: {} {}", m.id, m.name, m.dlc, m.sender);
        for s in &m.signals {
            let mux = match s.mux {
                Mux::None => String::new(),
                Mux::Switch => " M".into(),
                Mux::Value(v) => format!(" m{v}"),
            };
            let (lo, hi) = phys_range(s);
            let _ = writeln!(
                o,
                " SG_ {}{} : {}|{}@{}{} ({},{}) [{}|{}] \"{}\" {}",
                s.name,
                mux,
                s.field.start_bit,
                s.field.length,
                match s.field.order {
                    ByteOrder::BigEndian => 0,
                    ByteOrder::LittleEndian => 1,
                },
                if s.field.signed { '-' } else { '+' },
                num(s.factor),
                num(s.offset),
                num(lo),
                num(hi),
                s.unit,
                s.receivers.join(",")
            );
        }
        o.push('\n');
    }
    o.push('\n');
    let _ = writeln!(
        o,
        "CM_ \"rmc-can bridge database ({scope}): {} joint(s), {} Hz, generated from the bridge configuration\";",
        cfg.joints.len(),
        cfg.master.rate_hz
    );
    let _ = writeln!(o, "CM_ BU_ {MASTER_NODE} \"the bridge (CANopen master node {})\";", cfg.master.node_id);
    for j in &cfg.joints {
        let n = sanitize(&j.name);
        if nodes.contains(&n) {
            let _ = writeln!(
                o,
                "CM_ BU_ {n} \"joint {} on {}: {} node {}\";",
                quote(&j.name),
                quote(&j.bus),
                j.protocol_kind(),
                j.node_id
            );
        }
    }
    for m in msgs {
        let _ = writeln!(o, "CM_ BO_ {} \"{}\";", m.id, quote(&m.comment));
        for s in &m.signals {
            if !s.comment.is_empty() {
                let _ = writeln!(o, "CM_ SG_ {} {} \"{}\";", m.id, s.name, quote(&s.comment));
            }
        }
    }
    o.push_str("BA_DEF_  \"BusType\" STRING ;\n");
    o.push_str("BA_DEF_ BO_  \"GenMsgCycleTime\" INT 0 65535;\n");
    o.push_str("BA_DEF_DEF_  \"BusType\" \"CAN\";\n");
    o.push_str("BA_DEF_DEF_  \"GenMsgCycleTime\" 0;\n");
    o.push_str("BA_ \"BusType\" \"CAN\";\n");
    for m in msgs {
        if m.cycle_ms > 0 {
            let _ = writeln!(o, "BA_ \"GenMsgCycleTime\" BO_ {} {};", m.id, m.cycle_ms);
        }
    }
    for m in msgs {
        if !m.other_senders.is_empty() {
            let _ = writeln!(o, "BO_TX_BU_ {} : {},{};", m.id, m.sender, m.other_senders.join(","));
        }
    }
    for m in msgs {
        for s in &m.signals {
            if !s.field.values.is_empty() {
                let _ = write!(o, "VAL_ {} {}", m.id, s.name);
                for (v, d) in s.field.values {
                    let _ = write!(o, " {v} \"{d}\"");
                }
                o.push_str(" ;\n");
            }
        }
    }
    o
}
