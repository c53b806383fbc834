"""The data behind a sweep map: the arrays plotted are the table's."""

from __future__ import annotations

import numpy as np
import pytest

from flightopt import sweep
from flightopt.errors import FlightoptError
from flightopt.sweep.maps import sweep_map
from sweep_helpers import write_sweep

GRID = """
[grid]
"initial.altitude" = { values = [100, 2000, 11000] }
"initial.velocity" = { values = [-300, -50, 0, 20] }
"vehicle.max_mass_flow" = { values = [40, 50] }
"""


def test_map_cells_are_the_table_values(tmp_path):
    table = sweep.run(sweep.load(write_sweep(tmp_path, GRID)))
    m = sweep_map(
        table,
        "initial.altitude",
        "initial.velocity",
        "switch_time",
        {"vehicle.max_mass_flow": "50"},
    )
    np.testing.assert_array_equal(m.x, [100, 2000, 11000])
    np.testing.assert_array_equal(m.y, [-300, -50, 0, 20])
    for row in table.to_pylist():
        if row["vehicle.max_mass_flow"] != 50:
            continue
        i = list(m.y).index(row["initial.velocity"])
        j = list(m.x).index(row["initial.altitude"])
        assert m.solved[i, j] == (row["status"] == "success")
        if m.solved[i, j]:
            assert m.z[i, j] == row["switch_time"]
        else:
            assert np.isnan(m.z[i, j])
    assert sum(m.counts.values()) == 12


def test_map_needs_the_other_axes_fixed(tmp_path):
    table = sweep.run(sweep.load(write_sweep(tmp_path, GRID)))
    with pytest.raises(FlightoptError, match="--where"):
        sweep_map(table, "initial.altitude", "initial.velocity", "switch_time")
    with pytest.raises(FlightoptError, match="not a value"):
        sweep_map(
            table,
            "initial.altitude",
            "initial.velocity",
            "switch_time",
            {"vehicle.max_mass_flow": "45"},
        )


def test_figure_draws_the_map(tmp_path):
    from flightopt.plotting.sweep import sweep_figure

    table = sweep.run(sweep.load(write_sweep(tmp_path, GRID)))
    m = sweep_map(
        table, "initial.altitude", "initial.velocity", "final_mass", {"vehicle.max_mass_flow": "40"}
    )
    fig = sweep_figure(m, "t")
    mesh = fig.axes[0].collections[0]
    np.testing.assert_array_equal(
        np.ma.filled(mesh.get_array(), np.nan).ravel()[m.solved.ravel()], m.z[m.solved]
    )
