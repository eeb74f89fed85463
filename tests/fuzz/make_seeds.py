#!/usr/bin/env python3
"""tests/fuzz — writes the committed seed corpus (corpus/<target>/) from the formats'
definitions (linux/can.h, linux/joystick.h, command_packet.hpp), independently of the
C++ code. Re-run only to change the seeds: `python3 tests/fuzz/make_seeds.py`."""
import os
import struct
import zlib

here = os.path.dirname(os.path.abspath(__file__))
EFF, RTR, ERR = 0x80000000, 0x40000000, 0x20000000


def write(target, name, data):
    d = os.path.join(here, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def can(can_id, payload, len8_dlc=0):
    return struct.pack("<IBBBB8s", can_id, len(payload), 0, 0, len8_dlc, payload)


def canfd(can_id, payload, flags=0):
    return struct.pack("<IBBBB64s", can_id, len(payload), flags, 0, 0, payload)


# fuzz_can_wire: classic, extended, RTR, FD (BRS/ESI), error frames, near-misses
write("fuzz_can_wire", "classic_123", can(0x123, b"\x01\x02\x03"))
write("fuzz_can_wire", "classic_ext", can(0x18FF0001 | EFF, bytes(range(8))))
write("fuzz_can_wire", "classic_rtr", struct.pack("<IBBBB8s", 0x7FF | RTR, 4, 0, 0, 0, b""))
write("fuzz_can_wire", "classic_len8dlc", can(0x10, bytes(8), 12))
write("fuzz_can_wire", "mit_reply_like", can(0x001, bytes([1, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF])))
write("fuzz_can_wire", "fd_64_brs", canfd(0x42, bytes(range(64)), 0x01))
write("fuzz_can_wire", "fd_12_esi", canfd(0x1ABCDEF0 | EFF, bytes(12), 0x02 | 0x04))
write("fuzz_can_wire", "err_busoff", can(ERR | 0x40, bytes(8)))
write("fuzz_can_wire", "err_crtl_passive", can(ERR | 0x04 | 0x200, bytes([0, 0x20, 0, 0, 0, 0, 130, 7])))
write("fuzz_can_wire", "bad_len9", struct.pack("<IBBBB8s", 0x1, 9, 0, 0, 0, b""))
write("fuzz_can_wire", "bad_fd_len13", struct.pack("<IBBBB64s", 0x1, 13, 0, 0, 0, b""))
write("fuzz_can_wire", "send_dir", struct.pack("<IBBBB", 0x123, 0x08, 12, 1, 0) + bytes(12))

# fuzz_command_packet: valid packets (one and a stream), edge values, broken fields
def packet(session, seq, vx=0.0, vy=0.0, wz=0.0, roll=0.0, pitch=0.0, yaw=0.0, height=0.0,
           gait=0, mode=0, flags=0, reserved=0):
    b = struct.pack("<IHHII7fBBHI", 0x43434257, 1, 56, session, seq, vx, vy, wz, roll, pitch,
                    yaw, height, gait, mode, flags, reserved)
    return b + struct.pack("<I", zlib.crc32(b))


write("fuzz_command_packet", "trot", packet(7, 1, 0.3, 0.0, 0.1, gait=2, mode=1))
write("fuzz_command_packet", "limits", packet(7, 2, 0.6, -0.3, 0.6, 0.2, -0.2, 0.3, 0.6))
write("fuzz_command_packet", "stream",
      b"".join(packet(9, s, 0.01 * s, gait=2) for s in range(1, 6)) + packet(9, 3) + packet(10, 1))
write("fuzz_command_packet", "nan", packet(7, 3, float("nan")))
write("fuzz_command_packet", "reserved", packet(7, 4, reserved=1))
write("fuzz_command_packet", "badcrc", packet(7, 5)[:-1] + b"\x00")

# fuzz_js_event: struct js_event {u32 time; s16 value; u8 type; u8 number}
def js(t, value, typ, number):
    return struct.pack("<IhBB", t, value, typ, number)


write("fuzz_js_event", "init_state",
      b"".join(js(0, 0, 0x81, n) for n in range(6)) + b"".join(js(0, 0, 0x82, n) for n in range(8)))
write("fuzz_js_event", "sticks", js(10, -32767, 2, 1) + js(11, 32767, 2, 0) + js(12, -32768, 2, 3))
write("fuzz_js_event", "buttons", js(20, 1, 1, 0) + js(21, 0, 1, 0) + js(22, 1, 1, 2) + js(23, 1, 1, 3))
write("fuzz_js_event", "out_of_range", js(30, 5, 2, 200) + js(31, 1, 1, 255) + js(32, 2, 1, 0))

# fuzz_userspace_rx: datagrams (each prefixed by its length) after a config byte (bit 0: FD)
def chunks(*ds):
    return b"".join(bytes([len(x)]) + x for x in ds)


write("fuzz_userspace_rx", "classic_fd", b"\x01" + chunks(can(0x123, b"\x01\x02"), canfd(0x42, bytes(12), 1)))
write("fuzz_userspace_rx", "busoff", b"\x00" + chunks(can(ERR | 0x40, bytes(8)), can(0x5, b"")))
write("fuzz_userspace_rx", "junk", b"\x01" + chunks(b"abc", bytes(16), canfd(0x1, bytes(13))))
