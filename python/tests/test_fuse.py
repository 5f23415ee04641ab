"""imud.fuse and the step API against `imuctl fuse` (the same tracker, the same file), and their
errors for bad input."""

import numpy as np
import pytest

import imud
from conftest import tum_rows

SERIAL_CAPTURES = ["serial/ximu3/imu.csv", "serial/witmotion/imu.csv", "serial/mavlink/imu.csv"]


@pytest.fixture(scope="module")
def wobble_csv(tmp_path_factory):
    """20 s of the built-in hand-held wobble with a magnetometer (9D), as a CSV file."""
    path = tmp_path_factory.mktemp("sim") / "wobble.csv"
    s = imud.simulate("wobble", 20.0)["imu"]
    imud.write_euroc(path, s["timestamps_ns"], s["gyr"], s["acc"], s["mag"])
    return path


def fuse_file(path, **settings):
    d = imud.read_euroc(path)
    return d, imud.fuse(d["gyr"], d["acc"], d["mag"], timestamps_ns=d["timestamps_ns"], **settings)


def assert_same_as_imuctl(imuctl, tmp_path, csv, filter="layered", cli=(), **settings):
    d, r = fuse_file(csv, filter=filter, **settings)
    assert r.accepted.all()
    ours = tmp_path / "ours.tum"
    imud.write_tum(ours, d["timestamps_ns"][r.accepted], r.quat[r.accepted], nine_decimals=True)
    theirs = tmp_path / "imuctl.tum"
    imuctl("fuse", csv, "-o", theirs, "--filter", filter, *cli)
    ours_rows, their_rows = tum_rows(ours), tum_rows(theirs)
    assert len(ours_rows) == len(their_rows) == len(d["gyr"])
    assert ours_rows == their_rows
    # And as numbers: the printed nine decimals are the fused values to within half a unit.
    printed = np.loadtxt(their_rows)
    assert np.abs(printed[:, [7, 4, 5, 6]] - r.quat).max() <= 5e-10


@pytest.mark.parametrize("capture", SERIAL_CAPTURES)
def test_fuse_equals_imuctl_on_captures(imuctl, tmp_path, source_dir, capture):
    assert_same_as_imuctl(imuctl, tmp_path, source_dir / "tests/data" / capture)


@pytest.mark.parametrize("filter", ["layered", "complementary", "gyro"])
def test_fuse_equals_imuctl_9d(imuctl, tmp_path, wobble_csv, filter):
    assert_same_as_imuctl(imuctl, tmp_path, wobble_csv, filter=filter)


def test_offline_equals_imuctl_fuse_offline(imuctl, tmp_path, wobble_csv):
    assert_same_as_imuctl(imuctl, tmp_path, wobble_csv, cli=["--offline"], offline=True)
    _, online = fuse_file(wobble_csv)
    _, smoothed = fuse_file(wobble_csv, offline=True)
    assert smoothed.state is None
    assert np.abs(online.quat - smoothed.quat).max() > 1e-4


def test_settings_reach_the_filter_as_imuctl_gives_them(imuctl, tmp_path, wobble_csv):
    assert_same_as_imuctl(imuctl, tmp_path, wobble_csv,
                          cli=["--layered.accel_tau_s", "0.5", "--layered.mag.norm_tolerance", "0.05",
                               "--layered.rest_bias", "false", "--latency", "0.002"],
                          accel_tau_s=0.5, settings={"mag": {"norm_tolerance": 0.05}}, rest_bias=False,
                          latency_s=0.002)
    _, default = fuse_file(wobble_csv)
    _, changed = fuse_file(wobble_csv, accel_tau_s=0.5)
    assert np.abs(default.quat - changed.quat).max() > 1e-4
    _, dotted = fuse_file(wobble_csv, **{"mag.norm_tolerance": 0.05})
    _, nested = fuse_file(wobble_csv, settings={"mag": {"norm_tolerance": 0.05}})
    np.testing.assert_array_equal(dotted.quat, nested.quat)
    with pytest.raises(ValueError, match="accel_tau_s: given twice"):
        fuse_file(wobble_csv, settings={"accel_tau_s": 1.0}, accel_tau_s=2.0)


