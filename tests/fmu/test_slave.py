"""FMU export, checked with FMPy as a real FMI 2.0 co-simulation client.

The FMU runs cranksim's Python code inside the test process (pythonfmu's wrapper uses the
host's interpreter, where cranksim is installed). A 20 s run at 1 ms communication steps
is 20 000 ``fmi2DoStep`` calls (about 2 s); the 0.1 ms run, 200 000 calls, is most of the
file's half a minute on an idle machine.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import tomllib
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu
from pythonfmu.builder import FmuBuilder

from cranksim.cli.main import main
from cranksim.params.loader import load_params, to_toml
from cranksim.solve.simulate import simulate

pytestmark = pytest.mark.skipif(
    not FmuBuilder.has_binary(), reason="pythonfmu has no FMI wrapper binary for this platform"
)

DEFAULT = "ned-r78m45"
PARAMETERS = {
    "temperature_C": "degC",
    "battery_voltage_V": "V",
    "battery_resistance_Ohm": "Ohm",
    "cable_resistance_Ohm": "Ohm",
    "initial_crank_angle_deg": "deg",
}
INPUTS = {"supply_voltage_V": "V", "solenoid": None}
OUTPUTS = {
    "crank_speed_rpm": "rpm",
    "motor_speed_rpm": "rpm",
    "current_A": "A",
    "starter_voltage_V": "V",
    "drag_torque_Nm": "N.m",
    "peak_current_A": "A",
}


# ---------------------------------------------------------------- fixtures and helpers
@pytest.fixture(scope="module")
def fmu_file(tmp_path_factory) -> Path:
    """The default set exported through the CLI, as a user would."""
    out = tmp_path_factory.mktemp("fmu") / "cranking.fmu"
    assert main(["fmu", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def fmu_dir(fmu_file, tmp_path_factory) -> str:
    """The FMU extracted once (FMPy leaves its own extraction behind when a run fails)."""
    return str(fmpy.extract(str(fmu_file), unzipdir=str(tmp_path_factory.mktemp("unzip"))))


@pytest.fixture(scope="module")
def native():
    return simulate(DEFAULT, 293.15)


def settled_mean(res, name: str, window) -> float:
    """Time average over the settled window (trapezoid, as the native summary)."""
    t = res["time"]
    mask = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    return float(np.trapezoid(res[name][mask], t[mask]) / (t[mask][-1] - t[mask][0]))


def inputs(t_end: float, supply: float = 12.5, solenoid_off_at: float | None = None):
    """FMPy input signals: a constant supply voltage and the solenoid signal."""
    dtype = [("time", float), ("supply_voltage_V", float), ("solenoid", bool)]
    rows = [(0.0, supply, True)]
    if solenoid_off_at is not None:
        rows.append((solenoid_off_at, supply, False))
    rows.append((t_end, supply, solenoid_off_at is None))
    return np.array(rows, dtype=dtype)


def collecting_logger(messages: list):
    def logger(component, instance_name, status, category, message):
        messages.append((status, message.decode("utf-8", "replace")))

    return logger


# ---------------------------------------------------------------- the model description
def test_validate_fmu_finds_no_problem(fmu_file):
    assert validate_fmu(str(fmu_file)) == []


def test_model_description_lists_parameters_inputs_outputs_with_units(fmu_file):
    md = fmpy.read_model_description(str(fmu_file))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None and md.coSimulation.canHandleVariableCommunicationStepSize
    assert "cranksim" in md.description and "importable" in md.description
    variables = {v.name: v for v in md.modelVariables}
    expected = [(PARAMETERS, "parameter"), (INPUTS, "input"), (OUTPUTS, "output")]
    for table, causality in expected:
        for name, unit in table.items():
            v = variables[name]
            assert v.causality == causality, name
            assert v.unit == unit, name
            assert v.description, name
    assert variables["use_external_supply"].causality == "parameter"
    assert variables["use_external_supply"].type == "Boolean"
    assert variables["solenoid"].type == "Boolean"
    assert variables["failed"].type == "Boolean" and variables["failed"].causality == "output"
    assert variables["error_message"].type == "String"
    assert variables["error_message"].causality == "output"
    assert all(v.description for v in md.modelVariables)
    # start values from the embedded set
    p = load_params(DEFAULT).params
    assert float(variables["temperature_C"].start) == pytest.approx(20.0)
    assert float(variables["battery_voltage_V"].start) == p.battery.u0_ref
    assert float(variables["battery_resistance_Ohm"].start) == p.battery.r_internal_ref
    assert float(variables["cable_resistance_Ohm"].start) == p.cable.r_nom
    assert float(variables["initial_crank_angle_deg"].start) == pytest.approx(
        np.degrees(p.conditions.initial_crank_angle)
    )
    assert variables["solenoid"].start in ("true", True)
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    assert set(units) >= {"degC", "V", "A", "Ohm", "deg", "rpm", "N.m"}
    assert units["degC"].K == 1 and units["degC"].offset == pytest.approx(273.15)
    assert units["rpm"].rad == 1 and units["rpm"].s == -1
    assert units["rpm"].factor == pytest.approx(2 * np.pi / 60)


def test_the_parameter_set_is_embedded(tmp_path):
    """Exported from a user's file, the FMU keeps working after the file is gone."""
    user = tmp_path / "my-set.toml"
    user.write_text(to_toml(load_params(DEFAULT, ["battery.r_internal_ref=0.004"])), "utf-8")
    out = tmp_path / "out" / "mine.fmu"
    assert (
        main(["fmu", "--params", str(user), "--set", "cable.r_nom=0.0015", "--out", str(out)]) == 0
    )
    user.unlink()
    assert sorted(p.name for p in out.parent.iterdir()) == ["mine.fmu"]  # no temporaries
    with zipfile.ZipFile(out) as zf:
        embedded = tomllib.loads(zf.read("resources/cranksim_params.toml").decode())
    assert embedded["battery"]["r_internal_ref"]["value"] == 0.004
    assert embedded["cable"]["r_nom"]["value"] == 0.0015
    md = fmpy.read_model_description(str(out))
    start = {v.name: v.start for v in md.modelVariables}
    assert float(start["battery_resistance_Ohm"]) == 0.004
    assert float(start["cable_resistance_Ohm"]) == 0.0015
    res = fmpy.simulate_fmu(str(out), stop_time=0.5, output_interval=0.01)
    assert res["crank_speed_rpm"][-1] > 50.0


