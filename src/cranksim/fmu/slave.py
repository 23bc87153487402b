"""The FMI 2.0 co-simulation slave of the cranking system (the script inside the FMU).

:func:`cranksim.fmu.export.export_fmu` packs this file with pythonfmu's builder, next to
the chosen parameter set (``resources/cranksim_params.toml``). Inside the host the
pythonfmu wrapper runs it in the host's (or an embedded) Python interpreter: ``cranksim``
and its dependencies (numpy, numba, pydantic, ...) must be importable there. The FMU does
not bundle Python nor cranksim; it only carries the parameter set, so it does not depend
on the user's parameter file after the export.

Parameters (``fixed``: set before initialization) start from the embedded set and are
applied to it with :func:`~cranksim.params.loader.apply_overrides` when the host leaves
initialization mode. Each is checked in the unit the host uses (degC, deg, ...). A value the
parameter schema or the operating point rejects (a negative resistance, a temperature outside
-30 .. +90 degC, ...) is logged with status ``fmi2Error`` (delivered when the host has debug
logging on: pythonfmu filters every message on it); the first ``fmi2DoStep`` then returns
``fmi2Discard`` (pythonfmu then reports that the slave wants to terminate: FMPy ends the
run at the last successful time). A step that fails (an input out of range, a diverged
integration) is logged the same way and returns ``fmi2Discard``. So that a host without
debug logging (FMPy's ``simulate_fmu`` ends quietly on a discard) still sees why, the
outputs ``failed`` (Boolean) and ``error_message`` (String) carry the first failure from
the moment it happened, in the host's result rows. ``fmi2Error`` itself cannot be returned
safely from pythonfmu 0.7 (its only release with this API), see below. No FMI call of this slave
raises into pythonfmu: after an exception pythonfmu 0.7 releases the instance, its class and
its log queue in its error handler and again in ``fmi2FreeInstance`` (see
:meth:`CrankingSystem._guarded`).

The host's exit is guarded too: pythonfmu 0.7 releases its interpreter state twice at
process exit (see :func:`release_wrapper_state_at_exit`), which made about half of the Python
hosts abort at exit ("corrupted double-linked list"), after a failed instance or not.

The integrator inside is cranksim's own fixed-step one (see
:class:`cranksim.solve.cosim.CrankingSession`): a communication step is split into equal
sub-steps no longer than the set's ``simulation.time_step``, so communication steps that
are multiples of it reproduce the native run exactly.
"""

from __future__ import annotations

import atexit
import ctypes
import math
import os
import sys
import threading
from pathlib import Path
from xml.etree.ElementTree import Element, SubElement

from pythonfmu import (
    Boolean,
    DefaultExperiment,
    Fmi2Causality,
    Fmi2Slave,
    Fmi2Variability,
    Real,
    String,
)
from pythonfmu.enums import Fmi2Status

from cranksim.units import ZERO_CELSIUS_K

PARAMS_RESOURCE = "cranksim_params.toml"  # the embedded parameter set, in resources/

RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)

# unit name -> (exponents of the SI base units, factor, offset): value_SI = factor*v + offset
UNITS: dict[str, tuple[dict[str, int], float, float]] = {
    "degC": ({"K": 1}, 1.0, ZERO_CELSIUS_K),
    "V": ({"kg": 1, "m": 2, "s": -3, "A": -1}, 1.0, 0.0),
    "A": ({"A": 1}, 1.0, 0.0),
    "Ohm": ({"kg": 1, "m": 2, "s": -3, "A": -2}, 1.0, 0.0),
    "deg": ({"rad": 1}, math.pi / 180.0, 0.0),
    "rpm": ({"rad": 1, "s": -1}, 1.0 / RPM_PER_RAD_S, 0.0),
    "N.m": ({"kg": 1, "m": 2, "s": -2}, 1.0, 0.0),
}

REQUIREMENT = (
    "Runs cranksim's own Python code: the FMU needs a Python 3.11+ interpreter in which "
    "the cranksim package (with numpy, numba, pydantic) is importable - in a Python host "
    "such as FMPy the host's environment; a non-Python host on Linux must load libpython "
    "(LD_PRELOAD=libpython3.X.so) of such an environment."
)


