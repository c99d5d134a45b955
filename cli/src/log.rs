//! `rmc log`: reads the telemetry of an `rmc bridge` run.
//!
//! A binary cycle log (`cycles.rmclog`, see `rmc_bridge::telemetry::binlog`): a summary by default,
//! `--csv [FILE]` one row per cycle (stdout without FILE), `--plot PNG` the tracking error q − q_ref and
//! the commanded and measured torques over time. A candump frame log (`frames.log`): a summary of the
//! frames per interface and id. A torn tail (the bridge was killed mid-write) is reported on stderr and
//! ignored.

use crate::CliError;
use clap::Args;
use plotters::prelude::*;
use rmc_bridge::telemetry::{self, candump, LogContents, LogRecord, MAGIC};
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Arguments of `rmc log`.
#[derive(Args, Debug)]
pub struct LogArgs {
    /// A cycle log (cycles.rmclog) or a candump frame log (frames.log) of `rmc bridge --log DIR`.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// One CSV row per cycle, to FILE or stdout.
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    csv: Option<PathBuf>,
    /// PNG plot of the tracking error and the torques.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
}

/// Runs `rmc log`.
pub fn run(args: &LogArgs) -> Result<(), CliError> {
    let mut magic = [0u8; 8];
    let n = std::fs::File::open(&args.file)
        .and_then(|mut f| f.read(&mut magic))
        .map_err(|e| CliError::in_file(&args.file, CliError::Input(e.to_string())))?;
    if n < 8 || magic != MAGIC {
        if args.csv.is_some() || args.plot.is_some() {
            return Err(CliError::in_file(
                &args.file,
                CliError::Input("--csv and --plot read a cycle log (cycles.rmclog); this is not one".into()),
            ));
        }
        return frame_summary(&args.file);
    }
    let log = telemetry::read_log(&args.file).map_err(|e| CliError::in_file(&args.file, e))?;
    if let Some(t) = log.torn_tail {
        eprintln!(
            "warning: {}: torn tail at byte {} ({} bytes ignored): the writer was stopped mid-record",
            args.file.display(),
            t.offset,
            t.ignored_bytes
        );
    }
    if let Some(out) = &args.csv {
        write_csv(&log, out)?;
    }
    if let Some(png) = &args.plot {
        plot(&log, png).map_err(|e| CliError::Write { target: png.display().to_string(), source: e })?;
    }
    if args.csv.is_none() && args.plot.is_none() {
        summary(&log);
    }
    Ok(())
}

fn summary(log: &LogContents) {
    let h = &log.header;
    println!("format version  {}", h.version);
    println!("controller      {}", h.controller);
    println!("rate            {} Hz", h.rate_hz);
    println!("joints          {}", h.joints.join(", "));
    for (k, v) in &h.meta {
        println!("{k:<15} {v}");
    }
    println!("records         {}", log.records.len());
    if let (Some(a), Some(b)) = (log.records.first(), log.records.last()) {
        println!("cycles          {} .. {} (t {:.4} .. {:.4} s)", a.cycle, b.cycle, a.t, b.t);
        let gaps = log.records.windows(2).filter(|w| w[1].cycle != w[0].cycle + 1).count();
        println!("cycle gaps      {gaps}");
        let ticks = log.records.iter().filter(|r| r.tick >= 0).count();
        println!("controller ticks {ticks}");
        let max_err = log.records.iter().filter(|r| r.tick >= 0).map(max_error).fold(0.0, f64::max);
        println!("max |q - q_ref| {max_err:.3e} rad (while the controller ran)");
        let lat = log.records.iter().map(|r| r.wake_latency_ns).max().unwrap_or(0);
        let cyc = log.records.iter().map(|r| r.cycle_time_ns).max().unwrap_or(0);
        println!("max latency     {:.1} µs", f64::from(lat) / 1e3);
        println!("max cycle time  {:.1} µs", f64::from(cyc) / 1e3);
    }
}

fn max_error(r: &LogRecord) -> f64 {
    r.q.iter().zip(&r.q_ref).map(|(q, q_ref)| (q - q_ref).abs()).fold(0.0, f64::max)
}

