//! `fmi2GetDirectionalDerivative` of the controller FMU: a central difference of the pure
//! [`Controller::output`](rmc_core::control::Controller::output) along the requested direction of the
//! inputs (see [`ControllerInstance::directional_derivative`] for the step and the error).

use super::{ControllerInstance, Signal};
use crate::ffi::refusal::{Answer, Refusal};
use crate::variables::{Binding, Variable};

impl ControllerInstance {
    /// `fmi2GetDirectionalDerivative`: `dv_unknown = (∂y/∂u) dv_known` for Real outputs `y` (`tau`,
    /// `e_norm`, `V`) and Real inputs `u`, by a central difference of the pure `Controller::output`
    /// along the direction: `(y(u + ε d) − y(u − ε d)) / (2ε)` with
    /// `ε = `[`FD_STEP`]` · max(1, ‖u‖∞) / ‖d‖∞` over the known inputs. The error is `O(ε²)` where the
    /// output is smooth (roundoff `≈ 1e-16 |y| / ε`); where it is not (the torque limit, soft stops,
    /// sliding mode's boundary layer, Coulomb friction's sign at `q̇_d = 0`) it is the mean slope over
    /// `[u − ε d, u + ε d]`. Between grid points the held command does not depend on the inputs: 0.
    /// Nothing changes: the inputs are put back, the state is untouched.
    pub fn directional_derivative(
        &mut self,
        unknown: &[&Variable],
        known: &[&Variable],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Answer {
        for v in unknown {
            if !matches!(v.binding, Binding::Tau(_) | Binding::ENorm | Binding::Lyapunov) {
                return Err(Refusal::error(format!("`{}` is not a Real output (tau, e_norm, V)", v.name)));
            }
        }
        let slots: Vec<(usize, usize)> = known
            .iter()
            .map(|v| signal_of(v.binding).ok_or_else(|| Refusal::error(format!("`{}` is not a Real input", v.name))))
            .collect::<Answer<_>>()?;
        if let Some(d) = dv_known.iter().find(|d| !d.is_finite()) {
            return Err(Refusal::error(format!("dvKnown holds {d}")));
        }
        self.outputs()?;
        let d_inf = dv_known.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        if d_inf == 0.0 || !self.clock.on_grid() {
            dv_unknown.fill(0.0);
            return Ok(());
        }
        let saved = self.inputs.clone();
        let u_inf = slots.iter().fold(0.0f64, |m, &(s, i)| m.max(saved[s][i].abs()));
        let eps = FD_STEP * u_inf.max(1.0) / d_inf;
        let mut sides = [vec![0.0; unknown.len()], vec![0.0; unknown.len()]];
        let mut result = Ok(());
        for (side, sign) in sides.iter_mut().zip([1.0, -1.0]) {
            for (&(s, i), d) in slots.iter().zip(dv_known) {
                self.inputs[s][i] = saved[s][i] + sign * eps * d;
            }
            self.preview_valid = false;
            match self.outputs() {
                Ok(o) => {
                    for (y, v) in side.iter_mut().zip(unknown) {
                        *y = match v.binding {
                            Binding::Tau(i) => o.tau[i],
                            Binding::ENorm => o.e_norm,
                            _ => o.lyapunov,
                        };
                    }
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
            self.inputs.clone_from(&saved);
        }
        self.inputs = saved;
        self.preview_valid = false;
        result?;
        for (out, (p, m)) in dv_unknown.iter_mut().zip(sides[0].iter().zip(&sides[1])) {
            *out = (p - m) / (2.0 * eps);
        }
        Ok(())
    }
}

/// The relative step of [`ControllerInstance::directional_derivative`]: `∛ε_f64`, which balances the
/// central difference's `O(ε²)` truncation against its `O(ε_f64/ε)` roundoff.
pub const FD_STEP: f64 = 6.055_454_452_393_343e-6;

/// The input slot and entry of an input variable.
pub(super) fn signal_of(b: Binding) -> Option<(usize, usize)> {
    let (s, i) = match b {
        Binding::Q(i) => (Signal::Q, i),
        Binding::Qd(i) => (Signal::Qd, i),
        Binding::QRef(i) => (Signal::QRef, i),
        Binding::QdRef(i) => (Signal::QdRef, i),
        Binding::QddRef(i) => (Signal::QddRef, i),
        Binding::XRef(k) => (Signal::XRef, k),
        Binding::XdRef(k) => (Signal::XdRef, k),
        Binding::XddRef(k) => (Signal::XddRef, k),
        _ => return None,
    };
    Some((s.slot(), i))
}
