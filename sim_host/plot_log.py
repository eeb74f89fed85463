#!/usr/bin/env python3
"""wbc-plot LOG.csv OUTDIR [--start S] [--end S]

Turns a wbc-sim CSV log into PNG figures in the style of the paper's Figure 9,
with gnuplot (Debian gnuplot-nox; python3 standard library only):

  base.png      base roll, pitch, yaw [rad] (ground truth `gt_roll`...) against the
                controller's references `ref_roll`, `ref_pitch`, `ref_yaw`
                (telemetry columns) -- or, where one is missing, the operator
                command `cmd_roll`, `cmd_pitch`; base height above the stance
                feet `gt_height_feet` [m] against `ref_height` (and the
                controller's estimate `est_height` if logged).
  feet_LF.png   LF foot X, Y, Z [m] against the swing references `ref_LF_x`,
  feet_RH.png   `ref_LF_y`, `ref_LF_z` (and RH). The references are in the
                controller's W (origin at the base origin, inertial axes:
                DESIGN.md), so the measured curve is the ground-truth foot
                relative to the base origin, gt_LF_x - gt_x etc.
  joints.png    joint angles `q_*` against the postural reference `ref_q_*` (the
                whole-body controller's q_a,d), or the references sent `act_qref_*`.
  forces.png    ground-truth vertical contact forces `gt_*_fz` [N].

Only what exists in the log is plotted; a figure with nothing to show is skipped.
"""
import argparse
import os
import subprocess
import sys
import tempfile

LEGS = ["LF", "RF", "LH", "RH"]
JOINTS = ["HAA", "HFE", "KFE"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("outdir")
    ap.add_argument("--start", type=float, default=None, help="first time to plot [s]")
    ap.add_argument("--end", type=float, default=None, help="last time to plot [s]")
    a = ap.parse_args()
    try:
        with open(a.log) as f:
            header = f.readline().strip().split(",")
            if not f.readline():
                sys.exit(f"wbc-plot: error: {a.log} has no data rows")
    except OSError as e:
        sys.exit(f"wbc-plot: error: cannot read {a.log}: {e}")
    col = {n: i + 1 for i, n in enumerate(header)}  # gnuplot columns are 1-based
    if "t" not in col:
        sys.exit(f"wbc-plot: error: {a.log} is not a wbc-sim log (no 't' column)")
    os.makedirs(a.outdir, exist_ok=True)
    data = os.path.abspath(a.log).replace("'", "\\'")
    xr = f"set xrange [{'*' if a.start is None else a.start}:{'*' if a.end is None else a.end}]"

    def series(name, title, style):
        if "-" in name:  # "a-b": difference of two columns
            a_, b_ = name.split("-")
            y = f"(column({col[a_]})-column({col[b_]}))"
        else:
            y = str(col[name])
        return f"'{data}' every ::1 using {col['t']}:{y} with lines {style} title '{title}'"

    def exists(name):
        return all(n in col for n in name.split("-"))

    MEAS = "lw 1.5 lc rgb '#1f4e9c'"
    REF = "lw 1.5 dt 2 lc rgb '#d62728'"

    def figure(fname, title, panels):
        """panels: list of (ylabel, [(column, title, style), ...])."""
        panels = [(yl, [s for s in ser if exists(s[0])]) for yl, ser in panels]
        panels = [p for p in panels if p[1]]
        if not panels:
            return None
        out = os.path.join(a.outdir, fname)
        s = [
            "set terminal pngcairo size 1000,%d font 'Sans,10'" % (230 * len(panels) + 60),
            f"set output '{out}'",
            "set datafile separator ','",
            "set grid",
            "set key top right",
            xr,
            f"set multiplot layout {len(panels)},1 title '{title}'",
        ]
        for i, (yl, ser) in enumerate(panels):
            s.append(f"set ylabel '{yl}'")
            s.append("set xlabel 't [s]'" if i == len(panels) - 1 else "unset xlabel")
            s.append("plot " + ", ".join(series(c, t, st) for c, t, st in ser))
        s.append("unset multiplot")
        return out, "\n".join(s) + "\n"

    figs = []

    def ref_or(ref, fallback):
        return ref if ref in col else fallback

    figs.append(figure("base.png", "Base orientation and height", [
        ("roll [rad]", [("gt_roll", "roll", MEAS), (ref_or("ref_roll", "cmd_roll"), "reference", REF)]),
        ("pitch [rad]", [("gt_pitch", "pitch", MEAS), (ref_or("ref_pitch", "cmd_pitch"), "reference", REF)]),
        ("yaw [rad]", [("gt_yaw", "yaw", MEAS), ("ref_yaw", "reference", REF)]),
        ("height [m]", [("gt_height_feet", "height above stance feet", MEAS),
                        ("ref_height", "reference", REF),
                        ("est_height", "estimate", "lw 1 lc rgb '#2ca02c'")]),
    ]))
    for leg in ("LF", "RH"):
        figs.append(figure(f"feet_{leg}.png", f"{leg} foot in W", [
            (f"{ax.upper()} [m]", [(f"gt_{leg}_{ax}-gt_{ax}", f"{leg} {ax.upper()} (from base)", MEAS),
                                   (f"ref_{leg}_{ax}", "swing reference", REF)])
            for ax in "xyz"]))
    figs.append(figure("joints.png", "Joint angles vs references", [
        (f"{leg} [rad]", [s for j in JOINTS for s in (
            (f"q_{leg}_{j}", j, "lw 1.5"),
            (ref_or(f"ref_q_{leg}_{j}", f"act_qref_{leg}_{j}"), f"{j} ref", "lw 1 dt 2"))])
        for leg in LEGS]))
    figs.append(figure("forces.png", "Vertical contact forces (ground truth)", [
        ("f_z [N]", [(f"gt_{leg}_fz", leg, "lw 1.2") for leg in LEGS])]))

    made = []
    for fig in figs:
        if fig is None:
            continue
        out, script = fig
        with tempfile.NamedTemporaryFile("w", suffix=".gp", delete=False) as g:
            g.write(script)
            gp = g.name
        try:
            r = subprocess.run(["gnuplot", gp], capture_output=True, text=True)
        except FileNotFoundError:
            sys.exit("wbc-plot: error: gnuplot not found (install gnuplot-nox)")
        finally:
            os.unlink(gp)
        if r.returncode != 0:
            sys.exit(f"wbc-plot: error: gnuplot failed on {out}:\n{r.stderr}")
        made.append(out)
    for m in made:
        print(m)


if __name__ == "__main__":
    main()