# ---------------------------------------------------------------- against the native run
@pytest.mark.parametrize("step", [1e-3, 1e-2, 1e-4], ids=["1ms", "10ms", "0.1ms"])
def test_fmpy_run_matches_the_native_run(fmu_file, fmu_dir, native, step):
    # the 10 ms run goes through the .fmu file itself, the others the extracted FMU; the
    # 1 ms run also sets the inputs (at their defaults) at every step, 0.1 ms saves that.
    # Communication steps finer than the FMU's own 1 ms step are checked over the first 2 s
    # (inrush and run-up, 20 000 doStep calls): the trace against the native run's, 0.5 %.
    stop = 2.0 if step < 1e-3 else 20.0
    res = fmpy.simulate_fmu(
        str(fmu_file) if step == 1e-2 else fmu_dir,
        stop_time=stop,
        output_interval=step,
        input=inputs(stop) if step == 1e-3 else None,
    )
    assert res["time"][-1] == pytest.approx(stop)
    assert len(res) == round(stop / step) + 1
    s = native.summary
    if stop < 20.0:
        window = (1.0, stop)  # cranking at speed, after the inrush
        ref_rpm = settled_mean(native.signals, "crank_speed", window) * 30.0 / np.pi
        assert settled_mean(res, "crank_speed_rpm", window) == pytest.approx(ref_rpm, rel=0.005)
    else:
        mean = settled_mean(res, "crank_speed_rpm", s["settled_window_s"])
        assert mean == pytest.approx(s["mean_crank_speed_rpm"], rel=0.005)
    # the peak over every internal step, whatever the communication step
    assert res["peak_current_A"].max() == pytest.approx(s["peak_current_A"], rel=0.02)
    if step <= 1e-3:  # fine enough communication points catch the inrush peak themselves
        assert res["current_A"].max() == pytest.approx(s["peak_current_A"], rel=0.02)
    assert np.all(np.isfinite(res["drag_torque_Nm"]))
    assert 0.0 < res["starter_voltage_V"][-1] < 12.5


def test_host_parameters_are_applied(fmu_dir):
    start = {"temperature_C": -20.0, "cable_resistance_Ohm": 0.002, "initial_crank_angle_deg": 90.0}
    res = fmpy.simulate_fmu(
        fmu_dir, stop_time=20.0, output_interval=0.01, start_values=start, input=inputs(20.0)
    )
    ref = simulate(
        load_params(DEFAULT, ["cable.r_nom=0.002"]), 253.15, initial_crank_angle=np.radians(90.0)
    )
    s = ref.summary
    mean = settled_mean(res, "crank_speed_rpm", s["settled_window_s"])
    assert mean == pytest.approx(s["mean_crank_speed_rpm"], rel=0.005)
    assert res["peak_current_A"].max() == pytest.approx(s["peak_current_A"], rel=0.02)


