#!/usr/bin/env python3
"""tests/fuzz — seed corpus of fuzz_mit_reply (corpus/fuzz_mit_reply/), written from the
MIT-mode protocol's definition (hal/can/mit_codec.hpp header: reply = id, p 16 bit, v 12
bit, t 12 bit, big-endian) and linux/can.h, independently of the C++ code. A record is
[bus index][struct can_frame, 16 bytes]. Re-run only to change the seeds."""
import os
import struct

here = os.path.dirname(os.path.abspath(__file__))
ERR, EFF = 0x20000000, 0x80000000


def can(can_id, payload):
    return struct.pack("<IBBBB8s", can_id, len(payload), 0, 0, 0, payload)


def rec(bus, can_id, payload):
    return bytes([bus]) + can(can_id, payload)


def reply(motor, p, v, t):
    # codes (ranges of the fuzz config: p +-12.5, v +-30, t +-160), driver truncation
    pc = int((p + 12.5) * 65535 / 25)
    vc = int((v + 30) * 4095 / 60)
    tc = int((t + 160) * 4095 / 320)
    return bytes([motor, pc >> 8, pc & 0xFF, vc >> 4, ((vc & 0xF) << 4) | (tc >> 8), tc & 0xFF])


def write(name, data):
    d = os.path.join(here, "corpus", "fuzz_mit_reply")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


good = b"".join(rec(b, 0, reply(m, 0.1 * m, 1.0, -5.0)) for b in range(4) for m in (1, 2, 3))
imu = rec(4, 0x7A0, struct.pack(">4h", 32767, 0, 0, 0)) + rec(4, 0x7A1, struct.pack(">3hH", 100, -200, 300, 1)) + \
    rec(4, 0x7A2, struct.pack(">3hH", 0, 0, 4905, 1))
write("tick_ok", good + imu)
write("saturated", rec(0, 0, bytes([1, 0xFF, 0xFF, 0xFF, 0xF0, 0x00])) + rec(1, 0, bytes([2, 0, 0, 0, 0, 0])))
write("wrong_len", rec(0, 0, reply(1, 0, 0, 0)[:5]) + rec(2, 0, reply(3, 0, 0, 0) + b"\x00"))
write("wrong_id", rec(0, 0, reply(0x41, 0, 0, 0)) + rec(3, 0, reply(9, 0, 0, 0)))
write("foreign", rec(1, 0x321, b"\x01\x02") + rec(2, 0 | EFF, reply(1, 0, 0, 0)) + rec(4, 0x7A1, b"\x00"))
write("errors", rec(2, ERR | 0x40, bytes(8)) + rec(0, ERR | 0x08, bytes([0, 0, 0, 0x08, 0, 0, 0, 0])))
write("beyond_range", rec(0, 0, reply(1, 11.0, 0, 0)) + good)
