//! CiA 402 power drive system state machine (CiA 402-2 §6.2 / IEC 61800-7-201 figure 2).
//!
//! ```text
//!  Start ─0→ Not ready to switch on ─1→ Switch on disabled ◀─15── Fault ◀─14── Fault reaction active
//!                                        │  ▲  ▲   ▲                               ▲ 13 (any state)
//!                                      2 │  │7 │10 │12
//!                                        ▼  │  │   │
//!                                   Ready to switch on ◀─6/8─┐
//!                                        │ 3                 │
//!                                        ▼                   │
//!                                     Switched on ──────────┘ ◀─5─┐
//!                                        │ 4                       │
//!                                        ▼                         │
//!                                  Operation enabled ──────────────┘ ─11→ Quick stop active (─16→ back)
//! ```
//!
//! Statusword decoding by mask (bits 0–3, 5, 6): not ready 0x4F→0x00, switch on disabled
//! 0x4F→0x40, ready to switch on 0x6F→0x21, switched on 0x6F→0x23, operation enabled
//! 0x6F→0x27, quick stop active 0x6F→0x07, fault reaction active 0x4F→0x0F, fault 0x4F→0x08.
//!
//! Controlword commands (bits 7, 3–0): shutdown `0xxx x110`, switch on `0xxx 0111`, enable
//! operation `0xxx 1111`, disable voltage `0xxx xx0x`, quick stop `0xxx x01x`, disable operation
//! `0xxx 0111`, fault reset = rising edge of bit 7.
//!
//! Both sides are pure functions: [`drive_transition`] (drive: state + controlword → next state)
//! and [`master_controlword`] (master: which controlword brings the drive to operation enabled).
//! Real-time: allocation-free.

use crate::error::CodecError;

/// The states of the CiA 402 power drive system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DriveState {
    /// Low-level power on, drive initialising; brake applied, drive function disabled.
    NotReadyToSwitchOn,
    /// Initialisation complete, parameters may be changed, no high voltage.
    SwitchOnDisabled,
    /// High voltage may be applied, drive function disabled.
    ReadyToSwitchOn,
    /// Power stage ready, drive function disabled.
    SwitchedOn,
    /// Drive function enabled: the drive follows its set-points.
    OperationEnabled,
    /// Quick stop function being executed (or, per 0x605A, held).
    QuickStopActive,
    /// A fault occurred and the fault reaction is being executed.
    FaultReactionActive,
    /// Fault; drive function disabled until a fault reset.
    Fault,
}

impl DriveState {
    /// All eight states.
    pub const ALL: [Self; 8] = [
        Self::NotReadyToSwitchOn,
        Self::SwitchOnDisabled,
        Self::ReadyToSwitchOn,
        Self::SwitchedOn,
        Self::OperationEnabled,
        Self::QuickStopActive,
        Self::FaultReactionActive,
        Self::Fault,
    ];

    /// Whether the power stage drives the motor (torque is applied) in this state.
    #[must_use]
    pub const fn torque_enabled(self) -> bool {
        matches!(self, Self::OperationEnabled | Self::QuickStopActive | Self::FaultReactionActive)
    }
}

/// The CiA 402 statusword (object 0x6041).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Statusword(pub u16);

impl Statusword {
    /// Bit 4: voltage enabled (high voltage applied).
    pub const VOLTAGE_ENABLED: u16 = 1 << 4;
    /// Bit 5: quick stop (active low).
    pub const QUICK_STOP: u16 = 1 << 5;
    /// Bit 7: warning.
    pub const WARNING: u16 = 1 << 7;
    /// Bit 9: remote (controlword is processed).
    pub const REMOTE: u16 = 1 << 9;
    /// Bit 10: target reached.
    pub const TARGET_REACHED: u16 = 1 << 10;
    /// Bit 11: internal limit active.
    pub const INTERNAL_LIMIT: u16 = 1 << 11;
    /// Bit 12 in CSP/CSV/CST: drive follows the command value.
    pub const FOLLOWS_COMMAND: u16 = 1 << 12;

