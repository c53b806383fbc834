"""Wind forecasts on the sphere (models.wind_forecast, io.wind_forecast): the real ECMWF
GRIB sample read at a level, its valid times as seconds since the start; global grids
smooth across the seam and equal in either longitude convention; latitudes in either
order; gradients against finite differences; edges held and reported; and each way a
file can be wrong gives an InvalidInputError that says what to change."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from flightopt.errors import InvalidInputError
from flightopt.io.wind_forecast import forecast_dataset, read_forecast, write_forecast
from flightopt.models.wind_forecast import Forecast
from flightopt.models.wind_sphere import SphereWind

ROOT = Path(__file__).resolve().parents[1]
GRIB = ROOT / "examples" / "uv_on_different_levels.grib"
DEG = math.pi / 180


class Analytic:
    """A smooth global wind, time-dependent, with its exact gradient per radian."""

    time_dependent = True

    def velocity(self, lat, lon, t=0.0):
        c = np.cos(lat)
        u = 10 * c * np.cos(lon) + 4 * c**2 * np.sin(2 * lon) + 1e-4 * t
        v = 6 * c * np.sin(lon) * np.sin(lat) - 3 * c * np.cos(3 * lon)
        return u, v

    def gradient(self, lat, lon, t=0.0):
        c, s = np.cos(lat), np.sin(lat)
        u_lat = -10 * s * np.cos(lon) - 8 * c * s * np.sin(2 * lon)
        u_lon = -10 * c * np.sin(lon) + 8 * c**2 * np.cos(2 * lon)
        v_lat = 6 * np.sin(lon) * (c * c - s * s) + 3 * s * np.cos(3 * lon)
        v_lon = 6 * c * np.cos(lon) * s + 9 * c * np.sin(3 * lon)
        return u_lat, u_lon, v_lat, v_lon


FIELD = Analytic()
LATS = np.arange(-90.0, 90.1, 2.5)
LONS = np.arange(0.0, 360.0, 2.5)


@pytest.fixture(scope="module")
def steady():
    return Forecast.from_field(FIELD, LATS, LONS)


@pytest.fixture(scope="module")
def unsteady():
    return Forecast.from_field(FIELD, LATS, LONS, times=[0.0, 3600.0, 7200.0])


def _grib_u(name: str, level: float) -> np.ndarray:
    """The file's own numbers (cfgrib directly), latitudes made increasing."""
    kwargs = {"filter_by_keys": {"shortName": name}, "indexpath": ""}
    with xr.open_dataset(GRIB, engine="cfgrib", backend_kwargs=kwargs) as ds:
        values = ds[name].sel(isobaricInhPa=level).values
    return np.asarray(values, dtype=float)[:, ::-1, :]


# -- the real GRIB file ---------------------------------------------------------------


@pytest.fixture(scope="module")
def grib500():
    return read_forecast(GRIB, level="500 hPa")


def test_grib_at_500_hpa_gives_the_files_numbers_and_valid_times(grib500):
    f = grib500
    assert isinstance(f, SphereWind)
    assert f.is_global and f.time_dependent
    np.testing.assert_array_equal(f.latitudes, np.arange(-90.0, 91.0, 5.0))
    np.testing.assert_array_equal(f.longitudes, np.arange(0.0, 360.0, 5.0))
    # valid 2017-10-18T18:00 and 2017-10-19T00:00; the default start is the first
    np.testing.assert_array_equal(f.times, [0.0, 21600.0])
    assert f.time_range == (0.0, 21600.0)
    u, v = _grib_u("u", 500.0), _grib_u("v", 500.0)
    np.testing.assert_array_equal(f.u, u)
    np.testing.assert_array_equal(f.v, v)
    assert np.abs(u).max() > 40  # the jet: a real field, not zeros
    # at a node (lat 45°, lon 10°) the interpolant gives the file's numbers
    j, i = 27, 2
    for k, t in enumerate((0.0, 21600.0)):
        got = f.velocity(45 * DEG, 10 * DEG, t)
        assert got == pytest.approx((u[k, j, i], v[k, j, i]), abs=1e-9)
    # the same, written as plain numbers, and the other longitude convention
    assert read_forecast(GRIB, level=500).velocity(0.3, -0.2, 99.0) == f.velocity(0.3, -0.2, 99.0)


