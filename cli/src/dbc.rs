//! `rmc dbc`: the DBC database of a bridge configuration (via `rmc_can::dbc`).

use crate::CliError;
use clap::Args;
use rmc_can::BridgeConfig;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `rmc dbc`.
#[derive(Args, Debug)]
pub struct DbcArgs {
    /// Bridge configuration (TOML).
    #[arg(long, value_name = "FILE.toml")]
    config: PathBuf,
    /// Describe only this bus (interface name); default every bus in one file.
    #[arg(long, value_name = "NAME")]
    bus: Option<String>,
    /// Output file; default stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Reads a bridge configuration and prints on stderr, one `note:` line per table, the keys the file left out
/// and the default each took (the configuration's one rule for defaulted keys: printed where used).
pub fn load_config(path: &Path) -> Result<BridgeConfig, rmc_can::ConfigError> {
    let (cfg, defaults) = BridgeConfig::from_file_with_defaults(path)?;
    for d in &defaults {
        eprintln!("note: {}: not set, default used: {d}", path.display());
    }
    Ok(cfg)
}

/// The DBC text for `config` (one bus or all).
pub fn generate(config: &Path, bus: Option<&str>) -> Result<String, CliError> {
    let in_file = |e: rmc_can::ConfigError| CliError::in_file(config, rmc_can::Error::from(e));
    let cfg = load_config(config).map_err(in_file)?;
    let problems = cfg.structural_problems();
    if !problems.is_empty() {
        return Err(CliError::in_file(config, CliError::InvalidConfig { problems }));
    }
    let text = match bus {
        Some(b) => {
            if cfg.bus(b).is_none() {
                let names: Vec<&str> = cfg.buses.iter().map(|x| x.interface.as_str()).collect();
                return Err(CliError::Input(format!(
                    "{}: no bus `{b}` (buses: {})",
                    config.display(),
                    names.join(", ")
                )));
            }
            rmc_can::dbc::generate_for_bus(&cfg, b)
        }
        None => rmc_can::dbc::generate(&cfg),
    };
    text.map_err(in_file)
}

/// Writes the DBC to the output file or stdout.
pub fn run(args: &DbcArgs) -> Result<(), CliError> {
    let text = generate(&args.config, args.bus.as_deref())?;
    match &args.output {
        Some(path) => {
            std::fs::write(path, text).map_err(|source| CliError::Write { target: path.display().to_string(), source })
        }
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|source| CliError::Write { target: "to stdout".into(), source })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example(name: &str) -> PathBuf {
        Path::new(rmc_can_fixtures::EXAMPLES_DIR).join(name)
    }

    #[test]
    fn reproduces_the_committed_panda_dbc() {
        let text = generate(&example("bridge.toml"), None).unwrap();
        let committed = std::fs::read_to_string(example("bridge.dbc")).unwrap();
        assert_eq!(text, committed);
    }

    #[test]
    fn one_bus_and_errors() {
        let all = generate(&example("bridge.toml"), None).unwrap();
        let can2 = generate(&example("bridge.toml"), Some("can2")).unwrap();
        assert!(can2.contains("panda_joint5_MIT_Cmd") && !can2.contains("panda_joint1_TPDO1"), "{can2}");
        assert!(can2.len() < all.len());
        let e = generate(&example("bridge.toml"), Some("can9")).unwrap_err().to_string();
        assert!(e.contains("no bus `can9`") && e.contains("can0, can1, can2, can3"), "{e}");
        let e = generate(&example("missing.toml"), None).unwrap_err().to_string();
        assert!(e.contains("missing.toml"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("ur5.dbc");
        run(&DbcArgs { config: example("ur5.toml"), bus: None, output: Some(out.clone()) }).unwrap();
        assert_eq!(std::fs::read_to_string(out).unwrap(), generate(&example("ur5.toml"), None).unwrap());
    }
}
