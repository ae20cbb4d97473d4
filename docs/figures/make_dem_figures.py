#!/usr/bin/python3
"""The paper's DEM figures from grft's outputs (Debian's python3 with python3-matplotlib).

  /usr/bin/python3 docs/figures/make_dem_figures.py [DATA_DIR]

DATA_DIR (default data/dem) holds what the DEM pipeline wrote:
  ../tables/dem_glass_ding2011.csv and .flow.csv   (grft dem plate-sweep)
  rods.csv, rods.surface.csv                        (scripts/dem-rods)
  wedge_fit_curve.csv                               (grft dem wedge-fit -o, optional)
Writes docs/figures/fig1b_lift_depth.png (needs build/release/grft), fig2_dem_stress.png,
fig4b_lift.png, fig5c_weight.png, fig5e_sigma.png.
"""
import csv
import io
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "data", "dem")
tables = os.path.join(root, "data", "tables")
out = os.path.join(root, "docs", "figures")


def read_table(path):
    meta, rows, header = {}, [], None
    for line in open(path):
        line = line.strip()
        if not line:
            continue
        if line.startswith("#"):
            k, _, v = line[1:].partition(":")
            meta[k.strip()] = v.strip()
            continue
        if header is None:
            header = line.split(",")
            continue
        rows.append(dict(zip(header, map(float, line.split(",")))))
    return meta, rows


def finish(fig, ax, title, ylabel, name, xlim=True, legend_size=8):
    """Common axes, legend, title and output of one figure."""
    if xlim:
        ax.set_xlabel(r"$\alpha$ (deg)")
        ax.set_xlim(0, 180)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=legend_size)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=120)


def read_csv_text(text):
    return list(csv.DictReader(line for line in io.StringIO(text) if not line.startswith("#")))


def read_csv(path):
    with open(path) as f:
        return [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]


meta, dem = read_table(os.path.join(tables, "dem_glass_ding2011.csv"))
_, wedge = read_table(os.path.join(tables, "wedge_ding2011.csv"))
flow = read_csv(os.path.join(tables, "dem_glass_ding2011.csv.flow.csv"))
a = [r["alpha_deg"] for r in dem]

# Fig. 2: sigma and tau against alpha, the plate's (DEM sweep) and the rods' local stresses.
fig, ax = plt.subplots(figsize=(6, 4))
ax.errorbar(a, [r["sigma_Pa"] for r in dem], yerr=[r["sigma_err_Pa"] for r in dem], fmt="^-", color="red",
            label=r"$\sigma_{plate}$ (DEM)")
ax.errorbar(a, [r["tau_Pa"] for r in dem], yerr=[r["tau_err_Pa"] for r in dem], fmt="v-", color="blue",
            label=r"$\tau_{plate}$ (DEM)")
surf_path = os.path.join(data, "rods.surface.csv")
if os.path.exists(surf_path):
    surf = [r for r in read_csv(surf_path) if r["shape"] == "cylinder" and r["sigma_Pa"] != "nan"]
    ax.errorbar([float(r["alpha_deg"]) for r in surf], [float(r["sigma_Pa"]) for r in surf],
                yerr=[float(r["sigma_err_Pa"]) for r in surf], fmt="s", color="magenta", label=r"$\sigma_{cylinder}$ (DEM)")
    ax.errorbar([float(r["alpha_deg"]) for r in surf], [float(r["tau_Pa"]) for r in surf],
                yerr=[float(r["tau_err_Pa"]) for r in surf], fmt="o", color="green", label=r"$\tau_{cylinder}$ (DEM)")
ax.axhline(0, color="gray", lw=0.5)
finish(fig, ax, "Fig. 2: plate and cylinder surface stresses (grft DEM)", "stress at 12.5 PD (Pa)", "fig2_dem_stress.png")

# Fig. 5c: the up-flow weight W(alpha) and its c sin(alpha) fit (linear least squares).
wa = [float(r["alpha_deg"]) for r in flow]
W = [float(r["W_N"]) for r in flow]
s = [math.sin(math.radians(x)) for x in wa]
c = sum(si * wi for si, wi in zip(s, W)) / sum(si * si for si in s)
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.plot(wa, W, "s", color="red", label="W (DEM up-flow region)")
xs = [i for i in range(181)]
ax.plot(xs, [c * math.sin(math.radians(x)) for x in xs], "k-", label=f"c sin(alpha), c = {c:.2f} N")
ax.plot(xs, [5.7 * math.sin(math.radians(x)) for x in xs], "k:", label="paper: c = 5.7 N")
finish(fig, ax, "Fig. 5c: weight of the up-flow region", "W (N), l = 31.3 PD", "fig5c_weight.png")

