#!/usr/bin/env python3
"""`mavmpc sysid` on a DataFlash log of ArduCopter SITL (CTest `sitl.sysid_arducopter`).

Flies ArduCopter SITL (../shared/sitl/arducopter beside the checkout; the test is skipped, exit
77, when it is absent) through the excitation `mavmpc sysid --simulate` generates (doublets of
5 degrees, 10 s per axis) as SET_ATTITUDE_TARGET in GUIDED_NOGPS, with LOG_BITMASK including
ATTITUDE_FAST, lands, and identifies k, tau and the delay from the .BIN SITL wrote. They must
agree with the figures measured on the same SITL by hand (k 1.014, tau 0.146 s, delay 0.040 s,
fit 97 %, issue "sysid from the autopilot's own log").

Usage: sysid_arducopter.py --mavmpc BIN --source DIR --work DIR [--sitl BIN]
"""
import argparse
import csv
import json
import math
import os
import socket
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sitl import Sitl, sitl_binary  # noqa: E402

SKIP = 77
# The figures converted by hand and their tolerances: the hand conversion's own bounds are not
# known, and SITL's timing varies from run to run on a loaded machine (docs/sysid.md).
EXPECTED = {'gain': (1.014, 0.03), 'time_constant_s': (0.146, 0.01), 'delay_s': (0.040, 0.01)}
TAKEOFF_M = 3.0
GUIDED, LAND, GUIDED_NOGPS = 4, 9, 20

# MAVLink v2 (common.xml): CRC_EXTRA and field layout of the few messages this test uses.
CRC_EXTRA = {0: 50, 76: 152, 82: 49}


def crc16(data, crc=0xFFFF):
    """CRC-16/MCRF4XX, MAVLink's checksum."""
    for b in data:
        t = b ^ (crc & 0xFF)
        t = (t ^ (t << 4)) & 0xFF
        crc = ((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)) & 0xFFFF
    return crc


class Link:
    """A UDP MAVLink v2 link to SITL (which sends to our port; we answer the sender)."""

    def __init__(self, port):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(('127.0.0.1', port))
        self.sock.settimeout(0.005)
        self.peer = None
        self.seq = 0
        self.armed = False
        self.mode = None
        self.alt_m = 0.0
        self.last_heartbeat = 0.0

    def send(self, msgid, payload):
        if self.peer is None:
            return
        header = struct.pack('<BBBBBBBHB', 0xFD, len(payload), 0, 0, self.seq & 0xFF, 255, 190,
                             msgid & 0xFFFF, msgid >> 16)
        self.seq += 1
        crc = crc16(header[1:] + payload + bytes([CRC_EXTRA[msgid]]))
        self.sock.sendto(header + payload + struct.pack('<H', crc), self.peer)

    def command(self, cmd, *params):
        p = list(params) + [0.0] * (7 - len(params))
        self.send(76, struct.pack('<7fHBBB', *p, cmd, 1, 1, 0))

    def attitude_target(self, t_s, roll_rad, pitch_rad, thrust):
        """SET_ATTITUDE_TARGET: NED/FRD quaternion of roll, pitch, yaw 0; body rates ignored."""
        cr, sr = math.cos(roll_rad / 2), math.sin(roll_rad / 2)
        cp, sp = math.cos(pitch_rad / 2), math.sin(pitch_rad / 2)
        q = (cr * cp, sr * cp, cr * sp, -sr * sp)
        self.send(82, struct.pack('<I4f4fBBB', int(t_s * 1000) & 0xFFFFFFFF, *q, 0, 0, 0, thrust,
                                  1, 1, 7))

    def poll(self, seconds, log=None):
        """Receives for `seconds`, updating armed, mode and altitude; heartbeats at 1 Hz."""
        end = time.monotonic() + seconds
        while True:
            if time.monotonic() - self.last_heartbeat > 1.0:
                self.send(0, struct.pack('<IBBBBB', 0, 6, 8, 0, 0, 3))  # a GCS
                self.last_heartbeat = time.monotonic()
            try:
                data, self.peer = self.sock.recvfrom(65536)
                self._parse(data, log)
            except socket.timeout:
                pass
            if time.monotonic() >= end:
                return

    def _parse(self, buf, log):
        i = 0
        while i + 10 <= len(buf):
            if buf[i] != 0xFD:
                i += 1
                continue
            n, flags = buf[i + 1], buf[i + 2]
            msgid = buf[i + 7] | (buf[i + 8] << 8) | (buf[i + 9] << 16)
            p = buf[i + 10:i + 10 + n] + bytes(64)  # zero-extended, as MAVLink 2 truncates
            i += 12 + n + (13 if flags & 1 else 0)
            if msgid == 0 and p[5] != 6:  # HEARTBEAT of the vehicle
                self.mode = struct.unpack_from('<I', p)[0]
                self.armed = bool(p[6] & 128)
            elif msgid == 33:  # GLOBAL_POSITION_INT.relative_alt [mm]
                self.alt_m = struct.unpack_from('<i', p, 16)[0] / 1000.0
            elif msgid == 253 and log is not None:
                log.write('STATUSTEXT ' + p[1:51].split(b'\0')[0].decode(errors='replace') + '\n')


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def wait_for(link, what, condition, timeout_s, log, every=None):
    start = time.monotonic()
    while not condition():
        if time.monotonic() - start > timeout_s:
            raise RuntimeError('%s: not within %.0f s' % (what, timeout_s))
        if every:
            every()
        link.poll(0.5, log)
    print('%s after %.1f s' % (what, time.monotonic() - start), flush=True)


