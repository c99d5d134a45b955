//! rmc-can
