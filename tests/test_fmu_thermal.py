"""The FMU's thermal states (issue 22): the outputs with their units in the model
description, the thermal_feedback parameter, and attempts run by a host (FMPy) with the
solenoid signal: the winding warms attempt by attempt and cools in the pause."""

from __future__ import annotations

import fmpy
import numpy as np
import pytest
from pythonfmu.builder import FmuBuilder

from cranksim.cli.main import main

pytestmark = pytest.mark.skipif(
    not FmuBuilder.has_binary(), reason="pythonfmu has no FMI wrapper binary for this platform"
)

THERMAL_OUTPUTS = ("winding_temperature_C", "commutator_temperature_C",
                   "solenoid_temperature_C", "battery_temperature_C")  # fmt: skip


@pytest.fixture(scope="module")
def fmu_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmu") / "cranking.fmu"
    assert main(["fmu", "--out", str(out)]) == 0
    return out


def test_the_thermal_outputs_and_parameter_in_the_model_description(fmu_file):
    md = fmpy.read_model_description(str(fmu_file))
    variables = {v.name: v for v in md.modelVariables}
    for name in THERMAL_OUTPUTS:
        v = variables[name]
        assert v.causality == "output" and v.unit == "degC" and v.description, name
    assert variables["state_of_charge"].causality == "output"
    feedback = variables["thermal_feedback"]
    assert feedback.causality == "parameter" and feedback.type == "Boolean"
    assert feedback.start in ("false", False)


def test_a_host_runs_two_attempts_with_a_pause(fmu_file, tmp_path):
    # 3 s cranking, 10 s pause, 3 s cranking at -25 C with the feedback on
    dtype = [("time", float), ("supply_voltage_V", float), ("solenoid", bool)]
    signal = np.array([(0.0, 12.5, True), (3.0, 12.5, False), (13.0, 12.5, True),
                       (16.0, 12.5, True)], dtype=dtype)  # fmt: skip
    unzipped = fmpy.extract(str(fmu_file), unzipdir=str(tmp_path / "unzip"))
    res = fmpy.simulate_fmu(
        unzipped, stop_time=16.0, output_interval=0.01, input=signal,
        start_values={"temperature_C": -25.0, "thermal_feedback": True},
    )  # fmt: skip
    t, w = res["time"], res["winding_temperature_C"]
    at = lambda x: int(np.argmin(np.abs(t - x)))  # noqa: E731
    assert w[0] == pytest.approx(-25.0)
    assert w[at(3.0)] > -25.0 + 3.0
    # the pause: the commutator (the hottest, the smallest capacity) gives its heat to the
    # winding and the core
    comm = res["commutator_temperature_C"]
    assert comm[at(3.0)] > w[at(3.0)] and comm[at(12.9)] < comm[at(3.0)]
    assert w[-1] > w[at(3.0)] + 3.0  # the second attempt starts warm
    soc = res["state_of_charge"]
    assert soc[-1] < soc[at(12.9)] < 1.0
    assert soc[at(12.9)] == pytest.approx(soc[at(3.1)], abs=1e-9)  # no charge in the pause