class UnitReal(Real):
    """A pythonfmu Real with a ``unit`` attribute (pythonfmu 0.7 has none)."""

    def __init__(self, name: str, unit: str, **kwargs):
        super().__init__(name, **kwargs)
        self.unit = unit

    def to_xml(self) -> Element:
        node = super().to_xml()
        node.find("Real").set("unit", self.unit)
        return node


class FmuError(RuntimeError):
    """An FMI call of this FMU failed (already logged to the host)."""


_STATE_RELEASED_AT_EXIT: set[str] = set()  # the wrapper binaries already taken care of


def release_wrapper_state_at_exit(fmu_root: Path) -> bool:
    """Make pythonfmu's wrapper drop its interpreter state before the process exits.

    pythonfmu 0.7 keeps that state in a namespace-scope ``std::shared_ptr<PyState>``
    (PySlaveInstance.cpp) and also resets it in the library's
    ``__attribute__((destructor))`` (``finalizePythonInterpreter``). At exit the C++ static
    destructor runs first (``__run_exit_handlers``) and frees the PyState; the library
    destructor then releases the already freed block again (valgrind: "Invalid read of
    size 4 in finalizePythonInterpreter ... inside a block of size 128 free'd", allocated
    in ``pythonfmu::createInstance``). When an exit handler has reused that block meanwhile,
    the heap is corrupted and the host aborts ("corrupted double-linked list"). Calling the
    exported ``finalizePythonInterpreter`` at Python's exit, before both, empties the
    pointer, so that neither releases anything.

    Only where the host's Python owns the interpreter (its main thread is the process's
    main thread): when pythonfmu started the interpreter itself, its own thread finalizes it
    and must not be joined from inside. Returns True if the release was registered.
    """
    if sys.platform != "linux" or threading.main_thread().native_id != os.getpid():
        return False
    for binary in sorted((fmu_root / "binaries" / "linux64").glob("*.so")):
        key = str(binary.resolve())
        if key in _STATE_RELEASED_AT_EXIT:
            continue
        try:
            library = ctypes.CDLL(key)  # the loaded wrapper itself (kept loaded until exit)
            release = library.finalizePythonInterpreter
        except (OSError, AttributeError):  # not pythonfmu's wrapper: nothing to release
            continue
        release.argtypes, release.restype = [], None
        atexit.register(release)
        _STATE_RELEASED_AT_EXIT.add(key)
    return bool(_STATE_RELEASED_AT_EXIT)


def _fmt(value: float) -> str:
    return f"{value:.16g}"


def _bound(value: float | None, none: str) -> str:
    return none if value is None else f"{value:g}"


