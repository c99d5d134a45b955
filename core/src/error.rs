//! The error type of rmc-core.

use thiserror::Error;

/// Everything that can go wrong in rmc-core; each variant names what was wrong.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The URDF could not be read or parsed.
    #[error("URDF: {message}")]
    Urdf {
        /// What the parser said.
        message: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The robot file (TOML) is malformed or has an unknown key.
    #[error("robot file: {message}")]
    RobotFile {
        /// What was wrong, as the TOML parser said it.
        message: String,
    },
    /// A link name that the URDF does not have.
    #[error("unknown link `{link}`")]
    UnknownLink {
        /// The name asked for.
        link: String,
    },
    /// A joint name that the URDF (or the model) does not have.
    #[error("unknown joint `{joint}`{hint}")]
    UnknownJoint {
        /// The name asked for.
        joint: String,
        /// Extra context (where the name came from).
        hint: String,
    },
    /// Two links or two joints share a name.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// "link" or "joint".
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// The link tree is not a tree.
    #[error("URDF structure: {message}")]
    Structure {
        /// What is wrong (no root, several roots, a link with two parents, a cycle).
        message: String,
    },
    /// The tip link is not below the base link.
    #[error("tip link `{tip}` is not below base link `{base}`")]
    TipNotBelowBase {
        /// Tip link.
        tip: String,
        /// Base link.
        base: String,
    },
    /// No movable joint between base and tip.
    #[error("no movable joint below base link `{base}`")]
    NoMovableJoint {
        /// Base link.
        base: String,
    },
    /// A movable joint that is not on the base→tip chain and not locked.
    #[error("joint `{joint}` is movable but not on the chain {base} → {tip}; lock it (--lock {joint}=VALUE) or choose another tip")]
    OffChainJoint {
        /// The joint.
        joint: String,
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// A mimic joint left movable.
    #[error("joint `{joint}` is a mimic joint; mimic joints are not supported: lock it (--lock {joint}=VALUE)")]
    MimicJoint {
        /// The joint.
        joint: String,
    },
    /// A joint type rmc does not model.
    #[error("joint `{joint}` has type {kind}, which is not supported (revolute, continuous, prismatic, fixed)")]
    UnsupportedJointType {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A joint axis of zero length.
    #[error("joint `{joint}` has a zero-length axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A link with a zero or negative mass but an inertial element.
    #[error("link `{link}` has non-positive mass {mass} kg")]
    NonPositiveMass {
        /// The link.
        link: String,
        /// The mass found (kg).
        mass: f64,
    },
    /// A rotational inertia that no rigid body can have.
    #[error("link `{link}` has a physically impossible inertia: {reason}")]
    InvalidInertia {
        /// The link.
        link: String,
        /// Which condition failed, with the principal moments.
        reason: String,
    },
    /// The last body of the chain carries no mass at all.
    #[error("link `{link}` (end of the chain) and everything fixed to it have no <inertial>: the mass matrix would be singular")]
    MissingInertial {
        /// The link.
        link: String,
    },
    /// A joint that cannot be locked as asked.
    #[error("cannot lock joint `{joint}`: {reason}")]
    BadLock {
        /// The joint.
        joint: String,
        /// Why not.
        reason: String,
    },
    /// A vector or matrix of the wrong size.
    #[error("{what}: expected length {expected}, got {actual}")]
    SizeMismatch {
        /// Which argument.
        what: &'static str,
        /// The length the model needs.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// A NaN or infinite value where a finite one is needed.
    #[error("{what}[{index}] is not finite ({value})")]
    NotFinite {
        /// Which argument.
        what: &'static str,
        /// Index of the first bad entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A frame name the model does not have.
    #[error("unknown frame `{frame}`")]
    UnknownFrame {
        /// The name asked for.
        frame: String,
    },
    /// A parameter outside its valid range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: String,
    },
    /// A gains-file or FMU parameter key that the law does not declare.
    #[error("unknown parameter `{key}` in [{table}] (known: {known})")]
    UnknownParameter {
        /// The law's table.
        table: String,
        /// The key given.
        key: String,
        /// The keys the law declares.
        known: String,
    },
    /// A parameter list of the wrong length.
    #[error("{name}: expected {expected} value(s) (a scalar applies to every joint), got {actual}")]
    ParameterLength {
        /// `table.key`.
        name: String,
        /// Values needed.
        expected: usize,
        /// Values given.
        actual: usize,
    },
    /// The gains file is malformed.
    #[error("gains file: {message}")]
    GainsFile {
        /// What was wrong.
        message: String,
    },
    /// A controller name that rmc does not have.
    #[error("unknown controller `{name}` (known: {known})")]
    UnknownController {
        /// The name given.
        name: String,
        /// The names rmc knows.
        known: String,
    },
    /// A controller method called in the wrong lifecycle state.
    #[error("controller: {call} called while {state}")]
    Lifecycle {
        /// The call.
        call: &'static str,
        /// The state it was in.
        state: &'static str,
    },
    /// A numerical failure inside a control law (a singular matrix, a non-finite command).
    #[error("{law}: {reason}")]
    Control {
        /// The law.
        law: &'static str,
        /// What failed.
        reason: String,
    },
    /// A matrix that must be positive definite is not (mass matrix with a massless subtree).
    #[error("{what} is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
    /// `M(q) + diag(armature)` of a loaded model is singular: a joint moves no inertia of its own.
    #[error(
        "the mass matrix M(q) + diag(armature) is singular: joint `{joint}` moves no inertia about or along its axis \
         (besides what the joints before it move); give the links it carries an <inertial>, or the joint an \
         armature in the robot file"
    )]
    SingularMassMatrix {
        /// The joint whose Cholesky pivot vanished.
        joint: String,
    },
    /// An elastic joint too stiff for the plant's integration step (explicit integration would diverge).
    #[error("joint `{joint}` is too stiff for the integration step h = {h} s: its fastest mode ω = {omega:.1} rad/s gives h·ω = {:.3} > {bound}; use at least {substeps} substeps per control period", h * omega)]
    StiffJoint {
        /// The joint with the fastest transmission mode.
        joint: String,
        /// Its eigenvalue magnitude at the initial configuration (rad/s).
        omega: f64,
        /// The integration step asked for (s).
        h: f64,
        /// The largest `h·ω` the integrator accepts.
        bound: f64,
        /// Substeps per control period that would satisfy the bound.
        substeps: u32,
    },
    /// The plant diverged: its state turned non-finite in a control period (the state is left as before
    /// the step), or grew so large that the controller's torque did.
    #[error("the plant diverged at t = {t} s, joint `{joint}` (q = {q}, q̇ = {qd}, τ = {tau}): {what}; likely cause: {cause}")]
    PlantDiverged {
        /// The first joint whose position or velocity is not finite (or the fastest one).
        joint: String,
        /// Time at the start of the step (s).
        t: f64,
        /// What was seen.
        what: String,
        /// Its position before the step (rad / m).
        q: f64,
        /// Its velocity before the step (rad/s / m/s).
        qd: f64,
        /// Its applied torque over the step (N·m / N).
        tau: f64,
        /// What most likely diverged, from the plant's stiffness analysis.
        cause: String,
    },
    /// A trajectory CSV file (`t,q_1..q_n`) with a row that cannot be used.
    #[error("trajectory CSV {file}, line {line}: {reason}")]
    TrajectoryCsv {
        /// The file path, or `(text)` when parsed from a string.
        file: String,
        /// 1-based line number of the offending row.
        line: usize,
        /// What was wrong with it.
        reason: String,
    },
    /// A trajectory that leaves a joint's position limits.
    #[error("trajectory leaves the limits of joint {joint} at t = {t} s: q = {q} is outside [{lower}, {upper}]")]
    TrajectoryOutsideLimits {
        /// 0-based joint index.
        joint: usize,
        /// Trajectory time of the first sample found outside (s).
        t: f64,
        /// The position there (rad or m).
        q: f64,
        /// Lower limit (rad or m).
        lower: f64,
        /// Upper limit (rad or m).
        upper: f64,
    },
    /// A trajectory whose first point is farther from a given (measured) position than allowed.
    #[error(
        "trajectory starts at q = {start} for joint {joint}, {measured} was measured: farther apart than {tolerance}"
    )]
    TrajectoryStartFar {
        /// 0-based joint index (the first one too far).
        joint: usize,
        /// The trajectory's position at t = 0 (rad or m).
        start: f64,
        /// The given position (rad or m).
        measured: f64,
        /// The allowed distance (rad or m).
        tolerance: f64,
    },
    /// Inverse kinematics did not reach a target within the tolerance.
    #[error("inverse kinematics: target {sample} (t = {t} s) not reached: residual {position:.3e} m, {orientation:.3e} rad (unreachable, or off the path the arm can follow from the previous solution)")]
    IkUnreachable {
        /// Index of the target sample.
        sample: usize,
        /// Its time (s).
        t: f64,
        /// Position residual `‖x_d − p(q)‖` (m).
        position: f64,
        /// Orientation residual `‖e_O‖` (rad; 0 for a position task).
        orientation: f64,
    },
}

/// Result with [`Error`](enum@Error).
pub type Result<T> = std::result::Result<T, Error>;

/// Checks the length of an input vector.
#[inline]
pub fn check_len(what: &'static str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() == expected {
        Ok(())
    } else {
        Err(Error::SizeMismatch { what, expected, actual: x.len() })
    }
}

/// Checks that every entry is finite.
#[inline]
pub fn check_finite(what: &'static str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NotFinite { what, index, value: x[index] }),
    }
}
