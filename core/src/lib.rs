//! rmc-core
