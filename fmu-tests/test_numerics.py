"""Numerics: communication-step independence, internal-step convergence, energy residual."""

import numpy as np
import pytest

from conftest import (CASE_HINGE_MOMENT, CASE_THETA_REF, Slave, at_times,
                      case_study_input, simulate)

GRID = np.round(np.arange(1, 151) * 0.01, 10)  # common time points 0.01 .. 1.5 s

# Sub-step patterns of one 10 ms window (the last step of a window closes it exactly).
PATTERNS = [
    [0.004, 0.0005, 0.0025, 0.003],
    [0.0001, 0.0099],
    [0.01],
    [0.002, 0.002, 0.002, 0.002, 0.002],
    [0.0073, 0.0027],
    [0.00025, 0.00075, 0.001, 0.008],
]


@pytest.fixture(scope="module")
def fixed_step_runs(fmu_dir, md, case_run):
    runs = {1e-3: case_run}
    for h in (1e-4, 1e-2):
        runs[h] = simulate(fmu_dir, md, inputs=case_study_input(), output_interval=h)
    return runs


@pytest.fixture(scope="module")
def variable_step_theta(fmu_dir, md):
    """The case driven through FMU2Slave with mixed step sizes; theta on GRID."""
    case = {"theta_ref": CASE_THETA_REF, "hinge_moment": CASE_HINGE_MOMENT}
    with Slave(fmu_dir, md, name="varstep", start_values=case) as s:
        out = []
        for k, t_end in enumerate(GRID):
            steps = PATTERNS[k % len(PATTERNS)]
            for h in steps[:-1]:
                s.step(h)
            s.step(t_end - s.time)  # close the window on the grid point
            out.append(s.get("theta"))
    return np.array(out)


def test_communication_step_independence(fixed_step_runs, variable_step_theta):
    reference = at_times(fixed_step_runs[1e-4], GRID)
    candidates = {f"h={h:g}": at_times(r, GRID) for h, r in fixed_step_runs.items() if h != 1e-4}
    candidates["variable h"] = variable_step_theta
    deviations = {name: float(np.max(np.abs(th - reference))) for name, th in candidates.items()}
    print("max |theta - theta(h=1e-4)| on the 10 ms grid:",
          {k: f"{v:.3e} rad" for k, v in deviations.items()})
    assert all(np.all(np.isfinite(th)) for th in candidates.values())
    assert max(deviations.values()) < 1e-4, deviations


@pytest.fixture(scope="module")
def solver_step_runs(fmu_dir, md, variables, case_run):
    v = variables.get("solver_step")
    assert v is not None, "the FMU has no parameter solver_step"
    assert v.start is not None
    h = float(v.start)
    half = simulate(fmu_dir, md, inputs=case_study_input(), start_values={"solver_step": h / 2})
    tol = float(variables["solver_tolerance"].start)
    # the solver refines a substep whose energy-balance error exceeds solver_tolerance, so the
    # residual is bounded by that tolerance: it tightens with the step and the tolerance together
    # (as model_case.rs::energy_balance_closes_and_tightens_with_the_step)
    fine = simulate(fmu_dir, md, inputs=case_study_input(),
                    start_values={"solver_step": h / 2, "solver_tolerance": tol / 100})
    return h, case_run, half, fine


def test_internal_step_convergence(solver_step_runs):
    h, full, half, _ = solver_step_runs
    d = float(np.max(np.abs(full["theta"] - half["theta"])))
    print(f"solver_step {h:g} s -> {h / 2:g} s: max |dtheta| = {d:.3e} rad")
    assert np.all(np.isfinite(half["theta"]))
    assert d < 1e-5


def test_energy_residual_shrinks_with_solver_step(solver_step_runs):
    h, full, _, fine = solver_step_runs
    r_full = float(np.max(np.abs(full["energy_residual"])))
    r_fine = float(np.max(np.abs(fine["energy_residual"])))
    print(f"max |energy_residual|: solver_step {h:g} s -> {r_full:.3e} J, "
          f"{h / 2:g} s with solver_tolerance / 100 -> {r_fine:.3e} J "
          f"(ratio {r_fine / r_full if r_full else float('nan'):.3f})")
    assert r_fine < 0.5 * r_full


def test_solver_step_changes_the_integration(solver_step_runs):
    """Guard for the two tests above: solver_step must really be used (halving it changes
    the trajectory at all), else 'convergence' would be vacuous."""
    _, full, half, _ = solver_step_runs
    assert not np.array_equal(full["theta"], half["theta"])