def test_external_supply_drives_the_starter(fmu_dir):
    start = {"use_external_supply": True}
    res = fmpy.simulate_fmu(
        fmu_dir,
        stop_time=20.0,
        output_interval=0.01,
        start_values=start,
        input=inputs(20.0, supply=11.5),
    )
    ref = simulate(DEFAULT, 293.15, supply_voltage=(np.array([0.0, 20.0]), np.array([11.5, 11.5])))
    s = ref.summary
    mean = settled_mean(res, "crank_speed_rpm", s["settled_window_s"])
    assert mean == pytest.approx(s["mean_crank_speed_rpm"], rel=0.005)
    assert res["peak_current_A"].max() == pytest.approx(s["peak_current_A"], rel=0.02)


def test_solenoid_off_stops_the_current(fmu_dir):
    res = fmpy.simulate_fmu(
        fmu_dir, stop_time=8.0, output_interval=0.01, input=inputs(8.0, solenoid_off_at=5.0)
    )
    t = res["time"]
    on, off = (t > 4.0) & (t < 5.0), t > 5.05
    assert res["current_A"][on].mean() > 100.0
    assert np.abs(res["current_A"][off]).max() < 1e-3
    assert abs(res["motor_speed_rpm"][-1]) < 1.0  # coasted down, out of mesh
    assert abs(res["crank_speed_rpm"][-1]) < 50.0  # the engine came to (near) rest


# ---------------------------------------------------------------- errors the host causes
# Instances that fail run in their own host processes (a subprocess each script), so that the
# test process never holds a failed instance, and each host's exit status is checked: a host
# that aborts at exit ("corrupted double-linked list") fails the test.
FAILING_HOST = textwrap.dedent("""
    import json, sys
    import fmpy
    from fmpy import calloc, free
    from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
    d = sys.argv[1]
    md = fmpy.read_model_description(d)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    out = []
    for start, supply in json.loads(sys.argv[2]):
        messages = []
        def logger(component, instance_name, status, category, message):
            messages.append((status, message.decode("utf-8", "replace")))
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, instanceName="bad",
                        modelIdentifier=md.coSimulation.modelIdentifier)
        fmu.instantiate(callbacks=callbacks, loggingOn=True)
        fmu.setupExperiment(startTime=0.0)
        for name, value in start.items():
            if isinstance(value, bool):
                fmu.setBoolean([vr[name]], [value])
            else:
                fmu.setReal([vr[name]], [float(value)])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        if supply is not None:
            fmu.setReal([vr["supply_voltage_V"]], [supply])
        calls = []
        for k in range(3):
            try:
                fmu.doStep(currentCommunicationPoint=0.01 * k, communicationStepSize=0.01)
                calls.append("ok")
            except Exception as exc:
                calls.append(str(exc))
                break
        failed = bool(fmu.getBoolean([vr["failed"]])[0])
        error_message = fmu.getString([vr["error_message"]])[0].decode("utf-8", "replace")
        fmu.terminate()
        fmu.freeInstance()
        out.append({"calls": calls, "messages": messages, "failed": failed,
                    "error_message": error_message})
    # then a good run in the same host
    res = fmpy.simulate_fmu(d, stop_time=0.2, output_interval=0.01)
    out.append({"good_final_speed_rpm": float(res["crank_speed_rpm"][-1])})
    print(json.dumps(out), flush=True)
""")


