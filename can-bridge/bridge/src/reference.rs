//! The reference at enable: built once from the position `q_e` measured when every drive is
//! switched on, so that it starts where the arm is (`rmc sim`'s runs with `q_start = q_e`; see
//! [`crate::Reference`]). Allocates (once, before the brakes are released).

use rmc_core::trajectory::{check_start_near, DefaultRun, Hold, JointTrajectory, Quintic};

use crate::master::Master;
use crate::options::Reference;
use crate::report::Refusal;

impl Master {
    /// Builds [`Master::trajectory`] from the measured `q`; a trajectory starting too far from it
    /// is refused (the drive of the first joint too far, and why).
    pub(crate) fn build_reference(&mut self) -> Result<(), (usize, Refusal)> {
        let q = self.q.clone();
        let run = DefaultRun {
            q_start: q.clone(),
            q_goal: (0..self.n)
                .map(|i| (q[i] + DefaultRun::GOAL_STEP).max(self.band_lo[i]).min(self.band_hi[i]))
                .collect(),
            band_lo: self.band_lo.clone(),
            band_hi: self.band_hi.clone(),
        };
        let refuse = |joint: usize| Refusal::StartFar { joint, start: f64::NAN, measured: f64::NAN, tolerance: 0.0 };
        let trajectory = match &self.reference {
            Reference::Hold => match Hold::new(&q, 0.0) {
                Ok(h) => JointTrajectory::Hold(h),
                Err(_) => return Err((self.of_joint[0], refuse(0))),
            },
            Reference::Quintic => match Quintic::new(&q, &run.q_goal, DefaultRun::QUINTIC_MOTION) {
                Ok(t) => JointTrajectory::Quintic(t),
                Err(_) => return Err((self.of_joint[0], refuse(0))),
            },
            Reference::Sine => run.sine(),
            Reference::Excite => run.excite(),
            Reference::Trajectory { trajectory, tolerance } => match check_start_near(trajectory, &q, *tolerance) {
                Ok(()) => trajectory.clone(),
                Err(rmc_core::Error::TrajectoryStartFar { joint, start, measured, tolerance }) => {
                    let drive = self.of_joint.get(joint).copied().unwrap_or(0);
                    return Err((drive, Refusal::StartFar { joint, start, measured, tolerance }));
                }
                Err(_) => return Err((self.of_joint[0], refuse(0))),
            },
        };
        self.trajectory = Some(trajectory);
        Ok(())
    }
}
