#!/usr/bin/env python3
"""Writes HID recordings (*.hidrec) made from the real descriptors and calibration reports in this
folder, with their golden outputs (*.golden.csv).

No capture of a real device's input reports is public, so the input reports are synthesised here, laid
out as Linux's hid-playstation.c and amd_sfh (amd_sfh_hid_report_desc.h) read them; the descriptors
and feature reports are the real ones, byte for byte. Every report carries a receive time (at=), so a
replay is the same on every run. The golden values are computed here from the raw counts with the
kernel's formulas (docs/hid.md), independently of the C++ decoders they check.

Run from this folder: python3 make_recordings.py
"""
import json
import math
import struct
import zlib

DEG = math.pi / 180.0
G = 9.80665
T0_NS = 1_000_000_000  # receive time of the first report


def hexs(b):
    return " ".join(f"{x:02x}" for x in b)


def i16(b, at):
    return struct.unpack_from("<h", b, at)[0]


def descriptor(name):
    with open(name + ".descriptor.hex") as f:
        return bytes(int(t, 16) for t in f.read().split())


def features():
    with open("sony_feature_reports.json") as f:
        return {k: bytes(v) for k, v in json.load(f).items()}


def write(name, header, lines, golden_rows):
    with open(name + ".hidrec", "w") as f:
        f.write("# imud hid recording v1\n")
        for h in header:
            f.write("# " + h + "\n")
        for line in lines:
            f.write(line + "\n")
    with open(name + ".golden.csv", "w") as f:
        f.write("timestamp_ns,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,"
                "mag_x_uT,mag_y_uT,mag_z_uT\n")
        for ts, gyro, accel in golden_rows:
            cells = [str(ts)] + [f"{v:.12g}" for v in gyro]
            cells += [f"{v:.12g}" for v in accel] if accel else ["", "", ""]
            f.write(",".join(cells + ["", "", ""]) + "\n")


def sony_calibration(report, bluetooth_layout):
    """hid-playstation.c since 2023: (gyro deg/s per count, accel (bias, g per count)) per axis."""
    bias = [i16(report, 1 + 2 * k) for k in range(3)]
    if bluetooth_layout:
        plus = [i16(report, 7 + 2 * k) for k in range(3)]
        minus = [i16(report, 13 + 2 * k) for k in range(3)]
    else:
        plus = [i16(report, 7 + 4 * k) for k in range(3)]
        minus = [i16(report, 9 + 4 * k) for k in range(3)]
    speed_2x = i16(report, 19) + i16(report, 21)
    gyro = [speed_2x / (abs(plus[k] - bias[k]) + abs(minus[k] - bias[k])) for k in range(3)]
    accel = []
    for k in range(3):
        a_plus, a_minus = i16(report, 23 + 4 * k), i16(report, 25 + 4 * k)
        range_2g = a_plus - a_minus
        accel.append((a_plus - int(range_2g / 2), 2 / range_2g))
    return gyro, accel


def motion(n):
    """Raw counts of report n: a rotation about all three axes, gravity mostly on z."""
    gyro = [int(round(2500 * math.sin(0.05 * n + p))) for p in (0.0, 2.0, 4.0)]
    accel = [int(round(1200 * math.sin(0.03 * n))), int(round(900 * math.cos(0.04 * n))), 8000 - (n % 7)]
    return gyro, accel


