#!/usr/bin/python3
"""Speed-against-error plots from the bench CSVs (Debian's python3 with python3-matplotlib).

  build/release/bench/grft_bench_convergence_2d > bench/results/convergence_2d.csv   (keep the CSV rows)
  build/release/bench/grft_bench_table_resolution > bench/results/table_resolution.csv
  build/release/bench/grft_bench_mesh_resolution_3d > bench/results/mesh_resolution_3d.csv
  build/release/bench/grft_bench_model_choice > bench/results/model_choice.csv
  scripts/dem-convergence data/dem/convergence.csv 45 12 [BED]      (long: ~30 min)
  /usr/bin/python3 bench/plot_reports.py

Writes into bench/results/: convergence_2d.png (relative error of F_z against segments per turn,
and time per evaluation), table_resolution.png (error against the table's angle step),
mesh_resolution_3d.png (3D: error against elements and time against error, per body and
model), model_choice.png (F_x, F_z per body and model), dem_knobs.png (change of sigma per DEM
knob against wall time); prints the summary tables of docs/performance.md (fitted convergence
orders, model spreads, DEM knob changes) as Markdown.
"""
import math
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")


def rows(name):
    with open(os.path.join(here, name)) as f:
        return [r for r in csv.DictReader(f) if r.get("N", "x") != "reference"]


conv = rows("convergence_2d.csv")
fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
for shape in sorted({r["shape"] for r in conv}):
    rs = [r for r in conv if r["shape"] == shape]
    n = [int(r["N"]) for r in rs]
    a.loglog(n, [max(float(r["rel_err_Fz"]), 1e-16) for r in rs], "o-", label=shape)
    b.loglog([float(r["rel_err_Fz"]) + 1e-16 for r in rs], [float(r["ns_per_eval"]) for r in rs], "o-", label=shape)
