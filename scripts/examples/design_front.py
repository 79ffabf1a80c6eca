#!/usr/bin/env python3
"""Sweeps a design knob over a list of models and plots the trade-off front: for each model, the paper's ISMC +
DOB design at Q(s) cutoffs from 0.5 to 30 Hz, each point sea-design's prediction of the stored scenario (d = 200
step at 1 s, y measured with the virtual SEA's sensor): max|e1| (tracking) against HF rms u (chattering).

  PYTHONPATH=build/ci/apps/python /usr/bin/python3 scripts/examples/design_front.py [MODEL.json ...]
      [--out out/python] [--points 12]

Without models it identifies three actuators from 20 s chirps of the virtual SEA: configs/sim.json's (the
paper's), one with a spring twice as stiff, one with 1.5 times the moving mass. Writes front.png and prints the
table (a design the model refuses is skipped with its reason).
"""

import argparse
import json
import os

import numpy as np

import sea_toolchain as sea


# The virtual actuators: configs/sim.json's model G = b0 / (s^2 + a1 s + a0) = 1 / (m s^2 + b s + k), changed.
VARIANTS = {
    "paper's SEA": lambda b0, a1, a0: (b0, a1, a0),
    "spring x2": lambda b0, a1, a0: (b0, a1, 2 * a0),  # k doubled: a0 = k / m
    "mass x1.5": lambda b0, a1, a0: (b0 / 1.5, a1 / 1.5, a0 / 1.5),  # m grown: every coefficient / 1.5
}


def models_from(paths, folder):
    if paths:
        return [(p, sea.Model.load(p)) for p in paths]
    with open("configs/sim.json", encoding="utf-8") as f:
        base = json.load(f)
    (b0,), (_, a1, a0) = base["model"]["num"], base["model"]["den"]
    models = []
    for label, change in VARIANTS.items():
        nb0, na1, na0 = change(b0, a1, a0)
        config = dict(base, model={"num": [nb0], "den": [1.0, na1, na0]})
        path = os.path.join(folder, "sim-" + label.replace(" ", "_").replace("'", "") + ".json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(config, f)
        with sea.Device("sim", sim_config=path, seed=1) as dev:
            models.append((label, sea.identify(dev.chirp(duration_s=20))))
    return models


def pareto(points):
    """The points no other point beats on both axes (lower is better)."""
    return [p for p in points if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in points)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("models", nargs="*", help="model.json files (default: three identified here)")
    ap.add_argument("--out", default="out/python")
    ap.add_argument("--points", type=int, default=12, help="Q cutoffs per model (log-spaced 0.5..30 Hz)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    cutoffs = np.geomspace(0.5, 30.0, args.points)
    fronts = []
    print(f"{'model':14s} {'Q Hz':>7s} {'max|e1|':>9s} {'HF rms u':>9s}")
    for label, model in models_from(args.models, args.out):
        points = []
        for q in cutoffs:
            try:
                d = sea.design(model, config="configs/design.json", sim_config="configs/sim.json",
                               q_cutoff_hz=float(q))
            except sea.Error as e:
                print(f"{label:14s} {q:7.3g}  skipped: {e}")
                continue
            p = d.prediction
            points.append((p["max_abs_e"], p["hf_rms_u"], q))
            print(f"{label:14s} {q:7.3g} {p['max_abs_e']:9.4g} {p['hf_rms_u']:9.4g}")
        fronts.append((label, points))
    plot(os.path.join(args.out, "front.png"), fronts)


def plot(path, fronts):
    try:
        import matplotlib
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib): no plot")
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 6))
    for label, points in fronts:
        if not points:
            continue
        e, u, _ = zip(*points)
        line, = ax.plot(u, e, "o", ms=4, alpha=0.5)
        best = sorted(pareto(points), key=lambda p: p[1])
        ax.plot([p[1] for p in best], [p[0] for p in best], "-", color=line.get_color(), label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("HF rms u (chattering)")
    ax.set_ylabel("max|e1| (tracking)")
    ax.set_title("paper's ISMC + DOB over the Q(s) cutoff: the front per model")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"\nplot: {path}")


if __name__ == "__main__":
    main()
