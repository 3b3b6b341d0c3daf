#!/usr/bin/env python3
"""Smoke test of instinct_bench. Never looks at a time.

1. Works out, independently of the benchmark binary, which benchmarks it must
   have: every plan in plans/ and the shared corpus at the ID widths it loads
   at (decided with the `instinct` tool as reports/make-report decides), and
   the sweep sizes.
2. Runs the binary once with a tiny --benchmark_min_time and
   --benchmark_format=json, and checks that each expected benchmark is there,
   ran without error, and (cycle benchmarks) ran plan cycles on a table that
   reproduced its scenario's trace (counter trace_match, which the binary
   sets by comparing with host::runScenario).
3. For one project plan and r5/Plan6, compares the trace the binary's table
   drives with what `instinct run` prints for the same scenario, run twice
   in a row, with monitor events off and on.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

# As in bench_main.cpp (kSweepSizes, kScanLoadMax).
SWEEP_SIZES = [118, 300, 1000, 3000, 10000, 30000, 65000]
SCAN_LOAD_MAX = 10000


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def plan_files(args):
    """(key, path, scenario or None) of every plan, as the binary names them."""
    out = []
    if os.path.isdir(args.plans):
        for name in sorted(os.listdir(args.plans)):
            if name.endswith(".inst") and not name.endswith("-Names.inst"):
                out.append(("plans/" + name[:-5], os.path.join(args.plans, name)))
    else:
        print("note: %s is absent" % args.plans)
    if args.shared and os.path.isdir(args.shared):
        found = []
        for root, _, files in os.walk(args.shared):
            for name in files:
                if name.endswith(".inst") and not name.endswith("-Names.inst"):
                    path = os.path.join(root, name)
                    found.append((os.path.relpath(path, args.shared)[:-5].replace(os.sep, "/"), path))
        out += sorted(found, key=lambda kp: kp[1])
    else:
        print("note: the shared plans (%s) are absent: corpus benchmarks not expected" % args.shared)
    result = []
    for key, path in out:
        scenario = path[:-5] + ".scenario"
        result.append((key, path, scenario if os.path.exists(scenario) else None))
    return result


def run_cli(args, plan, scenario, ids, lenient, events=False):
    cmd = [args.instinct, "run", plan, "--scenario", scenario, "--ids", str(ids)]
    if lenient:
        cmd.append("--lenient")
    if events:
        cmd.append("--events")
    return subprocess.run(cmd, capture_output=True, text=True)


def widths(args, plan, scenario, trivial):
    """{ids: lenient} for the widths the plan runs at: strict when it can,
    lenient otherwise; 8-bit only when no more lines are skipped than at 16."""
    scen = scenario or trivial
    found = {}
    skipped = {}
    for ids in (16, 8):
        for lenient in (False, True):
            r = run_cli(args, plan, scen, ids, lenient)
            if r.returncode == 0:
                found[ids] = lenient
                skipped[ids] = r.stderr.count("(line skipped)")
                break
    if 8 in found and 16 in found and skipped[8] != skipped[16]:
        del found[8]  # some line holds a value too wide for 8 bits
    return found


def expected_names(args, plans, trivial):
    names, cycle_names, plan_widths = [], [], {}
    for key, path, scenario in plans:
        w = widths(args, path, scenario, trivial)
        plan_widths[key] = w
        for ids in (8, 16):
            if ids not in w:
                continue
            cycle_names += ["cycle/%s/ids%d/monitor_off" % (key, ids), "cycle/%s/ids%d/monitor_on" % (key, ids)]
            names += ["timers/%s/ids%d" % (key, ids),
                      "load/text/%s/ids%d/scan" % (key, ids),
                      "load/text/%s/ids%d/iddir" % (key, ids),
                      "load/image/%s/ids%d" % (key, ids)]
    for shape in ("path", "worst"):
        for n in SWEEP_SIZES:
            for ids in ((8, 16) if n <= 255 else (16,)):
                cycle_names.append("cycle/sweep/%s/%d/ids%d/monitor_off" % (shape, n, ids))
    for n in SWEEP_SIZES:
        if n <= SCAN_LOAD_MAX:
            names.append("load/text/sweep/path/%d/ids16/scan" % n)
        names += ["load/text/sweep/path/%d/ids16/iddir" % n, "load/image/sweep/path/%d/ids16" % n]
    return cycle_names, names, plan_widths


def check_json(args, cycle_names, other_names):
    cmd = [args.bench, "--benchmark_min_time=%s" % args.min_time, "--benchmark_format=json",
           "--plans=" + args.plans, "--shared-plans=" + (args.shared or "/nonexistent")]
    if args.filter:
        cmd.append("--benchmark_filter=" + args.filter)
    start = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    took = time.time() - start
    if r.returncode != 0:
        fail("%s exited with %d:\n%s" % (" ".join(cmd), r.returncode, r.stderr))
    try:
        report = json.loads(r.stdout)
    except ValueError as e:
        fail("the --benchmark_format=json output is not JSON (%s); stderr:\n%s" % (e, r.stderr))
    runs = {b["name"]: b for b in report.get("benchmarks", [])}
    problems = []
    expected = cycle_names + other_names
    if args.filter:
        import re
        expected = [n for n in expected if re.search(args.filter, n)]
    for name in expected:
        b = runs.get(name)
        if b is None:
            problems.append("missing: " + name)
            continue
        if b.get("error_occurred"):
            problems.append("%s: error: %s" % (name, b.get("error_message")))
            continue
        if b.get("iterations", 0) <= 0:
            problems.append("%s: ran no iteration" % name)
        if name.startswith("cycle/"):
            if b.get("cycles", 0) <= 0:
                problems.append("%s: ran no plan cycle" % name)
            if b.get("trace_match") != 1:
                problems.append("%s: its table does not reproduce the scenario's trace" % name)
    for name in sorted(set(runs) - set(expected)):
        problems.append("unexpected benchmark (names must be stable): " + name)
    if problems:
        fail("\n  ".join(["benchmark output:"] + problems) + "\nstderr:\n" + r.stderr)
    print("ok: %d benchmarks present and run (%d cycle benchmarks reproduce their scenario) in %.1f s"
          % (len(expected), sum(1 for n in expected if n.startswith("cycle/")), took))


def compare_with_cli(args, key, path, ids, lenient, tmp):
    """The binary's table-driven trace against `instinct run`, two passes."""
    passes = 2
    s = subprocess.run([args.bench, "--scenario-of=" + key, "--passes=%d" % passes, "--plans=" + args.plans,
                        "--shared-plans=" + (args.shared or "/nonexistent")], capture_output=True, text=True)
    if s.returncode != 0:
        fail("--scenario-of=%s: %s" % (key, s.stderr))
    scen = os.path.join(tmp, key.replace("/", "_") + ".scenario")
    with open(scen, "w") as f:
        f.write(s.stdout)
    for events in (False, True):
        mine = subprocess.run([args.bench, "--trace=%s/ids%d" % (key, ids), "--passes=%d" % passes,
                               "--plans=" + args.plans, "--shared-plans=" + (args.shared or "/nonexistent")]
                              + (["--events"] if events else []), capture_output=True, text=True)
        ref = run_cli(args, path, scen, ids, lenient, events)
        if mine.returncode != 0 or ref.returncode != 0:
            fail("trace of %s: bench rc %d (%s), instinct rc %d (%s)"
                 % (key, mine.returncode, mine.stderr, ref.returncode, ref.stderr))
        a, b = mine.stdout.splitlines(), ref.stdout.splitlines()
        results = sum(1 for line in b if line.startswith("result "))
        if results == 0:
            fail("trace of %s: `instinct run` ran no cycle" % key)
        if a != b:
            i = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), min(len(a), len(b)))
            fail("trace of %s/ids%d%s differs from `instinct run` at line %d: bench %r, instinct %r"
                 % (key, ids, " --events" if events else "", i + 1, a[i] if i < len(a) else None,
                    b[i] if i < len(b) else None))
        print("ok: %s/ids%d%s: the table drives the same %d-line trace as `instinct run` (%d cycles)"
              % (key, ids, " --events" if events else "", len(b), results))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", required=True)
    ap.add_argument("--instinct", required=True)
    ap.add_argument("--plans", required=True)
    ap.add_argument("--shared", default="")
    ap.add_argument("--min-time", default="0.0001", help="--benchmark_min_time for the run (seconds)")
    ap.add_argument("--filter", default="", help="only the benchmarks this regex finds")
    args = ap.parse_args()
    for tool in (args.bench, args.instinct):
        if not os.access(tool, os.X_OK):
            fail("%s is not built" % tool)
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        trivial = os.path.join(tmp, "one.scenario")
        with open(trivial, "w") as f:
            f.write("cycle 1\n")
        plans = plan_files(args)
        cycle_names, other_names, plan_widths = expected_names(args, plans, trivial)
        check_json(args, cycle_names, other_names)
        chosen = [p for p in plans if p[0] == "plans/or-group"] or [p for p in plans if p[2]][:1]
        chosen += [p for p in plans if p[0] == "r5/Plan6"]
        for key, path, _ in chosen:
            w = plan_widths[key]
            ids = 8 if 8 in w else 16
            compare_with_cli(args, key, path, ids, w[ids], tmp)
    print("bench smoke test passed in %.1f s" % (time.time() - start))


if __name__ == "__main__":
    main()
