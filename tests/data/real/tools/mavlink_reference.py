#!/usr/bin/env python3
"""An independent reading of the real MAVLink captures, for the numbers the C++ tests check.

Written from the MAVLink serialization guide and common.xml alone, the way pymavlink decodes: the
wire order of a message's fields is its base fields sorted by type size (stable), then the
extensions; a v2 payload cut short is zero-filled; the CRC is CRC-16/MCRF4XX over the frame after
the start byte, then CRC_EXTRA. Nothing here shares code with imud.

  mavlink_reference.py FILE [--tlog]     prints frame counts and the first IMU messages decoded
"""
import struct
import sys
from collections import Counter

CRC_EXTRA = {0: 50, 26: 170, 27: 144, 30: 39, 31: 246, 105: 93, 116: 76, 129: 46}
# (struct format of the wire order, field names, full length)
LAYOUT = {
    105: ('<Q13fH', 'time_usec xacc yacc zacc xgyro ygyro zgyro xmag ymag zmag abs_pressure diff_pressure pressure_alt temperature fields_updated', 62),
    26: ('<I10h', 'time_boot_ms xacc yacc zacc xgyro ygyro zgyro xmag ymag zmag temperature', 24),
    116: ('<I10h', 'time_boot_ms xacc yacc zacc xgyro ygyro zgyro xmag ymag zmag temperature', 24),
    129: ('<I10h', 'time_boot_ms xacc yacc zacc xgyro ygyro zgyro xmag ymag zmag temperature', 24),
    27: ('<Q9hBh', 'time_usec xacc yacc zacc xgyro ygyro zgyro xmag ymag zmag id temperature', 29),
}


def crc16(data, crc=0xFFFF):
    for b in data:
        tmp = b ^ (crc & 0xFF)
        tmp = (tmp ^ (tmp << 4)) & 0xFF
        crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
    return crc


def frames(buf):
    """(version, msgid, payload) of every frame whose CRC checks, scanning byte by byte."""
    i = 0
    while i < len(buf):
        if buf[i] == 0xFE and i + 6 <= len(buf):
            n, mid = buf[i + 1], buf[i + 5]
            end = i + 6 + n
            if mid in CRC_EXTRA and end + 2 <= len(buf):
                if crc16(bytes([CRC_EXTRA[mid]]), crc16(buf[i + 1:end])) == buf[end] | buf[end + 1] << 8:
                    yield 1, mid, buf[i + 6:end]
                    i = end + 2
                    continue
        if buf[i] == 0xFD and i + 10 <= len(buf):
            n, mid = buf[i + 1], buf[i + 7] | buf[i + 8] << 8 | buf[i + 9] << 16
            end = i + 10 + n
            if mid in CRC_EXTRA and end + 2 <= len(buf):
                if crc16(bytes([CRC_EXTRA[mid]]), crc16(buf[i + 1:end])) == buf[end] | buf[end + 1] << 8:
                    yield 2, mid, buf[i + 10:end]
                    i = end + 2 + (13 if buf[i + 2] & 1 else 0)
                    continue
        i += 1


def unpack(mid, payload):
    fmt, names, length = LAYOUT[mid]
    size = struct.calcsize(fmt)
    data = (payload + bytes(size))[:size]
    return dict(zip(names.split(), struct.unpack(fmt, data)))


def strip_tlog(buf):
    out, i = bytearray(), 0
    while i + 10 <= len(buf):
        start, n = buf[i + 8], buf[i + 9]
        total = 6 + n + 2 if start == 0xFE else 10 + n + 2 + (13 if buf[i + 10] & 1 else 0)
        out += buf[i + 8:i + 8 + total]
        i += 8 + total
    return bytes(out)


def main():
    buf = open(sys.argv[1], 'rb').read()
    if '--tlog' in sys.argv:
        buf = strip_tlog(buf)
    counts = Counter()
    first = {}
    for version, mid, payload in frames(buf):
        counts[(version, mid)] += 1
        if mid in LAYOUT and (version, mid) not in first:
            first[(version, mid)] = unpack(mid, payload)
    for key in sorted(counts):
        print('v%d msgid %d: %d frames' % (key[0], key[1], counts[key]))
    for key in sorted(first):
        print('first v%d %d:' % key, first[key])


if __name__ == '__main__':
    main()
