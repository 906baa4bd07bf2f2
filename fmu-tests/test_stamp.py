"""The FMU that `ema-size size` stamps for the sized rudder actuator: it validates, its XML
start values are what the binary holds after instantiation (read from its resources/), and
simulating it reproduces the in-process verification the tool reported."""
import json
import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.util import read_csv
from fmpy.validation import validate_fmu

from conftest import Slave, simulate, piecewise_input, step_figures


@pytest.fixture(scope="module")
def stamped(sized, tmp_path_factory):
    fmu = sized / "EMA.fmu"
    return fmu, pathlib.Path(extract(str(fmu), str(tmp_path_factory.mktemp("stamped")))), read_model_description(str(fmu))


@pytest.fixture(scope="module")
def report(sized):
    return json.loads((sized / "report.json").read_text())


def test_stamped_fmu_validates(stamped):
    fmu, _, _ = stamped
    assert validate_fmu(str(fmu)) == []


def test_stamped_design_is_the_reported_one_and_differs_from_the_baseline(stamped, report):
    _, _, md = stamped
    start = {v.name: v.start for v in md.modelVariables if v.causality == "parameter"}
    for name, value in report["design"].items():
        assert float(start[name]) == pytest.approx(value, rel=1e-15), name
    assert float(start["motor_stall_torque"]) != 8.0 or float(start["screw_lead"]) != 0.010, \
        "the stamped design is the baseline: the sizing did not reach the FMU"


def test_start_values_are_what_the_instance_holds(stamped):
    _, unzipped, md = stamped
    s = Slave(unzipped, md, initialize=False)
    try:
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        diffs = []
        for v in md.modelVariables:
            if v.causality != "parameter":
                continue
            got = s.get(v.name)
            want = {"Real": float, "Integer": int}.get(v.type, lambda x: x in ("true", "1"))(v.start)
            if got != want:
                diffs.append((v.name, v.start, got))
        assert diffs == []
    finally:
        s.fmu.freeInstance()


def test_simulation_reproduces_the_in_process_verification(stamped, sized, report):
    _, unzipped, md = stamped
    case = report["case"]
    theta_ref, hinge = case["step_command"]["value"], case["hinge_moment"]["value"]
    ref = read_csv(str(sized / "verification.csv"))
    stop = float(ref["time"][-1])
    inputs = piecewise_input(stop, {"theta_ref": theta_ref, "hinge_moment": hinge,
                                    "supply_voltage": case["supply_voltage"]["value"],
                                    "temperature": case["temperature"]["value"]})
    res = simulate(unzipped, md, inputs=inputs, stop_time=stop, output_interval=1e-3,
                   outputs=["theta", "theta_dot", "screw_force", "supply_power"])
    assert len(res) == len(ref)
    assert np.max(np.abs(res["theta"] - ref["theta"])) < 1e-9
    assert np.max(np.abs(res["screw_force"] - ref["screw_force"])) < 1e-3
    f = step_figures(res["time"], res["theta"], theta_ref, res["theta_dot"])
    v = report["verification"]
    assert f.settling_time == pytest.approx(v["settling_time_s"], abs=2e-3)
    assert np.degrees(np.max(np.abs(res["theta_dot"]))) == pytest.approx(v["max_rate_deg_s"], rel=1e-6)
    assert v["pass"] is True
