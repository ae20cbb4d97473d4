#!/usr/bin/python3
"""The paper's Fig. 3, force vectors on the rods and a 3D body's element stresses, from grft.

  /usr/bin/python3 docs/figures/make_model_figures.py     (needs build/release/grft)

Writes into docs/figures/:
  fig3_fx_fz.png        f_x and f_z against alpha: the DEM plate table (with its standard errors),
                        the wedge model, and a low-Reynolds-number fluid (dashed; see below)
  force_vectors_2d.png  the per-edge forces of `grft force --edges` drawn on the three rods
  sphere_rft3d.vtk      a half-submerged sphere under the 3D-RFT with per-element force, stress,
                        normal, depth and active flag (legacy VTK: open it in ParaView)
  sphere_rft3d.png      the same elements' stress magnitude, drawn with matplotlib

The fluid: a thin plate at Re << 1 feels a drag linear in the velocity with resistance C_n
normal to the plate and C_t along it. With the plate convention of docs/model.md (normal
(-sin a, cos a), tangent (cos a, sin a), motion +x), sigma = C_n sin a and tau = -C_t cos a, so
  f_x = -(C_n sin^2 a + C_t cos^2 a),   f_z = (C_n - C_t) sin a cos a,
symmetric (f_x) and antisymmetric (f_z) about 90 degrees. C_n / C_t = 2 is the slender-body
ratio of resistive force theory in viscous fluids (Gray & Hancock); C_n is set so that f_x(90)
equals the DEM plate's, since only the shapes of the curves are compared (as in the paper).
"""
import csv
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(root, "docs", "figures")
grft = os.environ.get("GRFT", os.path.join(root, "build", "release", "grft"))
if not os.access(grft, os.X_OK):
    sys.exit(f"make_model_figures: {grft} not found; build first (cmake --preset release && cmake --build build/release)")


def read_table(path):
    header, rows = None, []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if header is None:
            header = line.split(",")
            continue
        rows.append(dict(zip(header, map(float, line.split(",")))))
    return rows


def fxfz(r):
    a = math.radians(r["alpha_deg"])
    s, t = r["sigma_Pa"], r["tau_Pa"]
    return -s * math.sin(a) + t * math.cos(a), s * math.cos(a) + t * math.sin(a)


# ---------------------------------------------------------------- Fig. 3
dem = read_table(os.path.join(root, "data", "tables", "dem_glass_ding2011.csv"))
wedge = read_table(os.path.join(root, "data", "tables", "wedge_ding2011.csv"))
a = [r["alpha_deg"] for r in dem]
fx = [fxfz(r)[0] for r in dem]
fz = [fxfz(r)[1] for r in dem]
err = [math.hypot(math.sin(math.radians(r["alpha_deg"])) * r["sigma_err_Pa"],
                  math.cos(math.radians(r["alpha_deg"])) * r["tau_err_Pa"]) for r in dem]
errz = [math.hypot(math.cos(math.radians(r["alpha_deg"])) * r["sigma_err_Pa"],
                   math.sin(math.radians(r["alpha_deg"])) * r["tau_err_Pa"]) for r in dem]
fx90 = next(x for r, x in zip(dem, fx) if r["alpha_deg"] == 90)
cn = -fx90
ct = cn / 2
af = [i * 1.0 for i in range(181)]
fl_x = [-(cn * math.sin(math.radians(x)) ** 2 + ct * math.cos(math.radians(x)) ** 2) for x in af]
fl_z = [(cn - ct) * math.sin(math.radians(x)) * math.cos(math.radians(x)) for x in af]
fig, ax = plt.subplots(figsize=(6, 4))
ax.errorbar(a, [abs(x) for x in fx], yerr=err, fmt="<", color="blue", label=r"$|f_x|$ plate (grft DEM)")
ax.errorbar(a, fz, yerr=errz, fmt="^", color="red", label=r"$f_z$ plate (grft DEM)")
ax.plot(af, [abs(x) for x in fl_x], "--", color="blue", label=r"$|f_x|$ fluid, Re $\ll$ 1 ($C_n = 2 C_t$)")
ax.plot(af, fl_z, "--", color="red", label=r"$f_z$ fluid, Re $\ll$ 1")
ax.plot([r["alpha_deg"] for r in wedge], [fxfz(r)[1] for r in wedge], "-.", color="red", lw=1,
        label=r"$f_z$ wedge model (depth 12.5 PD)")
