#!/usr/bin/python3
"""The paper's Figure 5 for your own atlas: fit a constrained moment cube to a
spectra CSV, then plot, per constraint, the measured spectrum, its moment
round trip (what the cube stores) and each cube's uplift of its RGB, titled
with the round-trip ΔE00 under FL11 and the Table 1 mean.

    PYTHONPATH=build/python examples/figure5_atlas.py [ATLAS.csv] [-o figure5.png]
        [--lattice 16] [--columns N] [--compare builtin-sigmoid-srgb ...]

Headless: matplotlib's Agg backend, the figure is written to a PNG.
"""
import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import prism  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("atlas", nargs="?", default=str(REPO / "uplift/data/reflectances/colorchecker_n_ohta.csv"),
                    help="spectra CSV of measured reflectances (default: the ColorChecker)")
    ap.add_argument("-o", "--output", default="figure5.png")
    ap.add_argument("--lattice", type=int, default=16, help="lattice points per axis of the fitted cube")
    ap.add_argument("--columns", type=int, default=0, help="use only the first N spectra (0: all)")
    ap.add_argument("--compare", nargs="*", default=["builtin-sigmoid-srgb"], help="other cubes to plot")
    ap.add_argument("--save-cube", help="also write the fitted cube file")
    args = ap.parse_args()

    wl, values, names = prism.read_spectra(args.atlas)
    if args.columns:
        values, names = values[: args.columns], names[: args.columns]
    print(f"fitting a {args.lattice}^3 moment cube to {len(names)} spectra of {args.atlas} ...")
    cube = prism.fit_moment_cube(wl, values, names, source=args.atlas, lattice=args.lattice,
                                 progress=lambda f: print(f"\r  {100 * f:5.1f}%", end="", flush=True))
    print("\r" + cube.report.strip().splitlines()[0])
    if args.save_cube:
        cube.save(args.save_cube)

    cubes = [cube] + [prism.Cube.load(c) for c in args.compare]
    labels = [f"moment {args.lattice}^3 (fitted)"] + args.compare
    # Table 1: the round trip under the 24 illuminants, per cube.
    results = prism.evaluate(wl, values, names, cubes=cubes, illuminants="table1")
    for label, r in zip(labels, results):
        o = r["overall"]
        print(f"{label:28s} Table 1 mean ΔE00 {o['mean']:.4f}, ≥1: {100 * o['share_ge_1']:.2f}%, max {o['max']:.3f}")

    grid = prism.grid_wavelengths()
    # Each constraint's RGB under the fitting illuminant: what the renderer would see.
    rgb = prism.spectrum_to_rgb(wl, values, cube.illuminant, cube.space)
    uplifts = [c.query(rgb, grid.astype(np.float32)) for c in cubes]
    fl11 = results[0]["illuminants"].index("FL11")
    cols = min(6, len(names))
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.1 * rows), sharex=True, sharey=True, squeeze=False)
    colours = ["#d62728", "#2ca02c", "#ff7f0e", "#9467bd"]
    for k, name in enumerate(names):
        ax = axes[k // cols][k % cols]
        measured = np.interp(grid, wl, values[k])
        ax.plot(grid, measured, color="black", lw=1.5, label="measured")
        stored = cube.stored_spectrum(name)
        if stored is not None:
            ax.plot(grid, stored, color="#1f77b4", ls="--", lw=1.2, label="moment round trip")
        for j, (label, u) in enumerate(zip(labels, uplifts)):
            ax.plot(grid, u[k], color=colours[j % 4], lw=0.9, label="uplift: " + label)
        de = [r["delta_e00"][k, fl11] for r in results]
        ax.set_title(f"{name}\nFL11 ΔE00 " + " / ".join(f"{d:.2f}" for d in de), fontsize=7)
        ax.set_xlim(380, 780), ax.set_ylim(0, 1), ax.tick_params(labelsize=6)
    for k in range(len(names), rows * cols):
        axes[k // cols][k % cols].axis("off")
    handles, texts = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, texts, loc="lower center", ncol=len(texts), fontsize=7)
    fig.suptitle(f"{Path(args.atlas).name}: measured spectra, moment round trip and uplifts (after Tódová et al., Fig. 5)",
                 fontsize=9)
    fig.tight_layout(rect=(0, 0.04, 1, 0.96))
    fig.savefig(args.output, dpi=110)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
