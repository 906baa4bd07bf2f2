"""EMA.ssp, the SSP 1.0 package ``ema-size size`` writes next to EMA.fmu, through the two SSP
importers at hand.

- libcosim (libcosimpy 0.0.6, ``CosimExecution.from_ssp_file``) loads the .ssp archive, takes
  its step size from the SSD's OSP annotation, applies the parameter set bound to the component
  and runs it: on the rudder case it gives the trajectory fmpy gives on the FMU alone, and a
  changed parameter set reaches the FMU.
- fmpy 0.3.32 (``fmpy.ssp``): ``read_ssd`` validates SystemStructure.ssd and the bound .ssv
  against the SSP 1.0 schemas it ships and reads the system, the component, its connectors,
  units and parameter set. Its ``simulate_ssp`` cannot run this package: its
  ``get_connections`` needs every component input connector to be connected (an unconnected
  one ends in ``UnboundLocalError``); besides, it starts every connector at 0.0 and writes each
  input connector to the FMU before every step (so supply_voltage = 0 V and temperature = 0 K,
  which the FMU refuses), and it ignores the SSD's ParameterBindings (parameters only through
  its own ``parameter_set`` argument, with names prefixed by the component path). The
  workaround shown here: read the parameter set with ``read_ssd`` and pass it to
  ``simulate_fmu`` as start values.
"""
import pathlib
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description

from conftest import (CASE_DT, CASE_HINGE_MOMENT, CASE_STOP, CASE_THETA_REF, case_study_input,
                      isolated, simulate)

STEP_NS = 1_000_000


@pytest.fixture(scope="module")
def fmu_alone(sized, tmp_path_factory):
    """The sized FMU, extracted, with fmpy's model description."""
    fmu = sized / "EMA.fmu"
    return pathlib.Path(extract(str(fmu), str(tmp_path_factory.mktemp("ssp-fmu")))), \
        read_model_description(str(fmu))


def _with_parameter(ssp: pathlib.Path, out: pathlib.Path, name: str, value: float):
    """A copy of `ssp` whose parameter set gives `name` the value `value`."""
    with zipfile.ZipFile(ssp) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    ssv = entries["resources/EMA.ssv"].decode()
    start = ssv.index(f'<ssv:Parameter name="{name}">')
    value_at = ssv.index('value="', start) + len('value="')
    end = ssv.index('"', value_at)
    entries["resources/EMA.ssv"] = (ssv[:value_at] + repr(value) + ssv[end:]).encode()
    with zipfile.ZipFile(out, "w") as z:
        for n, b in entries.items():
            z.writestr(n, b)
    return out


