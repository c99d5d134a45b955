//! PNG plots (plotters): the tracking error and the joint torques of a `rmc sim` run, and the shared
//! look of every rmc plot — one colour per joint from [`PALETTE`], the legend in its own column right of
//! the data ([`with_legend`]), a log axis whose floor comes from the data ([`log_range`]).

use plotters::coord::Shift;
use plotters::prelude::*;
use rmc_core::simulation::{Record, Summary};
use rmc_core::Model;
use std::path::Path;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Twelve line colours that stay apart on white: Tableau 10 without its olive-yellow, then black, indigo
/// and a dark olive. Each has a WCAG contrast ratio ≥ 2.2 against white (plain yellow has 1.07) and any
/// two differ by ΔE*76 ≥ 27 in CIELAB (the closest pair: purple and pink).
pub const PALETTE: [RGBColor; 12] = [
    RGBColor(0x1f, 0x77, 0xb4), // blue
    RGBColor(0xff, 0x7f, 0x0e), // orange
    RGBColor(0x2c, 0xa0, 0x2c), // green
    RGBColor(0xd6, 0x27, 0x28), // red
    RGBColor(0x94, 0x67, 0xbd), // purple
    RGBColor(0x8c, 0x56, 0x4b), // brown
    RGBColor(0xe3, 0x77, 0xc2), // pink
    RGBColor(0x7f, 0x7f, 0x7f), // grey
    RGBColor(0x17, 0xbe, 0xcf), // cyan
    RGBColor(0x00, 0x00, 0x00), // black
    RGBColor(0x39, 0x3b, 0x79), // indigo
    RGBColor(0x80, 0x80, 0x00), // dark olive
];

/// The colour of joint `i` (the palette repeats past 12 joints).
pub fn joint_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Width of the legend column right of the data, pixels.
const LEGEND_WIDTH: u32 = 190;

/// Splits `root` into the plot area and a legend column on its right, draws the legend (a line of each
/// colour and its label, top-aligned below `top` pixels) and returns the plot area.
pub fn with_legend<'a>(
    root: &DrawingArea<BitMapBackend<'a>, Shift>,
    entries: &[(String, RGBColor)],
    top: i32,
) -> Result<DrawingArea<BitMapBackend<'a>, Shift>, Box<dyn std::error::Error>> {
    let (w, _) = root.dim_in_pixel();
    let (plot, legend) = root.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    let font = ("sans-serif", 15).into_font();
    for (k, (label, color)) in entries.iter().enumerate() {
        let y = top + 20 * k as i32;
        legend.draw(&PathElement::new(vec![(6, y), (30, y)], color.stroke_width(3)))?;
        legend.draw(&Text::new(label.clone(), (36, y - 8), font.clone()))?;
    }
    Ok(plot)
}

/// The range of a log axis for `values`: from the decade below the smallest positive finite value to the
/// decade above the largest (at least one decade); `None` when no value is positive. Values ≤ 0 are drawn
/// at the floor.
pub fn log_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return None;
    }
    let (a, b) = (10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil()));
    Some((a, b.max(a * 10.0)))
}

/// Writes `error.png` and `torque.png` into `dir`.
pub fn error_and_torque(dir: &Path, model: &Model, records: &[Record], summary: &Summary) -> PlotResult {
    if records.is_empty() {
        return Ok(());
    }
    let t_end = records.last().map_or(1.0, |r| r.t).max(1e-9);
    let unit = if summary.controller.starts_with("task-space") { "m" } else { "rad" };
    // error, log scale
    {
        let path = dir.join("error.png");
        let root = BitMapBackend::new(&path, (1000, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        // an error that is exactly zero everywhere (a perfect model from rest) has no log axis: one decade
        let (lo, hi) = log_range(records.iter().map(|r| r.error)).unwrap_or((1e-16, 1e-15));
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
        chart
            .draw_series(LineSeries::new(records.iter().map(|r| (r.t, r.error.max(lo))), PALETTE[0].stroke_width(2)))?;
        root.present()?;
    }
    // torques
    {
        let path = dir.join("torque.png");
        let root = BitMapBackend::new(&path, (1000 + LEGEND_WIDTH, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let entries: Vec<(String, RGBColor)> =
            model.joints().iter().enumerate().map(|(i, j)| (j.name().to_string(), joint_color(i))).collect();
        let plot = with_legend(&root, &entries, 50)?;
        let m = records.iter().flat_map(|r| r.tau.iter()).fold(0.0f64, |a, t| a.max(t.abs())).max(1e-6) * 1.05;
        let mut chart = ChartBuilder::on(&plot)
            .caption(format!("{}: joint torques", summary.controller), ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, -m..m)?;
        chart.configure_mesh().x_desc("t [s]").y_desc("tau [N.m]").label_style(("sans-serif", 14)).draw()?;
        for (i, (_, color)) in entries.iter().enumerate() {
            chart.draw_series(LineSeries::new(records.iter().map(|r| (r.t, r.tau[i])), color.stroke_width(2)))?;
        }
        root.present()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_floor_comes_from_the_data() {
        assert_eq!(log_range([0.0, 3e-7, 2e-3, f64::NAN].into_iter()), Some((1e-7, 1e-2)));
        assert_eq!(log_range([0.0, 0.0].into_iter()), None);
        // one value: one decade
        let (a, b) = log_range([5e-9].into_iter()).unwrap();
        assert!((a - 1e-9).abs() < 1e-24 && (b - 1e-8).abs() < 1e-23, "{a} {b}");
    }

    /// WCAG relative luminance of an sRGB colour.
    fn luminance(c: RGBColor) -> f64 {
        let lin = |v: u8| {
            let v = f64::from(v) / 255.0;
            if v <= 0.04045 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
    }

    #[test]
    fn twelve_joints_get_twelve_distinct_colours_readable_on_white() {
        for (i, a) in PALETTE.iter().enumerate() {
            let contrast = 1.05 / (luminance(*a) + 0.05);
            assert!(contrast >= 2.2, "colour {i} {a:?}: contrast {contrast:.2} against white");
            for b in &PALETTE[i + 1..] {
                let d = (f64::from(a.0) - f64::from(b.0)).abs()
                    + (f64::from(a.1) - f64::from(b.1)).abs()
                    + (f64::from(a.2) - f64::from(b.2)).abs();
                assert!(d >= 60.0, "{a:?} and {b:?} are too close");
            }
        }
        // yellow fails the contrast bound the palette meets
        assert!(1.05 / (luminance(RGBColor(0xff, 0xff, 0x00)) + 0.05) < 1.1);
    }
}
