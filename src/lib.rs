//! Safe set algorithm (Liu & Tomizuka, "Algorithmic Safety Measures for Intelligent Industrial
//! Co-Robots") for human-robot co-existence, packaged as FMI 2.0 co-simulation FMUs.
//!
//! The math (geometry, kinematics, safety index, QP, predictor) is plain safe Rust and knows
//! nothing of FMI. Each FMU model in [`models`] is a plain Rust type; [`fmi2`] is the only module
//! with `unsafe` code and wraps the models behind the FMI 2.0 C ABI.
#![deny(unsafe_code)]

mod builder;
pub mod documentation;
pub mod fmi_common;
pub mod geometry;
pub mod human;
pub mod math;
pub mod models;
pub mod packaging;
pub mod predict;
pub mod robot;
pub mod safety;

#[allow(unsafe_code)]
pub mod fmi2;
#[allow(unsafe_code)]
pub mod fmi3;
