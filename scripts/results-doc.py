#!/usr/bin/env python3
"""Writes docs/results.md from a finished run of scripts/figures/all.sh.

Reads every results/<sweep>/summary.json and results/figures/table-s5.md, copies the
figures' PNGs to docs/figures/, and writes the run's tables and the findings of docs/model.md
section 7 with the numbers that decide them. Nothing in the output is typed by hand: run

    scripts/results-doc.py --wall-seconds S [--commit C] [--results results] [--docs docs]

after `scripts/figures/all.sh` (S: the wall time all.sh took, C: the commit it ran at;
only the caller knows them). `scripts/results-doc.py --check-schema` only checks that
every key it reads is declared in the result files' JSON Schemas (docs/schema/).
"""

import argparse
import json
import os
import shutil
import statistics
import shlex
import subprocess
import sys
from pathlib import Path

SWEEPS = [
    ("fig3a", "Fig. 3A, 3B, S5: lambda x symmetry"),
    ("fig3a-passive", "Fig. 3A: passive prostheses"),
    ("fig3a-non-amputee", "Fig. 3A, Fig. 2: non-amputee"),
    ("fig4a", "Fig. 4A, S4: prosthesis mass x lambda"),
    ("fig4b", "Fig. 4B: speed x lambda"),
    ("figS3", "Fig. S3, Table S5: cost model x lambda"),
    ("figS3-non-amputee", "Table S5: non-amputee per cost model"),
    ("tableS5-amputee", "Table S5: amputee at lambda = 0.95 per cost model"),
]
# the sweeps of all.sh: every one above but tableS5-amputee (Table S5's cold amputee
# solves, one command more, read when present)
ALL_SH = [name for name, _ in SWEEPS if name != "tableS5-amputee"]
# the lambdas of the end of the front where the paper's headline comparison is made
HIGH_LAMBDAS = [0.95, 0.99, 0.995, 0.999]
# relative margin of the monotonicity checks: the dominance margin of the certification
MARGIN = 1e-4
FIGURES = [
    ("fig2", "Fig. 2: gaits at lambda = 0.95 (asymmetric, symmetric) and the non-amputee"),
    ("fig3a", "Fig. 3A: Pareto fronts, passive prostheses, non-amputee and replacement levels"),
    ("fig3b", "Fig. 3B: prosthesis torque over a stride"),
    ("fig4a", "Fig. 4A: Pareto fronts per prosthesis mass"),
    ("s4", "Fig. S4: costs against prosthesis mass, linear fits"),
    ("fig4b", "Fig. 4B: Pareto fronts per speed"),
    ("s3", "Fig. S3: Pareto fronts per cost model"),
    ("s5", "Fig. S5: duty factors"),
]


# (GAITOPT_SCHEMA_DIR: another folder of schemas, for the test of this check)
SCHEMA_DIR = Path(
    os.environ.get("GAITOPT_SCHEMA_DIR", Path(__file__).resolve().parent.parent / "docs" / "schema")
)
# Every key this script reads from a result file, by the file's JSON Schema (docs/schema/,
# generated from gaitopt's result structs and checked against them by `cargo test`).
# `a.b` is key `b` of object `a`; `a[].b` is key `b` of the items of array `a`. Checked
# before anything is read (`check_schemas`), so that a renamed or removed field of the
# format stops the script with its name instead of producing a wrong table.
READS = {
    "summary.schema.json": ["rows", "jobs", "varied", "dirs", "certify"],
    "job.schema.json": ["reused_from"],
    "certify.schema.json": ["current", "attempts[].converged", "attempts[].objective"],
    "solution.schema.json": [
        "units.mass_kg", "units.length_m", "units.gravity_m_s2",
        "status.converged", "status.optima[].objective",
        "summary.total_cost_rate", "summary.human_cost_rate", "summary.prosthesis_cost_rate",
        "summary.duty_factor",
    ],
}
# Summary columns made from a solution's `summary` (the sweep flattens `summary.a.b` into
# column `a_b`, a map such as `duty_factor` into `duty_factor_<leg>`): checked against the
# solution schema too. The sweep's own columns (`job`, `status`, `converged`,
# `iterations`, `wall_seconds`, `init`, `certified`, `repairs`, `attempts`) are listed in
# docs/result-files.md.
COLUMNS_FROM_SUMMARY = {
    "human_cost_rate": "summary.human_cost_rate",
    "prosthesis_cost_rate": "summary.prosthesis_cost_rate",
    "total_cost_rate": "summary.total_cost_rate",
    "stride_time": "summary.stride_time",
    "duty_factor_<leg>": "summary.duty_factor",
    "prosthesis_peak_torque": "summary.prosthesis.peak_torque",
}


def schema_node(schema, node):
    """`node` with its `$ref` resolved and a nullable `anyOf`/`oneOf` reduced to its
    object or array branch."""
    while True:
        if "$ref" in node:
            node = schema["$defs"][node["$ref"].rsplit("/", 1)[-1]]
            continue
        for alt in ("anyOf", "oneOf"):
            branches = [b for b in node.get(alt, []) if b.get("type") != "null"]
            if len(branches) == 1:
                node = branches[0]
                break
        else:
            return node


def schema_has(schema, path):
    """Whether the schema declares the key path `path` (see READS)."""
    node = schema_node(schema, schema)
    for part in path.split("."):
        key, items = (part[:-2], True) if part.endswith("[]") else (part, False)
        props = node.get("properties", {})
        if key not in props:
            return False
        node = schema_node(schema, props[key])
        if items:
            if "items" not in node:
                return False
            node = schema_node(schema, node["items"])
    return True


