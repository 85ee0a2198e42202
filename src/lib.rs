#![doc = "rodchain"]
pub mod math;
pub mod rod;
pub mod solve;
