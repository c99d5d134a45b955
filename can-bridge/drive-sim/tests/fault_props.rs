//! Properties of the fault parser: the CLI form round-trips through `Display`, and no input
//! makes the parsers panic.

use proptest::prelude::*;
use rmc_drive_sim::FaultSpec;

fn node() -> impl Strategy<Value = u8> {
    1u8..=127
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn fault_spec_display_round_trips(node in node(), kind in 0usize..7, ms in 0u32..100_000, arg in 0u32..0x1_0000) {
        let at = f64::from(ms) / 1000.0;
        let s = match kind {
            0 => format!("{node}:drop@{at}:{arg}"),
            1 => format!("{node}:delay@{at}:{arg}"),
            2 => format!("{node}:silent@{at}"),
            3 => format!("{node}:emcy@{at}:0x{arg:X}"),
            4 => format!("{node}:reboot@{at}"),
            5 => format!("{node}:wrong-dlc@{at}:{}", arg % 9),
            _ => format!("{node}:frozen@{at}:{arg}"),
        };
        let f = FaultSpec::parse(&s).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(FaultSpec::parse(&f.to_string()).map_err(|e| TestCaseError::fail(e.to_string()))?, f);
    }

    #[test]
    fn parsers_never_panic(s in ".{0,60}", t in "[a-z_=\\[\\]\" 0-9.\\n]{0,200}") {
        let _ = FaultSpec::parse(&s);
        let _ = FaultSpec::from_toml_tables(&t);
        let _ = FaultSpec::from_toml_tables(&s);
    }
}
