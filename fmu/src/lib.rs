//! rmc-fmu