def test_grib_start_between_valid_times_interpolates_linearly(grib500):
    f = read_forecast(GRIB, level="500 hPa", start_time="2017-10-18T21:00")
    np.testing.assert_array_equal(f.times, [-10800.0, 10800.0])
    j, i = 27, 2
    u = _grib_u("u", 500.0)
    assert f.velocity(45 * DEG, 10 * DEG, 0.0)[0] == pytest.approx(
        0.5 * (u[0, j, i] + u[1, j, i]), abs=1e-9
    )
    # the same instant as in the forecast read from its first valid time
    assert f.velocity(0.4, 2.0, 1234.0) == pytest.approx(
        grib500.velocity(0.4, 2.0, 1234.0 + 10800.0), abs=1e-12
    )
    aware = read_forecast(GRIB, level=500, start_time="2017-10-18T23:00+02:00")
    np.testing.assert_array_equal(aware.times, [-10800.0, 10800.0])


def test_grib_start_outside_the_valid_times_is_refused():
    with pytest.raises(InvalidInputError) as err:
        read_forecast(GRIB, level="500 hPa", start_time="2017-10-18T12:00")
    assert err.value.key == "wind.time"
    assert "2017-10-18T18:00 UTC to 2017-10-19T00:00 UTC" in str(err.value)


def test_grib_level_where_v_is_missing_says_u_has_it():
    with pytest.raises(InvalidInputError) as err:
        read_forecast(GRIB, level="850 hPa")
    message = str(err.value)
    assert err.value.key == "wind.level"
    assert "no level 850 hPa of 'v'" in message
    assert "'u' has it, 'v' does not" in message
    assert "1000, 700, 500 hPa" in message


def test_grib_with_several_levels_needs_one_and_lists_them():
    with pytest.raises(InvalidInputError) as err:
        read_forecast(GRIB)
    assert err.value.key == "wind.level"
    assert "1000, 850, 700, 500, 400 hPa" in str(err.value)
    with pytest.raises(InvalidInputError) as err:
        read_forecast(GRIB, level="300 hPa")
    assert "1000, 850, 700, 500, 400 hPa" in str(err.value)


def test_truncated_files_are_refused(tmp_path):
    grib = tmp_path / "cut.grib"
    grib.write_bytes(GRIB.read_bytes()[:64])
    with pytest.raises(InvalidInputError) as err:
        read_forecast(grib, level=500)
    assert err.value.key == "wind.file" and "truncated" in str(err.value)
    # a later message cut short too (cfgrib alone would skip it and drop a step)
    data = GRIB.read_bytes()
    grib.write_bytes(data[: len(data) - 100])
    with pytest.raises(InvalidInputError, match="truncated") as err:
        read_forecast(grib, level=500)
    assert err.value.key == "wind.file"
    whole = tmp_path / "whole.nc"
    write_forecast(Forecast.from_field(FIELD, LATS[::8], LONS[::8]), whole)
    netcdf = tmp_path / "cut.nc"
    netcdf.write_bytes(whole.read_bytes()[:64])
    with pytest.raises(InvalidInputError) as err:
        read_forecast(netcdf)
    assert err.value.key == "wind.file"
    with pytest.raises(InvalidInputError) as err:
        read_forecast(tmp_path / "absent.grib")
    assert err.value.key == "wind.file" and "no such file" in str(err.value)


# -- global grids: the seam -----------------------------------------------------------


def test_seam_is_smooth_and_matches_the_field(steady):
    f = steady
    lat = 0.3
    west, east = f.velocity_and_gradient(lat, 359.9 * DEG), f.velocity_and_gradient(lat, -0.1 * DEG)
    assert west == pytest.approx(east, abs=1e-12)
    exact = (*FIELD.velocity(lat, -0.1 * DEG), *FIELD.gradient(lat, -0.1 * DEG))
    assert east == pytest.approx(exact, abs=2e-4)
    # continuous across 0° and across the middle of the seam's cell (where the padded
    # spline is entered from the other side): value and gradient
    eps = 1e-9
    for lon in (0.0, -1.25 * DEG, 358.75 * DEG, 1.25 * DEG):
        a = np.array(f.velocity_and_gradient(lat, lon - eps))
        b = np.array(f.velocity_and_gradient(lat, lon + eps))
        assert np.abs(a - b).max() < 1e-7
    # everywhere round a parallel, to spline accuracy (2.5° grid)
    lons = np.radians(np.linspace(-180.0, 360.0, 2001))
    got = np.array(f.velocity_and_gradient(lat, lons))
    want = np.array([*FIELD.velocity(lat, lons), *FIELD.gradient(lat, lons)])
    assert np.abs(got - want).max() < 2e-4


