"""Files (EuRoC CSV, TUM, movement ranges) and BROAD's metrics against `imuctl eval` and hand-derived
errors."""

import math

import numpy as np
import pytest

import imud
from conftest import tum_rows


def test_euroc_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    t = np.arange(50, dtype=np.int64) * 3_333_333 + 17
    gyr, acc, mag = rng.normal(size=(3, 50, 3))
    path = tmp_path / "imu.csv"
    imud.write_euroc(path, t, gyr, acc, mag)
    d = imud.read_euroc(path)
    np.testing.assert_array_equal(d["timestamps_ns"], t)
    for key, v in (("gyr", gyr), ("acc", acc), ("mag", mag)):
        np.testing.assert_array_equal(d[key], v)
    imud.write_euroc(path, t, gyr, acc)
    assert imud.read_euroc(path)["mag"] is None


def test_bad_lines_name_file_and_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("#timestamp\n1,0,0,0,0,0,9.8\n2,0,0,x,0,0,9.8\n3,0,0,0,0,0,9.8\n")
    with pytest.raises(imud.FormatError, match=rf"^{path}:3: ") as e:
        imud.read_euroc(path)
    assert e.value.path == str(path) and e.value.line == 3 and isinstance(e.value, ValueError)
    d = imud.read_euroc(path, skip_bad_lines=True)
    assert len(d["gyr"]) == 2 and d["skipped_lines"] == 1
    with pytest.raises(imud.FormatError, match="missing.csv"):
        imud.read_euroc(tmp_path / "missing.csv")
    bad_ranges = tmp_path / "movement.csv"
    bad_ranges.write_text("# start_ns,end_ns\n10,20\n30,25\n")
    with pytest.raises(imud.FormatError, match=rf"{bad_ranges}:3: expected 'start_ns,end_ns' with start <= end"):
        imud.read_ranges(bad_ranges)


def test_tum_round_trip_with_nan(tmp_path):
    q = np.array([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [np.nan] * 4])
    t = np.array([0, 1_000_000_001, 2_000_000_002])
    path = tmp_path / "t.tum"
    imud.write_tum(path, t, q, header="a test")
    d = imud.read_tum(path)
    np.testing.assert_array_equal(d["timestamps_ns"], t)
    np.testing.assert_array_equal(d["quat"][:2], q[:2])
    assert np.isnan(d["quat"][2]).all()
    # The file's own order is t x y z qx qy qz qw.
    assert tum_rows(path)[1].split()[4:] == ["0.5", "0.5", "0.5", "0.5"]


def test_orientation_errors_hand_derived():
    ident = [1, 0, 0, 0]
    about_z = imud.axis_angle_to_quat([0, 0, 1], 0.1)
    about_x = imud.axis_angle_to_quat([1, 0, 0], 0.2)
    e = imud.eval.orientation_errors(np.array([about_z, about_x, -about_x]), ident)
    np.testing.assert_allclose(e["total_rad"], [0.1, 0.2, 0.2], atol=1e-12)
    np.testing.assert_allclose(e["heading_rad"], [0.1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(e["inclination_rad"], [0, 0.2, 0.2], atol=1e-7)


def test_compare_equals_imuctl_eval(imuctl, tmp_path):
    r = imud.simulate("wobble", 30.0)
    imu, truth = r["imu"], r["truth"]
    fused = imud.fuse(imu["gyr"], imu["acc"], imu["mag"], timestamps_ns=imu["timestamps_ns"])
    est_path, truth_path, ranges_path = tmp_path / "est.tum", tmp_path / "truth.tum", tmp_path / "movement.csv"
    imud.write_tum(est_path, imu["timestamps_ns"], fused.quat)
    imud.write_tum(truth_path, truth["timestamps_ns"], truth["quat"])
    ranges_path.write_text("5000000000,12000000000\n15000000000,29000000000\n")
    ranges = imud.read_ranges(ranges_path)
    np.testing.assert_array_equal(ranges, [[5_000_000_000, 12_000_000_000], [15_000_000_000, 29_000_000_000]])
    ours = imud.eval.compare(imu["timestamps_ns"], fused.quat, truth["timestamps_ns"], truth["quat"], ranges)
    printed = dict(line.split() for line in imuctl("eval", est_path, truth_path, "--movement", ranges_path).splitlines()
                   if line.endswith(tuple("0123456789")) and line.count(" ") == 1)
    for key in ("total_rmse_deg", "heading_rmse_deg", "inclination_rmse_deg"):
        assert f"{ours[key]:.4f}" == printed[key]
    # By hand: the RMSE over the scored rows of the per-sample total error.
    t = imu["timestamps_ns"]
    inside = ((t >= 5e9) & (t <= 12e9)) | ((t >= 15e9) & (t <= 29e9))
    rows = np.searchsorted(truth["timestamps_ns"], t[inside])
    total = imud.eval.orientation_errors(fused.quat[inside], truth["quat"][rows])["total_rad"]
    assert ours["total_rmse_deg"] == pytest.approx(math.degrees(math.sqrt(np.mean(total**2))), rel=1e-12)
    assert ours["matched"] == inside.sum() and ours["outside_ranges"] == (~inside).sum()
