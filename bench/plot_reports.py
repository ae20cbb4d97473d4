#!/usr/bin/python3
"""Speed-against-error plots from the bench CSVs (Debian's python3 with python3-matplotlib).

  build/release/bench/grft_bench_convergence_2d > bench/results/convergence_2d.csv   (keep the CSV rows)
  build/release/bench/grft_bench_table_resolution > bench/results/table_resolution.csv
  /usr/bin/python3 bench/plot_reports.py

Writes bench/results/convergence_2d.png (relative error of F_x, F_z against segments per turn,
and time per evaluation) and bench/results/table_resolution.png (error against the table's
angle step).
"""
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
print("wrote", here)