def fly(link, schedule, hover_throttle, log):
    # GUIDED, arm (refused until the EKF has a position: retried), take off.
    wait_for(link, 'vehicle heard', lambda: link.peer is not None, 30, log)
    link.command(511, 33, 100000)  # SET_MESSAGE_INTERVAL: GLOBAL_POSITION_INT at 10 Hz
    wait_for(link, 'armed in GUIDED', lambda: link.armed, 120, log,
             every=lambda: (link.command(176, 1, GUIDED), link.command(400, 1)))
    link.command(22, 0, 0, 0, 0, 0, 0, TAKEOFF_M)
    wait_for(link, 'took off', lambda: link.alt_m > 0.9 * TAKEOFF_M, 30, log)
    link.poll(1.0, log)
    # The excitation in GUIDED_NOGPS: mavmpc's FLU angles to ArduPilot's FRD (pitch negated),
    # the thrust tilt-compensated around hover, with a gentle altitude hold.
    link.command(176, 1, GUIDED_NOGPS)
    alt_ref = link.alt_m
    start = time.monotonic()
    i = 0
    while True:
        t = time.monotonic() - start
        if t > schedule[-1][0]:
            break
        while i + 1 < len(schedule) and schedule[i + 1][0] <= t:
            i += 1
        roll, pitch = schedule[i][1], -schedule[i][2]
        thrust = (hover_throttle + 0.05 * (alt_ref - link.alt_m)) / (math.cos(roll) * math.cos(pitch))
        link.attitude_target(t, roll, pitch, min(0.8, max(0.1, thrust)))
        link.poll(0.02, log)
    if link.mode != GUIDED_NOGPS:
        raise RuntimeError('the vehicle left GUIDED_NOGPS (mode %s)' % link.mode)
    print('excitation flown (%.1f s), altitude %.1f m' % (schedule[-1][0], link.alt_m), flush=True)
    link.command(176, 1, LAND)
    wait_for(link, 'landed and disarmed', lambda: not link.armed, 60, log)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--mavmpc', required=True)
    ap.add_argument('--source', required=True)
    ap.add_argument('--work', required=True)
    ap.add_argument('--sitl', default=None)
    a = ap.parse_args()
    sitl = a.sitl or sitl_binary(a.source)
    if sitl is None or not os.access(sitl, os.X_OK):
        print('SKIP: no ArduCopter SITL at ../shared/sitl/arducopter beside the checkout')
        return SKIP
    work = os.path.abspath(a.work)
    run = os.path.join(work, 'sitl')
    os.makedirs(run, exist_ok=True)
    if os.path.exists(os.path.join(work, 'summary.json')):
        os.remove(os.path.join(work, 'summary.json'))  # a failure must not leave an old pass
    for old in os.listdir(os.path.join(run, 'logs')) if os.path.isdir(os.path.join(run, 'logs')) else []:
        os.remove(os.path.join(run, 'logs', old))

    # The excitation mavmpc sysid generates, as the command series of its simulated log.
    subprocess.run([a.mavmpc, 'sysid', '--simulate',
                    os.path.join(a.source, 'config', 'vehicles', 'quad_x.yaml'), '--signal',
                    'doublets', '--amplitude-deg', '5', '--duration', '10', '--out',
                    os.path.join(work, 'excitation'), '--quiet'], check=True)
    with open(os.path.join(work, 'excitation', 'sysid_response.csv')) as f:
        schedule = [(float(r['t']), float(r['roll_cmd']), float(r['pitch_cmd']))
                    for r in csv.DictReader(f)]

    port = free_udp_port()
    link = Link(port)
    log = open(os.path.join(work, 'sitl_messages.txt'), 'w')
    # config/ardupilot/mavmpc.parm (GUID_OPTIONS 8: thrust is thrust; no angle boost) and
    # ATTITUDE_FAST (+1) on ArduCopter's default LOG_BITMASK. Stopping SITL cuts the log's last
    # record off, as a power cut does: sysid reads it with a note.
    start = time.monotonic()
    with Sitl(sitl, a.source, run, 20 + os.getpid() % 40, port, {'LOG_BITMASK': 180223}):
        try:
            fly(link, schedule, 0.39, log)
            link.poll(1.0, log)
        finally:
            log.close()
    print('flight %.0f s' % (time.monotonic() - start), flush=True)

    logs = sorted(f for f in os.listdir(os.path.join(run, 'logs')) if f.endswith('.BIN'))
    if len(logs) != 1:
        raise RuntimeError('expected one .BIN in %s, found %s' % (run, logs))
    out = os.path.join(work, 'id')
    subprocess.run([a.mavmpc, 'sysid', '--log', os.path.join(run, 'logs', logs[0]), '--delay',
                    '--out', out], check=True)
    with open(os.path.join(out, 'sysid.json')) as f:
        result = json.load(f)
    failures = []
    if result['log']['command'] != 'GUIA.Roll, GUIA.Pitch' or \
            result['log']['response'] != 'ANG.Roll, ANG.Pitch':
        failures.append('signals: %s / %s' % (result['log']['command'], result['log']['response']))
    if 'GUIDED_NOGPS' not in result['log']['segment']:
        failures.append('segment: %s' % result['log']['segment'])
    for axis in ('roll', 'pitch'):
        fit = result[axis]
        for key, (expected, tolerance) in EXPECTED.items():
            if abs(fit[key] - expected) > tolerance:
                failures.append('%s %s = %.4f, expected %.3f +- %.3f' %
                                (axis, key, fit[key], expected, tolerance))
        if fit['fit_percent'] < 90.0:
            failures.append('%s fit %.1f %% < 90 %%' % (axis, fit['fit_percent']))
        if fit['warnings']:
            failures.append('%s warnings: %s' % (axis, fit['warnings']))
    # MOT_THST_HOVER (learned in flight) must be the throttle that held the hover.
    mav = result['log']['mavlink']
    if mav['hover_throttle'] is None or mav['median_throttle'] is None or \
            abs(mav['hover_throttle'] - mav['median_throttle']) > 0.05:
        failures.append('hover throttle %s, median throttle %s' %
                        (mav['hover_throttle'], mav['median_throttle']))
    print('identified: ' + ', '.join('%s k %.4f tau %.4f s delay %.4f s fit %.1f %%' % (
        axis, result[axis]['gain'], result[axis]['time_constant_s'], result[axis]['delay_s'],
        result[axis]['fit_percent']) for axis in ('roll', 'pitch')), flush=True)
    for f in failures:
        print('FAIL: ' + f)
    # scripts/test.sh checks that this ran where SITL is present.
    with open(os.path.join(work, 'summary.json'), 'w') as f:
        json.dump({'ran': True, 'passed': not failures, 'failures': failures}, f, indent=2)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