def test_minus_180_to_180_equals_its_0_to_360_twin(tmp_path, steady):
    shifted = np.where(LONS >= 180, LONS - 360, LONS)
    order = np.argsort(shifted)
    twin = Forecast(LATS, shifted[order], steady.u[:, order], steady.v[:, order])
    assert twin.longitudes[0] == -180.0 and twin.is_global
    a = read_forecast(write_forecast(steady, tmp_path / "east.nc"))
    b = read_forecast(write_forecast(twin, tmp_path / "centred.nc"))
    np.testing.assert_array_equal(xr.open_dataset(tmp_path / "centred.nc").longitude[0], -180.0)
    rng = np.random.default_rng(1)
    lat, lon = rng.uniform(-1.5, 1.5, 500), rng.uniform(-4, 8, 500)
    np.testing.assert_allclose(
        a.velocity_and_gradient(lat, lon), b.velocity_and_gradient(lat, lon), rtol=0, atol=1e-8
    )
    # and the seam of the centred grid, at ±180°
    eps = 1e-9
    left = np.array(b.velocity_and_gradient(0.2, math.pi - eps))
    right = np.array(b.velocity_and_gradient(0.2, -math.pi + eps))
    assert np.abs(left - right).max() < 1e-7


def test_latitudes_in_either_order_give_identical_results(steady):
    flipped = Forecast(LATS[::-1], LONS, steady.u[::-1], steady.v[::-1])
    np.testing.assert_array_equal(flipped.latitudes, steady.latitudes)
    for point in ((0.3, 1.0), (-1.2, 5.0), (math.pi / 2, 0.7), (-math.pi / 2, 2.0)):
        assert flipped.velocity_and_gradient(*point) == steady.velocity_and_gradient(*point)


def test_a_column_repeated_at_360_is_kept_once(steady):
    lons = np.append(LONS, 360.0)
    u = np.concatenate([steady.u, steady.u[:, :1]], axis=1)
    v = np.concatenate([steady.v, steady.v[:, :1]], axis=1)
    again = Forecast(LATS, lons, u, v)
    np.testing.assert_array_equal(again.longitudes, LONS)
    assert again.velocity(0.1, 0.2) == steady.velocity(0.1, 0.2)
    u[5, -1] += 1.0
    with pytest.raises(InvalidInputError, match="same meridian") as err:
        Forecast(LATS, lons, u, v)
    assert err.value.key == "wind.lon"


# -- interpolation --------------------------------------------------------------------


def test_gradient_is_the_derivative_of_the_velocity(unsteady):
    rng = np.random.default_rng(7)
    h = 1e-6
    for _ in range(40):
        lat, lon, t = rng.uniform(-1.4, 1.4), rng.uniform(-3.5, 6.5), rng.uniform(0, 7200)
        u_lat, u_lon, v_lat, v_lon = unsteady.gradient(lat, lon, t)
        (u1, v1), (u0, v0) = unsteady.velocity(lat + h, lon, t), unsteady.velocity(lat - h, lon, t)
        assert (u_lat, v_lat) == pytest.approx(((u1 - u0) / (2 * h), (v1 - v0) / (2 * h)), abs=1e-5)
        (u1, v1), (u0, v0) = unsteady.velocity(lat, lon + h, t), unsteady.velocity(lat, lon - h, t)
        assert (u_lon, v_lon) == pytest.approx(((u1 - u0) / (2 * h), (v1 - v0) / (2 * h)), abs=1e-5)


