"""imud.simulate against truth worked out by hand, and its errors."""

import math

import numpy as np
import pytest

import imud


def test_quiz(source_dir):
    # The lecture's quiz (sim/scenarios/quiz.toml), two explicit-Euler steps of 0.01 s on a 1 kg
    # sphere (I = 0.4) pushed by F = (2√3, 2, 0) N at (-1, 0, 0) m during the first step, gravity
    # (0, -9.81, 0):
    #   v1 = dt (F/m + g) = (0.034641016, -0.0781, 0); x2 = dt v1 = (3.4641016e-4, -7.81e-4, 0)
    #   τ = r × F = (0, 0, -2); L1 = dt τ; ω1 = L1 / I = (0, 0, -0.05)
    #   q2 = normalize(q1 + dt/2 [0, ω1] ⊗ q1) = normalize([1, 0, 0, -2.5e-4])
    r = imud.simulate(source_dir / "sim/scenarios/quiz.toml")
    truth = r["truth"]
    np.testing.assert_array_equal(truth["timestamps_ns"], [0, 10_000_000, 20_000_000])
    np.testing.assert_allclose(truth["position"][-1], [0.01 * 0.01 * 2 * math.sqrt(3), 0.01 * 0.01 * (2 - 9.81), 0],
                               rtol=1e-12, atol=1e-18)
    w = 1 / math.sqrt(1 + 2.5e-4**2)
    np.testing.assert_allclose(truth["quat"][-1], [w, 0, 0, -2.5e-4 * w], rtol=1e-12, atol=1e-18)


def test_ideal_turntable_reads_its_truth():
    # Built-in turntable: tilted 20° about x, turning 45°/s about world z on a pivot, isotropic
    # body. An ideal IMU reads the body rate R(q)ᵀ ω_world, the specific force R(q)ᵀ (0, 0, g)
    # and the field R(q)ᵀ (0, 20, -40) µT.
    r = imud.simulate("turntable", 2.0, ideal=True)
    imu, truth = r["imu"], r["truth"]
    # Samples at 0, 5, …, 2000 ms: both ends included.
    assert len(imu["gyr"]) == 401 and imu["timestamps_ns"][1] - imu["timestamps_ns"][0] == 5_000_000
    # The sample instants fall on integrator steps (1 ms), so each has a truth row.
    rows = np.searchsorted(truth["timestamps_ns"], imu["timestamps_ns"])
    np.testing.assert_array_equal(truth["timestamps_ns"][rows], imu["timestamps_ns"])
    r_wb = imud.quat_to_matrix(truth["quat"][rows])
    body = lambda v: np.einsum("nji,j->ni", r_wb, v)  # noqa: E731 (Rᵀ v per row)
    np.testing.assert_allclose(imu["gyr"], body(np.array([0, 0, math.pi / 4])), atol=1e-9)
    np.testing.assert_allclose(imu["acc"], body(np.array([0, 0, 9.80665])), atol=1e-9)
    np.testing.assert_allclose(imu["mag"], body(np.array([0.0, 20.0, -40.0])), atol=1e-8)
    # The orientation is the tilt followed by the turn: R_z(45°/s · t) R_x(20°).
    t_s = truth["timestamps_ns"][-1] * 1e-9
    expected = imud.quat_multiply(imud.axis_angle_to_quat([0, 0, 1], math.pi / 4 * t_s),
                                  imud.axis_angle_to_quat([1, 0, 0], math.radians(20)))
    assert imud.angle_between(truth["quat"][-1], expected) < 1e-9


def test_toml_text_seed_and_rate():
    text = "[body]\nmass = 1.0\ninertia = [1, 1, 1]\npivot = true\n[imu]\nmagnetometer = false\n[run]\nduration = 1.0\n"
    a = imud.simulate(text, seed=1)["imu"]
    b = imud.simulate(text, seed=2, rate_hz=100)["imu"]
    assert a["mag"] is None and len(a["gyr"]) == 201 and len(b["gyr"]) == 101
    assert not np.array_equal(a["gyr"][:101], b["gyr"])
    # At rest on a pivot: the accelerometer reads +g up, plus noise.
    np.testing.assert_allclose(a["acc"].mean(axis=0), [0, 0, 9.80665], atol=0.05)


def test_errors_name_the_key_and_line(tmp_path):
    with pytest.raises(imud.ScenarioError, match=r"<string>: body.mas: unknown key"):
        imud.simulate("[body]\nmass = 1.0\ninertia = [1, 1, 1]\nmas = 2.0\n", 1.0)
    bad = tmp_path / "bad.toml"
    bad.write_text("[body]\nmass = 1.0\ninertia = [1, 1, 1\n")
    with pytest.raises(imud.ScenarioError, match=r"bad.toml:3:\d+: "):
        imud.simulate(bad, 1.0)
    with pytest.raises(ValueError, match="turntable: the scenario runs forever; give duration=SECONDS"):
        imud.simulate("turntable")
    with pytest.raises(ValueError, match=r"duration = -1 is outside its valid range"):
        imud.simulate("turntable", -1.0)
    with pytest.raises(imud.ScenarioError, match="no-such-scenario"):
        imud.simulate("no-such-scenario", 1.0)
    assert "turntable" in imud.builtin_scenarios()
