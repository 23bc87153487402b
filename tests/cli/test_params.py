"""``cranksim params`` (moved from tests/test_cli.py, every check kept)."""

from __future__ import annotations

from cranksim.params.loader import load_params, to_toml
from tests.cli.helpers import run, run_json


def test_params_show_json(capsys):
    doc = run_json(capsys, "params", "show", "ned-r78m45")
    assert doc["name"] == "ned-r78m45"
    bore = doc["parameters"]["engine"]["bore"]
    assert bore == {
        "value": 0.081,
        "unit": "m",
        "status": "given",
        "source": bore["source"],
    }
    assert "81 mm" in bore["source"]
    assert doc["parameters"]["battery"]["r_internal_ref"]["unit"] == "Ohm"


def test_params_show_override_marked(capsys):
    doc = run_json(capsys, "params", "show", "--set", "engine.bore=0.082")
    assert doc["parameters"]["engine"]["bore"]["value"] == 0.082
    assert doc["parameters"]["engine"]["bore"]["status"] == "override"


def test_params_list_and_show_table(capsys):
    code, out, _ = run(capsys, "params", "list")
    assert code == 0
    assert "ned-r78m45" in out and "r78m45-bench" in out
    code, out, _ = run(capsys, "params", "show", "r78m45-bench")
    assert code == 0
    assert "battery.u0_ref" in out and "calibrated" in out and "Ohm" in out


def test_params_check_ok(capsys, tmp_path):
    path = tmp_path / "good.toml"
    path.write_text(to_toml(load_params("ned-r78m45")))
    code, out, err = run(capsys, "params", "check", str(path))
    assert code == 0, err
    assert out.strip() == f"{path}: ok"