def test_floats_and_arrays_agree_and_match_the_field(unsteady):
    rng = np.random.default_rng(3)
    lat, lon = rng.uniform(-1.5, 1.5, 300), rng.uniform(-7, 7, 300)
    t = rng.uniform(-600, 7800, 300)  # beyond both ends too: held
    arrays = np.array(unsteady.velocity_and_gradient(lat, lon, t))
    floats = np.array(
        [
            unsteady.velocity_and_gradient(float(a), float(b), float(c))
            for a, b, c in zip(lat, lon, t, strict=True)
        ]
    ).T
    np.testing.assert_allclose(floats, arrays, rtol=0, atol=1e-11)
    held = np.clip(t, 0, 7200)
    want = np.array([*FIELD.velocity(lat, lon, held), *FIELD.gradient(lat, lon, held)])
    assert np.abs(arrays - want).max() < 2e-4
    assert unsteady.velocity(0.2, 0.3, 9000.0) == unsteady.velocity(0.2, 0.3, 7200.0)
    assert unsteady.time_range == (0.0, 7200.0)


def test_regional_grid_holds_its_edges_and_says_where_it_ends():
    lats, lons = np.arange(30.0, 60.1, 1.0), np.arange(-20.0, 30.1, 1.0)
    f = Forecast.from_field(FIELD, lats, lons)
    assert not f.is_global and f.time_range is None and not f.time_dependent
    np.testing.assert_array_equal(f.longitudes, lons)
    assert f.contains(45 * DEG, -10 * DEG) and f.contains(45 * DEG, 350 * DEG)
    assert not f.contains(45 * DEG, 40 * DEG) and not f.contains(20 * DEG, 0.0)
    np.testing.assert_array_equal(
        f.contains(np.radians([45, 45, 70]), np.radians([0, 100, 0])), [True, False, False]
    )
    # beyond the east edge: the edge's values, no gradient across it
    u, v, u_lat, u_lon, v_lat, v_lon = f.velocity_and_gradient(45 * DEG, 40 * DEG)
    edge = f.velocity_and_gradient(45 * DEG, 30 * DEG)
    assert (u, v, u_lat, v_lat) == pytest.approx((edge[0], edge[1], edge[2], edge[4]), abs=1e-12)
    assert u_lon == v_lon == 0.0
    above = f.velocity_and_gradient(np.array(80 * DEG), np.array(0.0))
    assert above[2] == above[4] == 0.0
    assert above[0] == pytest.approx(f.velocity(60 * DEG, 0.0)[0], abs=1e-12)
    # given 0–360, the same grid runs across 0°
    wrapped = Forecast(lats, np.mod(lons, 360), f.u, f.v)
    np.testing.assert_array_equal(wrapped.longitudes, lons)
    assert wrapped.velocity(0.8, 0.1) == pytest.approx(f.velocity(0.8, 0.1), abs=1e-12)


def test_missing_values_are_refused_with_their_count():
    u = np.ones((LATS.size, LONS.size))
    u[10:12, 3] = np.nan
    with pytest.raises(InvalidInputError) as err:
        Forecast(LATS, LONS, u, np.ones_like(u))
    assert err.value.key == "wind.u"
    assert "2 missing values (NaN)" in str(err.value)
    assert "lat = -65°, lon = 7.5°" in str(err.value)


def test_pickles_for_multiprocessing(unsteady):
    again = pickle.loads(pickle.dumps(unsteady))
    assert again.velocity_and_gradient(0.1, 2.0, 100.0) == unsteady.velocity_and_gradient(
        0.1, 2.0, 100.0
    )


# -- NetCDF files ---------------------------------------------------------------------


def _dataset(names=("u", "v"), members=None, units="m s-1"):
    lat, lon = LATS[::4], LONS[::4]
    shape = (lat.size, lon.size)
    dims: tuple[str, ...] = ("latitude", "longitude")
    coords = {"latitude": lat, "longitude": lon}
    rng = np.random.default_rng(0)
    if members is not None:
        shape, dims = (members, *shape), ("number", *dims)
        coords["number"] = np.arange(members)
    data = {n: (dims, rng.normal(size=shape), {"units": units}) for n in names}
    return xr.Dataset(data, coords=coords)


