#!/usr/bin/env python3
"""Mutation check: does the property suite catch a broken planner?

For each mutant of mutants.ini, applies it to a copy of planner/include,
rebuilds the property suite against that copy (CMake option
INSTINCT_CORE_INCLUDE_DIR) and runs it. A mutant is killed when a property
fails. Prints a table (mutant, rule, killed by) and exits 1 when a mutant
survived that is not marked equivalent.

Usage: mutate.py --source TOP --work DIR [--only ID ...] [--target T]
                 [--binary REL] [--rc-params P] [--timeout S]
"""
import argparse
import configparser
import os
import re
import shutil
import subprocess
import sys
import time


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", required=True, help="project top folder")
    ap.add_argument("--work", required=True, help="scratch folder (a build tree and the core copy)")
    ap.add_argument("--mutants", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "mutants.ini"))
    ap.add_argument("--only", nargs="*", help="run only these mutants")
    ap.add_argument("--target", default="proptests", help="build target of the property suite")
    ap.add_argument("--binary", default="proptests/proptests", help="its path inside the build tree")
    ap.add_argument("--rc-params", default="max_success=300", help="RC_PARAMS for each run")
    ap.add_argument("--jobs", default=str(os.cpu_count() or 2))
    ap.add_argument("--report", help="also write the table (markdown) here")
    ap.add_argument("--timeout", type=int, default=900, help="seconds one suite run may take")
    a = ap.parse_args()

    cfg = configparser.ConfigParser(interpolation=None)
    cfg.optionxform = str
    with open(a.mutants, encoding="utf-8") as f:
        cfg.read_file(f)
    ids = [s for s in cfg.sections() if not a.only or s in a.only]

    pristine = os.path.join(a.source, "planner", "include", "instinct")
    core = os.path.join(a.work, "core", "include")
    build = os.path.join(a.work, "build")
    if os.path.exists(core):
        shutil.rmtree(core)
    # Fresh modification times: make must see every copy as newer than the
    # objects a previous mutant left in the build tree.
    shutil.copytree(os.path.join(a.source, "planner", "include"), core, copy_function=shutil.copy)
    os.makedirs(build, exist_ok=True)
    r = run(["cmake", "-S", a.source, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DINSTINCT_FIRMWARE=OFF",
             "-DINSTINCT_CORE_INCLUDE_DIR=" + core])
    if r.returncode:
        print(r.stdout)
        sys.exit("mutate.py: cannot configure the mutant build")

    env = dict(os.environ, RC_PARAMS=a.rc_params)

    def build_and_run():
        b = run(["cmake", "--build", build, "--target", a.target, "-j", a.jobs])
        if b.returncode:
            return None, b.stdout
        try:
            t = run([os.path.join(build, a.binary), "--gtest_fail_fast"], env=env, cwd=build, timeout=a.timeout)
        except subprocess.TimeoutExpired:
            # A suite that hangs on a mutant has noticed it, if not politely.
            return ["a timeout after %d s (the suite hung)" % a.timeout], ""
        failed = sorted(set(re.findall(r"^\[  FAILED  \] ([A-Za-z0-9_]+\.[A-Za-z0-9_/]+)", t.stdout, re.M)))
        return (failed if t.returncode else []), t.stdout

    print("baseline (no mutant) ...", flush=True)
    failed, out = build_and_run()
    if failed is None or failed:
        print(out[-4000:])
        sys.exit("mutate.py: the unmutated core does not pass the suite")

    rows, survived = [], 0
    for mid in ids:
        m = cfg[mid]
        path = os.path.join(core, "instinct", m["file"])
        original = open(os.path.join(pristine, m["file"]), encoding="utf-8").read()
        # Whitespace-insensitive: the ini format drops continuation indents.
        pattern = re.compile(r"\s+".join(re.escape(w) for w in m["find"].split()))
        hits = len(pattern.findall(original))
        if hits != 1:
            rows.append((mid, m["rule"], "DOES NOT APPLY (find text occurs %d times)" % hits, 0))
            survived += 1
            continue
        with open(path, "w", encoding="utf-8") as f:
            f.write(pattern.sub(lambda _: m["replace"], original))
        start = time.time()
        failed, out = build_and_run()
        with open(path, "w", encoding="utf-8") as f:
            f.write(original)
        took = time.time() - start
        if failed is None:
            # A mutant that does not build says nothing about the suite.
            verdict = "DOES NOT BUILD: " + " ".join(l for l in out.splitlines() if "error" in l)[:300]
            survived += 1
        elif failed:
            verdict = "killed by " + ", ".join(failed)
        elif "equivalent" in m:
            verdict = "equivalent: " + m["equivalent"]
        else:
            verdict = "SURVIVED"
            survived += 1
        rows.append((mid, m["rule"], verdict, took))
        print("%-36s %s (%.0f s)" % (mid, verdict, took), flush=True)

    table = ["| mutant | rule broken | result |", "| --- | --- | --- |"]
    table += ["| %s | %s | %s |" % (mid, rule, verdict) for mid, rule, verdict, _ in rows]
    killed = sum(1 for r in rows if r[2].startswith("killed"))
    table.append("")
    table.append("%d of %d mutants killed, %d equivalent, %d survived (RC_PARAMS=%s)" %
                 (killed, len(rows), sum(1 for r in rows if r[2].startswith("equivalent")), survived, a.rc_params))
    print("\n".join(table))
    if a.report:
        with open(a.report, "w", encoding="utf-8") as f:
            f.write("\n".join(table) + "\n")
    sys.exit(1 if survived else 0)


if __name__ == "__main__":
    main()
