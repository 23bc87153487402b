"""The [starter_thermal] section, the battery's thermal masses and conditions.engine_temperature
(issue 22): optional with defaults, validated, every value of the sets with its provenance."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from cranksim.errors import ParameterError
from cranksim.params.loader import apply_overrides, load_params, to_toml
from cranksim.params.schema import SECTIONS, StarterThermal
from cranksim.physics.starter_thermal import StarterThermalDesign

SETS = Path(__file__).resolve().parents[2] / "src" / "cranksim" / "params" / "sets"
BATTERY_ADDED = (
    "lead_mass",
    "electrolyte_mass",
    "lead_specific_heat",
    "electrolyte_specific_heat",
    "ambient_conductance",
)


def test_registered_and_optional():
    assert SECTIONS["starter_thermal"] is StarterThermal
    bench = load_params("r78m45-bench")  # a set written before issue 22: loads, defaults
    assert bench.params.starter_thermal == StarterThermal()
    assert bench.params.conditions.engine_temperature is None
    assert bench.params.battery.ambient_conductance == 1.7


def test_the_defaults_are_phase_1s_design():
    d = StarterThermalDesign()
    s = StarterThermal()
    assert {k: getattr(s, k) for k in d._fields} == d._asdict()


@pytest.mark.parametrize("name", ["ned-r78m45.toml", "ned-r78m45-improved.toml"])
def test_every_value_of_the_sets_is_estimated_with_a_source(name):
    raw = tomllib.loads((SETS / name).read_text("utf-8"))
    section = raw["starter_thermal"]
    assert set(section) == set(StarterThermal.model_fields)
    for key in [*section, *BATTERY_ADDED]:
        entry = section.get(key) or raw["battery"][key]
        assert entry["status"] == "estimated", key
        assert len(entry["source"]) > 10, key
    if "improved" in name:  # the same hardware: the estimates of ned-r78m45, said so
        assert all(e["source"].startswith("as ned-r78m45") for e in section.values())


def test_bad_values_are_refused_naming_the_field():
    base = load_params("ned-r78m45")
    with pytest.raises(ParameterError, match="armature_copper_mass"):
        apply_overrides(base, {"starter_thermal.armature_copper_mass": -0.1})
    with pytest.raises(ParameterError, match="winding_insulation_limit"):
        apply_overrides(base, {"starter_thermal.winding_insulation_limit": 460.0})
    with pytest.raises(ParameterError, match="engine_temperature"):
        apply_overrides(base, {"conditions.engine_temperature": 500.0})


def test_the_section_round_trips_through_toml(tmp_path):
    loaded = apply_overrides(load_params("ned-r78m45"), {"starter_thermal.air_gap": 8e-4})
    path = tmp_path / "set.toml"
    path.write_text(to_toml(loaded), "utf-8")
    back = load_params(str(path))
    assert back.params.starter_thermal.air_gap == 8e-4
    assert back.params.starter_thermal == loaded.params.starter_thermal
