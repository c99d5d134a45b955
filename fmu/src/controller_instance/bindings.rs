//! Get and set of the controller FMU's variables by their [`Binding`] (the FFI layer has checked type,
//! causality, variability and state), and the gains' "unset means derived" rule of
//! [`crate::variables`]: a gain is explicit only when set to a value whose bits differ from its start.

use super::derivative::signal_of;
use super::{law_of, source_of, ControllerInstance, GainEntry, Signal};
use crate::ffi::refusal::{Answer, Refusal};
use crate::settings::TrajectorySource;
use crate::variables::{enum_value, pi_hat_index, Binding, Start, VarType, Variable};
use rmc_core::control::adaptive::ParamLayout;
use rmc_core::control::common::{COMMON_PARAMS, COMMON_TABLE};
use rmc_core::control::params::ParamSet;
use rmc_core::control::{LawKind, LawState};

impl ControllerInstance {
    /// The Real value of `var`.
    pub fn get_real(&mut self, var: &Variable) -> Answer<f64> {
        let t = &self.params.trajectory;
        Ok(match var.binding {
            Binding::Q(i) => self.input(Signal::Q, i),
            Binding::Qd(i) => self.input(Signal::Qd, i),
            Binding::QRef(i) => self.input(Signal::QRef, i),
            Binding::QdRef(i) => self.input(Signal::QdRef, i),
            Binding::QddRef(i) => self.input(Signal::QddRef, i),
            Binding::XRef(k) => self.input(Signal::XRef, k),
            Binding::XdRef(k) => self.input(Signal::XdRef, k),
            Binding::XddRef(k) => self.input(Signal::XddRef, k),
            Binding::Tau(i) => self.outputs()?.tau.get(i).copied().unwrap_or(f64::NAN),
            Binding::ENorm => self.outputs()?.e_norm,
            Binding::Lyapunov => self.outputs()?.lyapunov,
            Binding::PiHat(j) => self.pi_hat(j),
            Binding::ControlPeriod => self.params.period,
            Binding::ModelError => self.params.model_error,
            Binding::PayloadEstimate => self.params.payload_estimate,
            Binding::TrajectoryQStart(i) => t.q_start[i],
            Binding::TrajectoryQGoal(i) => t.q_goal[i],
            Binding::TrajectoryMotionTime => t.motion_time,
            Binding::TrajectoryHoldTime => t.hold_time,
            Binding::TrajectoryAmplitude(i) => t.amplitude[i],
            Binding::TrajectoryFrequency => t.frequency,
            Binding::TrajectoryDuration => t.duration,
            Binding::Gain { .. } | Binding::Common { .. } => self.gain(var),
            _ => return Err(not_bound(var)),
        })
    }

    /// Sets the Real `var` to `value` (finite: the FFI layer answered NaN and infinity).
    pub fn set_real(&mut self, var: &Variable, value: f64) -> Answer {
        if signal_of(var.binding).is_none() {
            self.stale = true;
        }
        let t = &mut self.params.trajectory;
        match var.binding {
            Binding::Q(i) => self.set_input(Signal::Q, i, value),
            Binding::Qd(i) => self.set_input(Signal::Qd, i, value),
            Binding::QRef(i) => self.set_input(Signal::QRef, i, value),
            Binding::QdRef(i) => self.set_input(Signal::QdRef, i, value),
            Binding::QddRef(i) => self.set_input(Signal::QddRef, i, value),
            Binding::XRef(k) => self.set_input(Signal::XRef, k, value),
            Binding::XdRef(k) => self.set_input(Signal::XdRef, k, value),
            Binding::XddRef(k) => self.set_input(Signal::XddRef, k, value),
            Binding::ControlPeriod if value > 0.0 => self.params.period = value,
            Binding::ControlPeriod => return Err(bad_value(var, value, "must be > 0 s")),
            Binding::ModelError if value > -1.0 => self.params.model_error = value,
            Binding::ModelError => return Err(bad_value(var, value, "must be > -1")),
            Binding::PayloadEstimate => self.params.payload_estimate = value,
            Binding::TrajectoryQStart(i) => t.q_start[i] = value,
            Binding::TrajectoryQGoal(i) => t.q_goal[i] = value,
            Binding::TrajectoryMotionTime if value > 0.0 => t.motion_time = value,
            Binding::TrajectoryHoldTime => t.hold_time = value,
            Binding::TrajectoryAmplitude(i) => t.amplitude[i] = value,
            Binding::TrajectoryFrequency if value > 0.0 => t.frequency = value,
            Binding::TrajectoryDuration if value > 0.0 => t.duration = value,
            Binding::TrajectoryMotionTime | Binding::TrajectoryFrequency | Binding::TrajectoryDuration => {
                return Err(bad_value(var, value, "must be > 0"))
            }
            Binding::Gain { .. } | Binding::Common { .. } => self.set_gain(var, value)?,
            _ => return Err(not_bound(var)),
        }
        Ok(())
    }