    /// The state bits (bits 0–3, 5, 6) of `state`; OR further flags into it as needed.
    #[must_use]
    pub const fn for_state(state: DriveState) -> Self {
        Self(match state {
            DriveState::NotReadyToSwitchOn => 0x0000,
            DriveState::SwitchOnDisabled => 0x0040,
            DriveState::ReadyToSwitchOn => 0x0021,
            DriveState::SwitchedOn => 0x0023,
            DriveState::OperationEnabled => 0x0027,
            DriveState::QuickStopActive => 0x0007,
            DriveState::FaultReactionActive => 0x000F,
            DriveState::Fault => 0x0008,
        })
    }

    /// A statusword as a drive would send it: the state bits plus voltage enabled (in the
    /// states with high voltage), remote and, in operation enabled, "follows command".
    #[must_use]
    pub const fn typical(state: DriveState) -> Self {
        let base = Self::for_state(state).0 | Self::REMOTE;
        let extra = match state {
            DriveState::ReadyToSwitchOn | DriveState::SwitchedOn | DriveState::QuickStopActive => Self::VOLTAGE_ENABLED,
            DriveState::OperationEnabled => Self::VOLTAGE_ENABLED | Self::FOLLOWS_COMMAND,
            DriveState::FaultReactionActive => Self::VOLTAGE_ENABLED,
            _ => 0,
        };
        Self(base | extra)
    }

    /// Decodes the state by mask; a bit pattern of no state is an error.
    pub const fn state(self) -> Result<DriveState, CodecError> {
        let sw = self.0;
        Ok(match (sw & 0x4F, sw & 0x6F) {
            (0x00, _) => DriveState::NotReadyToSwitchOn,
            (0x40, _) => DriveState::SwitchOnDisabled,
            (0x0F, _) => DriveState::FaultReactionActive,
            (0x08, _) => DriveState::Fault,
            (_, 0x21) => DriveState::ReadyToSwitchOn,
            (_, 0x23) => DriveState::SwitchedOn,
            (_, 0x27) => DriveState::OperationEnabled,
            (_, 0x07) => DriveState::QuickStopActive,
            _ => return Err(CodecError::InvalidStatusword { statusword: sw }),
        })
    }

    /// Whether bit `mask` is set.
    #[must_use]
    pub const fn has(self, mask: u16) -> bool {
        self.0 & mask != 0
    }
}

/// The CiA 402 controlword (object 0x6040).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Controlword(pub u16);

impl Controlword {
    /// Bit 7: fault reset (acts on its rising edge).
    pub const FAULT_RESET: u16 = 1 << 7;
    /// Bit 8: halt.
    pub const HALT: u16 = 1 << 8;
    /// Shutdown, 0x06.
    pub const SHUTDOWN: Self = Self(0x0006);
    /// Switch on, 0x07.
    pub const SWITCH_ON: Self = Self(0x0007);
    /// Enable operation (switch on + enable operation), 0x0F.
    pub const ENABLE_OPERATION: Self = Self(0x000F);
    /// Disable voltage, 0x00.
    pub const DISABLE_VOLTAGE: Self = Self(0x0000);
    /// Quick stop, 0x02.
    pub const QUICK_STOP: Self = Self(0x0002);
    /// Disable operation, 0x07 (same bits as switch on).
    pub const DISABLE_OPERATION: Self = Self(0x0007);
    /// Fault reset, 0x80 (must follow a controlword with bit 7 clear).
    pub const FAULT_RESET_CMD: Self = Self(0x0080);

    /// The command in this controlword, given the previous one (for the bit-7 edge).
    ///
    /// A rising edge of bit 7 is a fault reset whatever bits 0–3 say. While bit 7 stays set
    /// without an edge no command is given (`None`), as the table of CiA 402 requires bit 7 = 0
    /// for every other command.
    #[must_use]
    pub const fn command(self, previous: Self) -> Option<Command> {
        let rising = self.0 & Self::FAULT_RESET != 0 && previous.0 & Self::FAULT_RESET == 0;
        if rising {
            return Some(Command::FaultReset);
        }
        if self.0 & Self::FAULT_RESET != 0 {
            return None;
        }
        let cw = self.0;
        Some(if cw & 0x02 == 0 {
            Command::DisableVoltage
        } else if cw & 0x04 == 0 {
            Command::QuickStop
        } else if cw & 0x01 == 0 {
            Command::Shutdown
        } else if cw & 0x08 == 0 {
            Command::SwitchOn
        } else {
            Command::EnableOperation
        })
    }
}

