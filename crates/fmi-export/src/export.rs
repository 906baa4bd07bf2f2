//! [`export_fmi2!`](crate::export_fmi2): the C symbols of an FMU.

/// Defines every function of the FMI 2.0 API for the model type `$Model`, as
/// `pub unsafe extern "C" fn fmi2…` with the fmi-sys signatures, each delegating to
/// [`fmi_export::ffi`](crate::ffi). Every signature is checked at compile time against the
/// `fmi2…TYPE` of the standard's header.
///
/// - `export_fmi2!(Model)`: the common and the Co-Simulation functions; `fmi2Instantiate`
///   refuses `fmi2ModelExchange`.
/// - `export_fmi2!(Model, model_exchange)`: also the Model Exchange functions, for a model
///   that implements [`ModelExchange`](crate::contract::ModelExchange); one binary, both
///   interfaces (`<ModelExchange>` and `<CoSimulation>` with the same `modelIdentifier`).
///
/// Invoke it once, in the crate that is built as the FMU's shared library (the EMA's
/// `src/lib.rs` does `fmi_export::export_fmi2!(crate::model::EmaModel, model_exchange);`).
/// The integration tests of this crate export their fixture models the same way and call the
/// C symbols.
#[macro_export]
macro_rules! export_fmi2 {
    (@emit $(#[$attr:meta])* ; $model:ty ; $instantiate:ident) => {
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::ffi::get_types_platform()
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::ffi::get_version()
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::sys::fmi2Component,
            logging_on: $crate::sys::fmi2Boolean,
            n_categories: usize,
            categories: *const $crate::sys::fmi2String,
        ) -> $crate::sys::fmi2Status {
            unsafe {
                $crate::ffi::set_debug_logging::<$model>(c, logging_on, n_categories, categories)
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::sys::fmi2String,
            fmu_type: $crate::sys::fmi2Type,
            fmu_guid: $crate::sys::fmi2String,
            fmu_resource_location: $crate::sys::fmi2String,
            functions: *const $crate::sys::fmi2CallbackFunctions,
            visible: $crate::sys::fmi2Boolean,
            logging_on: $crate::sys::fmi2Boolean,
        ) -> $crate::sys::fmi2Component {
            unsafe {
                $crate::ffi::$instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::sys::fmi2Component) {
            unsafe { $crate::ffi::free_instance::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::sys::fmi2Component,
            tolerance_defined: $crate::sys::fmi2Boolean,
            tolerance: $crate::sys::fmi2Real,
            start_time: $crate::sys::fmi2Real,
            stop_time_defined: $crate::sys::fmi2Boolean,
            stop_time: $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe {
                $crate::ffi::setup_experiment::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::enter_initialization_mode::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::exit_initialization_mode::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::terminate::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::reset::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_real::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::sys::fmi2Integer,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_integer::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::sys::fmi2Boolean,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_boolean::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::sys::fmi2String,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_string::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_real::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::sys::fmi2Integer,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_integer::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::sys::fmi2Boolean,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_boolean::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::sys::fmi2String,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_string::<$model>(c, vr, nvr, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::sys::fmi2Component,
            fmu_state: *mut $crate::sys::fmi2FMUstate,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_fmu_state::<$model>(c, fmu_state) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::sys::fmi2Component,
            fmu_state: $crate::sys::fmi2FMUstate,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_fmu_state::<$model>(c, fmu_state) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::sys::fmi2Component,
            fmu_state: *mut $crate::sys::fmi2FMUstate,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::free_fmu_state::<$model>(c, fmu_state) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::sys::fmi2Component,
            fmu_state: $crate::sys::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::serialized_fmu_state_size::<$model>(c, fmu_state, size) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::sys::fmi2Component,
            fmu_state: $crate::sys::fmi2FMUstate,
            serialized_state: *mut $crate::sys::fmi2Byte,
            size: usize,
        ) -> $crate::sys::fmi2Status {
            unsafe {
                $crate::ffi::serialize_fmu_state::<$model>(c, fmu_state, serialized_state, size)
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::sys::fmi2Component,
            serialized_state: *const $crate::sys::fmi2Byte,
            size: usize,
            fmu_state: *mut $crate::sys::fmi2FMUstate,
        ) -> $crate::sys::fmi2Status {
            unsafe {
                $crate::ffi::deserialize_fmu_state::<$model>(c, serialized_state, size, fmu_state)
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::sys::fmi2Component,
            _v_unknown_ref: *const $crate::sys::fmi2ValueReference,
            _n_unknown: usize,
            _v_known_ref: *const $crate::sys::fmi2ValueReference,
            _n_known: usize,
            _dv_known: *const $crate::sys::fmi2Real,
            _dv_unknown: *mut $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_directional_derivative::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::sys::fmi2Component,
            _vr: *const $crate::sys::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::sys::fmi2Integer,
            _value: *const $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_real_input_derivatives::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::sys::fmi2Component,
            _vr: *const $crate::sys::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::sys::fmi2Integer,
            _value: *mut $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_real_output_derivatives::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::sys::fmi2Component,
            current_communication_point: $crate::sys::fmi2Real,
            communication_step_size: $crate::sys::fmi2Real,
            no_set_fmu_state_prior_to_current_point: $crate::sys::fmi2Boolean,
        ) -> $crate::sys::fmi2Status {
            unsafe {
                $crate::ffi::do_step::<$model>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                )
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::cancel_step::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind,
            value: *mut $crate::sys::fmi2Status,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_status::<$model>(c, s, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind,
            value: *mut $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_real_status::<$model>(c, s, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind,
            value: *mut $crate::sys::fmi2Integer,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_integer_status::<$model>(c, s, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind,
            value: *mut $crate::sys::fmi2Boolean,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_boolean_status::<$model>(c, s, value) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind,
            value: *mut $crate::sys::fmi2String,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_string_status::<$model>(c, s, value) }
        }

        // Every signature must be the one of the standard's header.
        const _: () = {
            use $crate::sys as s;
            let _: s::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            let _: s::fmi2GetVersionTYPE = Some(fmi2GetVersion);
            let _: s::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            let _: s::fmi2InstantiateTYPE = Some(fmi2Instantiate);
            let _: s::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            let _: s::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            let _: s::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
            let _: s::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
            let _: s::fmi2TerminateTYPE = Some(fmi2Terminate);
            let _: s::fmi2ResetTYPE = Some(fmi2Reset);
            let _: s::fmi2GetRealTYPE = Some(fmi2GetReal);
            let _: s::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            let _: s::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            let _: s::fmi2GetStringTYPE = Some(fmi2GetString);
            let _: s::fmi2SetRealTYPE = Some(fmi2SetReal);
            let _: s::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            let _: s::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            let _: s::fmi2SetStringTYPE = Some(fmi2SetString);
            let _: s::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            let _: s::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            let _: s::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            let _: s::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
            let _: s::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
            let _: s::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
            let _: s::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
            let _: s::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
            let _: s::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
            let _: s::fmi2DoStepTYPE = Some(fmi2DoStep);
            let _: s::fmi2CancelStepTYPE = Some(fmi2CancelStep);
            let _: s::fmi2GetStatusTYPE = Some(fmi2GetStatus);
            let _: s::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            let _: s::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            let _: s::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            let _: s::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        };
    };
    (@me $(#[$attr:meta])* ; $model:ty) => {
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterEventMode(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::enter_event_mode::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: $crate::sys::fmi2Component,
            event_info: *mut $crate::sys::fmi2EventInfo,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::new_discrete_states::<$model>(c, event_info) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
            c: $crate::sys::fmi2Component,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::enter_continuous_time_mode::<$model>(c) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: $crate::sys::fmi2Component,
            no_set_fmu_state_prior_to_current_point: $crate::sys::fmi2Boolean,
            enter_event_mode: *mut $crate::sys::fmi2Boolean,
            terminate_simulation: *mut $crate::sys::fmi2Boolean,
        ) -> $crate::sys::fmi2Status {
            unsafe {
                $crate::ffi::completed_integrator_step::<$model>(
                    c,
                    no_set_fmu_state_prior_to_current_point,
                    enter_event_mode,
                    terminate_simulation,
                )
            }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetTime(
            c: $crate::sys::fmi2Component,
            time: $crate::sys::fmi2Real,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_time::<$model>(c, time) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: $crate::sys::fmi2Component,
            x: *const $crate::sys::fmi2Real,
            nx: usize,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::set_continuous_states::<$model>(c, x, nx) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: $crate::sys::fmi2Component,
            derivatives: *mut $crate::sys::fmi2Real,
            nx: usize,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_derivatives::<$model>(c, derivatives, nx) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: $crate::sys::fmi2Component,
            event_indicators: *mut $crate::sys::fmi2Real,
            ni: usize,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_event_indicators::<$model>(c, event_indicators, ni) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: $crate::sys::fmi2Component,
            x: *mut $crate::sys::fmi2Real,
            nx: usize,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_continuous_states::<$model>(c, x, nx) }
        }

        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: $crate::sys::fmi2Component,
            x_nominal: *mut $crate::sys::fmi2Real,
            nx: usize,
        ) -> $crate::sys::fmi2Status {
            unsafe { $crate::ffi::get_nominals_of_continuous_states::<$model>(c, x_nominal, nx) }
        }

        const _: () = {
            use $crate::sys as s;
            let _: s::fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
            let _: s::fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
            let _: s::fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
            let _: s::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
            let _: s::fmi2SetTimeTYPE = Some(fmi2SetTime);
            let _: s::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
            let _: s::fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
            let _: s::fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
            let _: s::fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
            let _: s::fmi2GetNominalsOfContinuousStatesTYPE =
                Some(fmi2GetNominalsOfContinuousStates);
        };
    };
    ($model:ty) => {
        $crate::export_fmi2!(@emit #[unsafe(no_mangle)] ; $model ; instantiate);
    };
    ($model:ty, model_exchange) => {
        $crate::export_fmi2!(@emit #[unsafe(no_mangle)] ; $model ; instantiate_any);
        $crate::export_fmi2!(@me #[unsafe(no_mangle)] ; $model);
    };
}
