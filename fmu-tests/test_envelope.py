"""Issue 7's "done when": through fmpy, with the ema-brief section 6.1 figures computed here in
Python from the FMU's outputs (conftest.step_figures, not the tool's code), the rudder FMU that
`ema-size size` stamps meets every response requirement of its own case in every corner of the
case's [envelope] (temperature and bus-voltage extremes and the design point; every load
fraction opposing and aiding), and its small steps of [small_signal] overshoot < 10 %, at the
temperature extremes too."""
import itertools
import tomllib
import zipfile

import pytest

from conftest import DEG, piecewise_input, simulate, step_figures
from test_stamp import stamped  # noqa: F401  (the stamped FMU of conftest.sized)

KELVIN = 273.15


def md_start(md, name):
    return next(v.start for v in md.modelVariables if v.name == name)


def quantity(value):
    """A value of the FMU's resources/case.toml in SI: "218.15 K", "0.5 rad", or a plain fraction."""
    if isinstance(value, (int, float)):
        return float(value)
    number, unit = value.split()
    assert unit in {"K", "rad", "rad/s", "s", "V", "N.m"}, f"unit {unit} of {value!r}"
    return float(number)


@pytest.fixture(scope="module")
def case(stamped):  # noqa: F811
    fmu, _, _ = stamped
    with zipfile.ZipFile(fmu) as z:
        return tomllib.loads(z.read("resources/case.toml").decode())


def corners(case):
    env = case["envelope"]
    temperatures = sorted({quantity(env["temperature_min"]),
                           quantity(case["environment"]["temperature"]),
                           quantity(env["temperature_max"])})
    voltages = sorted({quantity(env["voltage_min"]), quantity(case["supply"]["voltage"]),
                       quantity(env["voltage_max"])})
    signs = {"opposing": 1.0, "aiding": -1.0}
    loads = sorted({signs[d] * float(f) for f in env["load_fractions"] for d in env["load_directions"]})
    return list(itertools.product(temperatures, voltages, loads))


def test_the_case_carries_the_brief_envelope(case):
    env = case["envelope"]
    assert quantity(env["temperature_min"]) == pytest.approx(-55 + KELVIN)
    assert sorted(env["load_fractions"]) == [0.0, 1.0]
    assert quantity(env["temperature_max"]) == pytest.approx(70 + KELVIN)
    assert (quantity(env["voltage_min"]), quantity(env["voltage_max"])) == (250.0, 280.0)
    assert set(env["load_directions"]) == {"opposing", "aiding"}


def test_the_large_step_meets_every_requirement_in_every_corner(stamped, case):  # noqa: F811
    _, fmu_dir, md = stamped
    req = case["response"]
    command = quantity(req["step"])
    moment = quantity(case["surface"]["hinge_moment"])
    stop = quantity(req["stop_time"])
    peak_rating = float(md_start(md, "motor_peak_torque"))
    failures, rows = [], []
    for temperature, voltage, load in corners(case):
        r = simulate(fmu_dir, md, stop_time=stop,
                     inputs=piecewise_input(stop, {"theta_ref": command, "hinge_moment": load * moment,
                                                   "temperature": temperature,
                                                   "supply_voltage": voltage}),
                     outputs=["theta", "theta_dot", "motor_torque"])
        peak_torque = float(abs(r["motor_torque"]).max())
        f = step_figures(r["time"], r["theta"], command, theta_dot=r["theta_dot"])
        where = f"{temperature - KELVIN:.0f} degC, {voltage:.0f} V, load {load:+.0%}"
        rows.append(f"{where}: settling {f.settling_time:.3f} s, overshoot {f.overshoot_pct:.2g} %, "
                    f"ss error {f.steady_state_error_pct:.3f} %, max {f.max_rate_deg_s:.2f} deg/s, "
                    f"avg {f.avg_rate_15_85_deg_s:.2f} deg/s, peak motor torque {peak_torque:.2f} N.m")
        checks = [
            (f.settling_time <= quantity(req["settling_time"]), "settling"),
            (f.overshoot_pct / 100 < quantity(req["overshoot"]), "overshoot"),
            (f.steady_state_error_pct / 100 < quantity(req["steady_state_error"]), "steady-state error"),
            (f.max_rate_deg_s * DEG <= quantity(req["max_rate"]), "max rate"),
            (f.avg_rate_15_85_deg_s * DEG >= quantity(req["avg_rate"]), "average rate"),
            (peak_torque <= peak_rating, "motor torque vs its peak rating"),
        ]
        failures += [f"{where}: {name}" for ok, name in checks if not ok]
    print("\n".join(rows))
    # temperature and voltage extremes and the design point; no load, opposing and aiding
    assert len(rows) == 27
    assert not failures, failures


@pytest.mark.parametrize("temperature", ["temperature_min", "design", "temperature_max"])
def test_small_steps_overshoot_less_than_the_limit(stamped, case, temperature):  # noqa: F811
    _, fmu_dir, md = stamped
    small = case["small_signal"]
    t = (quantity(case["environment"]["temperature"]) if temperature == "design"
         else quantity(case["envelope"][temperature]))
    limit = quantity(small["overshoot"])
    for start, amplitude in itertools.product(small["step_starts"], small["step_amplitudes"]):
        theta0, theta1 = quantity(start), quantity(start) + quantity(amplitude)
        # hold the start (reached through the shaped command), then step
        inputs = piecewise_input(2.0, {"theta_ref": theta0, "temperature": t},
                                 [(1.0, {"theta_ref": theta1})])
        r = simulate(fmu_dir, md, stop_time=2.0, inputs=inputs, outputs=["theta", "theta_dot"])
        f = step_figures(r["time"], r["theta"], theta1, theta_dot=r["theta_dot"], t_step=1.0)
        print(f"{t - KELVIN:.0f} degC, {amplitude} from {start}: overshoot {f.overshoot_pct:.3g} %, "
              f"settling {f.settling_time:.3f} s")
        assert f.overshoot_pct / 100 < limit
