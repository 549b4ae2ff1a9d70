#!/usr/bin/env python3
"""Independent reader of PX4 ULog files for tests/sysid/test_ulog_log.cpp, written from PX4's
"ULog File Format" page in plain Python (struct), sharing no code with the C++ reader.

Usage: ulog_reference.py FILE [FROM_S TO_S]

Prints one JSON object: message counts, parameters, the armed spans of vehicle_status and, for the
window [FROM_S, TO_S] (default: everything), the attitude samples as mavmpc's sysid takes them
(vehicle_attitude.q in the window from the first set-point on, each with the last
vehicle_attitude_setpoint.q_d at or before it; roll as is, pitch negated: FRD -> FLU), summed.
"""
import json
import math
import struct
import sys

BASIC = {'int8_t': 'b', 'uint8_t': 'B', 'int16_t': 'h', 'uint16_t': 'H', 'int32_t': 'i',
         'uint32_t': 'I', 'int64_t': 'q', 'uint64_t': 'Q', 'float': 'f', 'double': 'd',
         'bool': 'B', 'char': 'B'}


def read(path):
    data = open(path, 'rb').read()
    assert data[:7] == b'ULog\x01\x12\x35', 'not a ULog file'
    formats, subscriptions, params = {}, {}, {}
    records = {}  # topic -> list of raw bodies
    counts = {'D': 0}
    appended = []
    pos = 16
    ends = []
    while pos < len(data):
        if ends and pos == ends[0]:
            ends.pop(0)
            continue
        size, kind = struct.unpack_from('<HB', data, pos)
        body = data[pos + 3:pos + 3 + size]
        kind = chr(kind)
        if kind == 'B' and body[8] & 1:
            appended = [o for o in struct.unpack_from('<3Q', body, 16) if o]
            ends = list(appended)
        elif kind == 'F':
            name, fields = body.decode().split(':', 1)
            formats[name] = [f.split(' ') for f in fields.split(';') if f]
        elif kind == 'P':
            key = body[1:1 + body[0]].decode()
            ptype, pname = key.split(' ')
            params[pname] = struct.unpack_from('<f' if ptype == 'float' else '<i', body,
                                               1 + body[0])[0]
        elif kind == 'A':
            multi, msg_id = struct.unpack_from('<BH', body)
            subscriptions[msg_id] = (body[3:].decode(), multi)
        elif kind == 'D':
            counts['D'] += 1
            name, multi = subscriptions[struct.unpack_from('<H', body)[0]]
            if multi == 0:
                records.setdefault(name, []).append(body[2:])
        pos += 3 + size
    return formats, params, records, counts, appended


def size_of(formats, type_name):
    base = type_name.split('[')[0]
    n = int(type_name.split('[')[1][:-1]) if '[' in type_name else 1
    if base in BASIC:
        return struct.calcsize('<' + BASIC[base]) * n
    return sum(size_of(formats, t) for t, _ in formats[base]) * n


def field(formats, topic, wanted):
    """(offset, struct code, count) of a field of topic."""
    offset = 0
    for t, name in formats[topic]:
        if name == wanted:
            base = t.split('[')[0]
            n = int(t.split('[')[1][:-1]) if '[' in t else 1
            return offset, BASIC[base], n
        offset += size_of(formats, t)
    return None


def series(formats, records, topic, wanted):
    ts_off, ts_code, _ = field(formats, topic, 'timestamp')
    off, code, n = field(formats, topic, wanted)
    out = []
    for body in records.get(topic, []):
        t = struct.unpack_from('<' + ts_code, body, ts_off)[0] * 1e-6
        out.append((t, struct.unpack_from('<%d%s' % (n, code), body, off)))
    return out


def roll_pitch_flu(q):
    w, x, y, z = q
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if not math.isfinite(norm) or abs(norm - 1.0) > 0.01:
        return None
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch_frd = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    return roll, -pitch_frd


def main():
    path = sys.argv[1]
    lo = float(sys.argv[2]) if len(sys.argv) > 2 else -math.inf
    hi = float(sys.argv[3]) if len(sys.argv) > 3 else math.inf
    formats, params, records, counts, appended = read(path)
    att = [(t, roll_pitch_flu(q)) for t, q in series(formats, records, 'vehicle_attitude', 'q')]
    sp = [(t, roll_pitch_flu(q))
          for t, q in series(formats, records, 'vehicle_attitude_setpoint', 'q_d')]
    att = [(t, a) for t, a in att if a is not None]
    sp = [(t, a) for t, a in sp if a is not None]
    spans = []
    if 'vehicle_status' in records:
        status = list(zip(series(formats, records, 'vehicle_status', 'arming_state'),
                          series(formats, records, 'vehicle_status', 'nav_state')))
        changes = []
        for (t, arm), (_, nav) in status:
            if not changes or changes[-1][1:] != (arm[0], nav[0]):
                changes.append((t, arm[0], nav[0]))
        for i, (t, arm, nav) in enumerate(changes):
            if arm == 2:
                spans.append([t, changes[i + 1][0] if i + 1 < len(changes) else None, nav])
    samples = []
    k = -1
    for t, (roll, pitch) in att:
        if t < lo or t > hi:
            continue
        while k + 1 < len(sp) and sp[k + 1][0] <= t:
            k += 1
        if k < 0:
            continue
        samples.append((t, sp[k][1][0], roll, sp[k][1][1], pitch))
    print(json.dumps({
        'data_messages': counts['D'],
        'formats': len(formats),
        'appended_offsets': appended,
        'MPC_THR_HOVER': params.get('MPC_THR_HOVER'),
        'THR_MDL_FAC': params.get('THR_MDL_FAC'),
        'vehicle_attitude': len(records.get('vehicle_attitude', [])),
        'vehicle_attitude_setpoint': len(records.get('vehicle_attitude_setpoint', [])),
        'armed_spans': spans,
        'samples': len(samples),
        'first': samples[0] if samples else None,
        'last': samples[-1] if samples else None,
        'sums': [sum(s[i] for s in samples) for i in range(5)],
    }))


if __name__ == '__main__':
    main()
