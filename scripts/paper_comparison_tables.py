#!/usr/bin/env python3
"""Markdown tables of the paper-range sweep, every analysis variant side by
side, from the sweep tables written by scripts/paper-comparison.sh
(`hopper analyze` of the committed per-run tables). Standard library only.

    python3 scripts/paper_comparison_tables.py docs/results/paper-range > comparison-tables.md
"""
import csv
import json
import math
import os
import sys

VARIANTS = [
    ("column", "dense column y ∈ [10, 48], Eq. (space)"),
    ("from-top", "paper's y = 35..70 from the top (6.5–41.5 above the base), Eq. (space)"),
    ("column-geometric", "dense column, geometric-mean normalisation"),
]
PAPER = {"A0": 2.2, "lambda_vy": -1.3, "lambda_syy": -1.4, "tau_sxy": -1.6, "beta": 0.55}


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def pm(v, e, digits=3):
    if not math.isfinite(v):
        return "n/a"
    if not math.isfinite(e):
        return f"{v:.{digits}g}"
    return f"{v:.{digits}g} ± {e:.2g}"


def variant_tables(res, key, title):
    d = os.path.join(res, "sweep", key)
    if not os.path.isdir(d):
        return f"\n(no sweep tables for {key})\n"
    out = [f"\n## {title} (`sweep/{key}`)\n"]
    ens = rows(os.path.join(d, "ensembles.csv"))
    scales = rows(os.path.join(d, "ensemble_scales.csv"))
    summ = json.load(open(os.path.join(d, "summary.json")))
    by = {}
    for r in scales:
        by[(r["opening_d"], r["quantity"])] = r
    out.append("| A | runs | v_flow | λ(v_y) β=0.55 | λ(v_y) free | β(v_y) | λ₀.₄(v_y) | λ(σ_yy) β=0.55 | "
               "λ(σ_yy) free | β(σ_yy) | λ₀.₄(σ_yy) | τ₀.₁(σ_xy) | τ₀.₁(v_y) | −∂xσxy | −∂yσyy | ρg |")
    out.append("|" + "---|" * 16)
    for e in ens:
        a = e["opening_d"]
        vy, syy, sxy = by[(a, "vy")], by[(a, "syy")], by[(a, "sxy")]
        cells = [
            a, e["members"] + (f" (+{e['clogged_runs']} clogged)" if e["clogged_runs"] != "0" else ""),
            pm(num(e["v_flow_d_per_time"]), num(e["v_flow_err_d_per_time"])),
            pm(num(vy["lambda_d"]), num(vy["lambda_err_d"])),
            pm(num(vy["lambda_free_d"]), num(vy["lambda_free_err_d"])),
            pm(num(vy["beta_free"]), num(vy["beta_free_err"]), 2),
            pm(num(vy["lambda_04_d"]), num(vy["lambda_04_err_d"])),
            pm(num(syy["lambda_d"]), num(syy["lambda_err_d"])),
            pm(num(syy["lambda_free_d"]), num(syy["lambda_free_err_d"])),
            pm(num(syy["beta_free"]), num(syy["beta_free_err"]), 2),
            pm(num(syy["lambda_04_d"]), num(syy["lambda_04_err_d"])),
            pm(num(sxy["tau_01_time"]), num(sxy["tau_01_err_time"])),
            pm(num(by[(a, "vy")]["tau_01_time"]), num(by[(a, "vy")]["tau_01_err_time"])),
            pm(-num(e["dx_sxy_mg_per_d2"]), num(e["dx_sxy_err_mg_per_d2"])),
            pm(-num(e["dy_syy_mg_per_d2"]), num(e["dy_syy_err_mg_per_d2"])),
            pm(num(e["weight_density_mg_per_d2"]), num(e["weight_density_err_mg_per_d2"])),
        ]
        out.append("| " + " | ".join(cells) + " |")
    sw = summ["sweep"]

    def val(j):
        return pm(j["value"] if j["value"] is not None else math.nan,
                  j["error"] if j["error"] is not None else math.nan) + (f" ({j['note']})" if j.get("note") else "")

    c1 = sw["v_flow_linear"]["params"].get("c1", {"value": None, "error": None})
    out.append("")
    out.append(f"- A₀ (all openings) = {val(sw['A0'])} (paper {PAPER['A0']}); slope dv_flow/dA = {val(c1)}")
    out.append(f"- paper window (the five slowest flows from 0.60 up): openings "
               f"{', '.join(f'{x:g}' for x in sw['window_openings'])}; A₀ there = {val(sw['A0_window'])}")
    out.append(f"- shear/pressure gradient crossover: A = {val(sw['crossover_A'])}")
    out.append("")
    out.append("Exponents p of q ∝ (A − A₀)^p (paper: λ(v_y) −1.3, λ(σ_yy) −1.4, τ(σ_xy) −1.6):")
    out.append("")
    out.append("| quantity | length | A₀ fitted, all | A₀ = 2.2, all | A₀ fitted, window | A₀ = 2.2, window |")
    out.append("|---|---|---|---|---|---|")
    pl = rows(os.path.join(d, "power_laws.csv"))
    table = {}
    for r in pl:
        table.setdefault((r["quantity"], r["method"]), {})[(r["a0_mode"], r["window"])] = r
    for (q, m), cols in table.items():
        cells = [q, m]
        for mode in [("fitted", "all"), ("fixed", "all"), ("fitted", "paper"), ("fixed", "paper")]:
            r = cols.get(mode)
            if r is None or r["converged"] != "1":
                cells.append("n/a")
            else:
                cells.append(pm(num(r["exponent"]), num(r["exponent_err"]), 2) + f" [{r['points']}]")
        out.append("| " + " | ".join(cells) + " |")
    out.append("")
    out.append("([n] = openings in the fit.)")
    if summ.get("warnings"):
        out.append("")
        out.append("Warnings of the analysis:")
        for w in summ["warnings"]:
            out.append(f"- {w}")
    return "\n".join(out) + "\n"