/// A device control command decoded from the controlword.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    /// `0xxx x110`: transitions 2, 6, 8.
    Shutdown,
    /// `0xxx 0111`: transition 3 (switch on) and 5 (disable operation).
    SwitchOn,
    /// `0xxx 1111`: transitions 4, 16 and 3+4.
    EnableOperation,
    /// `0xxx xx0x`: transitions 7, 9, 10, 12.
    DisableVoltage,
    /// `0xxx x01x`: transitions 7, 10, 11.
    QuickStop,
    /// Rising edge of bit 7: transition 15.
    FaultReset,
}

/// What happens after a quick stop (0x605A quick stop option code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum QuickStopOption {
    /// Codes 0–4: after stopping, go to switch on disabled (transition 12).
    #[default]
    ToSwitchOnDisabled,
    /// Codes 5–8: stay in quick stop active; enable operation returns (transition 16).
    StayInQuickStop,
}

impl QuickStopOption {
    /// From the 0x605A value.
    #[must_use]
    pub const fn from_code(code: i16) -> Self {
        if code >= 5 && code <= 8 {
            Self::StayInQuickStop
        } else {
            Self::ToSwitchOnDisabled
        }
    }
}

/// Internal events of the drive for one step of the state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct DriveEvents {
    /// A fault is present (new or persisting). Triggers transition 13; blocks transition 15.
    pub fault: bool,
    /// Initialisation finished (transition 1). Drives normally set this once after power on.
    pub initialised: bool,
    /// The fault reaction finished (transition 14).
    pub fault_reaction_done: bool,
    /// The quick stop ramp finished (transition 12 with [`QuickStopOption::ToSwitchOnDisabled`]).
    pub quick_stop_done: bool,
}

/// Drive side: the next state from `state`, the controlword just received `cw`, the previous
/// controlword `previous` (for the fault-reset edge) and the drive's internal `events`.
///
/// Transitions follow CiA 402-2 figure "state machine"; "switch on + enable operation" from
/// ready to switch on performs 3 + 4 directly. Real-time: allocation-free.
#[must_use]
pub const fn drive_transition(
    state: DriveState,
    previous: Controlword,
    cw: Controlword,
    events: DriveEvents,
    quick_stop: QuickStopOption,
) -> DriveState {
    use Command as C;
    use DriveState as S;
    // 13: a fault in any state but the fault states.
    if events.fault && !matches!(state, S::FaultReactionActive | S::Fault) {
        return S::FaultReactionActive;
    }
    let cmd = cw.command(previous);
    match state {
        S::NotReadyToSwitchOn => {
            if events.initialised {
                S::SwitchOnDisabled // 1
            } else {
                state
            }
        }
        S::SwitchOnDisabled => match cmd {
            Some(C::Shutdown) => S::ReadyToSwitchOn, // 2
            _ => state,
        },
        S::ReadyToSwitchOn => match cmd {
            Some(C::SwitchOn) => S::SwitchedOn,                            // 3
            Some(C::EnableOperation) => S::OperationEnabled,               // 3 + 4
            Some(C::DisableVoltage | C::QuickStop) => S::SwitchOnDisabled, // 7
            _ => state,
        },
        S::SwitchedOn => match cmd {
            Some(C::EnableOperation) => S::OperationEnabled,               // 4
            Some(C::Shutdown) => S::ReadyToSwitchOn,                       // 6
            Some(C::DisableVoltage | C::QuickStop) => S::SwitchOnDisabled, // 10
            _ => state,
        },
        S::OperationEnabled => match cmd {
            Some(C::SwitchOn) => S::SwitchedOn,             // 5
            Some(C::Shutdown) => S::ReadyToSwitchOn,        // 8
            Some(C::DisableVoltage) => S::SwitchOnDisabled, // 9
            Some(C::QuickStop) => S::QuickStopActive,       // 11
            _ => state,
        },
        S::QuickStopActive => match (cmd, quick_stop) {
            (Some(C::DisableVoltage), _) => S::SwitchOnDisabled, // 12
            (Some(C::EnableOperation), QuickStopOption::StayInQuickStop) => S::OperationEnabled, // 16
            (_, QuickStopOption::ToSwitchOnDisabled) if events.quick_stop_done => {
                S::SwitchOnDisabled // 12
            }
            _ => state,
        },
        S::FaultReactionActive => {
            if events.fault_reaction_done {
                S::Fault // 14
            } else {
                state
            }
        }
        S::Fault => match cmd {
            Some(C::FaultReset) if !events.fault => S::SwitchOnDisabled, // 15
            _ => state,
        },
    }
}