/// The CSV columns (conventions: [`crate::csv`], the joint columns named as in `rmc sim`'s timeseries.csv):
/// `cycle`, `tick` (−1 before the controller starts), `activated`, `t [s]`, then per joint q, q̇, the
/// reference (q, q̇, q̈), the controller's torque, the torque commanded after the bridge's limits, the drive's
/// measured torque and its statusword, then the cycle's wake-up latency, its duration and its phase. The bridge's
/// joints are revolute (its drives are rotary), so the units are rad and N·m.
fn csv_header(joints: &[String]) -> String {
    use crate::csv::{joint_columns, Quantity};
    let joints: Vec<(String, rmc_core::JointKind)> =
        joints.iter().map(|j| (j.clone(), rmc_core::JointKind::Revolute)).collect();
    let mut cols = vec!["cycle".to_string(), "tick".to_string(), "activated".to_string(), "t [s]".to_string()];
    for (prefix, quantity) in [
        ("q", Quantity::Position),
        ("qd", Quantity::Velocity),
        ("q_ref", Quantity::Position),
        ("qd_ref", Quantity::Velocity),
        ("qdd_ref", Quantity::Acceleration),
        ("tau_ctrl", Quantity::Effort),
        ("tau_cmd", Quantity::Effort),
        ("tau_meas", Quantity::Effort),
    ] {
        cols.extend(joint_columns(prefix, quantity, &joints));
    }
    cols.extend(joints.iter().map(|(j, _)| format!("statusword_{j}")));
    cols.extend(["wake_latency [ns]", "cycle_time [ns]", "phase"].map(String::from));
    cols.join(",")
}

fn csv_row(r: &LogRecord) -> String {
    use crate::csv::float;
    let mut row = vec![r.cycle.to_string(), r.tick.to_string(), u8::from(r.activated).to_string(), float(r.t)];
    for v in [&r.q, &r.qd, &r.q_ref, &r.qd_ref, &r.qdd_ref, &r.tau_ctrl, &r.tau_cmd, &r.tau_meas] {
        row.extend(v.iter().map(|x| float(*x)));
    }
    row.extend(r.statusword.iter().map(|s| format!("0x{s:04X}")));
    row.push(r.wake_latency_ns.to_string());
    row.push(r.cycle_time_ns.to_string());
    row.push(r.phase.to_string());
    row.join(",")
}

fn write_csv(log: &LogContents, out: &Path) -> Result<(), CliError> {
    let to_stdout = out.as_os_str() == "-";
    let target = if to_stdout { "to stdout".to_string() } else { out.display().to_string() };
    let err = |source| CliError::Write { target: target.clone(), source };
    let mut w: Box<dyn Write> = if to_stdout {
        Box::new(std::io::BufWriter::new(std::io::stdout().lock()))
    } else {
        Box::new(std::io::BufWriter::new(std::fs::File::create(out).map_err(err)?))
    };
    writeln!(w, "{}", csv_header(&log.header.joints)).map_err(err)?;
    for r in &log.records {
        writeln!(w, "{}", csv_row(r)).map_err(err)?;
    }
    w.flush().map_err(err)
}

fn plot(log: &LogContents, png: &Path) -> Result<(), std::io::Error> {
    draw(log, png).map_err(|e| std::io::Error::other(e.to_string()))
}

