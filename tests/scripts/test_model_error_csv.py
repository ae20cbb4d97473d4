#!/usr/bin/python3
"""The model-error benchmark's committed results are what the engines give today: scripts/model-error
(the RFT side only: the DEM runs are the committed data/dem/model_error/) rerun into a temporary
CSV must repeat bench/results/model_error.csv, the README's headline, row by row. Reference: that
CSV, made by the same command; tolerance 1e-9 relative on each RFT force (the RFT side is
deterministic; the CSV prints 17 digits). A change to a law, an engine or a default that moves
the headline fails here until the benchmark is rerun and its figures restated."""
import csv
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRFT = os.environ["GRFT"]


def rows(path):
    with open(path) as f:
        return {(r["case"], r["law"]): r for r in csv.DictReader(l for l in f if not l.startswith("#"))}


def main():
    committed = rows(os.path.join(ROOT, "bench", "results", "model_error.csv"))
    # The committed CSV's cases, with its run count: the benchmark has grown (issue 35) while
    # its new cases' runs are being made; the headline's cases are held here.
    cases = sorted({c for c, _ in committed})
    runs = {r["runs"] for r in committed.values()}
    if len(runs) != 1:
        print("FAILED: the committed CSV mixes run counts %s" % sorted(runs))
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "me.csv")
        env = dict(os.environ, MPLBACKEND="Agg")
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "model-error"), "--runs", runs.pop(), "--cached", "--grft", GRFT,
                        "--cases", ",".join(cases), "--elements-out", "", "--out", out],
                       check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        now = rows(out)
    failed = 0
    if set(now) != set(committed):
        print("FAILED: the rows differ: only committed %s, only now %s" % (sorted(set(committed) - set(now)),
                                                                           sorted(set(now) - set(committed))))
        failed += 1
    for key in sorted(set(now) & set(committed)):
        for col in ("rft_Fx_N", "rft_Fz_N", "dem_Fx_N", "dem_Fz_N"):
            a, b = float(now[key][col]), float(committed[key][col])
            if abs(a - b) > 1e-9 * max(abs(a), abs(b), 1e-3):
                print("FAILED: %s %s: %s now %.17g, committed %.17g" % (key[0], key[1], col, a, b))
                failed += 1
    print("%d rows compared, %d differences" % (len(now), failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
