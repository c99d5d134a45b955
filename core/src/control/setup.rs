//! One controller set-up for every shell: `rmc sim`, the controller FMU and the CAN bridge build their
//! [`Controller`] here, from the same inputs, so the same settings give bit-identical torques in all three.
//!
//! * The controller's model is the arm's with every inertial parameter scaled by `1 + model_error`
//!   (`π̂ = (1 + e)·π`, the ten Atkeson–An–Hollerbach parameters of each body) and an optional payload
//!   estimate at the tip ([`controller_model`]).
//! * The configuration is [`ControllerConfig::new`] with the gains file's `[<law>]` and `[common]` tables
//!   applied ([`ControllerConfig::with_gains`]); entries set one by one afterwards (the FMU's structured
//!   parameters) go through [`ParamSet::set_entry`](super::params::ParamSet::set_entry).
//! * A payload is a point mass at the tip link's origin ([`tip_payload`]); `rmc sim --payload`, the plant
//!   FMU's `payload` and the controller FMU's payload estimate use it alike.

use super::params::GainsFile;
use super::{check_gains_file, Controller, ControllerConfig, KnownTrajectory, LawKind};
use crate::error::{Error, Result};
use crate::{dynamic_params, model_with_params, FrictionColumns, Inertia, Model};
use nalgebra::Matrix3;

/// What a shell knows about the controller it is to run.
#[derive(Clone, Debug)]
pub struct ControllerSetup {
    /// The control law.
    pub law: LawKind,
    /// Control rate (Hz); the period is `1 / rate_hz`.
    pub rate_hz: f64,
    /// Gains file, if any (`[<law>]` and `[common]` are read; other laws' tables are ignored).
    pub gains: Option<GainsFile>,
    /// Relative error of every inertial parameter in the controller's model (0.2: 20 % heavier).
    pub model_error: f64,
    /// Payload mass the controller assumes at the tip (kg).
    pub payload_estimate: f64,
}

impl ControllerSetup {
    /// A set-up with default gains, no model error and no payload estimate.
    pub fn new(law: LawKind, rate_hz: f64) -> Self {
        Self { law, rate_hz, gains: None, model_error: 0.0, payload_estimate: 0.0 }
    }

    /// Checks the numbers a user gives (rate, model error, payload).
    pub fn check(&self) -> Result<()> {
        if !(self.rate_hz > 0.0 && self.rate_hz.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "rate_hz".into(),
                value: self.rate_hz,
                reason: "must be > 0 Hz".into(),
            });
        }
        if !(self.model_error > -1.0 && self.model_error.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "model_error".into(),
                value: self.model_error,
                reason: "must be > -1 (a fraction: 0.2 = 20 % heavier)".into(),
            });
        }
        if !(self.payload_estimate >= 0.0 && self.payload_estimate.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "payload_estimate".into(),
                value: self.payload_estimate,
                reason: "must be ≥ 0 kg".into(),
            });
        }
        Ok(())
    }

    /// The configuration: defaults, then the gains file, then the known trajectory.
    pub fn config(&self, n: usize, trajectory: Option<KnownTrajectory>) -> Result<ControllerConfig> {
        self.check()?;
        let mut config = ControllerConfig::new(self.law, n, self.rate_hz);
        if let Some(gains) = &self.gains {
            check_gains_file(gains)?;
            config = config.with_gains(gains)?;
        }
        config.trajectory = trajectory;
        Ok(config)
    }

    /// The controller for `model` (the true arm's model): [`controller_model`] then
    /// [`Controller::configure`] with [`ControllerSetup::config`].
    pub fn build(&self, model: &Model, trajectory: Option<KnownTrajectory>) -> Result<Controller> {
        let config = self.config(model.nv(), trajectory)?;
        Controller::configure(&controller_model(model, self.model_error, self.payload_estimate)?, &config)
    }
}

/// The model the controller believes in: inertial parameters scaled by `1 + model_error`, plus a payload
/// estimate of `payload_kg` at the tip. Kinematics, limits, drives and friction are the arm's.
pub fn controller_model(model: &Model, model_error: f64, payload_kg: f64) -> Result<Model> {
    let mut m = if model_error != 0.0 {
        let pi = dynamic_params(model, FrictionColumns::None);
        let scaled: Vec<f64> = pi.iter().map(|p| p * (1.0 + model_error)).collect();
        model_with_params(model, &scaled)?
    } else {
        model.clone()
    };
    if payload_kg > 0.0 {
        m = m.with_payload(&tip_payload(model, payload_kg));
    }
    Ok(m)
}

/// A point mass of `mass_kg` at the origin of the tip link's frame, in the last body's frame.
pub fn tip_payload(model: &Model, mass_kg: f64) -> Inertia {
    let tip = &model.frames()[model.tip_frame()];
    Inertia::from_com(mass_kg, tip.placement().translation, Matrix3::zeros())
}
