#!/usr/bin/env python3
"""tests/can_e2e — wbc-firmware + wbc-can-emulator over the userspace CAN transport.

Runs the UNCHANGED deployment binary against the joint-driver emulator (MuJoCo HyQ behind
MIT-mode drivers and a CAN IMU, one unix SOCK_SEQPACKET socket per bus), drives it through
the UDP operator socket with wbc-command, and checks the result from the emulator's
ground truth (JSON summary) and the firmware's own log (CSV):

  trot       10 s of trot at 0.3 m/s: mean forward velocity over [6, 12] s within 15% of
             0.3 m/s, no fall, the controller active and fault-free from the end of the
             stand-up to the stand-down (the controller issue's trot acceptance).
  drop1, drop10, delay, corrupt
             faults from t = 4 s (emulator knobs: 1% / 10% of the replies dropped, 5%
             delayed by 3 ticks, 2% corrupted): none of them costs 25 ms of data, so the
             robot must keep walking (no fall, no fault, velocity within 15%); every
             injected fault is found in the firmware's log counters.
  cmd_timeout
             the operator's UDP stream stops at ~5.5 s: the robot stops walking (|mean vx|
             < 0.05 m/s over [7.5, 10] s, no fall, no fault but kCommandTimeout) and stands
             down once the command is 10 x command_timeout old.
  sigint     SIGINT while trotting: stand-down, damping, every driver told to leave motor
             mode (FF..FD), exit 0, no fall before the damping.
  silent, busoff
             a driver stops answering / a leg bus goes bus-off at t = 4 s: the controller
             must reach damping within 3 ticks of its rule firing (firmware/controller
             checkSensors: a joint/IMU sample older than sensor_timeout, kDriverFault,
             kOutOfRange) and command no torque afterwards; both processes exit 0.

Timing note: this shared 2-core VM wakes even a SCHED_FIFO thread up to ~5 ms late
(measured), so the firmware runs with a copy of robots/hyq/params.yaml whose
sensor_timeout is 25 ms instead of 5 ms (everything else unchanged). Exit 0 pass, 1 fail.
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

TROT_VX = 0.3
TOL = 0.15
FAULT_T = 4.0
SENSOR_TIMEOUT = 0.025
DRIVER_FAULT, OUT_OF_RANGE = 1 << 3, 1 << 2
STALE, COMM = 1 << 0, 1 << 1
MODE_ACTIVE, MODE_DAMPING = 2, 4
TRIPPING = ("silent", "busoff")  # faults the controller's rule must turn into damping

SCENARIOS = {
    # name: (emulator fault args, firmware duration [s], stats window [s])
    "trot": ([], 13.0, (6.0, 12.0)),
    "drop1": (["--drop", "0.01"], 9.0, (5.0, 8.0)),
    "drop10": (["--drop", "0.10"], 9.0, (5.0, 8.0)),
    "delay": (["--delay", "0.05:3"], 9.0, (5.0, 8.0)),
    "silent": (["--silent", "LF_KFE"], 7.0, (5.0, 6.5)),
    "busoff": (["--busoff", "leg_RH"], 7.0, (5.0, 6.5)),
    "corrupt": (["--corrupt", "0.02"], 9.0, (5.0, 8.0)),
    # the operator's packets stop at ~5.5 s (a 3 s trot stream): walking stops, then
    # (10 x command_timeout later) the controller stands down
    "cmd_timeout": ([], 12.0, (7.5, 10.0)),
    # SIGINT while trotting (no --duration): stand down -> damping -> motor mode left -> exit 0
    "sigint": ([], 0.0, (4.0, 5.0)),
}


def fail(msgs, m):
    msgs.append(m)
    print("FAIL: " + m)


def median(v):
    v = sorted(v)
    return v[len(v) // 2] if v else float("nan")


def check_can_log(msgs, tool, log, csv_out, rows, last):
    """The firmware's candump -L log decodes back (wbc-canlog, hardware.yaml) to the
    commands the controller computed: one command per driver and tick, and per joint the
    median feed-forward torque of the torque-mode ticks equal to the controller's."""
    p = subprocess.run([tool, "--robot", "hyq", log, "--csv", csv_out], capture_output=True, text=True)
    print(p.stderr.strip())
    if p.returncode != 0:
        fail(msgs, "wbc-canlog exited %d" % p.returncode)
        return
    dec = list(csv.DictReader(open(csv_out)))
    cmds = [d for d in dec if d["kind"] == "command"]
    replies = [d for d in dec if d["kind"] == "reply"]
    if abs(len(cmds) - 12 * len(rows)) > 12 * 50:
        fail(msgs, "CAN log: %d commands for %d ticks" % (len(cmds), len(rows)))
    if len(replies) < int(last["can_replies"]):
        fail(msgs, "CAN log: %d replies, the Hal used %s" % (len(replies), last["can_replies"]))
    joints = [k[len("tau_cmd_"):] for k in rows[0] if k.startswith("tau_cmd_")]
    worst = 0
    for j in joints:
        # torque mode with kp = 0 is the active whole-body controller (tau_ff only)
        ff = [float(d["e"]) for d in cmds if d["joint"] == j and float(d["c"]) == 0 and float(d["d"]) == 0]
        ctl = [float(r["tau_cmd_" + j]) for r in rows if int(r["mode"]) == MODE_ACTIVE]
        err = abs(median(ff) - median(ctl))
        worst = max(worst, err)
        if not ff or err > 0.5:
            fail(msgs, "CAN log: %s median tau_ff %.3f N m decoded vs %.3f N m commanded" % (j, median(ff), median(ctl)))
    print("CAN log: %d lines decoded, %d commands, %d replies; per-joint median tau_ff decoded vs "
          "commanded within %.3f N m" % (len(dec), len(cmds), len(replies), worst))