def runs_table(res):
    out = ["\n## Runs\n", "| run | v_flow (column) | clogged | run commit | analysis commit |", "|---|---|---|---|---|"]
    for name in sorted(os.listdir(res)):
        p = os.path.join(res, name, "column", "runs.csv")
        if not name.startswith("A") or not os.path.isfile(p):
            continue
        r = rows(p)[0]
        rc = open(os.path.join(res, name, "RUN_COMMIT")).read().strip()[:10]
        ac = open(os.path.join(res, name, "ANALYSIS_COMMIT")).read().strip()[:10]
        clog = r["clogged_at_time"]
        out.append(f"| {name} | {pm(num(r['v_flow_d_per_time']), num(r['v_flow_err_d_per_time']))} | "
                   f"{'no' if clog == 'nan' else 'at t = ' + clog} | {rc} | {ac} |")
    return "\n".join(out) + "\n"


def mean_err(values):
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return math.nan, math.nan
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, math.nan
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))


def interp(xs, ys, x):
    for i in range(1, len(xs)):
        if xs[i] >= x:
            f = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + f * (ys[i] - ys[i - 1])
    return math.nan


def run_checks(tdir, n_disks):
    """Numbers of one run's tables behind the paper's qualitative statements."""
    run = rows(os.path.join(tdir, "runs.csv"))[0]
    tau = num(run["tau_time"])
    summ = json.load(open(os.path.join(tdir, "summary.json")))["runs"][0]
    ix, iy = summ["region"]["ix"], summ["region"]["iy"]
    fields = rows(os.path.join(tdir, "fields.csv"))
    total_coll = sum(num(r["ncoll_per_window"]) for r in fields)
    inreg = [r for r in fields if ix[0] <= int(r["ix"]) <= ix[1] and iy[0] <= int(r["iy"]) <= iy[1]]
    sxy = sum(num(r["sxy_mg_per_d"]) for r in inreg) / len(inreg)
    asym = sum(abs(num(r["sxy_mg_per_d"]) - num(r["syx_mg_per_d"])) for r in inreg) / len(inreg)
    scale = sum(abs(num(r["sxy_mg_per_d"])) for r in inreg) / len(inreg)
    vx = sum(abs(num(r["vx_d_per_time"])) for r in inreg) / len(inreg)
    top = max(int(r["iy"]) for r in fields)
    syy_top = [num(r["syy_mg_per_d"]) for r in fields if int(r["iy"]) >= top - 2]
    syy_reg = [num(r["syy_mg_per_d"]) for r in inreg]
    out = {
        "v_flow": num(run["v_flow_d_per_time"]),
        "collision_time": n_disks * tau / (2 * total_coll) if total_coll > 0 else math.nan,
        "phi": num(rows(os.path.join(tdir, "momentum_balance.csv"))[0]["phi"]),
        "sxy_asym": asym / scale if scale > 0 else math.nan,
        "sxy_mean": sxy,
        "vx_abs": vx,
        "syy_top_over_region": (sum(syy_top) / len(syy_top)) / (sum(syy_reg) / len(syy_reg)),
    }
    sc = rows(os.path.join(tdir, "spatial_correlation.csv"))
    curves = {}
    for r in sc:
        curves.setdefault((r["quantity"], r["axis"]), ([], []))
        curves[(r["quantity"], r["axis"])][0].append(num(r["separation_d"]))
        curves[(r["quantity"], r["axis"])][1].append(num(r["C"]))
    for q, a in [("vx", "y"), ("sxy", "y"), ("sxy", "x"), ("vy", "y"), ("syy", "y"), ("vx", "x")]:
        out[f"C2_{q}_{a}"] = curves[(q, a)][1][1] if len(curves[(q, a)][1]) > 1 else math.nan
    lengths = rows(os.path.join(tdir, "lengths.csv"))
    ys = next((num(r["lambda_d"]) for r in lengths if r["quantity"] == "vy" and r["axis"] == "y"
               and r["method"] == "crossing_1/e"), math.nan)
    xs, cs = curves[("vy", "y")]
    out["C_vy_at_2ys"] = interp(xs, cs, 2 * ys) if math.isfinite(ys) else math.nan
    for r in rows(os.path.join(tdir, "timescales.csv")):
        out[f"tau_{r['quantity']}"] = num(r["tau_01_time"])
    for q in ("vy", "syy"):
        fit = summ["spatial"]["y"][q]["fixed_beta"]
        ok = fit.get("residual") is not None and fit.get("points")
        out[f"rms_{q}"] = math.sqrt(fit["residual"] / fit["points"]) if ok else math.nan
    return out