def test_complementary_settings_reach_the_filter_as_imuctl_gives_them(imuctl, tmp_path, wobble_csv):
    assert_same_as_imuctl(imuctl, tmp_path, wobble_csv, filter="complementary",
                          cli=["--complementary.accel_gain_per_s", "1.5", "--accel-lowpass", "0",
                               "--complementary.mag_norm_tolerance_uT", "4"],
                          accel_gain_per_s=1.5, accel_lowpass_tau_s=0, mag_norm_tolerance_uT=4.0)
    _, default = fuse_file(wobble_csv, filter="complementary")
    _, raw = fuse_file(wobble_csv, filter="complementary", accel_lowpass_tau_s=0)
    assert np.abs(default.quat - raw.quat).max() > 1e-4
    names = [s["name"] for s in imud.complementary_settings()]
    assert "accel_lowpass_tau_s" in names and "accel_lowpass_tau_s" in imud.ComplementaryFilter.__doc__
    with pytest.raises(ValueError, match=r"startup_gain_factor = 0.5 is outside its valid range \[1, 1000\]"):
        imud.ComplementaryFilter(0.01, startup_gain_factor=0.5)
    with pytest.raises(ValueError, match="accel_gain_per_s: is a setting of the complementary filter, not of 'layered'"):
        imud.LayeredFilter(0.01, accel_gain_per_s=1.0)


def assert_same_state(a, b, path=""):
    assert set(a) == set(b), path
    for key in a:
        if isinstance(a[key], dict):
            assert_same_state(a[key], b[key], path + key + ".")
        elif isinstance(a[key], list):  # a list of dicts (the clip bridge's path)
            assert len(a[key]) == len(b[key]), path + key
            for k, (x, y) in enumerate(zip(a[key], b[key])):
                assert_same_state(x, y, f"{path}{key}[{k}].")
        else:
            assert np.array_equal(a[key], b[key]), path + key