/// Master side: the controlword to send next so that a drive reported in `state` reaches
/// operation enabled, given the controlword `last_sent` in the previous cycle.
///
/// The path is 2 → 3 → 4 (shutdown, switch on, enable operation); from quick stop active the
/// master disables voltage (12), which works whatever 0x605A says; from fault it produces the
/// rising edge of bit 7 (first bit 7 low, then 0x80). In operation enabled it keeps sending
/// enable operation. Real-time: allocation-free.
#[must_use]
pub const fn master_controlword(state: DriveState, last_sent: Controlword) -> Controlword {
    use DriveState as S;
    match state {
        S::NotReadyToSwitchOn | S::FaultReactionActive => Controlword::DISABLE_VOLTAGE,
        S::SwitchOnDisabled => Controlword::SHUTDOWN,
        S::ReadyToSwitchOn => Controlword::SWITCH_ON,
        S::SwitchedOn | S::OperationEnabled => Controlword::ENABLE_OPERATION,
        S::QuickStopActive => Controlword::DISABLE_VOLTAGE,
        S::Fault => {
            if last_sent.0 & Controlword::FAULT_RESET != 0 {
                Controlword::DISABLE_VOLTAGE
            } else {
                Controlword::FAULT_RESET_CMD
            }
        }
    }
}

/// A drive's state machine with the memory it needs (the previous controlword).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DriveStateMachine {
    /// The current state.
    pub state: DriveState,
    /// The last controlword received.
    pub previous: Controlword,
    /// Quick stop behaviour (0x605A).
    pub quick_stop: QuickStopOption,
}

impl Default for DriveStateMachine {
    fn default() -> Self {
        Self { state: DriveState::NotReadyToSwitchOn, previous: Controlword(0), quick_stop: QuickStopOption::default() }
    }
}

