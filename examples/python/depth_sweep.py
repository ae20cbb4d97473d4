#!/usr/bin/python3
"""Notebook-style example: lift and drag against depth, from Python.

  PYTHONPATH=build/release/python /usr/bin/python3 examples/python/depth_sweep.py [OUT.png]

The paper's three rods (2.54 cm, 10 cm long) by the 2D engine and a sphere (r 2 cm) by the 3D
evaluator, with the wedge-model table; the sphere's depths go through one batched call.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import grft  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "depth_sweep.png"
depths = np.linspace(0.0, 0.08, 41)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.8))
for shape in ("cylinder", "square", "half-cylinder"):
    f = np.array([grft.force_2d(shape, 0.0254, d, 0.1) for d in depths])
    ax1.plot(depths * 100, f[:, 1], label=f"{shape} F_z")
    ax2.plot(depths * 100, -f[:, 0], label=f"{shape} drag")

ev = grft.Evaluator(grft.primitives.sphere(0.02, 96), model="table")
n = len(depths)
R = np.repeat(np.eye(3)[None], n, axis=0)
p = np.column_stack([np.zeros(n), np.zeros(n), -depths])
v = np.tile([0.1, 0.0, 0.0], (n, 1))
F, M, flags = ev.evaluate_batch(R, p, v, np.zeros((n, 3)))
ax1.plot(depths * 100, F[:, 2], "k--", label="sphere F_z (3D)")
ax2.plot(depths * 100, -F[:, 0], "k--", label="sphere drag (3D)")
for a, lab in ((ax1, "lift F_z (N)"), (ax2, "drag -F_x (N)")):
    a.set_xlabel("depth of the centre (cm)")
    a.set_ylabel(lab)
    a.axhline(0, color="k", lw=0.5)
    a.legend(fontsize=7)
fig.suptitle("grft from Python: wedge-model table, motion +x", fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=120)
print("wrote", out, "; sphere at 4 cm: F =", F[20])