@pytest.mark.parametrize("cls", [imud.LayeredFilter, imud.ComplementaryFilter])
def test_state_round_trip_continues_exactly(wobble_csv, cls):
    """A filter whose state is read and assigned back mid-stream continues exactly as one left
    alone: the dict carries every field (it is read into a default state, so a field it lacked
    would be reset and show here)."""
    d = imud.read_euroc(wobble_csv)
    dt = float(np.median(np.diff(d["timestamps_ns"]))) * 1e-9
    a, untouched = cls(dt), cls(dt)
    n = len(d["gyr"])
    for k in range(n):
        row = (d["gyr"][k], d["acc"][k], d["mag"][k])
        if k in (n // 3, n // 2):
            a.state = a.state
        qa, qu = a.update(*row), untouched.update(*row)
        assert np.array_equal(qa, qu), f"row {k}"
    assert np.array_equal(a.bias, untouched.bias)
    # Every field, also those the orientation does not depend on (the uncertainty model's).
    assert_same_state(a.state, untouched.state)
    state = a.state
    if cls is imud.LayeredFilter:
        assert {"q_inertial_body", "q_tilt", "q_heading", "bias_rad_s", "bias_covariance", "clip", "accel_lp",
                "mag", "window"} <= set(state)
        assert state["accel_lp"]["output"].shape == (3,) and state["bias_covariance"].shape == (3, 3)
    fresh = cls(dt)
    fresh.update(d["gyr"][0], d["acc"][0], d["mag"][0])
    fresh.state = state
    np.testing.assert_array_equal(fresh.quat, a.quat)
    if cls is imud.LayeredFilter:
        # An open clip's path (a list of steps) goes through the dict and back as it was.
        assert state["clip"]["path"] == [] and state["clip"]["path_overflowed"] is False
        state["clip"]["path"] = [{"t_s": 1.25, "q_inertial_body": np.array([0.6, 0.0, 0.8, 0.0]),
                                  "guess_rad": np.zeros(3)},
                                 {"t_s": 1.26, "q_inertial_body": np.array([0.0, 1.0, 0.0, 0.0]),
                                  "guess_rad": np.array([0.0, 0.0, 0.02])}]
        fresh.state = state
        assert_same_state(fresh.state, state)
        state["clip"]["path"] = [{"t_s": 1.25}]
        with pytest.raises(KeyError, match=r"state: missing key 'clip.path\[0\].q_inertial_body'"):
            fresh.state = state


def test_state_errors_name_the_key(wobble_csv):
    f = imud.LayeredFilter(0.01)
    f.update([0.0, 0.0, 0.0], [0.0, 0.0, 9.81], [0.0, 20.0, -40.0])
    state = f.state
    del state["mag"]["disturbed"]
    with pytest.raises(KeyError, match="state: missing key 'mag.disturbed'"):
        f.state = state
    state = f.state
    state["q_tilt"] = np.zeros(3)
    with pytest.raises(ValueError, match=r"state: q_tilt must have shape \(4,\)"):
        f.state = state
    with pytest.raises(ValueError, match="the gyro filter's state cannot be set"):
        g = imud.GyroFilter(0.01)
        g.state = g.state


def test_result_fields(wobble_csv):
    d, r = fuse_file(wobble_csv)
    n = len(d["gyr"])
    assert r.quat.shape == (n, 4) and r.bias.shape == (n, 3) and r.status.shape == (n,)
    assert r.rest.dtype == bool and r["quat"] is r.quat
    np.testing.assert_allclose(np.linalg.norm(r.quat, axis=1), 1.0, atol=1e-12)
    # The first 1.5 s are the tracker's start-up phase (startup_s), flagged as initializing.
    t_s = (d["timestamps_ns"] - d["timestamps_ns"][0]) * 1e-9
    assert r.initializing[t_s < 1.4].all() and not r.initializing[t_s > 5].any()
    assert r.counters["samples_in"] == n and r.counters["samples_accepted"] == n
    assert r.counters["rest_samples"] == int(r.rest.sum())
    assert set(r.state) >= {"q_world_body", "q_inertial_body", "q_tilt", "q_heading", "bias_rad_s"}
    np.testing.assert_array_equal(r.state["q_world_body"], r.quat[-1])


def test_dt_gives_timestamps_k_dt(imuctl, tmp_path):
    s = imud.simulate("turntable", 5.0)["imu"]
    dt = 1 / 200
    np.testing.assert_array_equal(s["timestamps_ns"], np.arange(len(s["gyr"])) * 5_000_000)
    a = imud.fuse(s["gyr"], s["acc"], s["mag"], dt=dt)
    b = imud.fuse(s["gyr"], s["acc"], s["mag"], timestamps_ns=s["timestamps_ns"])
    np.testing.assert_array_equal(a.quat, b.quat)


@pytest.mark.parametrize("filter_class, name", [(imud.LayeredFilter, "layered"),
                                                (imud.ComplementaryFilter, "complementary"),
                                                (imud.GyroFilter, "gyro")])
def test_step_api_equals_batch(filter_class, name):
    s = imud.simulate("wobble", 4.0)["imu"]
    settings = {"accel_tau_s": 1.0} if name == "layered" else {}
    batch = imud.fuse(s["gyr"], s["acc"], s["mag"], dt=0.005, filter=name, **settings)
    f = filter_class(0.005, **settings)
    steps = np.array([f.update(g, a, m) for g, a, m in zip(s["gyr"], s["acc"], s["mag"])])
    np.testing.assert_array_equal(steps, batch.quat)
    np.testing.assert_array_equal(f.quat, batch.quat[-1])
    np.testing.assert_array_equal(f.bias, batch.bias[-1])
    assert f.status == batch.status[-1] and f.samples == len(steps)


def test_6d_without_mag_and_nan_readings():
    s = imud.simulate("turntable", 3.0)["imu"]
    r6 = imud.fuse(s["gyr"], s["acc"], dt=0.005)
    acc = s["acc"].copy()
    acc[100:110] = np.nan
    r = imud.fuse(s["gyr"], acc, dt=0.005)
    assert r.accepted.all() and r.counters["accel_nonfinite"] == 10
    assert np.isfinite(r.quat).all()
    assert not np.array_equal(r.quat, r6.quat)


def test_dropped_rows_are_nan_and_counted():
    s = imud.simulate("turntable", 1.0)["imu"]
    t = s["timestamps_ns"].copy()
    t[50] = t[49]  # a duplicate time: the tracker drops it
    r = imud.fuse(s["gyr"], s["acc"], timestamps_ns=t)
    assert not r.accepted[50] and r.accepted.sum() == len(t) - 1
    assert np.isnan(r.quat[50]).all() and r.counters["dropped_duplicate_time"] == 1


def test_bad_shapes():
    g = np.zeros((10, 3))
    with pytest.raises(ValueError, match=r"gyr must have shape \(N, 3\), not \(10, 4\)"):
        imud.fuse(np.zeros((10, 4)), g, dt=0.01)
    with pytest.raises(ValueError, match=r"acc has 9 rows, gyr 10"):
        imud.fuse(g, np.zeros((9, 3)), dt=0.01)
    with pytest.raises(ValueError, match=r"mag must have shape \(N, 3\), not \(10,\)"):
        imud.fuse(g, g, np.zeros(10), dt=0.01)
    with pytest.raises(ValueError, match=r"timestamps_ns must be integers of shape \(10,\)"):
        imud.fuse(g, g, timestamps_ns=np.arange(5))
    with pytest.raises(TypeError, match="gyr must be an array of numbers"):
        imud.fuse("abc", g, dt=0.01)
    with pytest.raises(ValueError, match="acc must have shape"):
        imud.LayeredFilter(0.01).update([0, 0, 0], [1, 2])


def test_nan_gyro_and_bad_time():
    g = np.zeros((10, 3))
    bad = g.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"gyr\[3\] is not finite"):
        imud.fuse(bad, g, dt=0.01)
    with pytest.raises(ValueError, match="give either dt"):
        imud.fuse(g, g)
    with pytest.raises(ValueError, match="give either dt"):
        imud.fuse(g, g, dt=0.01, timestamps_ns=np.arange(10))
    for dt in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="dt must be > 0"):
            imud.fuse(g, g, dt=dt)
    with pytest.raises(ValueError, match="gyr is not finite"):
        imud.LayeredFilter(0.01).update([np.inf, 0, 0])


