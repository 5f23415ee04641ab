"""The step API: one filter object per stream, one update() per sample."""

from . import _imud
from ._settings import merged, settings_doc


class _StepFilter:
    _filter = None

    def __init__(self, dt, *, settings=None, **keywords):
        self._impl = _imud.StepFilter(self._filter, dt, merged(settings, keywords))

    def update(self, gyr, acc=None, mag=None):
        """Feed one sample: gyr (3,) rad/s, acc (3,) m/s² or None, mag (3,) µT or None, all in the
        body frame, dt seconds after the previous sample. Returns the orientation after it,
        q_world_body [w, x, y, z] (world ENU), or None when the tracker dropped the sample."""
        return self._impl.update(gyr, acc, mag)

    @property
    def quat(self):
        """The current orientation q_world_body, [w, x, y, z]."""
        return self._impl.quat

    @property
    def bias(self):
        """The gyro bias estimate after the last sample [rad/s, body frame]."""
        return self._impl.bias

    @property
    def status(self):
        """Status bits of the last estimate (imud.STATUS_*)."""
        return self._impl.status

    @property
    def rest(self):
        """The rest detector called the last sample still."""
        return bool(self._impl.status & _imud.STATUS_AT_REST)

    @property
    def samples(self):
        """Samples fed so far."""
        return self._impl.samples

    @property
    def state(self):
        """The filter's state as far as its C++ API exposes it, as a dict of arrays: for the
        layered filter its layers (q_inertial_body, q_tilt, q_heading), the bias it removed
        (bias_rad_s) and mag_disturbed; for the complementary filter its complete state. Reading
        only: a state cannot be restored into a running filter in this version."""
        return self._impl.state


class LayeredFilter(_StepFilter):
    __doc__ = f"""LayeredFilter(dt, *, settings=None, **keywords): the layered filter (imud's default)
    with the tracker around it (input rules, rest detection, rest bias), one sample per update().

    dt: seconds between samples. Settings as in imud.fuse: the configuration file's
    [device.layered] keys and latency_s, gap_threshold_s, as keywords (accel_tau_s=1.0), dotted
    names (**{{"bias.clip_rad_s": 0.1}}) or a table, nested as TOML reads it
    (settings={{"mag": {{"norm_tolerance": 0.2}}}}):
{settings_doc()}

    update() after update() gives exactly what imud.fuse(..., dt=dt) gives for the same rows."""
    _filter = "layered"


class ComplementaryFilter(_StepFilter):
    """ComplementaryFilter(dt, *, gap_threshold_s=None): the Mahony-style complementary filter with the
    tracker around it; its gains are the defaults (the configuration file's [device.complementary]
    has no shared table the package could read yet)."""
    _filter = "complementary"


class GyroFilter(_StepFilter):
    """GyroFilter(dt, *, gap_threshold_s=None): strapdown integration of the gyro only (after the
    tracker's rest bias), no correction."""
    _filter = "gyro"
