//! Writes the EDS of every simulated CiA 402 node of a bridge configuration (what
//! `rmc drive-sim --eds DIR` is to do), and lists what the Rust side wrote, one variable a
//! line, for `tests/python/test_eds.py` to compare with python-canopen's reading:
//!
//! `file  node  index  sub  name  data-type  access  pdo-mapping  default(resolved)`
//!
//! Run: `cargo run -p rmc-drive-sim --example export_eds -- CONFIG.toml DIR`

use std::path::PathBuf;
use std::process::ExitCode;

use rmc_can::BridgeConfig;
use rmc_drive_sim::eds_export::{config_descriptions, write_dir};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [config, dir] = args.as_slice() else {
        eprintln!("usage: export_eds CONFIG.toml DIR");
        return ExitCode::from(2);
    };
    let run = || -> Result<(), String> {
        let cfg = BridgeConfig::from_file(config).map_err(|e| format!("{config}: {e}"))?;
        let dir = PathBuf::from(dir);
        let files = write_dir(&cfg, &dir).map_err(|e| e.to_string())?;
        let nodes = config_descriptions(&cfg).map_err(|e| e.to_string())?;
        for (file, n) in files.iter().zip(&nodes) {
            for (index, o) in &n.description.objects {
                for (sub, v) in &o.subs {
                    let default = v.default.as_ref().and_then(|x| x.resolve(n.node_id)).unwrap_or(0);
                    println!(
                        "{}\t{}\t{index}\t{sub}\t{}\t{}\t{}\t{}\t{default}",
                        file.display(),
                        n.node_id,
                        v.name,
                        v.data_type.code(),
                        v.access.keyword(),
                        u8::from(v.pdo_mapping),
                    );
                }
            }
        }
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