def test_bad_settings_say_what_the_configuration_file_says():
    g = np.zeros((10, 3))
    cases = [
        ({"accel_tau_s": 0}, r"accel_tau_s = 0 is outside its valid range \(0, 86400\]"),
        ({"mag.dip_tolerance_rad": 2.0}, r"mag.dip_tolerance_rad = 2 is outside its valid range \(0, 1.5707963267948966\]"),
        ({"accel_tau_s": float("nan")}, "accel_tau_s: expected a number"),
        ({"accel_tau_s": True}, "accel_tau_s: expected a number"),
        ({"rest_bias": 1}, "rest_bias: expected true or false"),
        ({"acel_tau_s": 1.0}, r"acel_tau_s: unknown key \(known here: latency_s, gap_threshold_s, accel_tau_s"),
        ({"latency_s": -1.0}, "latency_s: must be >= 0"),
        ({"gap_threshold_s": 0.0}, r"gap_threshold_s: 0 is outside \(0, 3600\] s"),
    ]
    for settings, message in cases:
        with pytest.raises(ValueError, match=message):
            imud.fuse(g, g, dt=0.01, **settings)
        with pytest.raises(ValueError, match=message):
            imud.LayeredFilter(0.01, **settings)
    with pytest.raises(ValueError, match="accel_tau_s: is a setting of the layered filter, not of 'complementary'"):
        imud.fuse(g, g, dt=0.01, filter="complementary", accel_tau_s=1.0)
    with pytest.raises(ValueError, match=r"unknown filter 'vqf' \(known: layered, complementary, gyro\)"):
        imud.fuse(g, g, dt=0.01, filter="vqf")


def test_settings_table_is_the_configuration_files():
    names = [s["name"] for s in imud.layered_settings()]
    assert "accel_tau_s" in names and "bias.clip_rad_s" in names and "mag.norm_tolerance" in names
    assert "accel_tau_s" in imud.fuse.__doc__ and "bias.clip_rad_s" in imud.LayeredFilter.__doc__