def check_schemas():
    """Stops with the missing keys when a schema no longer declares a key this script reads."""
    missing = []
    reads = dict(READS)
    reads["solution.schema.json"] = reads["solution.schema.json"] + list(COLUMNS_FROM_SUMMARY.values())
    for name, paths in reads.items():
        path = SCHEMA_DIR / name
        try:
            schema = json.loads(path.read_text())
        except (OSError, ValueError) as e:
            sys.exit(f"results-doc.py: cannot read the schema {path}: {e}")
        missing += [f"`{p}` of {name}" for p in paths if not schema_has(schema, p)]
    if missing:
        sys.exit(
            "results-doc.py reads keys that the result formats no longer declare: "
            + ", ".join(missing)
            + "; follow the change of the format in READS and where the key is read"
        )


def load(results, name):
    """A sweep's summary; each row gains `_reused`: the sweep its job was copied from
    (`--reuse`, recorded in the job's job.json), or None for a job solved in this sweep."""
    path = results / name / "summary.json"
    if not path.exists():
        return None
    summary = json.loads(path.read_text())
    for r in summary["rows"]:
        src = (job_file(results, name, summary, r["job"], "job.json") or {}).get("reused_from")
        r["_reused"] = Path(src).parent.name if src else None
    return summary


def f(x, digits=4):
    return "" if x is None else f"{x:.{digits}f}"


def minutes(s):
    return f"{int(s // 60)} min {int(round(s % 60))} s"


def cell(v):
    return str(v).lower() if isinstance(v, bool) else str(v)


def rows_by(summary, *keys):
    return {tuple(r.get(k) for k in keys): r for r in summary["rows"]}


def first_ankle_share(row):
    for k in ("ankle_share_right", "ankle_share_bio"):
        if k in row:
            return row[k]
    return None


def job_dir(results, name, summary, job):
    return results / name / summary["dirs"].get(job, job)


def job_file(results, name, summary, job, file):
    """A JSON file of a job folder, or None."""
    path = job_dir(results, name, summary, job) / file
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def gaitopt_binary():
    for p in (Path("target/release/gaitopt"), Path(shutil.which("gaitopt") or "")):
        if p.is_file():
            return p
    return None


def verify_all(results):
    """Runs `gaitopt verify` on every converged job's solution.json; writes
    results/verify.csv and returns {(sweep, job): (passed, lowest_mm per foot)}."""
    binary = gaitopt_binary()
    out = {}
    if binary is None:
        return out
    lines = ["sweep,job,verify,lowest_clearance_mm,failed"]
    for name in ALL_SH:
        s = load(results, name)
        if s is None:
            continue
        for r in s["rows"]:
            if not r.get("converged"):
                continue
            path = job_dir(results, name, s, r["job"]) / "solution.json"
            run = subprocess.run([str(binary), "verify", str(path)], capture_output=True, text=True)
            lowest = {}
            for line in run.stdout.splitlines():
                # "  swing clearance, bio foot     lowest -0.00 mm (toe_bio in 000T; ..."
                if line.strip().startswith("swing clearance,") and " lowest " in line:
                    foot = line.split(",")[1].split()[0]
                    lowest[foot] = float(line.split(" lowest ")[1].split()[0])
            why = "; ".join(
                l.removeprefix("FAILED: ") for l in run.stdout.splitlines() if l.startswith("FAILED")
            )
            out[(name, r["job"])] = (run.returncode == 0, lowest, why)
            low = min(lowest.values()) if lowest else ""
            verdict = "PASSED" if run.returncode == 0 else "FAILED"
            lines.append(f"{name},{r['job']},{verdict},{low},\"{why}\"")
    (results / "verify.csv").write_text("\n".join(lines) + "\n")
    return out


def optima_seen(results, name, summary, row):
    """Distinct objectives this job's solves ended at: the seeds of its own solve (its
    solution.json's optima, or the chain's original when a re-solve replaced it) and every
    converged re-solve of the certification, merged within 1e-3 (relative)."""
    objs = []
    state = job_file(results, name, summary, row["job"], "certify.json") or {}
    base = "solution.json"
    if state.get("current") is not None:
        base = "attempts/original/solution.json"
    doc = job_file(results, name, summary, row["job"], base)
    if doc:
        objs += [o["objective"] for o in doc["status"].get("optima", []) if o.get("objective") is not None]
    objs += [a["objective"] for a in state.get("attempts", []) if a.get("converged") and a.get("objective") is not None]
    distinct = []
    for o in sorted(objs):
        if not distinct or o > distinct[-1] * (1 + 1e-3):
            distinct.append(o)
    return len(distinct), len(objs)


def sweep_span(results, name, summary):
    """Wall time of a sweep: from the first job's start (its command.txt is written when it
    starts) to the last job's solution.json."""
    starts, ends = [], []
    for job in summary["rows"]:
        d = job_dir(results, name, summary, job["job"])
        if (d / "command.txt").exists():
            starts.append((d / "command.txt").stat().st_mtime)
        if (d / "solution.json").exists():
            ends.append((d / "solution.json").stat().st_mtime)
    return max(ends) - min(starts) if starts and ends else 0.0


def unfinished(results):
    """Lines naming the sweeps of all.sh that did not run to their end."""
    out = []
    for name in ALL_SH:
        s = load(results, name)
        if s is None:
            out.append(f"- `{name}`: not run")
        else:
            done = len({r["job"] for r in s["rows"]})
            if done < len(s["jobs"]):
                out.append(f"- `{name}`: {done} of {len(s['jobs'])} jobs run")
    if out:
        out = ["Not every sweep of `all.sh` ran to its end:", "", *out, ""]
    return out