def test_ensemble_member_is_chosen(tmp_path):
    path = tmp_path / "ensemble.nc"
    ds = _dataset(members=3)
    ds.to_netcdf(path, engine="scipy")
    f = read_forecast(path, member=2)
    np.testing.assert_array_equal(f.u, ds.u.values[2])
    with pytest.raises(InvalidInputError) as err:
        read_forecast(path)
    assert err.value.key == "wind.member" and "3 members (0, 1, 2)" in str(err.value)
    with pytest.raises(InvalidInputError, match="no member 7; its members: 0, 1, 2"):
        read_forecast(path, member=7)


def test_a_file_without_winds_lists_its_variables(tmp_path):
    path = tmp_path / "temperature.nc"
    _dataset(names=("t", "z")).to_netcdf(path, engine="scipy")
    with pytest.raises(InvalidInputError) as err:
        read_forecast(path)
    assert err.value.key == "wind.u"
    assert "its variables: 't', 'z'" in str(err.value)


def test_u10_v10_are_read_under_the_default_names(tmp_path):
    path = tmp_path / "surface.nc"
    ds = _dataset(names=("u10", "v10"))
    ds.to_netcdf(path, engine="scipy")
    np.testing.assert_array_equal(read_forecast(path).v, ds.v10.values)


def _grib2(path: Path, names: tuple[str, ...]) -> Path:
    """A small GRIB 2 file of surface fields, from ecCodes' own sample."""
    import eccodes

    rng = np.random.default_rng(5)
    with path.open("wb") as out:
        for name in names:
            handle = eccodes.codes_grib_new_from_samples("regular_ll_sfc_grib2")
            eccodes.codes_set(handle, "shortName", name)
            size = eccodes.codes_get(handle, "Ni") * eccodes.codes_get(handle, "Nj")
            eccodes.codes_set_values(handle, rng.normal(size=size))
            eccodes.codes_write(handle, out)
            eccodes.codes_release(handle)
    return path


def test_grib_10_m_winds_and_a_grib_without_winds(tmp_path):
    surface = _grib2(tmp_path / "surface.grib", ("10u", "10v"))
    f = read_forecast(surface)  # the default u, v: read as u10, v10
    assert not f.is_global and f.time_range is None
    assert read_forecast(surface, u="10u", v="10v").velocity(0.5, 0.2) == f.velocity(0.5, 0.2)
    assert read_forecast(surface, level="10 m").velocity(0.5, 0.2) == f.velocity(0.5, 0.2)
    with pytest.raises(InvalidInputError, match="'u10' is on 10 m") as err:
        read_forecast(surface, level="500 hPa")
    assert err.value.key == "wind.level"
    with pytest.raises(InvalidInputError) as err:
        read_forecast(_grib2(tmp_path / "t.grib", ("2t", "msl")))
    assert err.value.key == "wind.u"
    assert "no wind variable 'u' (nor u10); its variables: 'msl', 't2m'" in str(err.value)


def test_winds_not_in_metres_per_second_are_refused(tmp_path):
    path = tmp_path / "knots.nc"
    _dataset(units="knots").to_netcdf(path, engine="scipy")
    with pytest.raises(InvalidInputError, match="'knots'") as err:
        read_forecast(path)
    assert err.value.key == "wind.u"


def test_u_and_v_on_different_grids_are_refused(tmp_path):
    path = tmp_path / "staggered.nc"
    ds = _dataset(names=("u",))
    lat = LATS[1::4][: ds.latitude.size]
    ds["v"] = (("lat", "lon"), np.zeros((lat.size, ds.longitude.size)), {"units": "m/s"})
    ds = ds.assign_coords(lat=lat, lon=ds.longitude.values)
    ds.to_netcdf(path, engine="scipy")
    with pytest.raises(InvalidInputError, match="different grids") as err:
        read_forecast(path)
    assert err.value.key == "wind.v"


def test_written_forecast_reads_back(tmp_path, unsteady):
    path = write_forecast(unsteady, tmp_path / "f.nc", start_time="2020-03-01T06:00")
    again = read_forecast(path)
    np.testing.assert_array_equal(again.u, unsteady.u)
    np.testing.assert_array_equal(again.times, unsteady.times)
    later = read_forecast(path, start_time="2020-03-01T06:30")
    np.testing.assert_array_equal(later.times, [-1800.0, 1800.0, 5400.0])
    assert forecast_dataset(unsteady).u.attrs["units"] == "m s-1"
