#!/usr/bin/env python3
"""Re-solves the solutions of a results folder that `gaitopt verify` failed, each from its
own solution with its job's command, so that a solve with the integration refinement
(`strategy.refine_substeps`, docs/solve.md "Integration refinement") checks and refines it;
then verifies each new solution and prints a table of before and after.

    scripts/refine-failed.py [--results results] [--out /tmp/refined] [--jobs 2] [--only SWEEP/JOB ...]

The failed solutions are those `results/verify.csv` (written by scripts/results-doc.py)
marks FAILED. Nothing in `results/` is changed: every re-solve goes to OUT/<sweep>/<job>/.
"""

import argparse
import concurrent.futures
import csv
import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def job_command(results, sweep, job, out, gaitopt):
    """The job's recorded `gaitopt solve` command, from its own solution, into `out`."""
    words = shlex.split((results / sweep / job / "command.txt").read_text())
    config = words[2]
    # the config as this checkout has it (the recorded path may be another checkout's)
    if "configs/" in config:
        config = str(REPO / "configs" / config.split("configs/", 1)[1])
    rest, k = [], 3
    while k < len(words):
        w = words[k]
        if w in ("--out", "--init"):
            k += 2
            continue
        if w != "-q":
            rest.append(w)
        k += 1
    return [
        gaitopt, "solve", config, *rest,
        "--set", "seeds=1",
        "--init", str(results / sweep / job / "solution.json"),
        "--out", str(out), "-q",
    ]


def run(cmd, out, workers):
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, GAITOPT_WORKERS=str(workers))
    with open(out / "solve.log", "w") as log:
        code = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env).returncode
    (out / "command.txt").write_text(shlex.join(cmd) + "\n")
    return code


def verified(gaitopt, path):
    p = subprocess.run([gaitopt, "verify", str(path)], capture_output=True, text=True)
    lines = [l for l in p.stdout.splitlines() if l.startswith("FAILED")]
    return "passes" if p.returncode == 0 else "; ".join(lines) or f"exit {p.returncode}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", default="results", type=Path)
    ap.add_argument("--out", default="/tmp/refined", type=Path)
    ap.add_argument("--jobs", default=2, type=int)
    ap.add_argument("--gaitopt", default=str(REPO / "target/release/gaitopt"))
    ap.add_argument(
        "--only",
        action="append",
        default=[],
        metavar="SWEEP/JOB",
        help="re-solve only these of the failed solutions (repeatable)",
    )
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.results / "verify.csv")))
    failed = [(r["sweep"], r["job"]) for r in rows if r["verify"] != "PASSED"]
    if a.only:
        failed = [f for f in failed if f"{f[0]}/{f[1]}" in a.only]
    print(f"{len(failed)} of {len(rows)} solutions failed verify; re-solving each", file=sys.stderr)
    outs = {f: a.out / f[0] / f[1] for f in failed}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        codes = dict(zip(failed, pool.map(
            lambda f: run(job_command(a.results, *f, outs[f], a.gaitopt), outs[f], a.jobs),
            failed,
        )))
    print("| sweep | job | before: total cost rate, verify | refinement | after: total cost rate | verify | wall s |")
    print("|---|---|---|---|---|---|---|")
    for f in failed:
        before = json.load(open(a.results / f[0] / f[1] / "solution.json"))
        path = outs[f] / "solution.json"
        if not path.exists():
            print(f"| {f[0]} | {f[1]} | | no solution (exit {codes[f]}) | | | |")
            continue
        after = json.load(open(path))
        r = after["status"].get("refinement")
        ref = (
            f"{r['substeps'][0]} -> {r['substeps'][1]} sub-steps, {r['status']}, "
            f"{r['iterations']} iterations ({'; '.join(r['failed'])})"
            if r else "none (passed at its own sub-steps)"
        )
        print(
            f"| {f[0]} | {f[1]} | {before['summary']['total_cost_rate']:.6f}, "
            f"{verified(a.gaitopt, a.results / f[0] / f[1] / 'solution.json')} | {ref} | "
            f"{after['summary']['total_cost_rate']:.6f} | {verified(a.gaitopt, path)} | "
            f"{after['status']['wall_seconds']:.0f} |"
        )


if __name__ == "__main__":
    main()