    /// The Integer (or Enumeration) value of `var`.
    pub fn get_integer(&mut self, var: &Variable) -> Answer<i32> {
        Ok(match var.binding {
            Binding::Controller => enum_value(LawKind::ALL.iter().position(|k| *k == self.params.law).unwrap_or(0)),
            Binding::TrajectorySource => {
                enum_value(TrajectorySource::ALL.iter().position(|s| *s == self.params.trajectory.source).unwrap_or(0))
            }
            Binding::Saturated => self.outputs()?.saturated as i32,
            Binding::Gain { .. } | Binding::Common { .. } => {
                let v = self.gain(var);
                match var.ty {
                    VarType::Enumeration(_) => enum_value(v as usize),
                    _ => v as i32,
                }
            }
            _ => return Err(not_bound(var)),
        })
    }

    /// Sets the Integer (or Enumeration) `var`.
    pub fn set_integer(&mut self, var: &Variable, value: i32) -> Answer {
        self.stale = true;
        match var.binding {
            Binding::Controller => {
                self.params.law = law_of(value).ok_or_else(|| bad_value(var, value as f64, "not an item"))?
            }
            Binding::TrajectorySource => {
                self.params.trajectory.source =
                    source_of(value).ok_or_else(|| bad_value(var, value as f64, "not an item"))?
            }
            Binding::Gain { .. } | Binding::Common { .. } => {
                let v = match (var.ty, &var.start) {
                    (VarType::Enumeration(_), _) => {
                        (value as i64 - 1) as f64 // item index; ParamSet checks the range
                    }
                    _ => value as f64,
                };
                self.set_gain(var, v)?;
            }
            _ => return Err(not_bound(var)),
        }
        Ok(())
    }

    /// The Boolean value of `var`.
    pub fn get_boolean(&mut self, var: &Variable) -> Answer<bool> {
        Ok(match var.binding {
            Binding::UseXRef => self.params.use_x_ref,
            Binding::Gain { .. } | Binding::Common { .. } => self.gain(var) != 0.0,
            _ => return Err(not_bound(var)),
        })
    }

    /// Sets the Boolean `var`.
    pub fn set_boolean(&mut self, var: &Variable, value: bool) -> Answer {
        self.stale = true;
        match var.binding {
            Binding::UseXRef => self.params.use_x_ref = value,
            Binding::Gain { .. } | Binding::Common { .. } => self.set_gain(var, if value { 1.0 } else { 0.0 })?,
            _ => return Err(not_bound(var)),
        }
        Ok(())
    }

    fn input(&self, signal: Signal, index: usize) -> f64 {
        self.inputs.get(signal.slot()).and_then(|v| v.get(index)).copied().unwrap_or(f64::NAN)
    }

    fn set_input(&mut self, signal: Signal, index: usize, value: f64) {
        if let Some(slot) = self.inputs.get_mut(signal.slot()).and_then(|v| v.get_mut(index)) {
            if slot.to_bits() != value.to_bits() {
                *slot = value;
                self.preview_valid = false;
            }
        }
    }

