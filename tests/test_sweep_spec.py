"""Sweep files: what they accept, and the errors for what they do not."""

from __future__ import annotations

import numpy as np
import pytest

from flightopt import sweep
from flightopt.errors import FlightoptError
from sweep_helpers import EXAMPLES, write_sweep

GRID = """
[grid]
"initial.altitude" = { start = "1 km", stop = "3 km", num = 3 }
"initial.velocity" = { values = [-50, 0] }
"""


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("sweep_*.toml")), ids=lambda p: p.stem)
def test_example_sweeps_load(path):
    spec = sweep.load(path)
    assert spec.size > 0 and spec.output is not None


def test_product_grid_in_order_and_si(tmp_path):
    spec = sweep.load(write_sweep(tmp_path, GRID))
    assert spec.size == 6
    cols = spec.columns()
    np.testing.assert_array_equal(cols["initial.altitude"], [1000, 1000, 2000, 2000, 3000, 3000])
    np.testing.assert_array_equal(cols["initial.velocity"], [-50, 0, -50, 0, -50, 0])
    part = spec.columns(3, 5)
    np.testing.assert_array_equal(part["initial.altitude"], [2000, 3000])


def test_zip_grid(tmp_path):
    text = 'combine = "zip"\n' + GRID.replace("[-50, 0]", "[-50, 0, 10]")
    spec = sweep.load(write_sweep(tmp_path, text))
    assert spec.size == 3
    np.testing.assert_array_equal(spec.columns()["initial.velocity"], [-50, 0, 10])


def test_override_puts_values_into_the_base(tmp_path):
    spec = sweep.load(write_sweep(tmp_path, GRID))
    doc = spec.document({"initial.altitude": np.float64(5.0)})
    assert doc["initial"]["altitude"] == 5.0 and type(doc["initial"]["altitude"]) is float
    assert spec.base["initial"]["altitude"] == "11 km"  # the base is not modified


@pytest.mark.parametrize(
    "text, key",
    [
        ('[grid]\n"initial.altitud" = { values = [1] }', "grid.initial.altitud"),
        ('[grid]\n"vehicles.mass" = { values = [1] }', "grid.vehicles.mass"),
        ('[grid]\n"initial.altitude" = { values = [] }', "grid.initial.altitude.values"),
        ('[grid]\n"initial.altitude" = { start = 1, stop = 2 }', "grid.initial.altitude"),
        ('[grid]\n"initial.altitude" = { start = 1, stop = 2, num = 0 }', "num"),
        ('[grid]\n"initial.altitude" = { values = [1, nan] }', "values[1]"),
        ('[grid]\n"initial.altitude" = { values = ["3 kg"] }', "values[0]"),
        ('[grid]\n"initial.altitude" = { values = [1], step = 2 }', "step"),
        ('[grid]\n"vehicle.mass" = { values = [1000, -5] }', "grid.vehicle.mass"),
        ('[grid]\n"vehicle.constant_mass" = { start = 0, stop = 1, num = 2 }', "not a number"),
        ('combine = "outer"\n[grid]\n"initial.altitude" = { values = [1] }', "combine"),
        ('[grid]\n"initial.altitude" = { values = [1] }\n[run]\ntimeout = -1', "run.timeout"),
        ('[grid]\n"initial.altitude" = { values = [1] }\n[run]\nretries = 1', "run.retries"),
        ('[grids]\n"initial.altitude" = { values = [1] }', "grids"),
        ("", "grid"),
    ],
)
def test_bad_sweep_files_name_the_key(tmp_path, text, key):
    with pytest.raises(FlightoptError) as info:
        sweep.load(write_sweep(tmp_path, text))
    assert key in str(info.value)


def test_zip_needs_equal_lengths(tmp_path):
    with pytest.raises(FlightoptError, match="equal length"):
        sweep.load(write_sweep(tmp_path, 'combine = "zip"\n' + GRID))


def test_missing_base_and_missing_file(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('base = "nowhere.toml"\n[grid]\n"a.b" = { values = [1] }\n')
    with pytest.raises(FlightoptError, match="not found"):
        sweep.load(path)
    with pytest.raises(FlightoptError, match="sweep file not found"):
        sweep.load(tmp_path / "absent.toml")


def test_string_axis_for_a_non_numeric_key(tmp_path):
    text = '[grid]\n"solver.method" = { values = ["closed-form", "shooting"] }\n'
    spec = sweep.load(write_sweep(tmp_path, text))
    assert list(spec.columns()["solver.method"]) == ["closed-form", "shooting"]
    assert not spec.axes[0].numeric


def test_whole_number_axis_keeps_its_type(tmp_path):
    text = (
        '[grid]\n"solver.method" = { values = ["collocation"] }\n'
        '"solver.intervals" = { values = [20, 40] }\n'
    )
    spec = sweep.load(write_sweep(tmp_path, text, base="meditch_lander.toml"))
    assert spec.axes[1].kind == "int"
    assert list(spec.columns()["solver.intervals"]) == [20, 40]
    schema = sweep.table_schema(spec)
    assert str(schema.field("solver.intervals").type) == "int64"
    with pytest.raises(FlightoptError, match="all whole numbers"):
        sweep.load(write_sweep(tmp_path, '[grid]\n"solver.intervals" = { values = [20, "x"] }'))


def test_sweep_hash_changes_with_what_decides_the_table(tmp_path):
    a = sweep.load(write_sweep(tmp_path, GRID))
    b = sweep.load(write_sweep(tmp_path, GRID.replace("num = 3", "num = 4")))
    assert sweep.sweep_hash(a) != sweep.sweep_hash(b)
    assert sweep.sweep_hash(a) != sweep.sweep_hash(a, version="9.9")
    assert sweep.sweep_hash(a) == sweep.sweep_hash(sweep.load(write_sweep(tmp_path, GRID)))


def test_chunking_is_whole_rounds(tmp_path):
    spec = sweep.load(write_sweep(tmp_path, GRID))
    assert sweep.chunk_points(spec, 10.0, workers=1) == 1
    assert sweep.chunk_points(spec, 1e-6, workers=1) == 6
    assert sweep.chunk_points(spec, 1e-6, workers=2) == 3
    chunks = sweep.chunks(spec, 4)
    assert [(c.start, c.stop) for c in chunks] == [(0, 4), (4, 6)]
    assert len({c.key for c in chunks}) == 2