ax.axhline(0, color="k", lw=0.5)
ax.set_xlim(0, 180)
ax.set_xlabel(r"$\alpha$ (deg)")
ax.set_ylabel("stress at 12.5 PD (Pa)")
ax.legend(fontsize=7)
ax.set_title("Fig. 3: plate stresses in the lab frame, granular against a viscous fluid", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig3_fx_fz.png"), dpi=120)

# ---------------------------------------------------------------- force vectors on the rods
fig, axes = plt.subplots(1, 3, figsize=(10, 3.6))
for ax, (shape, label) in zip(axes, (("cylinder", "cylinder"), ("square", "square"), ("half-cylinder", "half cylinder"))):
    edges = os.path.join("/tmp", f"grft_edges_{os.getpid()}_{shape}.csv")
    size = ["--side" if shape == "square" else "--diameter", "0.0254"]
    res = subprocess.run([grft, "force", "--shape", shape] + size + ["--depth", "0.04", "--resolution", "48",
                          "--edges", edges, "--json"], check=True, capture_output=True, text=True)

    total = json.loads(res.stdout)
    with open(edges) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    os.remove(edges)
    for r in rows:
        ax.plot([float(r["ax_m"]) * 100, float(r["bx_m"]) * 100], [float(r["az_m"]) * 100, float(r["bz_m"]) * 100], "k-", lw=1)
    # Arrows per unit edge length (N/m per m of rod), at edge midpoints of leading edges.
    scale = 0.6 / max(math.hypot(float(r["Fx_N"]), float(r["Fz_N"])) / max(float(r["submerged_m"]), 1e-12) for r in rows
                      if r["leading"] == "1")
    for r in rows:
        if r["leading"] != "1":
            continue
        mx = (float(r["ax_m"]) + float(r["bx_m"])) / 2 * 100
        mz = (float(r["az_m"]) + float(r["bz_m"])) / 2 * 100
        L = max(float(r["submerged_m"]), 1e-12)
        ax.arrow(mx, mz, float(r["Fx_N"]) / L * scale, float(r["Fz_N"]) / L * scale, head_width=0.08, color="C3",
                 length_includes_head=True)
    ax.set_aspect("equal")
    ax.set_xlim(-2.3, 1.8)
    ax.set_ylim(-5.8, -2.3)
    ax.set_xlabel("x (cm), motion +x")
    ax.set_title(f"{label}: F = ({total['Fx']:.2f}, {total['Fz']:.2f}) N", fontsize=8)
axes[0].set_ylabel("z (cm), surface at 0")
fig.suptitle("Plate-element forces on the leading surface (wedge table, 12.5 PD, l = 10 cm)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "force_vectors_2d.png"), dpi=120)

# ---------------------------------------------------------------- 3D element stresses
vtk = os.path.join(out, "sphere_rft3d.vtk")
subprocess.run([grft, "force", "--body", "sphere", "--radius", "0.02", "--segments", "48", "--depth", "0", "--model",
                "rft3d", "--vtk", vtk], check=True, capture_output=True)
lines = open(vtk).read().split("\n")
i = next(k for k, l in enumerate(lines) if l.startswith("POINTS"))
n = int(lines[i].split()[1])
pts = [tuple(map(float, lines[i + 1 + k].split())) for k in range(n)]
j = next(k for k, l in enumerate(lines) if l.startswith("POLYGONS"))
m = int(lines[j].split()[1])
polys = [list(map(int, lines[j + 1 + k].split()[1:])) for k in range(m)]
s = next(k for k, l in enumerate(lines) if l.startswith("VECTORS stress"))
stress = [math.sqrt(sum(float(x) ** 2 for x in lines[s + 1 + k].split())) for k in range(m)]
fig = plt.figure(figsize=(5.5, 4.5))
ax = fig.add_subplot(projection="3d")
vmax = max(stress)
cmap = plt.get_cmap("viridis")
coll = Poly3DCollection([[pts[v] for v in p] for p in polys], facecolors=[cmap(x / vmax) for x in stress],
                        edgecolors="none")
ax.add_collection3d(coll)
ax.set_xlim(-0.02, 0.02)
ax.set_ylim(-0.02, 0.02)
ax.set_zlim(-0.02, 0.02)
ax.set_box_aspect((1, 1, 1))
ax.view_init(elev=12, azim=-25)
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_zlabel("z (m)")
sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
fig.colorbar(sm, ax=ax, shrink=0.6, label="|stress| (Pa)")
ax.set_title("3D-RFT, sphere half submerged, moving +x: element stress", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "sphere_rft3d.png"), dpi=120)
# ---------------------------------------------------------------- shape optimisation (if run)
shape_dir = os.path.join(out, "shape_optimisation")
if os.path.isdir(shape_dir):
    fig, ax = plt.subplots(figsize=(5, 4))
    t = [2 * math.pi * i / 200 for i in range(201)]
    r0 = 0.0127
    ax.plot([r0 * math.cos(x) * 100 for x in t], [(r0 * math.sin(x) - 0.04) * 100 for x in t], "k-", lw=1,
            label="cylinder (start)")
    for name, style in (("LD_MMA", "r-"), ("LN_COBYLA", "b--")):
        path = os.path.join(shape_dir, f"shape_{name}.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rs = list(csv.DictReader(line for line in f if not line.startswith("#")))
        xs = [float(r["x_m"]) * 100 for r in rs] + [float(rs[0]["x_m"]) * 100]
        zs = [(float(r["z_m"]) - 0.04) * 100 for r in rs] + [(float(rs[0]["z_m"]) - 0.04) * 100]
        ax.plot(xs, zs, style, label=f"max lift, {name}")
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm), motion +x")
    ax.set_ylabel("z (cm), surface at 0")
    ax.legend(fontsize=7)
    ax.set_title("Fixed-area cross-section of maximum lift (wedge model, 12.5 PD)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "shape_optimisation.png"), dpi=120)
print("wrote figures to", out)