class CrankingSystem(Fmi2Slave):
    """Engine cranking system (battery, cable, PMDC starter, diesel engine) as an FMU."""

    author = "cranksim"
    description = (
        "cranksim engine cranking system (battery, cable, solenoid, PMDC starter with "
        "planetary gear and pinion, crank-angle resolved diesel engine losses) as an FMI "
        "2.0 co-simulation FMU; cranksim's fixed-step integrator runs inside. " + REQUIREMENT
    )

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        try:
            from cranksim import __version__
            from cranksim.params.loader import load_params
        except ImportError as exc:  # reported by pythonfmu: fmi2Instantiate fails
            raise ImportError(
                f"cranksim is not importable in the Python running this FMU "
                f"({sys.executable}): {exc}. {REQUIREMENT}"
            ) from None

        self.version = __version__
        resources = Path(self.resources) if self.resources else Path(__file__).parent
        if "logger" in kwargs:  # inside pythonfmu's wrapper (see release_wrapper_state_at_exit)
            release_wrapper_state_at_exit(resources.parent)
        self._params_file = resources / PARAMS_RESOURCE
        self._base = load_params(self._params_file)
        p = self._base.params
        self._set_name = p.meta.name
        self.modelName = "CrankingSystem"
        self.default_experiment = DefaultExperiment(
            start_time=0.0, stop_time=p.simulation.duration, step_size=p.simulation.time_step
        )

        # parameters, from the embedded set
        self.temperature_C = round(p.conditions.temperature - ZERO_CELSIUS_K, 10)
        self.battery_voltage_V = p.battery.u0_ref
        self.battery_resistance_Ohm = p.battery.r_internal_ref
        self.cable_resistance_Ohm = p.cable.r_nom
        self.initial_crank_angle_deg = math.degrees(p.conditions.initial_crank_angle)
        self.use_external_supply = False
        self.thermal_feedback = False
        self._start = {
            "temperature_C": self.temperature_C,
            "battery_voltage_V": self.battery_voltage_V,
            "battery_resistance_Ohm": self.battery_resistance_Ohm,
            "cable_resistance_Ohm": self.cable_resistance_Ohm,
            "initial_crank_angle_deg": self.initial_crank_angle_deg,
        }
        # inputs
        self.supply_voltage_V = p.battery.u0_ref
        self.solenoid = True
        # outputs
        self.crank_speed_rpm = 0.0
        self.motor_speed_rpm = 0.0
        self.current_A = 0.0
        self.starter_voltage_V = 0.0
        self.drag_torque_Nm = 0.0
        self.peak_current_A = 0.0
        ambient_C = self.temperature_C
        self.winding_temperature_C = ambient_C
        self.commutator_temperature_C = ambient_C
        self.solenoid_temperature_C = ambient_C
        self.battery_temperature_C = ambient_C
        self.state_of_charge = p.battery.state_of_charge

        self.failed = False
        self.error_message = ""
        self._in_wrapper = "logger" in kwargs  # pythonfmu's C++ wrapper passes its logger
        self._session = None
        self._error: str | None = None
        self._t0 = 0.0
        self._register()

    # ------------------------------------------------------------ interface
    def _register(self) -> None:
        self._register_parameters()
        self._register_inputs()
        self._register_outputs()

    def _register_parameters(self) -> None:
        b, c = self._base.params.battery, self._base.params.cable
        par = {"causality": Fmi2Causality.parameter, "variability": Fmi2Variability.fixed}
        self.register_variable(
            UnitReal(
                "temperature_C",
                "degC",
                **par,
                description="Ambient and oil temperature of battery, cable, starter and engine; "
                "allowed -30 .. +90 degC (conditions.temperature)",
            )
        )
        self.register_variable(
            UnitReal(
                "battery_voltage_V",
                "V",
                **par,
                description="Battery source (open-circuit) voltage U0 at the battery reference "
                f"temperature {b.t_ref - ZERO_CELSIUS_K:g} degC (battery.u0_ref); 0 .. 30 V",
            )
        )
        self.register_variable(
            UnitReal(
                "battery_resistance_Ohm",
                "Ohm",
                **par,
                description="Battery internal resistance at the battery reference temperature "
                f"{b.t_ref - ZERO_CELSIUS_K:g} degC (battery.r_internal_ref); 0 .. 0.1 Ohm",
            )
        )
        self.register_variable(
            UnitReal(
                "cable_resistance_Ohm",
                "Ohm",
                **par,
                description="Starter cable resistance at "
                f"{c.t_nom - ZERO_CELSIUS_K:g} degC (cable.r_nom); 0 .. 0.1 Ohm",
            )
        )
        self.register_variable(
            UnitReal(
                "initial_crank_angle_deg",
                "deg",
                **par,
                description="Crank angle of cylinder 1 from its gas-exchange TDC at rest "
                "(conditions.initial_crank_angle); 0 .. 720 deg",
            )
        )
        self.register_variable(
            Boolean(
                "use_external_supply",
                **par,
                description="true: the input supply_voltage_V drives the starter cable (a "
                "host's battery or vehicle-network model replaces the internal battery); "
                "false: the internal battery model",
            )
        )
        self.register_variable(
            Boolean(
                "thermal_feedback",
                **par,
                description="true: the starter's and battery's temperatures (lumped thermal "
                "network, outputs *_temperature_C) set the armature resistance, Kt, the "
                "hold-in winding and the battery as the run goes; false: they are observed "
                "only and the run is the native one (cranksim.solve.cosim)",
            )
        )

    def _register_inputs(self) -> None:
        self.register_variable(
            UnitReal(
                "supply_voltage_V",
                "V",
                causality=Fmi2Causality.input,
                variability=Fmi2Variability.continuous,
                description="External supply voltage at the battery end of the starter cable, "
                "held over each communication step; used only when use_external_supply = "
                "true; allowed -1 .. 60 V",
            )
        )
        self.register_variable(
            Boolean(
                "solenoid",
                causality=Fmi2Causality.input,
                variability=Fmi2Variability.discrete,
                description="Starter solenoid signal: true closes the main contacts and "
                "meshes the pinion; false opens them (no starter current, pinion out of "
                "mesh)",
            )
        )

    def _register_outputs(self) -> None:
        self.register_variable(
            Boolean(
                "failed",
                causality=Fmi2Causality.output,
                variability=Fmi2Variability.discrete,
                description="true once a parameter, an input or a step has failed: the "
                "message is in error_message (and logged with status fmi2Error); the "
                "failing fmi2DoStep returns fmi2Discard and the slave asks to terminate",
            )
        )
        self.register_variable(
            String(
                "error_message",
                causality=Fmi2Causality.output,
                variability=Fmi2Variability.discrete,
                description="Why the slave failed (the field, the value and what is "
                "allowed); empty while it has not",
            )
        )
        out = {"causality": Fmi2Causality.output, "variability": Fmi2Variability.continuous}
        self.register_variable(
            UnitReal("crank_speed_rpm", "rpm", **out, description="Crankshaft speed")
        )
        self.register_variable(
            UnitReal("motor_speed_rpm", "rpm", **out, description="Starter armature speed")
        )
        self.register_variable(
            UnitReal("current_A", "A", **out, description="Starter (armature) current")
        )
        self.register_variable(
            UnitReal("starter_voltage_V", "V", **out, description="Starter terminal voltage")
        )
        self.register_variable(
            UnitReal(
                "drag_torque_Nm",
                "N.m",
                **out,
                description="Sum of the engine loss torques at the crankshaft (compression, "
                "reciprocating, friction, valvetrain, oil pump); positive resists rotation",
            )
        )
        self.register_variable(
            UnitReal(
                "peak_current_A",
                "A",
                **out,
                description="Highest starter current since the start, over every internal "
                "integrator step (the inrush peak, also when the communication step is "
                "coarser than the integrator step)",
            )
        )

        for name, what in (
            ("winding_temperature_C", "armature winding"),
            ("commutator_temperature_C", "commutator and brushes"),
            ("solenoid_temperature_C", "solenoid windings (pull-in and hold-in)"),
            ("battery_temperature_C", "battery plates and electrolyte"),
        ):
            self.register_variable(
                UnitReal(name, "degC", **out, description=f"Temperature of the {what} "
                         "(lumped thermal network, carried across solenoid-off pauses)")
            )  # fmt: skip
        self.register_variable(
            Real("state_of_charge", **out, description="Battery state of charge [-]")
        )

    def to_xml(self, model_options=None) -> Element:
        """The model description, with the unit definitions the variables refer to."""
        root = super().to_xml() if model_options is None else super().to_xml(model_options)
        units = Element("UnitDefinitions")
        for name, (base, factor, offset) in UNITS.items():
            unit = SubElement(units, "Unit", {"name": name})
            attrib = {k: str(v) for k, v in base.items()}
            if factor != 1.0:
                attrib["factor"] = _fmt(factor)
            if offset != 0.0:
                attrib["offset"] = _fmt(offset)
            SubElement(unit, "BaseUnit", attrib)
        # FMI 2.0 order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, ...
        index = list(root).index(root.find("CoSimulation")) + 1
        root.insert(index, units)
        # the outputs are calculated in initialization mode: initial unknowns (FMI 2.0 3.2)
        structure = root.find("ModelStructure")
        outputs = structure.find("Outputs")
        if outputs is not None and structure.find("InitialUnknowns") is None:
            initial = SubElement(structure, "InitialUnknowns")
            for unknown in outputs:
                SubElement(initial, "Unknown", {"index": unknown.get("index")})
        return root

    # ------------------------------------------------------------ FMI calls
    # None of these raises into pythonfmu's wrapper: pythonfmu 0.7's failure path
    # (PySlaveInstance::handle_py_exception) releases the instance, its class and its log
    # queue, and fmi2FreeInstance releases them a second time - a double release that
    # corrupts the host's heap ("corrupted double-linked list" at exit, about one run in
    # two with a failed and a good instance in one process). A failure is recorded and
    # logged with status fmi2Error instead; fmi2DoStep then returns False, which pythonfmu
    # reports cleanly as fmi2Discard.
    def setup_experiment(self, start_time=0.0, stop_time=None, tolerance=None):
        self._t0 = float(start_time or 0.0)

    def exit_initialization_mode(self):
        """Start the session from the host's parameters; a bad value is logged, not raised.

        The failure shows as fmi2Error messages now and as fmi2Discard of the first
        fmi2DoStep (see the comment above: pythonfmu 0.7 cannot fail this call safely).
        """
        self._guarded(self._ensure_session)

    def do_step(self, current_time: float, step_size: float) -> bool:
        return bool(self._guarded(self._step, current_time, step_size))

    # ------------------------------------------------------------ helpers
    def _guarded(self, call, *args):
        """``call(*args)``; a failure is logged and recorded (inside the wrapper: False)."""
        if self._error is not None and call == self._step:
            return self._fail(f"cannot step: {self._error}")
        try:
            return call(*args)
        except FmuError as exc:
            return self._fail(str(exc))
        except Exception as exc:  # anything unexpected: reported to the host, never raised
            return self._fail(f"{type(exc).__name__}: {exc}")

    def _fail(self, message: str) -> bool:
        """Log ``message`` with status fmi2Error and record it; False (the step failed).

        Called from Python directly (not inside pythonfmu's wrapper), it raises
        :class:`FmuError` instead, so a script sees the failure as an exception.
        """
        if self._error is None:
            self._error = message
            self.failed = True
            self.error_message = message
        self.log(message, Fmi2Status.error)
        if not self._in_wrapper:
            raise FmuError(message)
        return False

    def _step(self, current_time: float, step_size: float) -> bool:
        self._ensure_session()
        session = self._session
        expected = self._t0 + session.time
        if abs(current_time - expected) > 1e-6 + 1e-9 * abs(current_time):
            raise FmuError(
                f"communication point {current_time!r} s does not follow the "
                f"previous one ({expected!r} s): this FMU cannot go back in time"
            )
        supply = float(self.supply_voltage_V) if self.use_external_supply else None
        solenoid = bool(self.solenoid)
        try:
            # in internal steps (as the session would split it) to see the peak current
            n = max(1, math.ceil(step_size / session.h - 1e-9)) if step_size > 0 else 1
            sub = step_size / n
            peak = self.peak_current_A
            for _ in range(n):
                out = session.do_step(sub, supply, solenoid)
                peak = max(peak, out.current)
        except Exception as exc:  # SimulationError, and anything unexpected
            raise FmuError(f"step at t = {current_time:.6g} s failed: {exc}") from None
        self.peak_current_A = peak
        self._publish(out)
        return True

    def _host_parameters(self):
        """name -> (set path, unit, host value -> SI, SI -> host value) of the parameters."""
        return {
            "temperature_C": (
                "conditions.temperature",
                "degC",
                lambda v: round(v + ZERO_CELSIUS_K, 10),
                lambda k: k - ZERO_CELSIUS_K,
            ),
            "battery_voltage_V": ("battery.u0_ref", "V", float, float),
            "battery_resistance_Ohm": ("battery.r_internal_ref", "Ohm", float, float),
            "cable_resistance_Ohm": ("cable.r_nom", "Ohm", float, float),
            "initial_crank_angle_deg": (
                "conditions.initial_crank_angle",
                "deg",
                math.radians,
                math.degrees,
            ),
        }

    def _overrides(self) -> dict[str, object]:
        """The host's parameter values that differ from the embedded set, as set paths.

        Each value is checked in the host's unit first (the schema's bounds, and for the
        temperature the model's validity range, converted to that unit), so that a message
        names the value the host gave: ``temperature_C = -300 degC``, not ``-26.85`` K.
        """
        result, problems = {}, []
        for name, (path, unit, to_si, from_si) in self._host_parameters().items():
            value = float(getattr(self, name))
            if value == self._start[name]:
                continue  # unchanged: the embedded value itself, no round trip
            if not math.isfinite(value):
                problems.append(f"{name} = {value!r}: not a finite number")
                continue
            lo, hi, what = self._allowed(path, from_si)
            if (lo is not None and value < lo) or (hi is not None and value > hi):
                problems.append(
                    f"{name} = {value:g} {unit}: allowed {_bound(lo, '-inf')} .. "
                    f"{_bound(hi, 'inf')} {unit} ({path}{what})"
                )
                continue
            result[path] = to_si(value)
        if problems:
            raise ValueError("; ".join(problems))
        return result

    def _allowed(self, path: str, from_si) -> tuple[float | None, float | None, str]:
        """Bounds of set path ``path`` in the host's unit (``from_si`` converts)."""
        section, key = path.split(".")
        if path == "conditions.temperature":
            from cranksim.units import T_MAX_K, T_MIN_K

            return from_si(T_MIN_K), from_si(T_MAX_K), ", the model's validity range"
        field = type(getattr(self._base.params, section)).model_fields[key]
        lo = hi = None
        for item in field.metadata:
            lo = getattr(item, "ge", None) if getattr(item, "ge", None) is not None else lo
            lo = getattr(item, "gt", None) if getattr(item, "gt", None) is not None else lo
            hi = getattr(item, "le", None) if getattr(item, "le", None) is not None else hi
        return (
            None if lo is None else round(from_si(lo), 10),
            None if hi is None else round(from_si(hi), 10),
            "",
        )

    def _ensure_session(self) -> None:
        """Start the cranking session from the embedded set and the host's parameters.

        Raises :class:`FmuError` (with the message for the host) when it cannot.
        """
        if self._session is not None:
            return
        if self._error is not None:
            raise FmuError(self._error)
        try:
            from cranksim.errors import CranksimError
            from cranksim.params.loader import apply_overrides
            from cranksim.solve.cosim import CrankingSession
        except Exception as exc:  # an environment without cranksim
            message = f"cannot import cranksim in this Python ({exc}). {REQUIREMENT}"
            raise FmuError(message) from None
        try:
            loaded = apply_overrides(self._base, self._overrides())
            session = CrankingSession(loaded, thermal_feedback=bool(self.thermal_feedback))
        except (CranksimError, ValueError) as exc:
            raise FmuError(
                f"invalid parameter value (parameter set '{self._set_name}' "
                f"embedded in the FMU): {exc}"
            ) from None
        except Exception as exc:
            raise FmuError(
                f"cannot start the cranking session: {type(exc).__name__}: {exc}"
            ) from None
        self._session = session
        self._publish(session.outputs)

    def _publish(self, out) -> None:
        self.crank_speed_rpm = out.crank_speed * RPM_PER_RAD_S
        self.motor_speed_rpm = out.motor_speed * RPM_PER_RAD_S
        self.current_A = out.current
        self.starter_voltage_V = out.starter_voltage
        self.drag_torque_Nm = out.drag_torque
        self.winding_temperature_C = out.winding_temperature - ZERO_CELSIUS_K
        self.commutator_temperature_C = out.commutator_temperature - ZERO_CELSIUS_K
        self.solenoid_temperature_C = out.solenoid_temperature - ZERO_CELSIUS_K
        self.battery_temperature_C = out.battery_temperature - ZERO_CELSIUS_K
        self.state_of_charge = out.state_of_charge
