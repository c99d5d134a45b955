//! PNG plots of a `rmc sim` run (plotters): the tracking error and the joint torques over time.

use plotters::prelude::*;
use rmc_core::simulation::{Record, Summary};
use rmc_core::Model;
use std::path::Path;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Writes `error.png` and `torque.png` into `dir`.
pub fn error_and_torque(dir: &Path, model: &Model, records: &[Record], summary: &Summary) -> PlotResult {
    if records.is_empty() {
        return Ok(());
    }
    let t_end = records.last().map_or(1.0, |r| r.t).max(1e-9);
    let unit = if summary.max_error > 0.0 && summary.controller.starts_with("task-space") { "m" } else { "rad" };
    // error, log scale
    {
        let path = dir.join("error.png");
        let root = BitMapBackend::new(&path, (1000, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let floor = 1e-12;
        let lo = records.iter().map(|r| r.error.max(floor)).fold(f64::INFINITY, f64::min);
        let hi = records.iter().map(|r| r.error.max(floor)).fold(0.0, f64::max).max(lo * 10.0);
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{}: tracking error (final {:.2e} {unit})", summary.controller, summary.final_error),
                ("sans-serif", 22),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc(format!("error [{unit}]"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        chart.draw_series(LineSeries::new(records.iter().map(|r| (r.t, r.error.max(floor))), &BLUE))?;
        root.present()?;
    }
    // torques
    {
        let path = dir.join("torque.png");
        let root = BitMapBackend::new(&path, (1000, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let m = records.iter().flat_map(|r| r.tau.iter()).fold(0.0f64, |a, t| a.max(t.abs())).max(1e-6) * 1.05;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{}: joint torques", summary.controller), ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, -m..m)?;
        chart.configure_mesh().x_desc("t [s]").y_desc("tau [N.m]").label_style(("sans-serif", 14)).draw()?;
        for i in 0..model.nv() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(records.iter().map(|r| (r.t, r.tau[i])), color.stroke_width(1)))?
                .label(model.joints()[i].name().to_string())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(())
}
