//! EMA: the bond-graph model of a flight-control electromechanical actuator, built as the
//! FMU's shared library (`binaries/linux64/EMA.so`).
//!
//! - [`model`]: the elements (one constitutive law each), their assembly into the actuator's
//!   state equations, the controller, the solver, the energy accounting, and [`model::EmaModel`]
//!   behind the FMI contract ([`fmi_export::contract::FmuModel`]).
//! - The FMI C API comes from [`fmi_export`], generic over the model; this crate only names the
//!   model it exports. The sizing tool (`crates/ema-size`) uses this crate as a library.

pub mod model;

// The FMU's C symbols for the EMA model: FMI 2.0 (fmi2Instantiate, fmi2DoStep, ...) and
// FMI 3.0 (fmi3InstantiateCoSimulation, fmi3DoStep, ...), one binary for both FMUs.
fmi_export::export_fmi2!(model::EmaModel, model_exchange);
fmi_export::export_fmi3!(model::EmaModel);