impl DriveStateMachine {
    /// Applies controlword `cw` and `events`; returns the new state.
    pub fn step(&mut self, cw: Controlword, events: DriveEvents) -> DriveState {
        self.state = drive_transition(self.state, self.previous, cw, events, self.quick_stop);
        self.previous = cw;
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statusword_masks() {
        let cases = [
            (0x0000, DriveState::NotReadyToSwitchOn),
            (0x0040, DriveState::SwitchOnDisabled),
            (0x0021, DriveState::ReadyToSwitchOn),
            (0x0023, DriveState::SwitchedOn),
            (0x0027, DriveState::OperationEnabled),
            (0x0007, DriveState::QuickStopActive),
            (0x000F, DriveState::FaultReactionActive),
            (0x0008, DriveState::Fault),
            // Typical values with extra bits (remote, voltage enabled, warning, ...)
            (0x0250, DriveState::SwitchOnDisabled),
            (0x1637, DriveState::OperationEnabled),
            (0x0231, DriveState::ReadyToSwitchOn),
            (0x0218, DriveState::Fault),
            (0x0030, DriveState::NotReadyToSwitchOn),
        ];
        for (sw, st) in cases {
            assert_eq!(Statusword(sw).state().unwrap(), st, "0x{sw:04X}");
        }
        for st in DriveState::ALL {
            assert_eq!(Statusword::for_state(st).state().unwrap(), st);
            assert_eq!(Statusword::typical(st).state().unwrap(), st);
        }
        assert!(matches!(Statusword(0x0001).state(), Err(CodecError::InvalidStatusword { statusword: 1 })));
    }

    #[test]
    fn controlword_commands() {
        let p = Controlword(0);
        assert_eq!(Controlword(0x06).command(p), Some(Command::Shutdown));
        assert_eq!(Controlword(0x0E).command(p), Some(Command::Shutdown));
        assert_eq!(Controlword(0x07).command(p), Some(Command::SwitchOn));
        assert_eq!(Controlword(0x0F).command(p), Some(Command::EnableOperation));
        assert_eq!(Controlword(0x00).command(p), Some(Command::DisableVoltage));
        assert_eq!(Controlword(0x0D).command(p), Some(Command::DisableVoltage));
        assert_eq!(Controlword(0x02).command(p), Some(Command::QuickStop));
        assert_eq!(Controlword(0x0B).command(p), Some(Command::QuickStop));
        assert_eq!(Controlword(0x80).command(p), Some(Command::FaultReset));
        assert_eq!(Controlword(0x8F).command(p), Some(Command::FaultReset));
        // bit 7 held high: no edge, no command
        assert_eq!(Controlword(0x80).command(Controlword(0x80)), None);
    }

    #[test]
    fn standard_enable_sequence() {
        let mut sm = DriveStateMachine::default();
        let init = DriveEvents { initialised: true, ..DriveEvents::default() };
        assert_eq!(sm.step(Controlword(0), init), DriveState::SwitchOnDisabled);
        assert_eq!(sm.step(Controlword::SHUTDOWN, DriveEvents::default()), DriveState::ReadyToSwitchOn);
        assert_eq!(sm.step(Controlword::SWITCH_ON, DriveEvents::default()), DriveState::SwitchedOn);
        assert_eq!(sm.step(Controlword::ENABLE_OPERATION, DriveEvents::default()), DriveState::OperationEnabled);
        assert_eq!(sm.step(Controlword::QUICK_STOP, DriveEvents::default()), DriveState::QuickStopActive);
        let done = DriveEvents { quick_stop_done: true, ..DriveEvents::default() };
        assert_eq!(sm.step(Controlword::QUICK_STOP, done), DriveState::SwitchOnDisabled);
    }

    #[test]
    fn fault_and_reset_edge() {
        let mut sm = DriveStateMachine { state: DriveState::OperationEnabled, ..Default::default() };
        let fault = DriveEvents { fault: true, ..DriveEvents::default() };
        assert_eq!(sm.step(Controlword::ENABLE_OPERATION, fault), DriveState::FaultReactionActive);
        let done = DriveEvents { fault: true, fault_reaction_done: true, ..DriveEvents::default() };
        assert_eq!(sm.step(Controlword::ENABLE_OPERATION, done), DriveState::Fault);
        // Reset while the fault persists: stays.
        assert_eq!(sm.step(Controlword::FAULT_RESET_CMD, fault), DriveState::Fault);
        // Fault gone but bit 7 still high: no edge, stays.
        assert_eq!(sm.step(Controlword::FAULT_RESET_CMD, DriveEvents::default()), DriveState::Fault);
        assert_eq!(sm.step(Controlword(0), DriveEvents::default()), DriveState::Fault);
        assert_eq!(sm.step(Controlword::FAULT_RESET_CMD, DriveEvents::default()), DriveState::SwitchOnDisabled);
    }

    #[test]
    fn quick_stop_option_16() {
        let s = drive_transition(
            DriveState::QuickStopActive,
            Controlword(2),
            Controlword::ENABLE_OPERATION,
            DriveEvents::default(),
            QuickStopOption::StayInQuickStop,
        );
        assert_eq!(s, DriveState::OperationEnabled);
        assert_eq!(QuickStopOption::from_code(6), QuickStopOption::StayInQuickStop);
        assert_eq!(QuickStopOption::from_code(2), QuickStopOption::ToSwitchOnDisabled);
    }

    /// The master's controlwords bring a drive from every state to operation enabled.
    #[test]
    fn master_reaches_operation_enabled_from_every_state() {
        for start in DriveState::ALL {
            for qs in [QuickStopOption::ToSwitchOnDisabled, QuickStopOption::StayInQuickStop] {
                for prev in [Controlword(0), Controlword(0x80), Controlword(0x0F)] {
                    let mut sm = DriveStateMachine { state: start, previous: prev, quick_stop: qs };
                    let ev = DriveEvents { initialised: true, fault_reaction_done: true, ..Default::default() };
                    let mut last = prev;
                    let mut steps = 0;
                    while sm.state != DriveState::OperationEnabled {
                        let cw = master_controlword(sm.state, last);
                        sm.step(cw, ev);
                        last = cw;
                        steps += 1;
                        assert!(steps <= 8, "stuck from {start:?}: {:?}", sm.state);
                    }
                }
            }
        }
    }
}
