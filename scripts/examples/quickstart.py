#!/usr/bin/env python3
"""The quickstart (scripts/quickstart.sh) in Python: chirp the virtual SEA, identify G(s), design the paper's
ISMC + DOB (configs/design.json) and the recommended design (configs/design-recommended.json), run both on the
device and compare each run with sea-design's prediction; then plot the chirp, the fit and the runs with
matplotlib (Agg backend, PNG files).

  PYTHONPATH=build/ci/apps/python /usr/bin/python3 scripts/examples/quickstart.py [--out out/python]
      [--port sim | /dev/pts/N] [--chirp-s 60]

From the checkout (configs/ is read from the working directory, as the tools do). With --port sim (the default)
the virtual SEA runs in-process with configs/sim.json and seed 1, the quickstart's sea-sim; one session serves
the chirp and both runs, as the quickstart's sea-sim does.
"""

import argparse
import os

import sea_toolchain as sea


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/python", help="folder for the logs, model, controllers and PNGs")
    ap.add_argument("--port", default="sim", help="'sim' (in-process virtual SEA) or a port / sea-sim PTY")
    ap.add_argument("--chirp-s", type=float, default=None, help="sweep length (default configs/chirp.json's 60 s)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    out = lambda name: os.path.join(args.out, name)  # noqa: E731

    designs = {}
    with sea.Device(args.port, sim_config="configs/sim.json", seed=1) as dev:
        chirp = dev.chirp(out("chirp.csv"), config="configs/chirp.json", force=True, duration_s=args.chirp_s)
        model = sea.identify(chirp)
        model.save(out("model.json"))
        for name, config in (("paper's ISMC + DOB", "configs/design.json"),
                             ("recommended", "configs/design-recommended.json")):
            d = sea.design(model, config=config, sim_config="configs/sim.json")
            d.save(out(os.path.basename(config).replace("design", "controller")))
            designs[name] = (d, dev.run(d, output=out(f"run-{os.path.basename(config)[:-5]}.csv"), force=True))

    print(f"chirp: {len(chirp)} samples, {chirp.stats['missing']} missing, {chirp.stats['saturated']} saturated")
    num = " ".join(f"{v:.6g}" for v in model.num)
    den = ", ".join(f"{v:.6g}" for v in model.den)
    print(f"identified: num [{num}]  den [{den}]  fit {model.fit_percent:.2f} %  noise std {model.noise_std:.3g}")
    for k in model.params:
        print(f"  {k:4s} {model.params[k]:12.6g} +- {model.std[k]:.3g}")
    print(f"\n{'design':22s} {'max|e1| run (pred.)':>24s} {'HF rms u run (pred.)':>24s} {'TV u/s run (pred.)':>22s}")
    for name, (d, run) in designs.items():
        m, p = run.metrics, d.prediction
        print(f"{name:22s} {m['max_abs_e']:11.4g} ({p['max_abs_e']:.4g}) {m['hf_rms_u']:13.4g} ({p['hf_rms_u']:.4g})"
              f" {m['tv_u_per_s']:11.5g} ({p['tv_u_per_s']:.5g})")
    plot(args.out, chirp, model, designs)


def plot(folder, chirp, model, designs):
    try:
        import matplotlib
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib): no plots")
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(10, 6))
    a.plot(chirp.t, chirp.u, lw=0.5)
    a.set_ylabel("u")
    b.plot(chirp.t, chirp.y, lw=0.5, color="#c03030")
    b.set_ylabel("y")
    b.set_xlabel("t [s]")
    fig.suptitle(f"chirp on {chirp.metadata.get('port', '')}")
    fig.savefig(os.path.join(folder, "chirp.png"), dpi=100)
    plt.close(fig)

    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(10, 6), gridspec_kw={"height_ratios": [3, 1]})
    a.plot(model.fit_t, model.fit_y, lw=0.5, label="measured y")
    a.plot(model.fit_t, model.fit_y_sim, lw=0.8, label=f"model (fit {model.fit_percent:.2f} %)")
    a.legend(loc="upper right")
    b.plot(model.fit_t, model.fit_y - model.fit_y_sim, lw=0.5, color="gray")
    b.set_ylabel("residual")
    b.set_xlabel("t [s]")
    fig.suptitle("identified G(s): measured and simulated output")
    fig.savefig(os.path.join(folder, "fit.png"), dpi=100)
    plt.close(fig)

    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(10, 6))
    for name, (_, run) in designs.items():
        a.plot(run.t, run.y, lw=0.7, label=f"{name}: max|e1| {run.metrics['max_abs_e']:.3g}")
        b.plot(run.t, run.u, lw=0.5, label=f"{name}: HF rms u {run.metrics['hf_rms_u']:.3g}")
    a.plot(run.t, run.r, "k--", lw=0.8, label="r")
    a.set_ylabel("y")
    a.legend(loc="upper right")
    b.set_ylabel("u")
    b.set_xlabel("t [s]")
    b.legend(loc="upper right")
    fig.suptitle("the two designs on the device (d = 200 step at 1 s)")
    fig.savefig(os.path.join(folder, "run.png"), dpi=100)
    plt.close(fig)
    print(f"\nplots: {folder}/chirp.png, fit.png, run.png")


if __name__ == "__main__":
    main()
