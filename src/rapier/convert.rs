//! rapier's f32 glam types and the solver's f64 nalgebra types: the conversions of
//! [`crate::contact::parry::convert`] (rapier's poses and vectors are parry3d's).

pub use crate::contact::parry::convert::*;