a.set_xlabel("segments per turn")
a.set_ylabel("relative error of F_z vs quadrature")
a.legend(fontsize=7)
b.set_xlabel("relative error of F_z")
b.set_ylabel("time per evaluation (ns)")
fig.suptitle("2D engine: speed against error (wedge table)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "convergence_2d.png"), dpi=120)

tab = rows("table_resolution.csv")
fig, ax = plt.subplots(figsize=(5, 3.6))
for shape in ("cylinder", "half-cylinder", "square"):
    # Exact results (0: the rod's faces sit on table rows) have no place on a log axis: left out.
    rs = [r for r in tab if r["shape"] == shape and int(r["step_deg"]) > 1 and float(r["rel_err_Fz"]) > 0]
    exact = sum(1 for r in tab if r["shape"] == shape and int(r["step_deg"]) > 1 and float(r["rel_err_Fz"]) == 0)
    ax.loglog([int(r["step_deg"]) for r in rs], [float(r["rel_err_Fz"]) for r in rs], "o-",
              label=f"{shape} F_z" + (f" (exact at {exact} other steps)" if exact else ""))
ax.set_xlabel("table angle step (deg)")
ax.set_ylabel("relative error vs the 1-degree table")
ax.legend(fontsize=7)
ax.set_title("Table resolution (Steffen interpolation, wedge model)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "table_resolution.png"), dpi=120)


def order(xs, ys):
    """Least-squares slope of log(ys) against log(xs)."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


# 2D mesh resolution: order in the segment count over the four finest resolutions whose error
# is above 1e-13 (polygonal sections are exact).
print("| 2D shape | depth (m) | rel. error of F_z at 4096 segments | order in N (4 finest) |")
print("|---|---|---|---|")
for shape in dict.fromkeys(r["shape"] for r in conv):
    rs = [r for r in conv if r["shape"] == shape]
    for depth in dict.fromkeys(r["depth_m"] for r in rs):
        rd = [r for r in rs if r["depth_m"] == depth]
        e = [float(r["rel_err_Fz"]) for r in rd]
        pts = [(int(r["N"]), x) for r, x in zip(rd, e) if x > 1e-13][-4:]
        o = f"{-order([p[0] for p in pts], [p[1] for p in pts]):.2f}" if len(pts) >= 3 else "exact"
        print(f"| {shape} | {depth} | {e[-1]:.1e} | {o} |")
print()

# 3D mesh resolution. Element size h ~ elements^(-1/2), so the order in h is -2 x the slope
# against elements, fitted over the four finest resolutions.
m3 = rows("mesh_resolution_3d.csv")
bodies = ["sphere-half", "sphere-deep", "stl-cylinder", "box"]
models = ["table", "li2013", "rft3d"]
fig, axes = plt.subplots(1, 2, figsize=(10, 4))
print("| body | model | elements (finest) | rel. error of F (finest) | order in h (4 finest) | ns per element (finest) |")
print("|---|---|---|---|---|---|")
for body in bodies:
    for model, mk in zip(models, "o^s"):
        rs = [r for r in m3 if r["body"] == body and r["model"] == model]
        n = [int(r["elements"]) for r in rs]
        e = [float(r["rel_err_F"]) for r in rs]
        t = [float(r["ns_per_eval"]) for r in rs]
        if body == "box":  # exact at any cell: rounding only
            print(f"| {body} | {model} | {n[-1]} | {e[-1]:.1e} (exact: flat faces) | - | {float(rs[-1]['ns_per_element']):.2f} |")
            continue
        p = -2 * order(n[-4:], [max(x, 1e-300) for x in e[-4:]])
        print(f"| {body} | {model} | {n[-1]} | {e[-1]:.1e} | {p:.2f} | {float(rs[-1]['ns_per_element']):.2f} |")
        axes[0].loglog(n, e, mk + "-", label=f"{body} {model}", ms=4)
        axes[1].loglog(e, t, mk + "-", ms=4)
axes[0].set_xlabel("elements")
axes[0].set_ylabel("relative error of |F| vs quadrature")
axes[0].legend(fontsize=6, ncol=2)
axes[1].set_xlabel("relative error of |F|")
axes[1].set_ylabel("time per evaluation (ns)")
fig.suptitle("3D evaluator: speed against error (box: exact at any cell, not drawn)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "mesh_resolution_3d.png"), dpi=120)

# Model choice: the spread between models per body, (max - min) / |median|.
mc = rows("model_choice.csv")
print()
print("| body | F_x by table-dem / table-wedge / li2013 / rft3d (N) | F_z (N) | spread F_x | spread F_z | ns per eval (same order) |")
print("|---|---|---|---|---|---|")
mbodies = list(dict.fromkeys(r["body"] for r in mc))
mnames = list(dict.fromkeys(r["model"] for r in mc))
fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
width = 0.8 / len(mnames)
for i, body in enumerate(mbodies):
    rs = [r for r in mc if r["body"] == body]
    fx = [float(r["Fx_N"]) for r in rs]
    fz = [float(r["Fz_N"]) for r in rs]

    def spread(v):
        med = sorted(v)[len(v) // 2]
        return (max(v) - min(v)) / abs(med) if med else float("inf")

    print(f"| {body} | {' / '.join(f'{x:.2f}' for x in fx)} | {' / '.join(f'{z:.2f}' for z in fz)} | "
          f"{spread(fx):.2f} | {spread(fz):.2f} | {' / '.join(r['ns_per_eval'] for r in rs)} |")
    for j, r in enumerate(rs):
        axes[0].bar(i + j * width, -float(r["Fx_N"]), width, color=f"C{j}", label=r["model"] if i == 0 else None)
        axes[1].bar(i + j * width, float(r["Fz_N"]), width, color=f"C{j}")
for a, lab in zip(axes, ("drag -F_x (N)", "lift F_z (N)")):
    a.set_xticks([i + 0.4 - width / 2 for i in range(len(mbodies))])
    a.set_xticklabels(mbodies, fontsize=7)
    a.set_ylabel(lab)
    a.axhline(0, color="k", lw=0.5)
axes[0].legend(fontsize=7)
fig.suptitle("Model choice on the same bodies and motion (3D evaluator, +x at 0.1 m/s)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "model_choice.png"), dpi=120)

# DEM knobs: change of sigma against the default bed, with the combined standard error, and
# the wall time of each run.
knobs_path = os.path.join(os.path.dirname(here), "..", "data", "dem", "convergence.csv")
with open(knobs_path) as f:
    kn = list(csv.DictReader(f))
base = kn[0]
s0, e0 = float(base["sigma_Pa"]), float(base["sigma_err_Pa"])
print()
print("| DEM knob | grains | sigma (Pa) | change vs default | combined std. error | wall (s) |")
print("|---|---|---|---|---|---|")
fig, ax = plt.subplots(figsize=(6.5, 4))
for r in kn:
    s1, e1 = float(r["sigma_Pa"]), float(r["sigma_err_Pa"])
    d, e = (s1 - s0) / s0, math.hypot(e0, e1) / s0
    print(f"| {r['variant']} | {r['grains']} | {s1:.0f} +- {e1:.0f} | {100 * d:+.1f}% | {100 * e:.1f}% | {float(r['wall_s']):.0f} |")
    if r is base:
        continue
    ax.errorbar(float(r["wall_s"]), 100 * d, yerr=100 * e, fmt="o", ms=4)
    ax.annotate(r["variant"], (float(r["wall_s"]), 100 * d), fontsize=6, xytext=(3, 3), textcoords="offset points")
ax.axhline(0, color="k", lw=0.5)
ax.set_xlabel("wall time of the run (s, 2 threads)")
ax.set_ylabel("change of sigma vs the default (%)")
ax.set_title("DEM knobs at alpha = 45 deg, 12 PD of travel (one run each)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "dem_knobs.png"), dpi=120)
print()
print("wrote", here)