def _run_ssp(ssp, vr, observe):
    """The rudder case through libcosim's SSP loader: theta_ref and hinge_moment set as
    initial values, `observe` (value references) read after every step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(str(ssp))
    assert ex.num_slaves() == 1
    index = ex.slave_index_from_instance_name("EMA")
    assert index >= 0, get_last_error_message()
    observer = CosimObserver.create_last_value()
    assert ex.add_observer(observer=observer)
    assert ex.real_initial_value(index, vr["theta_ref"], CASE_THETA_REF), get_last_error_message()
    assert ex.real_initial_value(index, vr["hinge_moment"], CASE_HINGE_MOMENT)
    n = int(round(CASE_STOP / CASE_DT))
    times, values = np.empty(n), np.empty((n, len(observe)))
    for k in range(n):
        assert ex.step(), f"libcosim step {k + 1}: {get_last_error_message()}"
        times[k] = ex.status().current_time * 1e-9
        values[k] = observer.last_real_values(index, observe)
    return times, values


@isolated
def test_libcosim_runs_the_ssp_like_fmpy_runs_the_fmu_alone(sized, fmu_alone):
    unzipped, md = fmu_alone
    vr = {v.name: v.valueReference for v in md.modelVariables}
    times, values = _run_ssp(sized / "EMA.ssp", vr, [vr["theta"], vr["screw_force"]])
    # the step size came from the SSD (1 ms): 1500 steps to 1.5 s
    assert np.allclose(times, CASE_DT * np.arange(1, len(times) + 1), rtol=0, atol=1e-12)
    alone = simulate(unzipped, md, inputs=case_study_input(), outputs=["theta", "screw_force"])
    assert np.allclose(alone["time"][1:], times, rtol=0, atol=1e-9)
    d_theta = np.abs(values[:, 0] - alone["theta"][1:])
    print(f"libcosim SSP vs fmpy FMU alone: max |dtheta| = {d_theta.max():.3e} rad")
    assert d_theta.max() < 1e-9
    assert np.max(np.abs(values[:, 1] - alone["screw_force"][1:])) < 1e-6
    assert values[-1, 0] > 0.9 * CASE_THETA_REF, "the surface moved to the command"


@isolated
def test_the_parameter_set_reaches_the_fmu(sized, fmu_alone, tmp_path):
    """A parameter set with a 50 % larger rotor inertia: libcosim reads that value back from
    the FMU, and the trajectory is fmpy's with that start value, not the design's."""
    unzipped, md = fmu_alone
    vr = {v.name: v.valueReference for v in md.modelVariables}
    design = float(next(v.start for v in md.modelVariables if v.name == "motor_inertia"))
    heavier = 1.5 * design
    ssp = _with_parameter(sized / "EMA.ssp", tmp_path / "heavier.ssp", "motor_inertia", heavier)
    _, values = _run_ssp(ssp, vr, [vr["theta"], vr["motor_inertia"]])
    assert np.all(values[:, 1] == heavier)
    alone = simulate(unzipped, md, inputs=case_study_input(), start_values={
        "motor_inertia": heavier}, outputs=["theta"])
    assert np.max(np.abs(values[:, 0] - alone["theta"][1:])) < 1e-9
    design_run = simulate(unzipped, md, inputs=case_study_input(), outputs=["theta"])
    assert np.max(np.abs(values[:, 0] - design_run["theta"][1:])) > 1e-4


def test_fmpy_reads_and_validates_the_ssd_and_its_parameter_set(sized, fmu_alone):
    from fmpy.ssp.ssd import read_ssd

    _, md = fmu_alone
    ssd = read_ssd(str(sized / "EMA.ssp"), validate=True)  # raises on a schema violation
    assert ssd.version == "1.0"
    (component,) = ssd.system.elements
    assert (component.name, component.source) == ("EMA", "resources/EMA.fmu")
    kinds = {c.name: c.kind for c in component.connectors}
    expected = {v.name: v.causality for v in md.modelVariables
                if v.causality in ("input", "output", "parameter")}
    assert kinds == expected
    units = {u.name: (u.kg, u.m, u.s, u.A, u.K, u.rad) for u in ssd.units}
    fmu_units = {u.name: (u.baseUnit.kg, u.baseUnit.m, u.baseUnit.s, u.baseUnit.A, u.baseUnit.K,
                          u.baseUnit.rad) for u in md.unitDefinitions}
    used = {v.unit for v in md.modelVariables if v.type == "Real" and v.name in expected}
    assert {u: units[u] for u in used} == {u: fmu_units[u] for u in used}
    (binding,) = component.parameterBindings
    assert binding.source == "resources/EMA.ssv"
    (parameter_set,) = binding.parameterValues
    values = {p.name: (p.type, p.value) for p in parameter_set.parameters}
    starts = {v.name: (v.type, v.start) for v in md.modelVariables if v.causality == "parameter"}
    assert values == starts


def test_fmpy_simulate_ssp_cannot_run_a_component_with_unconnected_inputs(sized):
    """fmpy 0.3.32's limit, as the module docstring says: kept as a test so that an fmpy that
    lifts it is noticed (and the README updated)."""
    from fmpy.ssp.simulation import simulate_ssp

    with pytest.raises(UnboundLocalError, match="start_p"):
        simulate_ssp(str(sized / "EMA.ssp"), stop_time=0.01, step_size=1e-3)


def test_fmpy_runs_the_packaged_fmu_with_the_parameter_set(sized, fmu_alone, tmp_path):
    """The workaround for fmpy users: the .ssv through read_ssd as start values of the FMU
    inside the package; same trajectory as the stamped FMU alone."""
    from fmpy.ssp.ssd import read_ssd

    unzipped, md = fmu_alone
    ssp_dir = tmp_path / "ssp"
    shutil.unpack_archive(str(sized / "EMA.ssp"), str(ssp_dir), "zip")
    (component,) = read_ssd(str(sized / "EMA.ssp")).system.elements
    convert = {"Real": float, "Integer": int, "Boolean": lambda s: s == "true"}
    start_values = {p.name: convert[p.type](p.value)
                    for p in component.parameterBindings[0].parameterValues[0].parameters}
    packaged = pathlib.Path(extract(str(ssp_dir / component.source), str(tmp_path / "fmu")))
    res = simulate(packaged, md, inputs=case_study_input(), start_values=start_values,
                   outputs=["theta"])
    alone = simulate(unzipped, md, inputs=case_study_input(), outputs=["theta"])
    assert np.max(np.abs(res["theta"] - alone["theta"])) == 0.0
