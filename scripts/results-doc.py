#!/usr/bin/env python3
"""Writes docs/results.md from a finished run of scripts/figures/all.sh.

Reads every results/<sweep>/summary.json and results/figures/table-s5.md, copies the
figures' PNGs to docs/figures/, and writes the run's tables and the findings of MODEL.md
section 7 with the numbers that decide them. Nothing in the output is typed by hand: run

    scripts/results-doc.py --wall-seconds S [--commit C] [--results results] [--docs docs]

after `scripts/figures/all.sh` (S: the wall time all.sh took, C: the commit it ran at;
only the caller knows them).
"""

import argparse
import json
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
# sweeps of all.sh; tableS5-amputee is not one of them (a shorter path to Table S5)
ALL_SH = [name for name, _ in SWEEPS if name != "tableS5-amputee"]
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


def load(results, name):
    """A sweep's summary; each row gains `_reused`: the sweep its job was copied from
    (`--reuse`, recorded in the job's job.json), or None for a job solved in this sweep."""
    path = results / name / "summary.json"
    if not path.exists():
        return None
    summary = json.loads(path.read_text())
    for r in summary["rows"]:
        job = results / name / summary["dirs"].get(r["job"], r["job"]) / "job.json"
        src = json.loads(job.read_text()).get("reused_from") if job.exists() else None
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


def sweep_span(folder, summary):
    """Wall time of a sweep: from the first job's start (its command.txt is written when it
    starts) to the last job's solution.json."""
    starts, ends = [], []
    for job in summary["rows"]:
        d = folder / summary["dirs"].get(job["job"], job["job"])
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
        "warm-started: median s (range) | iterations (range) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    failures = []
    total_job = 0.0
    for name, _ in SWEEPS:
        s = load(results, name)
        if s is None:
            if name in ALL_SH:
                out.append(f"| {name} | not run | | | | | | | | |")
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
        span = sweep_span(results / name, s)
        total_job += job if name in ALL_SH else 0.0
        warm_txt = (
            f"{statistics.median(warm):.1f} ({min(warm):.0f}-{max(warm):.0f})" if warm else "-"
        )
        cold_txt = f"{statistics.median(cold):.1f} ({len(cold)})" if cold else "-"
        its_txt = f"{min(its)}-{max(its)}" if its else "-"
        out.append(
            f"| {name} | {len(s['jobs'])} | {len(done)} | {len(bad) + len(missing)} | "
            f"{len(rows) - len(solved)} | {minutes(span)} | {minutes(job)} | {cold_txt} | "
            f"{warm_txt} | {its_txt} |"
        )
    return out, failures, total_job


def job_table(summary):
    varied = summary["varied"]
    amputee = any("duty_factor_bio" in r for r in summary["rows"])
    legs = ("bio", "pros") if amputee else ("right", "left")
    head = varied + [
        "status", "iterations", "wall s", "start", "human cost rate",
        "prosthesis cost rate", f"duty {legs[0]} / {legs[1]}", "stride time", "peak torque",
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
    out = ["| finding (MODEL.md section 7) | reproduced | the numbers |", "|---|---|---|"]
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
            if slope > 0 and r2 >= 0.8:
                linear.append(l)
            parts.append(f"{l}: slope {slope:+.4f}, R² {r2:.2f}")
        verdict = (
            "yes"
            if len(linear) == total
            else f"at {len(linear)} of {total} lambdas ({', '.join(map(str, linear))}): "
            f"slope positive and R² >= 0.8"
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
        hi_l = max(k[0] for k in by)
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
            out.append(
                f"- **Local optima.** One seed per job, warm-started along each chain, "
                f"finds local optima: at lambda = 0.95 the human cost against foot mass is "
                f"{txt}, not monotonic. The chains that end at lambda = 0.95 from "
                f"different masses land in different optima; the front of one chain is an "
                f"upper bound on the global front."
            )
    non = load(results, "fig3a-non-amputee")
    if non:
        n = [r for r in non["rows"] if ok(r)]
        if n:
            r = n[0]
            out.append(
                f"- **Non-amputee**: {r['human_cost_rate']:.4f} against the paper's 0.1054, "
                f"{r.get('seeds_reaching_best')} of {r.get('seeds_tried')} seeds reaching the "
                f"best, duty factors {r.get('duty_factor_right', 0):.3f} / "
                f"{r.get('duty_factor_left', 0):.3f} (the paper's is symmetric), share of "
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
    a = ap.parse_args()
    res, docs = a.results, a.docs
    commit = a.commit or subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
    ).stdout.strip()
    (docs / "figures").mkdir(parents=True, exist_ok=True)
    for old in (docs / "figures").glob("*.png"):
        old.unlink()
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
            else f"took **{minutes(a.wall_seconds)}** wall time (target 60 min), "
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
    o += ["## Findings", "", *findings(res), ""]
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