def run_failing_host(fmu_dir: str, cases: list, timeout: float = 300.0) -> list:
    """Run ``cases`` ((start values, supply voltage)) in a fresh host; its parsed output."""
    proc = subprocess.run(
        [sys.executable, "-c", FAILING_HOST, fmu_dir, json.dumps(cases)],
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert proc.returncode == 0, f"host exit status {proc.returncode}: {proc.stderr[-2000:]}"
    return json.loads(proc.stdout.strip().splitlines()[-1])


BAD_PARAMETERS = [
    # (host parameters, text the fmi2Error message must hold)
    ({"battery_resistance_Ohm": -1.0}, "battery_resistance_Ohm = -1 Ohm: allowed 0 .. 0.1 Ohm"),
    ({"temperature_C": -60.0}, "temperature_C = -60 degC: allowed -30 .. 90 degC"),
    # the unit the host gave (degC), never kelvin (-300 C is -26.85 K)
    ({"temperature_C": -300.0}, "temperature_C = -300 degC: allowed -30 .. 90 degC"),
    ({"temperature_C": 95.0}, "temperature_C = 95 degC: allowed -30 .. 90 degC"),
    ({"cable_resistance_Ohm": float("nan")}, "cable_resistance_Ohm = nan: not a finite number"),
    ({"initial_crank_angle_deg": 800.0}, "initial_crank_angle_deg = 800 deg: allowed 0 .. 720"),
]


@pytest.fixture(scope="module")
def failing_host_results(fmu_dir):
    """Every bad parameter value and a supply voltage out of range, in one host process."""
    cases = [(start, None) for start, _ in BAD_PARAMETERS]
    cases.append(({"use_external_supply": True}, 100.0))
    return run_failing_host(fmu_dir, cases)


@pytest.mark.parametrize(("k", "expected"), list(enumerate(e for _, e in BAD_PARAMETERS)))
def test_a_bad_parameter_value_is_logged_and_fails_the_first_step(
    failing_host_results, k, expected
):
    """The message (status fmi2Error = 3) names the host's variable and value in the host's
    unit; the first fmi2DoStep returns fmi2Discard (2), which pythonfmu reports cleanly."""
    result = failing_host_results[k]
    assert result["calls"] == ["fmi2DoStep failed with status 2 (discard)."]
    errors = [m for status, m in result["messages"] if status == 3]
    assert errors, result["messages"]
    assert "invalid parameter value" in errors[0] and expected in errors[0], errors[0]
    assert "-26.85" not in " ".join(errors)
    # the outputs carry it for a host without debug logging
    assert result["failed"] is True and result["error_message"] == errors[0]


def test_an_input_out_of_range_fails_the_step(failing_host_results):
    result = failing_host_results[len(BAD_PARAMETERS)]
    assert result["calls"] == ["fmi2DoStep failed with status 2 (discard)."]
    errors = [m for status, m in result["messages"] if status == 3]
    assert any("supply voltage" in m for m in errors), result["messages"]
    assert result["failed"] is True and "supply voltage" in result["error_message"]


def test_the_host_survives_failed_instances(failing_host_results):
    """After seven failed instances the same host runs a good one, then exits normally
    (exit status 0, checked by run_failing_host)."""
    assert failing_host_results[-1]["good_final_speed_rpm"] > 10.0


FAIL_THEN_GOOD = textwrap.dedent("""
    import sys
    import fmpy
    d = sys.argv[1]
    res = fmpy.simulate_fmu(d, stop_time=0.1, output_interval=0.01,
                            start_values={"battery_resistance_Ohm": -1.0})
    assert res["time"][-1] == 0.0, res["time"]  # ended at once: the instance failed
    assert res["failed"][-1], res["failed"]  # and says so in the result, without logging
    res = fmpy.simulate_fmu(d, stop_time=0.2, output_interval=0.01)
    assert res["crank_speed_rpm"][-1] > 10.0 and not res["failed"].any()
    print("ok", flush=True)
""")


HOSTS = 16  # see the test's docstring


@pytest.mark.slow
def test_many_hosts_fail_an_instance_run_a_good_one_and_exit_normally(fmu_dir):
    """Issue 12's acceptance: host processes in a row (two at a time on the 2 cores), each a
    failing FMU instance then a good one, then a normal exit: zero crashes. Issue 12 ran 50;
    16 keep the guard (before the fix at least 3 of 8 hosts crashed: zero crashes in 16
    hosts with the bug present has a probability below (5/8)^16 = 5e-4) at a third of the
    suite's time.

    Before the fix, hosts of this kind aborted at exit ("corrupted double-linked list",
    SIGABRT, exit status -6) in 3 to 6 runs of 8, depending on what the host loaded and
    when; the cause (pythonfmu 0.7 releases its PyState a second time in the library's
    destructor, a use after free that valgrind reports in ``finalizePythonInterpreter``)
    and its fix are described in :func:`cranksim.fmu.slave.release_wrapper_state_at_exit`.
    How often a given host crashed depended on its heap layout, so this test guards the
    outcome, not the mechanism.
    """
    from concurrent.futures import ThreadPoolExecutor

    def host(_):
        proc = subprocess.run(
            [sys.executable, "-c", FAIL_THEN_GOOD, fmu_dir],
            capture_output=True,
            text=True,
            timeout=300,
        )
        return proc.returncode, proc.stdout.strip(), proc.stderr[-500:]

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(host, range(HOSTS)))
    crashed = [(code, err) for code, out, err in results if code != 0 or out != "ok"]
    assert crashed == [], f"{len(crashed)} of {HOSTS} hosts failed: {crashed[:3]}"


# ---------------------------------------------------------------- the command line
def test_cli_unknown_parameter_set_exits_2_and_writes_nothing(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["fmu", "--params", "no-such-set", "--out", "x.fmu"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith("cranksim: error: unknown parameter set 'no-such-set'")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "argv",
    [
        ["--set", "battery.r_internal_ref=-1", "--out", "x.fmu"],
        ["--set", "no.such=1", "--out", "x.fmu"],
        ["--out", "x.zip"],
    ],
)
def test_cli_user_errors_exit_2_and_write_nothing(tmp_path, capsys, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    assert main(["fmu", *argv]) == 2
    _, err = capsys.readouterr()
    assert err.startswith("cranksim: error: ") and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