# Fig. 5e: sigma from the DEM and from the wedge model (shipped paper-parameter table).
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.errorbar(a, [r["sigma_Pa"] for r in dem], yerr=[r["sigma_err_Pa"] for r in dem], fmt="^", color="red",
            label="DEM (grft)")
ax.plot([r["alpha_deg"] for r in wedge], [r["sigma_Pa"] for r in wedge], "k-", label="wedge model, paper parameters")
fit_path = os.path.join(data, "wedge_fit_curve.csv")
if os.path.exists(fit_path):
    fit = read_csv(fit_path)
    ax.plot([float(r["alpha_deg"]) for r in fit], [float(r["sigma_Pa"]) for r in fit], "b--",
            label="wedge model fitted to the DEM (grft dem wedge-fit)")
ax.axvline(97, color="k", ls="--", lw=0.8)
# The fitted model is near-singular close to its invalid interval at small alpha: clip there.
ax.set_ylim(0, 1.15 * max(max(r["sigma_Pa"] for r in wedge), max(r["sigma_Pa"] for r in dem)))
finish(fig, ax, "Fig. 5e: normal stress, DEM and wedge model", r"$\sigma$ (Pa)", "fig5e_sigma.png")

# Fig. 4b: lift by RFT integration of the DEM table against the direct DEM force.
rods_path = os.path.join(data, "rods.csv")
if os.path.exists(rods_path):
    rods = read_csv(rods_path)
    names = [r["shape"] for r in rods]
    x = range(len(rods))
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.bar([i - 0.2 for i in x], [float(r["dem_Fz_N"]) for r in rods], 0.4,
           yerr=[float(r["dem_Fz_err_N"]) for r in rods], color="red", label="direct DEM")
    ax.bar([i + 0.2 for i in x], [float(r["rft_Fz_N"]) for r in rods], 0.4, color="white", edgecolor="red",
           hatch="//", label="RFT sum with the DEM table")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xticks(list(x))
    ax.set_xticklabels(names)
    finish(fig, ax, "Fig. 4b: lift, direct DEM and plate-element sum", r"$F_z$ (N), l = 31.3 PD, depth 12.5 PD",
           "fig4b_lift.png", xlim=False)
# Fig. 1b: lift against depth for the three rods: the plate-element sum with the DEM table and
# with the wedge table (grft sweep-depth), and the direct DEM force at 12.5 PD.
grft = os.path.join(root, "build", "release", "grft")
if os.path.exists(grft):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    shapes = [("cylinder", "red", "o"), ("square", "c", "s"), ("half-cylinder", "blue", "^")]
    for shape, color, marker in shapes:
        size = ["--side" if shape == "square" else "--diameter", "0.0254"]
        for table, ls, what in (("dem_glass_ding2011.csv", "-", "DEM table"), ("wedge_ding2011.csv", ":", "wedge table")):
            txt = subprocess.run([grft, "sweep-depth", "--shape", shape, *size, "--length", str(31.3 * 0.0032),
                                  "--from", "0.0127", "--to", "0.08", "--step", "0.0025",
                                  "--model", os.path.join(tables, table)], check=True, capture_output=True, text=True).stdout
            rows = read_csv_text(txt)
            ax.plot([float(r["depth_m"]) / 0.0032 for r in rows], [float(r["Fz_N"]) for r in rows], ls, color=color,
                    label=f"{shape}, RFT with the {what}")
    if os.path.exists(rods_path):
        for r in read_csv(rods_path):
            color, marker = {s: (c, m) for s, c, m in shapes}[r["shape"]]
            ax.errorbar([12.5], [float(r["dem_Fz_N"])], yerr=[float(r["dem_Fz_err_N"])], fmt=marker, color=color,
                        mfc="white", label=f"{r['shape']}, direct DEM")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("depth of the centre (PD)")
    finish(fig, ax, "Fig. 1b: lift against depth", r"$F_z$ (N), l = 31.3 PD", "fig1b_lift_depth.png", xlim=False,
           legend_size=6)
print("wrote figures to", out)