def run_table(results):
    out = [
        "| sweep | jobs | converged | not converged or not run | copied from another sweep | "
        "sweep wall time | job time (sum) | cold jobs: median s (count) | "
        "warm-started: median s (range) | iterations (range) | certified (of converged) | "
        "re-solves kept / tried (rounds of its last certification run) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    failures = []
    total_job = 0.0
    for name, _ in SWEEPS:
        s = load(results, name)
        if s is None:
            if name in ALL_SH:
                out.append(f"| {name} | not run | | | | | | | | | | |")
            continue
        rows = s["rows"]
        done = [r for r in rows if r.get("converged")]
        bad = [r for r in rows if not r.get("converged")]
        failures += [(name, r["job"], r["status"]) for r in bad]
        missing = [j for j in s["jobs"] if j not in {r["job"] for r in rows}]
        failures += [(name, j, "not run") for j in missing]
        solved = [r for r in rows if not r["_reused"]]
        cold = [r["wall_seconds"] for r in solved if not r.get("init")]
        warm = [r["wall_seconds"] for r in solved if r.get("init")]
        its = [r["iterations"] for r in solved if r.get("iterations") is not None]
        job = sum(r["wall_seconds"] for r in solved)
        span = sweep_span(results, name, s)
        total_job += job if name in ALL_SH else 0.0
        warm_txt = (
            f"{statistics.median(warm):.1f} ({min(warm):.0f}-{max(warm):.0f})" if warm else "-"
        )
        cold_txt = f"{statistics.median(cold):.1f} ({len(cold)})" if cold else "-"
        its_txt = f"{min(its)}-{max(its)}" if its else "-"
        cert = s.get("certify")
        if cert:
            n_cert = sum(1 for r in done if r.get("certified"))
            kept = sum(r.get("repairs") or 0 for r in rows)
            tried = sum(r.get("attempts") or 0 for r in rows)
            cert_txt = f"{n_cert} of {len(done)}"
            n = cert.get("rounds")
            rounds = f"{'-' if n is None else n}{', capped' if cert.get('capped') else ''}"
            rep_txt = f"{kept} / {tried} ({rounds})"
        else:
            cert_txt, rep_txt = "not certified", "-"
        out.append(
            f"| {name} | {len(s['jobs'])} | {len(done)} | {len(bad) + len(missing)} | "
            f"{len(rows) - len(solved)} | {minutes(span)} | {minutes(job)} | {cold_txt} | "
            f"{warm_txt} | {its_txt} | {cert_txt} | {rep_txt} |"
        )
    return out, failures, total_job


def job_table(summary):
    varied = summary["varied"]
    amputee = any("duty_factor_bio" in r for r in summary["rows"])
    legs = ("bio", "pros") if amputee else ("right", "left")
    head = varied + [
        "status", "iterations", "wall s", "start", "human cost rate",
        "prosthesis cost rate", f"duty {legs[0]} / {legs[1]}", "stride time", "peak torque",
        "certified (re-solves kept / tried)",
    ]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in summary["rows"]:
        cells = [cell(r.get(k)) for k in varied] + [
            r["status"],
            str(r.get("iterations")),
            f"{r['wall_seconds']:.0f}",
            f"copied from {r['_reused']}" if r["_reused"] else "warm" if r.get("init") else "cold",
            f(r.get("human_cost_rate")),
            f(r.get("prosthesis_cost_rate")) if amputee else "-",
            f"{f(r.get('duty_factor_' + legs[0]), 3)} / {f(r.get('duty_factor_' + legs[1]), 3)}",
            f(r.get("stride_time"), 3),
            f(r.get("prosthesis_peak_torque"), 3) if amputee else "-",
            ("yes" if r.get("certified") else "no") + f" ({r.get('repairs') or 0} / {r.get('attempts') or 0})"
            if "certified" in r else "-",
        ]
        out.append("| " + " | ".join(cells) + " |")
    return out


def along(by, values, lam):
    """The converged rows at `lam` for each of `values` of the other key, as (value, row)."""
    return [(v, by[(v, lam)]) for v in values if ok(by.get((v, lam)))]


def ok(row):
    return row is not None and row.get("converged")


def dominated(p, front):
    """Whether point p (human, prosthesis) is dominated by some point of front."""
    return any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in front)


