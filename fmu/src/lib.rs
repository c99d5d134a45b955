//! rmc-fmu: the FMI 2.0 co-simulation FMUs of the rmc controller and arm plant.
//!
//! Not built yet: this crate is reserved by the workspace layout and filled by the FMU issue, on top of
//! `rmc-core` (the controller laws and `plant::Plant`, whose state serializes with serde for
//! `fmi2GetFMUstate`/`fmi2SerializeFMUstate`). It exports no FMI functions today.
