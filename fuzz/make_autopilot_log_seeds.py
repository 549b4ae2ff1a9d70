#!/usr/bin/env python3
"""Writes the seeds of the dataflash_log and ulog_log fuzzers (fuzz/seeds/<target>/): small but
complete logs of each format (a few kB, under the fuzzers' -max_len) that load, so the fuzzers
start from the paths a real log takes. Run from the repository root; the output is committed."""
import math
import struct
from pathlib import Path

N = 60          # attitude samples
DT_US = 10000   # 100 Hz


def command_deg(i):
    """A doublet on roll and the opposite on pitch: varies, as the segment choice needs."""
    return (5.0 if (i // 15) % 2 == 0 else -5.0), (-3.0 if (i // 15) % 2 == 0 else 3.0)


def response_deg():
    roll = pitch = 0.0
    for i in range(N):
        rc, pc = command_deg(i)
        roll += (rc - roll) * 0.05
        pitch += (pc - pitch) * 0.05
        yield i, rc, pc, roll, pitch


def dataflash():
    out = bytearray()
    sizes = {'B': 1, 'b': 1, 'h': 2, 'f': 4, 'd': 8, 'n': 4, 'N': 16, 'Z': 64, 'Q': 8}
    pack = {'B': 'B', 'b': 'b', 'h': 'h', 'f': 'f', 'd': 'd', 'n': '4s', 'N': '16s', 'Z': '64s',
            'Q': 'Q'}
    formats = {}

    def fmt(t, name, f, cols):
        formats[t] = f
        length = 3 + sum(sizes[c] for c in f)
        rec(128, t, length, name.encode(), f.encode(), cols.encode())

    def rec(t, *values):
        f = 'BBnNZ' if t == 128 else formats[t]
        out.extend(b'\xa3\x95' + bytes([t]) +
                   struct.pack('<' + ''.join(pack[c] for c in f), *values))

    fmt(128, 'FMT', 'BBnNZ', 'Type,Length,Name,Format,Columns')
    fmt(64, 'UNIT', 'QbZ', 'TimeUS,Id,Label')
    fmt(65, 'FMTU', 'QBNN', 'TimeUS,FmtType,UnitIds,MultIds')
    fmt(66, 'MULT', 'Qbd', 'TimeUS,Id,Mult')
    fmt(67, 'PARM', 'QNf', 'TimeUS,Name,Value')
    fmt(68, 'MODE', 'QBB', 'TimeUS,Mode,ModeNum')
    fmt(69, 'ATT', 'Qffffff', 'TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw')
    fmt(70, 'CTUN', 'Qf', 'TimeUS,ThO')
    for uid, label in ((b'-', b''), (b's', b's'), (b'd', b'deg')):
        rec(64, 0, uid[0], label)
    for mid, m in ((b'-', 0.0), (b'F', 1e-6), (b'0', 1.0)):
        rec(66, 0, mid[0], m)
    rec(65, 0, 67, b's--', b'F--')
    rec(65, 0, 68, b's--', b'F--')
    rec(65, 0, 69, b'sdddddd', b'F000000')
    rec(65, 0, 70, b's-', b'F-')
    rec(67, 1000, b'MOT_THST_HOVER', 0.39)
    rec(67, 1000, b'MOT_THST_EXPO', 0.65)
    rec(68, 2000, 20, 20)
    for i, rc, pc, roll, pitch in response_deg():
        t = 10000 + i * DT_US
        rec(69, t, rc, roll, pc, pitch, 0.0, 0.0)
        if i % 10 == 0:
            rec(70, t, 0.4)
    return bytes(out)


def ulog():
    out = bytearray(b'ULog\x01\x12\x35\x01' + struct.pack('<Q', 0))

    def msg(kind, body):
        out.extend(struct.pack('<HB', len(body), ord(kind)) + body)

    msg('B', bytes(16) + bytes(24))
    msg('F', b'vehicle_attitude:uint64_t timestamp;float[4] q;uint8_t[4] _padding0;')
    msg('F', b'vehicle_attitude_setpoint:uint64_t timestamp;float[4] q_d;float[3] thrust_body;')
    key = b'float MPC_THR_HOVER'
    msg('P', bytes([len(key)]) + key + struct.pack('<f', 0.45))
    msg('A', struct.pack('<BH', 0, 0) + b'vehicle_attitude')
    msg('A', struct.pack('<BH', 0, 1) + b'vehicle_attitude_setpoint')

    def quat(roll_deg, pitch_deg):
        r, p = math.radians(roll_deg) / 2, math.radians(pitch_deg) / 2
        return (math.cos(r) * math.cos(p), math.sin(r) * math.cos(p), math.cos(r) * math.sin(p),
                -math.sin(r) * math.sin(p))

    for i, rc, pc, roll, pitch in response_deg():
        t = 10000 + i * DT_US
        msg('D', struct.pack('<HQ4f3f', 1, t, *quat(rc, pc), 0.0, 0.0, -0.45))
        # The last padding is not logged, as PX4's logger leaves it out.
        msg('D', struct.pack('<HQ4f', 0, t + 500, *quat(roll, pitch)))
    return bytes(out)


if __name__ == '__main__':
    root = Path('fuzz/seeds')
    (root / 'dataflash_log').mkdir(parents=True, exist_ok=True)
    (root / 'ulog_log').mkdir(parents=True, exist_ok=True)
    (root / 'dataflash_log' / 'guided_nogps_doublet.BIN').write_bytes(dataflash())
    (root / 'ulog_log' / 'attitude_doublet.ulg').write_bytes(ulog())