def sony(name, vid_pid, bus, product, feature, bluetooth_layout, kind):
    cal = features()[feature]
    gyro_cal, accel_cal = sony_calibration(cal, bluetooth_layout)
    desc_name = {"ds4_usb": "sony_PS4ControllerUSB", "ds4_bluetooth": "sony_PS4ControllerBluetooth",
                 "dualsense_usb": "sony_PS5ControllerUSB"}[kind]
    lines = [f"device vid={vid_pid[0]} pid={vid_pid[1]} bus={bus} path=/dev/hidraw3 product={product}",
             "descriptor " + hexs(descriptor(desc_name)),
             "feature " + hexs(cal)]
    golden = []
    count = 250  # one second at 250 Hz
    for n in range(count):
        gyro_raw, accel_raw = motion(n)
        at_ns = T0_NS + n * 4_000_000 + (n * 37 % 300) * 1000  # 4 ms, with some USB jitter
        if kind == "dualsense_usb":
            ticks = (0xFFFF0000 + n * 12000) % (1 << 32)  # 1/3 µs, wraps after 6 reports
            r = bytearray(64)
            r[0] = 0x01
            r[16:22] = struct.pack("<3h", *gyro_raw)
            r[22:28] = struct.pack("<3h", *accel_raw)
            r[28:32] = struct.pack("<I", ticks)
            ts = (0xFFFF0000 + n * 12000) * 1000 // 3
        else:
            ticks = (60000 + n * 750) % 65536  # 16/3 µs, wraps after 8 reports
            off = 2 if kind == "ds4_bluetooth" else 0
            r = bytearray(78 if off else 64)
            r[0] = 0x11 if off else 0x01
            if off:
                r[1] = 0xC0
            r[10 + off:12 + off] = struct.pack("<H", ticks)
            r[12 + off] = 0x1A
            r[13 + off:19 + off] = struct.pack("<3h", *gyro_raw)
            r[19 + off:25 + off] = struct.pack("<3h", *accel_raw)
            if off:
                r[74:78] = struct.pack("<I", zlib.crc32(bytes([0xA1]) + bytes(r[:74])))
            ts = (60000 + n * 750) * 16000 // 3
        delay_us = 0 if n == 0 else (at_ns - prev_at) // 1000
        prev_at = at_ns
        lines.append(f"input {delay_us} at={at_ns} {hexs(r)}")
        gyro = [gyro_raw[k] * gyro_cal[k] * DEG for k in range(3)]
        accel = [(accel_raw[k] - accel_cal[k][0]) * accel_cal[k][1] * G for k in range(3)]
        golden.append((ts, gyro, accel))
    write(name, [f"{product} over {bus}: the real report descriptor and calibration feature report ({feature} of",
                 "sony_feature_reports.json) with 250 input reports at 250 Hz SYNTHESISED by make_recordings.py",
                 "(no real input-report capture is public)."], lines, golden)


def amd_sfh():
    accel_desc, gyro_desc = descriptor("amd_sfh_accel3"), descriptor("amd_sfh_gyro3")
    # As imud records the joined device: the gyrometer first, descriptors one after the other.
    lines = ["device vid=1022 pid=0001 bus=unknown path=/dev/hidraw6+/dev/hidraw5 product=hid-amdsfh 1022:0001",
             "descriptor " + hexs(gyro_desc + accel_desc)]
    golden = []
    prev_at = None
    pending_accel = None
    for n in range(40):  # the hub polls every 100 ms here; four seconds
        t = T0_NS + n * 100_000_000
        accel_raw = [int(round(40 * math.sin(0.2 * n))), -25 + n, 97]  # 0.01 g per count, X/Y signed
        gyro_raw = [int(round(3000 * math.sin(0.15 * n + p))) for p in (0.0, 1.0, 2.0)]  # 0.01 deg/s
        reports = []
        if n % 4 != 3:  # now and then no accelerometer report before the gyrometer's
            reports.append((t, bytes([1, 2, 1]) + struct.pack("<3i", *accel_raw) + bytes([0])))
        reports.append((t + 3_000_000, bytes([2, 2, 1]) + struct.pack("<3i", *gyro_raw)))
        for at_ns, r in reports:
            delay_us = 0 if prev_at is None else (at_ns - prev_at) // 1000
            prev_at = at_ns
            lines.append(f"input {delay_us} at={at_ns} {hexs(r)}")
        accel = [v * 0.01 * G for v in accel_raw] if n % 4 != 3 else None
        golden.append((t + 3_000_000, [v * 0.01 * DEG for v in gyro_raw], accel))
    write("amd_sfh_accel_gyro", ["AMD Sensor Fusion Hub, accelerometer and gyrometer joined as imud joins sibling devices:",
                                 "the real report descriptors (amd_sfh_gyro3, amd_sfh_accel3) with input reports every",
                                 "100 ms SYNTHESISED by make_recordings.py (no real input-report capture is public)."],
          lines, golden)


sony("ds4_usb_real_calibration", ("054c", "09cc"), "usb", "Wireless Controller", "PS4ControllerUSB:2", False, "ds4_usb")
sony("ds4_bluetooth_real_calibration", ("054c", "09cc"), "bluetooth", "Wireless Controller",
     "PS4ControllerBluetooth:5", True, "ds4_bluetooth")
sony("dualsense_usb_real_calibration", ("054c", "0ce6"), "usb", "DualSense Wireless Controller", "PS5Controller:5",
     False, "dualsense_usb")
amd_sfh()
