#!/usr/bin/env python3
"""Worst-case stack use of the controller tick from GCC's -fstack-usage and
-fcallgraph-info=su output (.ci files, one per translation unit, written when the
firmware is configured with -DWBC_STACK_USAGE=ON; scripts/tick_stack.sh does that).

What it measures: the sum of the static frame sizes along the deepest call chain
from wbc::Controller::tick through the static call graph GCC recorded after
inlining (so an inlined function's locals are in its caller's frame). Indirect
calls (the generated model is called through RobotModel's function pointers) are
resolved to the most expensive function of the robot's generated model TU (an
upper bound). Calls out of the analysed code (libm: sin, cos, atan2, sqrt;
steady_clock::now -> clock_gettime in the vDSO) have no .ci record: they are
listed and counted as 0 bytes, so the total is a lower bound by their frames
(small leaf functions, typically < 200 B each). Frames marked "dynamic" (alloca,
VLAs) would make the figure unbounded: they are reported.

--exclude SUBSTRING (repeatable) drops the calls to matching functions, for a
second figure (e.g. the steady-state tick without the mode-transition resets).

usage: tick_stack.py BUILD_DIR [--robot hyq] [--root SUBSTRING] [--exclude S]... [--json FILE]
"""
import argparse
import glob
import json
import os
import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "((?:[^"\\]|\\.)*)"(.*)\}')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
SIZE = re.compile(r'\\n(\d+) bytes \((static|dynamic|dynamic,bounded)\)')


def parse(build):
    nodes, edges, origin = {}, {}, {}
    files = glob.glob(os.path.join(build, "**", "*.ci"), recursive=True)
    for f in files:
        with open(f, encoding="utf-8", errors="replace") as fh:
            for line in fh:
                m = NODE.match(line.strip())
                if m:
                    title, label = m.group(1), m.group(2)
                    s = SIZE.search(label)
                    name = label.split("\\n")[0]
                    where = label.split("\\n")[1] if "\\n" in label else ""
                    if s:  # a definition (an external declaration has no size)
                        nodes[title] = {"name": name, "bytes": int(s.group(1)),
                                        "kind": s.group(2), "where": where}
                        origin[title] = f
                    elif title not in nodes:
                        nodes.setdefault(title, {"name": name, "bytes": None,
                                                 "kind": "external", "where": where})
                    continue
                m = EDGE.match(line.strip())
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    return files, nodes, edges, origin


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--robot", default="hyq")
    ap.add_argument("--root", default="wbc::Controller::tick(")
    ap.add_argument("--exclude", action="append", default=[])
    ap.add_argument("--json")
    a = ap.parse_args()
    files, nodes, edges, origin = parse(a.build)
    if not files:
        sys.exit(f"tick_stack: no .ci files under {a.build} (configure with -DWBC_STACK_USAGE=ON)")
    roots = [t for t, n in nodes.items() if n["bytes"] is not None and n["name"].find(a.root) >= 0]
    if not roots:
        sys.exit(f"tick_stack: no function matching '{a.root}' in the .ci files")
    model_tu = [t for t, f in origin.items()
                if re.search(rf"wbc_model_{re.escape(a.robot)}\.cpp\.ci$", f)]
    if not model_tu:
        sys.exit(f"tick_stack: no generated model TU for robot '{a.robot}'")

    memo, externals, dynamic, recursion = {}, set(), set(), set()

    def worst(t, stack):
        """(bytes, chain) of the deepest path from t."""
        if t in memo:
            return memo[t]
        if t in stack:
            recursion.add(nodes.get(t, {}).get("name", t))
            return (0, [])
        n = nodes.get(t)
        if t == "__indirect_call":
            best = (0, [])
            for m in model_tu:
                c = worst(m, stack | {t})
                if c[0] > best[0]:
                    best = c
            memo[t] = (best[0], [("(indirect: RobotModel function pointer, worst of the "
                                  f"{a.robot} model)", 0, "")] + best[1])
            return memo[t]
        if n is not None and any(x in n["name"] for x in a.exclude):
            memo[t] = (0, [])
            return memo[t]
        if n is None or n["bytes"] is None:
            externals.add(n["name"] if n else t)
            return (0, [])
        if n["kind"] != "static":
            dynamic.add(n["name"])
        best = (0, [])
        for c in sorted(edges.get(t, ())):
            w = worst(c, stack | {t})
            if w[0] > best[0]:
                best = w
        memo[t] = (n["bytes"] + best[0], [(n["name"], n["bytes"], n["where"])] + best[1])
        return memo[t]

    root = max(roots, key=lambda r: worst(r, frozenset())[0])
    total, chain = worst(root, frozenset())
    reach, todo = set(), [root]
    while todo:
        t = todo.pop()
        if t in reach:
            continue
        reach.add(t)
        nxt = set(edges.get(t, ()))
        if t == "__indirect_call":
            nxt |= set(model_tu)
        todo.extend(nxt)
    frames = sorted(((nodes[t]["bytes"], nodes[t]["name"]) for t in reach
                     if t in nodes and nodes[t]["bytes"] is not None), reverse=True)

    print(f"tick_stack: {len(files)} .ci files, {len(reach)} functions reachable from "
          f"{nodes[root]['name'].split('(')[0]}, robot model {a.robot}")
    if a.exclude:
        print("excluded calls to: " + ", ".join(a.exclude))
    print(f"worst-case stack of the tick (static frames along the deepest chain): {total} bytes "
          f"({total / 1024:.1f} KiB)")
    for name, b, where in chain:
        print(f"  {b:7d} B  {name[:110]}")
    print("largest frames reachable from the tick:")
    for b, name in frames[:12]:
        print(f"  {b:7d} B  {name[:110]}")
    print("not counted (no stack record; library / vDSO leaf calls): "
          + (", ".join(sorted(externals)) if externals else "none"))
    print("dynamic (alloca/VLA) frames: " + (", ".join(sorted(dynamic)) if dynamic else "none"))
    print("recursion: " + (", ".join(sorted(recursion)) if recursion else "none"))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"worst_stack_bytes": total, "excluded": a.exclude,
                       "chain": [{"function": n, "bytes": b, "where": w} for n, b, w in chain],
                       "largest_frames": [{"function": n, "bytes": b} for b, n in frames[:20]],
                       "externals_not_counted": sorted(externals),
                       "dynamic_frames": sorted(dynamic),
                       "recursion": sorted(recursion),
                       "reachable_functions": len(reach)}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
