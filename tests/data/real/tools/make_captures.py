#!/usr/bin/env python3
"""Wraps the real device bytes of tests/data/real into imud raw captures (tests/data/real/captures),
so `imud --device replay:CAPTURE` replays them through the serial decoders exactly as a live port.

The originals stay beside them byte for byte; a capture adds only what a port adds: a header line
naming the device URI it was read with (protocol=auto, so detection is part of the replay), and the
bytes cut into reads with receive times. Those times are made up where the source has none: reads
of 64 bytes at the pace of 115200 baud for the MAVLink streams, one 20-byte packet every 100 ms for
the WitMotion BLE packets (the device's default 10 Hz). The x-IMU3 recording (a CSV of what the
device measured) is sent as the device sends it, in its ASCII and in its binary form: an inertial
message per row and a magnetometer message on every fifth row, the first 30 s, each message one
read at its own time.

  make_captures.py        rewrites every capture (run from anywhere)
"""
import csv
import os
import re
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
REAL = os.path.dirname(HERE)
OUT = os.path.join(REAL, 'captures')
RECORDS_NOTE = '; records: int64 receive_ns, uint32 length, bytes (LE)\n'


def write_capture(name, uri, reads):
    """reads: (receive_ns, bytes) in order."""
    with open(os.path.join(OUT, name), 'wb') as f:
        f.write(('# imud raw capture: ' + uri + RECORDS_NOTE).encode())
        for t_ns, data in reads:
            f.write(struct.pack('<qI', t_ns, len(data)) + data)


def chunks_at_baud(data, size=64, baud=115200, start_ns=1_000_000_000):
    ns_per_byte = 10 * 1e9 / baud  # 8N1: ten bits a byte
    return [(start_ns + int(i * ns_per_byte), data[i:i + size]) for i in range(0, len(data), size)]


def stuff(message):
    return message.replace(b'\xdb', b'\xdb\xdd').replace(b'\n', b'\xdb\xdc') + b'\n'


def ximu3_reads(binary, seconds=30.0):
    reads = []
    with open(os.path.join(REAL, 'ximu3', 'fusion_sensor_data.csv')) as f:
        rows = csv.reader(f)
        next(rows)
        for i, row in enumerate(rows):
            t = float(row[0])
            if t > seconds:
                break
            t_us = round(t * 1e6)
            gyro, accel, mag = row[1:4], row[4:7], row[7:10]
            t_ns = 1_000_000_000 + t_us * 1000
            if binary:
                message = stuff(struct.pack('<BQ6f', 0xC9, t_us, *map(float, gyro + accel)))
                if i % 5 == 0:
                    message += stuff(struct.pack('<BQ3f', 0xCD, t_us, *map(float, mag)))
            else:
                message = ('I,%d,%s\r\n' % (t_us, ','.join(gyro + accel))).encode()
                if i % 5 == 0:
                    message += ('M,%d,%s\r\n' % (t_us, ','.join(mag))).encode()
            reads.append((t_ns, message))
    return reads


def witmotion_packets():
    text = open(os.path.join(REAL, 'witmotion', 'wt901blecl_packets.txt')).read()
    rows = re.findall(r'\{([^{}]*)\}', text)
    return [bytes(int(h, 16) for h in re.findall(r'0x([0-9a-fA-F]{2})', row)) for row in rows]


def main():
    os.makedirs(OUT, exist_ok=True)
    for name in ('px4_GH-5.bin', 'ardupilot_raw_imu.mavlink'):
        data = open(os.path.join(REAL, 'mavlink', name), 'rb').read()
        write_capture(name + '.raw.bin', 'serial:/dev/ttyACM0?baud=115200&protocol=auto', chunks_at_baud(data))
    packets = witmotion_packets()
    write_capture('wt901blecl_packets.raw.bin', 'serial:/dev/ttyUSB0?baud=115200&protocol=auto',
                  [(1_000_000_000 + i * 100_000_000, p) for i, p in enumerate(packets)])
    for binary, name in ((False, 'ximu3_ascii_30s.raw.bin'), (True, 'ximu3_binary_30s.raw.bin')):
        write_capture(name, 'serial:/dev/ttyACM0?protocol=auto&mag_uT_per_unit=1', ximu3_reads(binary))


if __name__ == '__main__':
    main()