    /// Sets a gain entry: explicit when its bits differ from the start (checked against the table's
    /// declaration: range, integer, choice), else back to "derived" (see [`crate::variables`]).
    fn set_gain(&mut self, var: &Variable, value: f64) -> Answer {
        let (table, key, index) = gain_of(var).ok_or_else(|| not_bound(var))?;
        let entry = GainEntry { table: table.to_string(), key: key.to_string(), index };
        // `value` is in ParamSet's terms (an enumeration's item index, a switch's 0/1): so is the start
        let start = match var.ty {
            VarType::Enumeration(_) => start_real(var).map(|s| s - 1.0),
            _ => start_real(var),
        };
        if start.is_some_and(|s| s.to_bits() == value.to_bits()) {
            self.params.gains.remove(&entry);
            return Ok(());
        }
        let mut scratch = scratch_params(table, self.n()).ok_or_else(|| not_bound(var))?;
        scratch.set_entry(key, index, value).map_err(|e| Refusal::error(format!("{}: {e}", var.name)))?;
        self.params.gains.insert(entry, value);
        Ok(())
    }

    /// A gain entry's value: the one set; else, once configured for this table's law, the value in use;
    /// else the start (the value in use with the generation-time settings).
    fn gain(&self, var: &Variable) -> f64 {
        let Some((table, key, index)) = gain_of(var) else { return f64::NAN };
        let entry = GainEntry { table: table.to_string(), key: key.to_string(), index };
        if let Some(v) = self.params.gains.get(&entry) {
            return *v;
        }
        if let Some(c) = self.controller.as_ref().filter(|_| !self.stale) {
            let set = if table == COMMON_TABLE {
                Some(c.common_params())
            } else if table == c.kind().table() {
                Some(c.params())
            } else {
                None
            };
            if let Some(v) = set.and_then(|p| resolved(p, key, index)) {
                return v;
            }
        }
        match (var.ty, start_real(var)) {
            (VarType::Enumeration(_), Some(s)) => s - 1.0,
            (_, Some(s)) => s,
            (_, None) => f64::NAN,
        }
    }

    /// The adaptive law's estimate, entry `j` of the full layout (0 where the configured layout lacks it,
    /// when the law is not adaptive, and before the first tick: the estimate starts at activation).
    fn pi_hat(&self, j: usize) -> f64 {
        let Some(c) = &self.controller else { return 0.0 };
        let Some(LawState::Adaptive(s)) = c.state().law.as_ref() else { return 0.0 };
        let flag = |key: &str| resolved(c.params(), key, 0).is_some_and(|v| v != 0.0);
        let layout =
            ParamLayout { n: self.n(), friction: flag("friction_columns"), armature: flag("armature_columns") };
        pi_hat_index(j, &layout).and_then(|k| s.pi_hat().get(k).copied()).unwrap_or(0.0)
    }
}

fn not_bound(var: &Variable) -> Refusal {
    Refusal::error(format!("{}: not a variable of this type in the controller FMU", var.name))
}

fn bad_value(var: &Variable, value: f64, rule: &str) -> Refusal {
    Refusal::error(format!("{} = {value}: {rule}", var.name))
}

/// The start value as a real (an enumeration's item value, a boolean's 0/1).
fn start_real(var: &Variable) -> Option<f64> {
    match var.start.as_ref()? {
        Start::Real(x) => Some(*x),
        Start::Integer(i) => Some(*i as f64),
        Start::Boolean(b) => Some(if *b { 1.0 } else { 0.0 }),
        Start::String(_) => None,
    }
}

/// Table, key and entry of a gain variable.
fn gain_of(var: &Variable) -> Option<(&'static str, &'static str, usize)> {
    match var.binding {
        Binding::Gain { law, key, index } => Some((law.table(), key, index.unwrap_or(0))),
        Binding::Common { key, index } => Some((COMMON_TABLE, key, index.unwrap_or(0))),
        _ => None,
    }
}

/// A fresh parameter table for `table` (a law's or `common`) on `n` joints.
fn scratch_params(table: &str, n: usize) -> Option<ParamSet> {
    if table == COMMON_TABLE {
        return Some(ParamSet::new(COMMON_TABLE, COMMON_PARAMS, n));
    }
    LawKind::ALL.iter().find(|k| k.table() == table).map(|k| ParamSet::new(k.table(), k.params(), n))
}

/// The value in use of `key[index]` in a configured table.
fn resolved(p: &ParamSet, key: &str, index: usize) -> Option<f64> {
    p.resolved().find(|(s, _)| s.key == key).and_then(|(_, v)| v).and_then(|v| v.get(index).copied())
}
