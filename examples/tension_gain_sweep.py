"""Sweep the TMS's tension-feedback gain from Python and plot the load-error RMS against it.

    pip install ./python          # once (the package; numpy comes with it)
    python examples/tension_gain_sweep.py [--duration 300] [--plot sweep.png]

It loads studies/tms_rotational.toml, sets `controller.tension_gain` of the full controller
(`pd-ff-tension`) to each value, simulates, and prints the load-error RMS (m) and the pump
energy (kWh) of each run: the numbers `heavecomp simulate` prints and writes to summary.json
for the same study (the last line shows the command that gives the last point). With
matplotlib installed, --plot draws the curve.
"""

from __future__ import annotations

import argparse
import os
import sys

import heavecomp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GAINS = [0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0]


def sweep(duration_s: float):
    study = heavecomp.load_study(os.path.join(ROOT, "studies", "tms_rotational.toml"))
    study = study.set("simulation.duration_s", duration_s)
    rows = []
    for g in GAINS:
        s = study.set("controller.tension_gain", g, design="pd-ff-tension")
        run = s.simulate(design="pd-ff-tension")[0]
        rows.append((g, run.summary["load_error_m"]["rms"], run.summary["pump_energy_kwh"], s))
    return rows


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration", type=float, default=300.0, help="simulated time per run, s")
    p.add_argument("--plot", help="write the curve to this image (needs matplotlib)")
    p.add_argument("--write-last", help="write the last point's study to this .toml file")
    a = p.parse_args()
    rows = sweep(a.duration)
    print("tension_gain,load_error_rms_m,pump_energy_kwh")
    for g, rms, e, _ in rows:
        print(f"{g!r},{rms!r},{e!r}")
    if a.write_last:
        with open(a.write_last, "w", encoding="utf-8") as f:
            f.write(rows[-1][3].to_toml())
        print(f"# the CLI gives the last point: heavecomp simulate {a.write_last} --design pd-ff-tension", file=sys.stderr)
    if a.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no plot", file=sys.stderr)
            return 0
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot([r[0] for r in rows], [1e3 * r[1] for r in rows], "o-")
        ax.set_xlabel("tension gain (-)")
        ax.set_ylabel("load error RMS (mm)")
        ax.set_title("TMS, full controller, 3000 m")
        ax.grid(True)
        fig.tight_layout()
        fig.savefig(a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