fn draw(log: &LogContents, png: &Path) -> Result<(), Box<dyn std::error::Error>> {
    // the tracking error means something only while the controller runs (tick ≥ 0)
    let running: Vec<&LogRecord> = log.records.iter().filter(|r| r.tick >= 0).collect();
    let recs = &log.records;
    let root = BitMapBackend::new(png, (1190, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let entries: Vec<(String, RGBColor)> =
        log.header.joints.iter().enumerate().map(|(i, j)| (j.clone(), crate::plot::joint_color(i))).collect();
    let plot_area = crate::plot::with_legend(&root, &entries, 50)?;
    let (top, bottom) = plot_area.split_vertically(400);
    let t0 = recs.first().map_or(0.0, |r| r.t);
    let t1 = recs.last().map_or(1.0, |r| r.t).max(t0 + 1e-9);
    let e =
        running.iter().flat_map(|r| r.q.iter().zip(&r.q_ref).map(|(a, b)| (a - b).abs())).fold(1e-9, f64::max) * 1.05;
    let mut chart = ChartBuilder::on(&top)
        .caption(format!("{}: tracking error q - q_ref", log.header.controller), ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, -e..e)?;
    chart.configure_mesh().x_desc("t [s]").y_desc("error [rad]").draw()?;
    for (i, (_, color)) in entries.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            running.iter().filter(|r| i < r.q.len() && i < r.q_ref.len()).map(|r| (r.t, r.q[i] - r.q_ref[i])),
            color.stroke_width(2),
        ))?;
    }
    let m = recs
        .iter()
        .flat_map(|r| r.tau_cmd.iter().chain(&r.tau_meas))
        .filter(|x| x.is_finite())
        .fold(1e-6f64, |a, t| a.max(t.abs()))
        * 1.05;
    let mut chart = ChartBuilder::on(&bottom)
        .caption("torques: commanded (solid), measured (thin)", ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, -m..m)?;
    chart.configure_mesh().x_desc("t [s]").y_desc("tau [N.m]").draw()?;
    for (i, (_, color)) in entries.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            recs.iter().filter(|r| i < r.tau_cmd.len()).map(|r| (r.t, r.tau_cmd[i])),
            color.stroke_width(2),
        ))?;
        chart.draw_series(LineSeries::new(
            recs.iter().filter(|r| i < r.tau_meas.len() && r.tau_meas[i].is_finite()).map(|r| (r.t, r.tau_meas[i])),
            color.mix(0.5).stroke_width(1),
        ))?;
    }
    root.present()?;
    Ok(())
}

fn frame_summary(path: &Path) -> Result<(), CliError> {
    let f = std::fs::File::open(path).map_err(|e| CliError::in_file(path, CliError::Input(e.to_string())))?;
    let entries = candump::read(std::io::BufReader::new(f)).map_err(|e| CliError::in_file(path, e))?;
    println!("frames          {}", entries.len());
    if let (Some(a), Some(b)) = (entries.first(), entries.last()) {
        println!("span            {:.6} s", (b.t_us.saturating_sub(a.t_us)) as f64 / 1e6);
    }
    let mut per: BTreeMap<(&str, u32, bool), u64> = BTreeMap::new();
    for e in &entries {
        *per.entry((e.interface.as_str(), e.frame.id, e.frame.error)).or_default() += 1;
    }
    for ((iface, id, error), n) in per {
        let id = if error { format!("error 0x{id:X}") } else { format!("0x{id:03X}") };
        println!("{iface:<8} {id:<14} {n}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_columns_match_rows() {
        let joints = vec!["a".to_string(), "b".to_string()];
        let r = LogRecord {
            cycle: 3,
            tick: 1,
            activated: false,
            qd_ref: vec![0.0; 2],
            qdd_ref: vec![0.0; 2],
            tau_ctrl: vec![1.0, -1.0],
            t: 0.012,
            q: vec![0.1, 0.2],
            qd: vec![0.0, 0.0],
            q_ref: vec![0.1, 0.25],
            tau_cmd: vec![1.0, -1.0],
            tau_meas: vec![0.9, -1.1],
            statusword: vec![0x0237, 0x0237],
            wake_latency_ns: 12,
            cycle_time_ns: 34,
            phase: 2,
        };
        let h = csv_header(&joints);
        let row = csv_row(&r);
        assert_eq!(h.split(',').count(), row.split(',').count());
        assert!(h.starts_with("cycle,tick,activated,t [s],q_a [rad],q_b [rad],qd_a [rad/s]"), "{h}");
        let names: std::collections::HashSet<&str> = h.split(',').collect();
        assert_eq!(names.len(), h.split(',').count(), "no column twice: {h}");
        assert!(row.contains("0x0237"));
        assert!((max_error(&r) - 0.05).abs() < 1e-15);
    }
}
