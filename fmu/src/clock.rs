//! The communication clock of a co-simulation instance (FMI 2.0.2 §4.2.2, `fmi2DoStep`): the start and
//! stop time of `fmi2SetupExperiment`, the FMU's own time, and the grid `t_k = t0 + k·T` on which a
//! discrete controller ticks.
//!
//! Time is never accumulated: on the grid it is `t0 + k·T` from the integer `k`; after a step that ends
//! between two grid points it is the end `t + h` of that step as the importer gave it, until a step ends on
//! the grid again. A communication point `t` is accepted when `|t − t_FMU| ≤ 1e-9·max(1, |t_FMU|)`
//! (importers accumulate `t += h`), the same tolerance decides whether a time is on the grid.
//!
//! The ticks a step `[t, t + h)` runs are the grid points `t_k` with `t_k < t + h − ε` not yet run; a
//! grid point within `ε` of the step's end belongs to the next step. With `h = T` from a grid point, every
//! step runs exactly one tick.

use crate::ffi::refusal::{Answer, Refusal};
use serde::{Deserialize, Serialize};

/// `1e-9·max(1, |t|)`: the tolerance on communication points and grid points (s).
pub fn tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Start, stop and current time, and the position on the tick grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// `tStart` (s).
    pub t0: f64,
    /// `tStop` when `stopTimeDefined` (s).
    pub stop: Option<f64>,
    /// Grid period `T` (s).
    pub period: f64,
    /// Index of the next grid point to run (`t_k = t0 + k·T`).
    pub next_tick: u64,
    /// The time when it is off the grid (s); `None`: on the grid at `t_{next_tick}`.
    pub off_grid: Option<f64>,
}

impl Clock {
    /// A clock at `t0 = 0`, no stop time, on a grid of period `period` (s).
    pub fn new(period: f64) -> Self {
        Self { t0: 0.0, stop: None, period, next_tick: 0, off_grid: None }
    }

    /// `fmi2SetupExperiment`: `t0` and the stop time, checked (finite, stop > t0).
    pub fn setup(&mut self, t0: f64, stop: Option<f64>) -> Answer {
        if !t0.is_finite() {
            return Err(Refusal::error(format!("fmi2SetupExperiment: startTime {t0} is not finite")));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= t0) {
                return Err(Refusal::error(format!(
                    "fmi2SetupExperiment: stopTime {s} must be finite and ≥ startTime {t0}"
                )));
            }
        }
        *self = Self { t0, stop, period: self.period, next_tick: 0, off_grid: None };
        Ok(())
    }

    /// Grid point `k` (s).
    pub fn grid(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.period
    }

    /// The FMU's time (s).
    pub fn time(&self) -> f64 {
        self.off_grid.unwrap_or_else(|| self.grid(self.next_tick))
    }

    /// Whether the FMU's time is a grid point (the next tick is due now).
    pub fn on_grid(&self) -> bool {
        self.off_grid.is_none()
    }

    /// Checks a step `[t, t + h)`: `h > 0`, `t` the FMU's time, not past the stop time.
    pub fn check_step(&self, t: f64, h: f64) -> Answer {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Refusal::error(format!("fmi2DoStep: communicationStepSize {h} must be finite and > 0")));
        }
        let now = self.time();
        if !t.is_finite() || (t - now).abs() > tolerance(now) {
            return Err(Refusal::error(format!(
                "fmi2DoStep: currentCommunicationPoint {t} differs from the FMU's time {now} by more than 1e-9·max(1, |t|)"
            )));
        }
        if let Some(stop) = self.stop {
            if t + h > stop + tolerance(stop) {
                return Err(Refusal::error(format!(
                    "fmi2DoStep: the step to {} ends past the stop time {stop}",
                    t + h
                )));
            }
        }
        Ok(())
    }

    /// How many grid points fall in `[t, t + h)` from the next one (a grid point within `ε` of `t + h`
    /// belongs to the next step).
    pub fn ticks_in(&self, t: f64, h: f64) -> u64 {
        let end = t + h;
        let limit = end - tolerance(end);
        let mut k = 0;
        while self.grid(self.next_tick + k) < limit {
            k += 1;
        }
        k
    }

    /// Moves past `ticks` grid points to the end `end` of a step: on the grid when `end` is within `ε`
    /// of the next grid point.
    pub fn advance(&mut self, ticks: u64, end: f64) {
        self.next_tick += ticks;
        let g = self.grid(self.next_tick);
        self.off_grid = ((end - g).abs() > tolerance(g)).then_some(end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accumulated_steps_of_one_period_run_one_tick_each_and_stay_on_the_grid() {
        let mut c = Clock::new(1e-3);
        c.setup(0.0, Some(10.0)).unwrap();
        let (mut t, h) = (0.0f64, 1e-3);
        for k in 0..10_000u64 {
            c.check_step(t, h).unwrap();
            assert_eq!(c.ticks_in(t, h), 1, "step {k}");
            c.advance(1, t + h);
            assert!(c.on_grid(), "step {k}");
            t += h; // the importer accumulates
        }
        assert_eq!(c.next_tick, 10_000);
        // the FMU's time is t0 + k·T exactly, not the accumulated sum
        assert_eq!(c.time(), 10_000.0 * 1e-3);
        assert!((t - c.time()).abs() > 0.0, "accumulation drifted, as it does");
    }

    #[test]
    fn any_step_size_runs_the_grid_points_inside_it() {
        // property: over any sequence of steps, the ticks run are exactly the grid points before the end
        let period = 1e-3;
        for h in [2.5e-4, 7e-4, 1e-3, 1.3e-3, 3e-3, 0.0101] {
            let mut c = Clock::new(period);
            c.setup(0.5, None).unwrap();
            let mut t = 0.5;
            let mut ran = 0;
            for _ in 0..500 {
                c.check_step(t, h).unwrap();
                let k = c.ticks_in(t, h);
                ran += k;
                c.advance(k, t + h);
                t = c.time();
            }
            let expected = ((t - 0.5) / period - 1e-6).ceil() as u64;
            assert_eq!(ran, expected, "h = {h}");
        }
    }

    #[test]
    fn bad_steps_are_refused() {
        let mut c = Clock::new(1e-3);
        c.setup(0.0, Some(1.0)).unwrap();
        assert!(c.check_step(0.0, 0.0).is_err());
        assert!(c.check_step(0.0, -1e-3).is_err());
        assert!(c.check_step(0.0, f64::NAN).is_err());
        assert!(c.check_step(1e-8, 1e-3).is_err(), "1e-8 off the FMU's time");
        assert!(c.check_step(5e-10, 1e-3).is_ok(), "within 1e-9");
        assert!(c.check_step(0.0, 1.0 + 5e-10).is_ok(), "ends at the stop time within tolerance");
        assert!(c.check_step(0.0, 1.001).is_err(), "past the stop time");
        assert!(c.setup(0.0, Some(-1.0)).is_err());
    }
}