def main():
    if len(sys.argv) != 6:
        print("usage: can_e2e.py SCENARIO FIRMWARE EMULATOR COMMAND_TOOL CANLOG_TOOL")
        return 2
    # A run in which the machine stalled the firmware's real-time loop thread (its own log:
    # wake-up latency) or the data path (the emulator's summary: worst gap between two ticks'
    # replies) for longer than the sensor timeout, and that then failed, is inconclusive: repeated, at most 5
    # attempts (3 were not enough on a clean-clone CI run of session 4: the VM stalled all
    # three trot attempts 33-64 ms while its cyclic test alone missed 234 deadlines in 10 s).
    # Every other failure fails at once.
    for attempt in range(1, 6):
        rc, stalled = run(*sys.argv[1:])
        if rc == 0 or not stalled:
            return rc
        print("attempt %d inconclusive: the firmware or the emulator was stalled %.1f ms (> sensor timeout); again" %
              (attempt, stalled * 1e3))
    return 1


def run(name, fw, emu, cmd_tool, canlog_tool):
    emu_args, duration, (s0, s1) = SCENARIOS[name]
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    work = tempfile.mkdtemp(prefix="wbc_can_e2e_%s_" % name)
    params = os.path.join(work, "params.yaml")
    with open(os.path.join(src, "robots/hyq/params.yaml")) as f:
        text = f.read()
    assert "sensor_timeout: 0.005" in text
    with open(params, "w") as f:
        f.write(text.replace("sensor_timeout: 0.005", "sensor_timeout: %g" % SENSOR_TIMEOUT))
    port = 20000 + (os.getpid() % 20000)
    hw = os.path.join(src, "robots/hyq/hardware.yaml")
    emu_json, fw_log = os.path.join(work, "emu.json"), os.path.join(work, "fw.csv")
    can_log = os.path.join(work, "can.log")
    faults = ["--fault-start", str(FAULT_T)] + emu_args if emu_args else []
    emu_cmd = [emu, "--robot", "hyq", "--hardware", hw, "--socket-dir", work, "--json", emu_json,
               "--stats", "%g:%g" % (s0, s1), "--rt-priority", "70", "--seed", "3"] + faults
    fw_cmd = [fw, "--robot", "hyq", "--params", params, "--hardware", hw, "--transport",
              "unix:" + work, "--duration", str(duration), "--log", fw_log, "--udp-port", str(port)]
    if name == "trot":
        fw_cmd += ["--can-log", can_log]
    print("emulator:", " ".join(emu_cmd))
    print("firmware:", " ".join(fw_cmd))
    t_wall = time.time()
    e = subprocess.Popen(emu_cmd, stderr=subprocess.PIPE, text=True)
    for _ in range(100):  # wait for the listening sockets
        if os.path.exists(os.path.join(work, "imu.sock")) or e.poll() is not None:
            break
        time.sleep(0.05)
    if e.poll() is not None:
        print(e.communicate()[1])
        print("FAIL: wbc-can-emulator did not start (exit %d)" % e.returncode)
        return 1, 0
    f = subprocess.Popen(fw_cmd, stderr=subprocess.PIPE, text=True)
    fw_lines = []
    ready = threading.Event()

    def reader():
        for line in f.stderr:
            fw_lines.append(line)
            if "start-up read done" in line:
                ready.set()
    th = threading.Thread(target=reader, daemon=True)
    th.start()
    # The robot is in damping from the end of the start-up read; the operator asks for
    # StandUp right away (the simulated robot has no joint stops to rest on).
    if not ready.wait(10) or f.poll() is not None:
        e.terminate()
        f.wait()
        th.join(2)
        print("".join(fw_lines))
        print("FAIL: wbc-firmware did not start (exit %s)" % f.returncode)
        return 1, 0
    # operator: stand up, then trot (a 50 Hz stream, as a joypad bridge would send)
    subprocess.run([cmd_tool, "--port", str(port), "--mode", "stand-up", "--gait", "stand",
                    "--duration", "2.2", "--session", "1"], check=True, stdout=subprocess.DEVNULL)
    trot_s = 3.0 if name in ("cmd_timeout", "sigint") else duration + 1
    subprocess.run([cmd_tool, "--port", str(port), "--gait", "trot", "--vx", str(TROT_VX),
                    "--duration", str(trot_s), "--session", "2"], check=False,
                   stdout=subprocess.DEVNULL)
    if name == "sigint":
        f.send_signal(signal.SIGINT)
    try:
        f.wait(timeout=30)
    except subprocess.TimeoutExpired:
        f.send_signal(signal.SIGTERM)
        f.wait()
    th.join(5)
    fw_err = "".join(fw_lines)
    try:
        _, emu_err = e.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        e.kill()
        _, emu_err = e.communicate()
    print(fw_err.strip())
    print(emu_err.strip())
    msgs = []
    if f.returncode != 0:
        fail(msgs, "wbc-firmware exited %d" % f.returncode)
    if e.returncode != 0:
        fail(msgs, "wbc-can-emulator exited %d" % e.returncode)
    if msgs:
        return 1, 0
    with open(emu_json) as jf:
        gt = json.load(jf)
    rows = list(csv.DictReader(open(fw_log)))
    last = rows[-1]
    n = lambda r, k: float(r[k])
    lat = [int(r["latency_ns"]) * 1e-9 for r in rows]
    worst = max(lat)
    print("run: %.1f s wall, %d firmware ticks, %d emulator ticks (%d partial); firmware wake-up latency "
          "median %.3f ms, max %.3f ms, deadlines missed %d" %
          (time.time() - t_wall, len(rows), gt["ticks"], gt["partial_ticks"], 1e3 * sorted(lat)[len(lat) // 2],
           1e3 * worst, sum(int(r["missed"]) for r in rows)))
    # A sample's age is the wall time since its reply: at most the emulator's worst gap
    # between two ticks' replies (its own clock; whoever stalled: the firmware not sending,
    # the emulator not running). A firing can be blamed on the machine only if that gap, or
    # the firmware's own wake-up latency, reached the timeout; otherwise a failure is the
    # firmware's and fails at once.
    gap = gt.get("max_tick_gap_s", 0.0)
    print("emulator worst gap between ticks %.3f ms at t = %.3f s" % (1e3 * gap, gt.get("max_tick_gap_sim_time_s", 0)))
    worst_stall = max(worst, gap)
    stalled = worst_stall if worst_stall > SENSOR_TIMEOUT - 0.002 else 0

    # ---- the rule and the 3-tick reaction ----
    fired = None
    for i, r in enumerate(rows):
        st = int(r["status_or"])
        imu_bad = (int(r["imu_status"]) & (STALE | COMM | DRIVER_FAULT)) and n(r, "imu_age") > SENSOR_TIMEOUT
        if n(r, "max_age") > SENSOR_TIMEOUT or (st & (DRIVER_FAULT | OUT_OF_RANGE)) or imu_bad:
            # only a live mode (stand-up, active, stand-down before this tick) has anything
            # to escalate
            if i > 0 and int(rows[i - 1]["mode"]) in (1, 2, 3):
                fired = i
                break
    damped_at = None
    if fired is not None:
        for j in range(fired, min(fired + 4, len(rows))):
            if int(rows[j]["mode"]) == MODE_DAMPING and int(rows[j]["act_damping"]) == 12:
                damped_at = j
                break
        rf = rows[fired]
        print("rule fired at tick %d (t = %.3f s: oldest joint sample %.4f s, joint status 0x%x, IMU "
              "status 0x%x age %.4f s, wake-up latency %.3f ms), damping at tick %s" %
              (fired, n(rf, "t"), n(rf, "max_age"), int(rf["status_or"]), int(rf["imu_status"]),
               n(rf, "imu_age"), int(rf["latency_ns"]) * 1e-6, damped_at))
        # The rule may fire only because of a fault that trips it: a silent driver or a
        # bus-off, from FAULT_T. Drops (1%, 10%), delays and corrupted frames cost single
        # replies and never 25 ms of data, so the robot must keep walking through them.
        if name not in TRIPPING or n(rf, "t") < FAULT_T - 0.05:
            fail(msgs, "the rule fired at t = %.3f s without a fault that trips it" % n(rf, "t"))
            # every sample (all joints and the IMU) too old at once: the machine stalled
            # the emulator or the firmware, not the CAN path
            if n(rf, "imu_age") > SENSOR_TIMEOUT and n(rf, "max_age") > SENSOR_TIMEOUT:
                stalled = max(stalled, n(rf, "imu_age"))
        if damped_at is None:
            fail(msgs, "no damping within 3 ticks of the rule firing at t = %.3f s" % n(rows[fired], "t"))
        # and it stays there (latched)
        for r in rows[fired + 4:]:
            if int(r["act_torque"]) != 0:
                fail(msgs, "torque commanded after the fault at t = %s" % r["t"])
                break
    elif name == "sigint":
        modes = [int(r["mode"]) for r in rows]
        seq = [m for i, m in enumerate(modes) if i == 0 or m != modes[i - 1]]
        print("mode sequence", seq, "; driver special frames", gt["specials"])
        if seq[-3:] != [MODE_ACTIVE, 3, MODE_DAMPING]:
            fail(msgs, "mode sequence %s does not end active -> stand down -> damping" % seq)
        if int(rows[-1]["act_damping"]) != 12:
            fail(msgs, "last command not damping on every joint")
        if gt["specials"] != 24:
            fail(msgs, "%d special frames: want 12 enter + 12 exit" % gt["specials"])
        if any(int(r["faults"]) for r in rows):
            fail(msgs, "a fault during the run")
        if gt["fell"]:
            fail(msgs, "fell at t = %.3f s" % gt["fall_time_s"])
    elif name == "cmd_timeout":
        vx = gt["mean_vx"]
        print("after the last packet: mean vx %.4f m/s over [%g, %g] s" % (vx, s0, s1))
        if abs(vx) > 0.05:
            fail(msgs, "still walking %.3f m/s after the operator went silent" % vx)
        if gt["fell"]:
            fail(msgs, "fell at t = %.3f s" % gt["fall_time_s"])
        walking = [r for r in rows if 2.6 <= n(r, "t") <= 5.0]
        if not walking or any(int(r["mode"]) != MODE_ACTIVE for r in walking):
            fail(msgs, "not trotting while the packets came")
        down = [r for r in rows if int(r["mode"]) == 3]
        if not down:
            fail(msgs, "never stood down after the command timed out")
        else:
            td = n(down[0], "t")
            print("stand-down at t = %.3f s, faults 0x%x" % (td, int(down[0]["faults"])))
            if not (int(down[0]["faults"]) & (1 << 7)):
                fail(msgs, "stand-down without the command-timeout fault bit")
            if td < 7.0:
                fail(msgs, "stood down at %.3f s, before 10 x command_timeout of silence" % td)
        before = [r for r in rows if n(r, "t") < (n(down[0], "t") if down else 1e9)]
        if any(int(r["faults"]) & ~(1 << 7) for r in before if int(r["mode"]) != 0):
            fail(msgs, "a fault other than the command timeout")
    else:
        # kept walking: the trot acceptance
        act = [r for r in rows if 2.6 <= n(r, "t") <= s1]
        bad = [r for r in act if int(r["mode"]) != MODE_ACTIVE or int(r["faults"]) != 0]
        if not act or bad:
            fail(msgs, "controller not active/fault-free while walking (%d bad ticks, first t = %s)" %
                 (len(bad), bad[0]["t"] if bad else "-"))
        if gt["fell"]:
            fail(msgs, "fell at t = %.3f s" % gt["fall_time_s"])
        vx = gt["mean_vx"]
        print("mean vx %.4f m/s over [%g, %g] s (ground truth), tilt max %.4f rad" % (vx, s0, s1, gt["tilt_max"]))
        if abs(vx - TROT_VX) > TOL * TROT_VX:
            fail(msgs, "mean vx %.4f m/s not within 15%% of %.2f" % (vx, TROT_VX))
        if name in TRIPPING:
            fail(msgs, "the fault did not reach the controller")

    # ---- every injected fault is counted in the firmware's log ----
    miss, stale = int(last["can_missing"]), int(last["can_stale_replies"])
    print("firmware counters: missing %d, stale replies %d, wrong len %s, wrong id %s, unexpected %s, "
          "error frames %s, bus-off %s; emulator: dropped %d, delayed %d, corrupted %d, silent %d, bus-off %d" %
          (miss, stale, last["can_wrong_length"], last["can_wrong_id"], last["can_unexpected"],
           last["can_error_frames"], last["can_bus_off"], gt["dropped"], gt["delayed"], gt["corrupted"],
           gt["silent_skipped"], gt["bus_off_injected"]))
    if name.startswith("drop"):
        if gt["dropped"] < 10:
            fail(msgs, "too few drops injected (%d)" % gt["dropped"])
        if miss < gt["dropped"] - 12:
            fail(msgs, "%d replies dropped but only %d counted missing" % (gt["dropped"], miss))
    if name == "delay":
        if gt["delayed"] < 10:
            fail(msgs, "too few delays injected (%d)" % gt["delayed"])
        # A delayed reply that arrives while a reply is outstanding (that tick's own reply
        # was delayed too, 5% of the time) passes as that tick's reply, so that tick counts
        # neither a missing nor a stale reply (one with none outstanding, dropped): >= 90% of
        # the delays are counted both ways.
        if miss < 0.9 * gt["delayed"] - 12 or stale < 0.9 * gt["delayed"] - 12:
            fail(msgs, "%d replies delayed: %d counted missing, %d counted stale" % (gt["delayed"], miss, stale))
    if name == "silent" and gt["silent_skipped"] > 0 and miss < gt["silent_skipped"] - 12:
        fail(msgs, "silent driver: %d replies withheld, %d counted missing" % (gt["silent_skipped"], miss))
    if name == "busoff" and int(last["can_bus_off"]) != 1:
        fail(msgs, "bus-off not counted")
    if name == "corrupt":
        got = sum(int(last[k]) for k in ("can_wrong_length", "can_wrong_id", "can_unexpected", "can_error_frames"))
        if gt["corrupted"] < 10 or abs(got - gt["corrupted"]) > 12:
            fail(msgs, "%d frames corrupted, %d counted" % (gt["corrupted"], got))
    if name == "trot":
        # Without injected faults a reply can go missing two ways. Every driver of the tick at
        # once: the emulator's whole tick came after the firmware's read (that process starved
        # of CPU on this shared VM: 1-5% of the ticks on a noisy day, at normal firmware
        # wake-up latency). Some drivers only: a reply lost between the emulator and the
        # controller, the transport's or the Hal's bug; or the emulator mid-send at the read
        # (0-24 replies a run in session 7, against a bound of ~130).
        whole = partial = prev = 0
        prev_seq = None
        for r in rows:
            m, seq = int(r["can_missing"]), int(r["seq"])
            d, prev = m - prev, m
            # a row the log ring dropped would merge two ticks' counts: skip the tick after it
            gap, prev_seq = prev_seq is not None and seq != prev_seq + 1, seq
            if int(r["mode"]) != MODE_ACTIVE or d == 0 or gap:
                continue
            if d >= 12:
                whole += 1
            else:
                partial += d
        active = sum(1 for r in rows if int(r["mode"]) == MODE_ACTIVE)
        print("missing replies while active: %d whole ticks late of %d (%.2f%%), %d replies lost on "
              "their own" % (whole, active, 100.0 * whole / max(active, 1), partial))
        if partial > 0.001 * active * 12:
            fail(msgs, "%d replies lost on their own without any injected fault (> 0.1%%)" % partial)
        if whole > 0.10 * active:
            fail(msgs, "%d of %d ticks without any reply in time (> 10%%): firmware and emulator out of step"
                 % (whole, active))
    if name == "trot":
        check_can_log(msgs, canlog_tool, can_log, os.path.join(work, "can.csv"), rows, last)
    if msgs:
        print("kept in", work)
        return 1, stalled
    shutil.rmtree(work, ignore_errors=True)
    print("PASS")
    return 0, 0


if __name__ == "__main__":
    sys.exit(main())