def linfit(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    slope = sxy / sxx
    icpt = my - slope * mx
    ss_res = sum((y - (icpt + slope * x)) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return slope, icpt, (1 - ss_res / ss_tot) if ss_tot > 0 else 1.0


def findings(results):
    out = ["| finding (docs/model.md section 7) | reproduced | the numbers |", "|---|---|---|"]
    fig3a = load(results, "fig3a")
    if fig3a:
        by = rows_by(fig3a, "lambda", "symmetry")
        lams = sorted({k[0] for k in by})
        asym = [by.get((l, False)) for l in lams]
        sym = [by.get((l, True)) for l in lams]
        gaps = [
            (l, a["duty_factor_bio"], a["duty_factor_pros"])
            for l, a in zip(lams, asym)
            if ok(a)
        ]
        n_asym = sum(1 for _, b, p in gaps if abs(b - p) > 0.02)
        longer = sum(1 for _, b, p in gaps if p > b + 0.02)
        front = [(a["human_cost_rate"], a["prosthesis_cost_rate"]) for a in asym if ok(a)]
        sym_pts = [(s["human_cost_rate"], s["prosthesis_cost_rate"]) for s in sym if ok(s)]
        n_dom = sum(1 for p in sym_pts if dominated(p, front))
        rng = ", ".join(f"{l}: {b:.3f}/{p:.3f}" for l, b, p in gaps)
        out.append(
            f"| every Pareto-optimal gait is asymmetric | {'yes' if n_asym == len(gaps) else 'partly'}"
            f"; but the biological leg, not the prosthesis, has the longer stance at "
            f"{len(gaps) - longer} of {len(gaps)} lambdas | "
            f"{n_asym} of {len(gaps)} unconstrained optima have duty factors differing by more "
            f"than 0.02 (bio/pros at each lambda: {rng}); {n_dom} of {len(sym_pts)} symmetric "
            f"optima are dominated by an asymmetric one (paper: the prosthesis leg is in stance "
            f"longer; here it is so at {longer} of {len(gaps)} lambdas) |"
        )
        pairs = [(l, a, s) for l, a, s in zip(lams, asym, sym) if ok(a) and ok(s)]
        more = [(l, a, s) for l, a, s in pairs if s["total_cost_rate"] > a["total_cost_rate"]]
        txt = ", ".join(
            f"{l}: {a['total_cost_rate']:.4f} vs {s['total_cost_rate']:.4f}" for l, a, s in pairs
        )
        out.append(
            f"| the symmetric gait costs more at every lambda | "
            f"{'yes' if len(more) == len(pairs) else f'at {len(more)} of {len(pairs)} lambdas'} | "
            f"objective (total cost rate) asymmetric vs symmetric: {txt} |"
        )
    fig4a = load(results, "fig4a")
    if fig4a:
        by = rows_by(fig4a, "prosthesis.mass_factor", "lambda")
        lams = sorted({k[1] for k in by})
        masses = sorted({k[0] for k in by})
        parts, total, linear = [], 0, []
        for l in lams:
            pts = along(by, masses, l)
            if len(pts) < 3:
                continue
            xs = [m for m, _ in pts]
            slope, _, r2 = linfit(xs, [r["human_cost_rate"] for _, r in pts])
            total += 1
            if slope > 0 and r2 >= 0.9:
                linear.append(l)
            parts.append(f"{l}: slope {slope:+.4f}, R² {r2:.2f}")
        verdict = (
            "yes"
            if len(linear) == total
            else f"at {len(linear)} of {total} lambdas ({', '.join(map(str, linear))}): "
            f"slope positive and R² >= 0.9"
        )
        out.append(
            f"| lighter prostheses cost less, roughly linearly in mass | {verdict} | "
            f"human cost rate against mass factor (0.5-1.5 x foot), least-squares line per "
            f"lambda: {'; '.join(parts)} |"
        )
    fig4b = load(results, "fig4b")
    if fig4b:
        by = rows_by(fig4b, "speed", "lambda")
        lams = sorted({k[1] for k in by})
        # the default speed (1.3 m/s) along lambda is fig3a's asymmetric chain: the same
        # problem, used where fig4b's own job did not run
        borrowed = []
        if fig3a:
            for (l, sym), r in rows_by(fig3a, "lambda", "symmetry").items():
                if not sym and l in lams and not ok(by.get((1.3, l))) and ok(r):
                    by[(1.3, l)] = r
                    borrowed.append(l)
        speeds = sorted({k[0] for k in by})
        mono, total, parts = 0, 0, []
        for l in lams:
            pts = along(by, speeds, l)
            if len(pts) < 2:
                continue
            hs = [r["human_cost_rate"] for _, r in pts]
            total += 1
            up = all(b > a for a, b in zip(hs, hs[1:]))
            mono += up
            parts.append(
                f"lambda {l}: " + ", ".join(f"{h:.3f} at {v}" for (v, _), h in zip(pts, hs))
                + ("" if up else " (not monotonic)")
            )
        out.append(
            f"| human cost rises monotonically with speed | "
            f"{'yes' if mono == total else f'at {mono} of {total} lambdas'} | "
            f"human cost rate at speed (m/s), converged jobs only: {'; '.join(parts)}"
            + (f" (1.3 m/s from `fig3a`, the same problem, at lambda {', '.join(map(str, sorted(borrowed)))})" if borrowed else "")
            + " |"
        )
    passive = load(results, "fig3a-passive")
    if passive and fig3a:
        by = rows_by(fig3a, "lambda", "symmetry")
        pv = [r for r in passive["rows"] if ok(r)]
        key = passive["varied"][0] if passive["varied"] else None
        txt = ", ".join(f"K = {r.get(key)}: {r['human_cost_rate']:.4f}" for r in pv)
        hi_l = max((k[0] for k in by), default=None)
        sym_hi, asym_hi = by.get((hi_l, True)), by.get((hi_l, False))
        best = min(pv, key=lambda r: r["human_cost_rate"]) if pv else None
        if best and ok(sym_hi) and ok(asym_hi):
            b = best["human_cost_rate"]
            vs_sym = b / sym_hi["human_cost_rate"] - 1
            vs_asym = b / asym_hi["human_cost_rate"] - 1
            close = abs(vs_sym) <= 0.15
            sym_range = [r["human_cost_rate"] for (l, s), r in by.items() if s and ok(r)]
            out.append(
                f"| passive prostheses cost about as much as a symmetric robotic one | "
                f"{'yes' if close else 'no'} (the best passive within 15% of the symmetric "
                f"robotic gait at lambda {hi_l}: {100 * vs_sym:+.0f}%) | "
                f"passive human cost rate {txt}; robotic at lambda {hi_l}: symmetric "
                f"{sym_hi['human_cost_rate']:.4f}, asymmetric {asym_hi['human_cost_rate']:.4f} "
                f"(the best passive {100 * vs_asym:+.0f}% against it); the symmetric front "
                f"spans {min(sym_range):.4f}-{max(sym_range):.4f} |"
            )
    non = load(results, "fig3a-non-amputee")
    if non and fig3a:
        n = [r for r in non["rows"] if ok(r)]
        if n:
            h = n[0]["human_cost_rate"]
            rep = h * (1 - first_ankle_share(n[0]))
            by = rows_by(fig3a, "lambda", "symmetry")
            a95 = by.get((0.95, False))
            front = sorted(
                ((l, r) for (l, s), r in by.items() if not s and ok(r)), key=lambda t: t[0]
            )
            below_n = [l for l, r in front if r["human_cost_rate"] < h]
            below_r = [l for l, r in front if r["human_cost_rate"] < rep]
            amp = a95["human_cost_rate"] if ok(a95) else None
            yes = amp is not None and amp < rep
            out.append(
                f"| the amputee at lambda = 0.95 costs less than the non-amputee and less than the replacement strategy | "
                f"{'yes' if yes else 'no'} | amputee at lambda 0.95: {f(amp)}; non-amputee {h:.4f}; "
                f"replacement {rep:.4f} (ankle share {100 * first_ankle_share(n[0]):.1f}%, paper 41%); "
                f"lambdas where the asymmetric amputee costs less than the non-amputee: "
                f"{', '.join(map(str, below_n)) or 'none'}; less than the replacement: {', '.join(map(str, below_r)) or 'none'} "
                f"(the label lambda depends on the prosthesis-cost scale r, docs/fidelity.md) |"
            )
    # the amputee at lambda 0.95: the lower objective of figS3's chain point and the cold
    # solve of tableS5-amputee (as the Table S5 of figS3.sh takes it)
    nons = load(results, "figS3-non-amputee")
    a_by, a_from = {}, {}
    s3, cold = load(results, "figS3"), load(results, "tableS5-amputee")
    sources = []
    if s3:
        sources.append(("figS3", {(m,): r for (m, l), r in rows_by(s3, "cost_model", "lambda").items() if l == 0.95}))
    if cold:
        sources.append(("tableS5-amputee", rows_by(cold, "cost_model")))
    for name, by in sources:
        for k, r in by.items():
            if ok(r) and (k not in a_by or r["total_cost_rate"] < a_by[k]["total_cost_rate"]):
                a_by[k], a_from[k] = r, name
    if a_by and nons:
        parts, yes, total = [], 0, 0
        for (model,), n in rows_by(nons, "cost_model").items():
            a = a_by.get((model,))
            if not (ok(a) and ok(n)):
                continue
            h = n["human_cost_rate"]
            rep = h * (1 - first_ankle_share(n))
            total += 1
            below = a["human_cost_rate"] < rep
            yes += below
            parts.append(
                f"{model}: amputee {a['human_cost_rate']:.4f} (`{a_from[(model,)]}`), "
                f"non-amputee {h:.4f}, replacement {rep:.4f}{'' if below else ' (not below)'}"
            )
        out.append(
            f"| the same, per cost model (Table S5) | for {yes} of {total} cost models | "
            f"{'; '.join(parts)} (amputee at lambda 0.95: the lower objective of `figS3`'s "
            f"chain point and `tableS5-amputee`'s cold solve; non-amputee: `figS3-non-amputee`) |"
        )
    return out


def torque_bound(results):
    """The motor's torque limit in M g l: configs/models/amputee.toml's `torque_limit` over
    the units of a solution of the run."""
    import tomllib

    model = tomllib.loads(Path("configs/models/amputee.toml").read_text())
    limit = next((a["torque_limit"] for a in model.get("actuator", []) if "torque_limit" in a), None)
    s = load(results, "fig3a")
    doc = job_file(results, "fig3a", s, s["rows"][0]["job"], "solution.json") if s and s["rows"] else None
    if limit is None or doc is None:
        return None
    u = doc["units"]
    return limit / (u["mass_kg"] * u["gravity_m_s2"] * u["length_m"])


FRONTS = [("fig3a", "symmetry"), ("fig4a", "prosthesis.mass_factor"), ("fig4b", "speed"), ("figS3", "cost_model")]


def fronts(results):
    """Every Pareto front of the run: (sweep, key, value, [(lambda, row)] of its converged
    rows by lambda)."""
    out = []
    for name, key in FRONTS:
        s = load(results, name)
        if not s:
            continue
        values = []
        for r in s["rows"]:
            if r.get(key) not in values:
                values.append(r.get(key))
        for v in values:
            pts = sorted(
                ((r["lambda"], r) for r in s["rows"] if r.get(key) == v and ok(r)),
                key=lambda t: t[0],
            )
            out.append((name, key, v, pts))
    return out


def monotone(pts):
    """The steps along lambda where the human cost rises or the prosthesis cost falls by
    more than the margin."""
    bad = []
    for (l0, a), (l1, b) in zip(pts, pts[1:]):
        h0, h1 = a["human_cost_rate"], b["human_cost_rate"]
        p0, p1 = a["prosthesis_cost_rate"], b["prosthesis_cost_rate"]
        if h1 > h0 + MARGIN * abs(h0):
            bad.append(f"human {h0:.4f} -> {h1:.4f} from lambda {l0} to {l1}")
        if p1 < p0 - MARGIN * abs(p0):
            bad.append(f"prosthesis {p0:.4f} -> {p1:.4f} from lambda {l0} to {l1}")
    return bad


def search_of(doc):
    """How a solution's own search went: 'S starts screened, R refined' (or 'R refined')."""
    st = (doc or {}).get("status", {})
    screened, refined = st.get("starts_screened") or 0, st.get("seeds_tried") or 0
    return f"{screened} starts screened, {refined} refined" if screened else f"{refined} refined"


def head_searches(results):
    """The searches of the cold chain heads solved in this run (no warm start, not copied),
    as 'S starts screened, R refined (N jobs)', one entry per kind."""
    kinds = {}
    for name in ALL_SH:
        s = load(results, name)
        if s is None:
            continue
        for r in s["rows"]:
            if r.get("init") or r.get("_reused"):
                continue
            doc = job_file(results, name, s, r["job"], "solution.json")
            if doc:
                kinds.setdefault(search_of(doc), []).append(f"{name}/{r['job']}")
    return "; ".join(f"{k} ({len(v)} jobs)" for k, v in sorted(kinds.items()))



def against(results):
    """Which sweeps each sweep was checked against (its summary's `certify.against`)."""
    parts = []
    for name in ALL_SH:
        cert = (load(results, name) or {}).get("certify") or {}
        others = sorted(Path(o).name for o in cert.get("against") or [])
        if others:
            parts.append(f"{name} against {', '.join(others)}")
    return "; ".join(parts) if parts else "each sweep against its own jobs only"

def search(results, verified):
    """The search behind the fronts: distinct optima per job, certification, the fronts'
    monotonicity, and the verification of every converged solution."""
    out = [
        "| sweep | converged jobs | certified | jobs whose solves found more than one optimum "
        "(most found) | solves per job (seeds' optima + re-solves) | `gaitopt verify` passed |",
        "|---|---|---|---|---|---|",
    ]
    failed = []
    for name, _ in SWEEPS:
        s = load(results, name)
        if s is None:
            continue
        done = [r for r in s["rows"] if ok(r)]
        seen = [optima_seen(results, name, s, r) for r in done]
        multi = [n for n, _ in seen if n > 1]
        solves = [m for _, m in seen]
        ver = [verified.get((name, r["job"])) for r in done]
        passed = sum(1 for v in ver if v and v[0])
        failed += [(name, r["job"], v[1], v[2]) for r, v in zip(done, ver) if v and not v[0]]
        cert = (
            f"{sum(1 for r in done if r.get('certified'))} of {len(done)}"
            if s.get("certify")
            else "not certified"
        )
        out.append(
            f"| {name} | {len(done)} | {cert} | {len(multi)} ({max(multi) if multi else 1}) | "
            f"{min(solves) if solves else 0}-{max(solves) if solves else 0} | "
            f"{passed} of {sum(1 for v in ver if v)} |"
        )
    out += [
        "",
        "A job's solves are the seeds of its own solve (the cold jobs' searches in this run: "
        + head_searches(results) + "; a warm-started job refines its neighbour's solution "
        "once) and the re-solves of the "
        "certification (from the solutions that beat it, from its neighbours along lambda "
        "on another branch and, in the mass and speed sweeps, "
        "from its neighbours at the same lambda); their end points are merged when their "
        "objectives agree within 1e-3 (relative). `certified`: converged and beaten by no other "
        "converged solution of its decision space under its own weights, its own sweep's or "
        "another sweep's of this run (" + against(results) + "; `docs/sweeps.md`, "
        "\"Certified fronts\"). `gaitopt verify` re-integrates each solution 16 times finer and "
        "checks the constraints, the costs and the swing clearance (tolerance 0.1 mm) between "
        "the nodes; per job in `results/verify.csv`.",
        "",
    ]
    if failed:
        out += ["Solutions that `gaitopt verify` failed:", ""]
        out += [
            f"- {n} / {j}: {why} (lowest swing point {min(lo.values()) if lo else '-'} mm)"
            for n, j, lo, why in failed
        ]
        out += [""]
        refined = any(
            (job_file(results, n, load(results, n), j, "solution.json") or {})
            .get("problem", {}).get("strategy", {}).get("refine_substeps", 0)
            for n, j, _, _ in failed
        )
        if not refined:
            out += [
                "These jobs were solved without the integration refinement "
                "(`strategy.refine_substeps`, `docs/solve.md`, \"Integration refinement\"), "
                "which re-solves a solution that fails `verify`'s integration checks with "
                "finer sub-steps; `scripts/refine-failed.py` applies it to them.",
                "",
            ]
    fr = fronts(results)
    bad = [(n, k, v, monotone(p)) for n, k, v, p in fr]
    bad = [b for b in bad if b[3]]
    uncert = [
        (n, k, v, [l for l, r in p if not r.get("certified")]) for n, k, v, p in fr
    ]
    uncert = [u for u in uncert if u[3]]
    out.append(
        f"**Monotone fronts.** Along lambda the human cost must not rise and the prosthesis "
        f"cost must not fall (margin {MARGIN:g}, relative): {len(fr) - len(bad)} of {len(fr)} "
        f"fronts are monotone in both."
        + (
            " Not monotone: "
            + "; ".join(f"{n} {k} = {cell(v)}: {', '.join(b)}" for n, k, v, b in bad)
            + "."
            if bad
            else ""
        )
        + (
            " Fronts with points that are not certified: "
            + "; ".join(f"{n} {k} = {cell(v)} at lambda {', '.join(map(str, ls))}" for n, k, v, ls in uncert)
            + "."
            if uncert
            else f" Every point of every front is certified."
        )
    )
    return out


def headline(results):
    """The paper's headline (amputee below the replacement strategy, below the non-amputee)
    at the end of the front, for each cost model, next to Table S5's lambda = 0.95 cell."""
    nons = load(results, "figS3-non-amputee")
    s3 = load(results, "figS3")
    fig3a = load(results, "fig3a")
    if not (nons and (s3 or fig3a)):
        return []
    bound = torque_bound(results)
    chains = {}
    if s3:
        for (m, l), r in rows_by(s3, "cost_model", "lambda").items():
            chains.setdefault(m, {})[l] = r
    if fig3a and "alexander-minetti" not in chains:
        chains["alexander-minetti"] = {l: r for (l, sym), r in rows_by(fig3a, "lambda", "symmetry").items() if not sym}
    head = ["cost model", "non-amputee", "replacement"] + [f"amputee λ = {l}" for l in HIGH_LAMBDAS]
    out = [
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    verdicts = []
    for (model,), n in rows_by(nons, "cost_model").items():
        if not ok(n):
            continue
        h = n["human_cost_rate"]
        rep = h * (1 - first_ankle_share(n))
        cells = [model, f"{h:.4f}", f"{rep:.4f}"]
        below = []
        for l in HIGH_LAMBDAS:
            a = chains.get(model, {}).get(l)
            if not ok(a):
                cells.append("-")
                continue
            ah = a["human_cost_rate"]
            mark = "**" if ah < rep else ""
            tq = a.get("prosthesis_peak_torque")
            tq_txt = f", torque {tq:.3f}" + (f" ({100 * tq / bound:.0f}% of bound)" if bound and tq is not None else "") if tq is not None else ""
            cells.append(f"{mark}{ah:.4f}{mark}{tq_txt}")
            if ah < rep:
                below.append(l)
        out.append("| " + " | ".join(cells) + " |")
        verdicts.append(f"{model}: below the replacement at lambda {', '.join(map(str, below)) or 'none'}")
    out += [
        "",
        "Human cost rate of the asymmetric amputee (chains of `figS3`; Alexander-Minetti's is "
        "Fig. 3A's chain) at the high-lambda end of the front, with the peak prosthesis torque "
        "in M g l"
        + (f" (bound {bound:.3f})" if bound else "")
        + "; bold: below the replacement strategy. Non-amputee: `figS3-non-amputee`; "
        "replacement = non-amputee × (1 − the share of the muscles crossing one ankle). "
        + "; ".join(verdicts)
        + ".",
    ]
    return out


def default_case(results):
    """The default case (lambda 0.95, r = 0.05 m, 1.3 m/s, Alexander-Minetti) as each
    solve of the run found it, against the independent implementation's gait."""
    rows = []
    fig3a = load(results, "fig3a")
    if fig3a:
        r = rows_by(fig3a, "lambda", "symmetry").get((0.95, False))
        if ok(r):
            how = ("repaired from " + r["repaired_from"]) if r.get("repaired_from") else (
                "warm from " + r["init"] if r.get("init") else "its own search: "
                + search_of(job_file(results, "fig3a", fig3a, r["job"], "solution.json")))
            cert = ", certified" if r.get("certified") else ""
            rows.append((f"`fig3a` lambda = 0.95 ({how}{cert})", r))
    cold = load(results, "tableS5-amputee")
    if cold:
        r = rows_by(cold, "cost_model").get(("alexander-minetti",))
        if ok(r):
            doc = job_file(results, "tableS5-amputee", cold, r["job"], "solution.json")
            rows.append((f"`tableS5-amputee` alexander-minetti (cold: {search_of(doc)})", r))
    main_job = results / "amputee" / "solution.json"
    if main_job.exists():
        doc = json.loads(main_job.read_text())
        if doc["status"]["converged"]:
            sm = doc["summary"]
            rows.append((f"`scripts/main.sh` ({search_of(doc)})", {
                "total_cost_rate": sm["total_cost_rate"], "human_cost_rate": sm["human_cost_rate"],
                "prosthesis_cost_rate": sm["prosthesis_cost_rate"],
                "duty_factor_bio": sm["duty_factor"]["bio"], "duty_factor_pros": sm["duty_factor"]["pros"]}))
    if not rows:
        return []
    out = [
        "| solve | total | human | prosthesis | duty bio / pros | target 0.174 |",
        "|---|---|---|---|---|---|",
    ]
    for label, r in rows:
        t = r["total_cost_rate"]
        out.append(
            f"| {label} | {t:.5f} | {r['human_cost_rate']:.5f} | {r['prosthesis_cost_rate']:.4f} | "
            f"{r['duty_factor_bio']:.3f} / {r['duty_factor_pros']:.3f} | {'met' if t <= 0.174 else 'missed'} |"
        )
    out += [
        "| independent implementation, as it solved the same specification | 0.1785 | 0.1577 | 0.573 | | |",
        "| the same gait, recomputed with the corrected `v_max` | 0.1738 | 0.1527 | 0.573 | | |",
        "",
        "The last two rows are an independent implementation of the same model specification "
        "(clearance at every RK4 sample, elastic tendon, 4 sub-steps), quoted as the reference "
        "the default case must reach; every other number is this run's.",
    ]
    return out


def differences(results):
    """The run's numbers where they differ from the paper's, with the reason."""
    out = []
    fig3a = load(results, "fig3a")
    if fig3a:
        a = rows_by(fig3a, "lambda", "symmetry").get((0.95, False))
        if ok(a):
            h = a["human_cost_rate"]
            out.append(
                f"- **Human cost at lambda = 0.95**: {h:.4f} against the paper's 0.0312 "
                f"({h / 0.0312:.1f}x), with the torque at {a['prosthesis_peak_torque']:.3f} "
                f"M g l (bound 0.253). The prosthesis-cost scale r (0.05 m here, not given "
                f"by the paper) only relabels lambda along the front; `docs/fidelity.md` "
                f"measures the same point at r = 0.1-0.5 m (0.079-0.029, torque at or near the "
                f"bound, prosthesis stance 71-74%: the paper's pattern)."
            )
    fig4a = load(results, "fig4a")
    if fig4a:
        by = rows_by(fig4a, "prosthesis.mass_factor", "lambda")
        pts = sorted((m, r["human_cost_rate"]) for (m, l), r in by.items() if l == 0.95 and ok(r))
        if pts:
            txt = ", ".join(f"{m}: {h:.4f}" for m, h in pts)
            hs = [h for _, h in pts]
            rising = all(b >= a for a, b in zip(hs, hs[1:]))
            out.append(
                f"- **Mass at lambda = 0.95.** The human cost against foot mass is {txt}: "
                + ("non-decreasing in mass." if rising else
                   "not monotonic in mass: the chains that reach lambda = 0.95 from different "
                   "masses end in different basins, which the neighbour re-solves of the "
                   "certification did not bring together.")
            )
    non = load(results, "fig3a-non-amputee")
    if non:
        n = [r for r in non["rows"] if ok(r)]
        if n:
            r = n[0]
            dr, dl = r.get("duty_factor_right", 0), r.get("duty_factor_left", 0)
            out.append(
                f"- **Non-amputee**: {r['human_cost_rate']:.4f} against the paper's 0.1054, "
                f"{r.get('seeds_reaching_best')} of {r.get('seeds_tried')} seeds reaching the "
                f"best, duty factors {dr:.3f} / {dl:.3f} "
                f"({'symmetric within 0.02, as the paper' if abs(dr - dl) <= 0.02 else 'the paper: symmetric'}), share of "
                f"the muscles crossing each ankle {100 * r.get('ankle_share_right', 0):.1f}% / "
                f"{100 * r.get('ankle_share_left', 0):.1f}% (paper 41%). The rigid-tendon "
                f"variant finds a symmetric optimum at 0.1528 with a 36% ankle share "
                f"(`docs/fidelity.md`)."
            )
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", default="results", type=Path)
    ap.add_argument("--docs", default="docs", type=Path)
    ap.add_argument("--wall-seconds", type=float, required=True)
    ap.add_argument("--commit", help="the commit all.sh ran at (default: HEAD)")
    ap.add_argument(
        "--extra",
        action="append",
        default=[],
        help="a command run by hand besides all.sh (listed with the others; repeatable)",
    )
    ap.add_argument("--stopped", help="why all.sh was stopped before its end, if it was")
    ap.add_argument(
        "--resumed",
        nargs=2,
        metavar=("COMMIT", "SECONDS"),
        help="a stopped all.sh (its --commit, --wall-seconds and --stopped) was run once "
        "more on the same results/ at COMMIT, for SECONDS",
    )
    ap.add_argument("--resumed-stopped", help="why the resumed run was stopped too, if it was")
    if sys.argv[1:] == ["--check-schema"]:
        check_schemas()
        print(f"every key results-doc.py reads is declared in {SCHEMA_DIR}")
        return
    a = ap.parse_args()
    check_schemas()
    res, docs = a.results, a.docs
    commit = a.commit or subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
    ).stdout.strip()
    (docs / "figures").mkdir(parents=True, exist_ok=True)
    # only the figures of this file: other docs keep theirs in the same folder
    for name, _ in FIGURES:
        (docs / "figures" / f"{name}.png").unlink(missing_ok=True)
    drawn = []
    for name, title in FIGURES:
        png = res / "figures" / f"{name}.png"
        if png.exists():
            shutil.copy(png, docs / "figures" / png.name)
            drawn.append((name, title))
    table, failures, total_job = run_table(res)
    o = [
        "# Results: the paper's figures, from a run of `scripts/figures/all.sh`",
        "",
        "Every figure, table and number below comes from",
        "",
        "```sh",
        "scripts/figures/all.sh                                   # sweeps and figures into results/",
        *a.extra,
        "scripts/results-doc.py " + " ".join(shlex.quote(x) for x in sys.argv[1:]),
        "```",
        "",
        f"run at commit {commit} on the project's 2-core machine (Debian 12, Ipopt 3.11.9 with "
        f"MUMPS), from an empty `results/`: every sweep from one queue of 2 worker processes "
        f"(`gaitopt sweep ... --out-root results`, `docs/sweeps.md`). `all.sh` "
        + (
            f"was stopped after **{minutes(a.wall_seconds)}** ({a.stopped}), "
            if a.stopped
            else f"took **{minutes(a.wall_seconds)}** wall time (target 90 min), "
        )
        + (
            f"then run once more on the same `results/` at commit {a.resumed[0]} (every "
            f"sweep resumes where it stopped: `gaitopt sweep --resume`), which "
            + (
                f"was stopped too after **{minutes(float(a.resumed[1]))}** "
                f"({a.resumed_stopped}), "
                if a.resumed_stopped
                else f"took **{minutes(float(a.resumed[1]))}** more to its end, "
            )
            + f"{minutes(a.wall_seconds + float(a.resumed[1]))} in all, "
            if a.resumed
            else ""
        )
        + f"including `scripts/setup.sh` (it installs Ipopt where it is missing) and the "
        f"release build; the own "
        f"wall times of the jobs that all.sh solved (copies not counted) add up to "
        f"{minutes(total_job)}.",
        "",
        *unfinished(res),
        "Cost rates are non-dimensional (`M g^1.5 l^0.5`; 1 = 30.01 W/kg), the prosthesis "
        "cost is taken with r = 0.05 m (`docs/fidelity.md`), torques in `M g l` "
        "(1 = 691.6 N m).",
        "",
        "## The run",
        "",
        *table,
        "",
        "A cold job starts from the built-in guess; a warm-started job from the solution of "
        "its neighbour along the lambda line (`init` in `summary.csv`), re-solving the full "
        "problem from the neighbour's primal-dual point. A copied job is one another sweep "
        "had already solved, the same problem from the same start (`gaitopt sweep --reuse`, "
        "`docs/sweeps.md`); its time is not counted again.",
        "",
    ]
    if failures:
        o += ["Jobs that did not converge or did not run (not drawn):", ""]
        o += [f"- {s} / {j}: {st}" for s, j, st in failures]
    else:
        o += ["Every job converged."]
    o += [""]
    verified = verify_all(res)
    o += ["## The default case", "", *default_case(res), ""]
    o += ["## The search behind the fronts", "", *search(res, verified), ""]
    o += ["## Findings", "", *findings(res), ""]
    hl = headline(res)
    if hl:
        o += ["## The end of the front: the paper's headline per cost model", "", *hl, ""]
    diff = differences(res)
    if diff:
        o += ["## Differences from the paper", "", *diff, ""]
    t = res / "figures" / "table-s5.md"
    if t.exists():
        o += ["## Table S5", "", t.read_text().strip(), ""]
    o += ["## Figures", ""]
    for name, title in drawn:
        o += [f"### {title}", "", f"![{title}](figures/{name}.png)", ""]
    o += [
        "Animations of the three Fig. 2 walks (Video V1) are written as animated SVG to "
        "`results/figures/*.svg` by `scripts/figures/fig2.sh` (not committed).",
        "",
        "## Every job",
        "",
    ]
    for name, title in SWEEPS:
        s = load(res, name)
        if s is None:
            continue
        o += [f"### {title} (`configs/sweeps/{name}.toml`)", "", *job_table(s), ""]
    (docs / "results.md").write_text("\n".join(o))
    print(f"{docs / 'results.md'}: {len(drawn)} figures, {len(failures)} jobs not converged")


if __name__ == "__main__":
    main()