CHECKS = [
    ("collision_time", "mean time between collisions of a disk N τ / (2 Σ collisions per window)", 3),
    ("phi", "area fraction φ in the region", 3),
    ("vx_abs", "region mean of abs ⟨v_x⟩ per box (structureless v_x)", 2),
    ("sxy_asym", "region mean abs(σ_xy − σ_yx) / mean abs(σ_xy) (symmetric stress)", 2),
    ("syy_top_over_region", "σ_yy in the top three box rows / in the region (no pressure where disks fall)", 2),
    ("tau_vx", "τ₀.₁(v_x)", 3), ("tau_vy", "τ₀.₁(v_y)", 3), ("tau_sxx", "τ₀.₁(σ_xx)", 3),
    ("tau_syy", "τ₀.₁(σ_yy)", 3), ("tau_sxy", "τ₀.₁(σ_xy)", 3),
    ("C2_vx_y", "C at 2 d: v_x along y", 2), ("C2_vx_x", "C at 2 d: v_x along x", 2),
    ("C2_sxy_y", "C at 2 d: σ_xy along y", 2), ("C2_sxy_x", "C at 2 d: σ_xy along x", 2),
    ("C2_vy_y", "C at 2 d: v_y along y", 2), ("C2_syy_y", "C at 2 d: σ_yy along y", 2),
    ("C_vy_at_2ys", "v_y correlation at y = 2 y_s (rescaled curves collapse if equal)", 2),
    ("rms_vy", "rms residual of the β = 0.55 fit, v_y", 2), ("rms_syy", "rms residual of the β = 0.55 fit, σ_yy", 2),
]


def checks_table(res, key):
    by_a = {}
    for name in sorted(os.listdir(res)):
        t = os.path.join(res, name, key)
        if not name.startswith("A"):
            continue
        if not os.path.isfile(os.path.join(t, "summary.json")):
            continue
        scene = open(os.path.join(res, name, "scene.toml")).read()
        n = next((int(l.split("=")[1]) for l in scene.splitlines() if l.strip().startswith("n =")), 1000)
        c = run_checks(t, n)
        a = num(rows(os.path.join(t, "runs.csv"))[0]["opening_d"])
        by_a.setdefault(a, []).append(c)
    if not by_a:
        return ""
    openings = sorted(by_a)
    out = [f"\n## Checks of the qualitative statements ({key}; mean ± standard error over seeds)\n",
           "| quantity | " + " | ".join(f"A = {a:g}" for a in openings) + " |",
           "|---|" + "---|" * len(openings)]
    for k, label, digits in CHECKS:
        cells = [label]
        for a in openings:
            m, e = mean_err([c.get(k, math.nan) for c in by_a[a]])
            cells.append(pm(m, e, digits))
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main():
    res = sys.argv[1] if len(sys.argv) > 1 else "docs/results/paper-range"
    print("# Paper-range sweep: every number, every analysis variant\n")
    print("Generated by `scripts/paper-comparison.sh` from the per-run tables in this directory; "
          "do not edit by hand. Errors are one standard deviation (see docs/analysis.md).")
    print(runs_table(res))
    for key, title in VARIANTS:
        print(variant_tables(res, key, title))
    for key in ("column", "from-top"):
        print(checks_table(res, key))


if __name__ == "__main__":
    main()
