#!/usr/bin/python3
"""A metamerism study: the ColorChecker booth rendered under several
illuminants twice — with the measured spectra of its patches (ground truth)
and with their RGB uplifted by a cube — and the spectral radiance of chosen
pixels plotted for both. Where the uplift is a metamer of the measured patch
(same colour under D65), the curves differ, and so do the colours under FL11
or an LED.

    PYTHONPATH=build/python examples/metamerism.py [-o metamerism.png]
        [--illuminants D65,FL11,LED-B1] [--cube builtin-sigmoid-srgb]
        [--patches "dark skin,blue sky,..."] [--spp 32] [--res 240x160]

Each patch's curve is the mean spectral radiance over its pixels (found
through the material AOV of the measured scene); the title gives the ΔE00
between the two renders' mean colours under each illuminant.

Headless: matplotlib's Agg backend, the figure is written to a PNG.
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import prism  # noqa: E402

BOOTH = Path(__file__).resolve().parents[1] / "scenes" / "colorchecker-booth"


def display(rgb, white_y=1.0):
    """Linear sRGB to 8-bit for the figure (exposed so the white reaches 0.9)."""
    v = np.clip(rgb / max(white_y, 1e-6) * 0.9, 0, 1)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", default="metamerism.png")
    ap.add_argument("--illuminants", default="D65,FL11,LED-B1")
    ap.add_argument("--cube", default="builtin-sigmoid-srgb", help="the uplift of the RGB scene")
    ap.add_argument("--patches", default="dark skin,blue sky,foliage,purplish blue,orange yellow,magenta")
    ap.add_argument("--spp", type=int, default=32)
    ap.add_argument("--res", default="240x160")
    ap.add_argument("--spectral", default="380:780:10")
    args = ap.parse_args()
    illuminants = args.illuminants.split(",")
    patches = args.patches.split(",")
    opts = dict(spp=args.spp, res=args.res, spectral=args.spectral, white_balance=True)

    # Where the patches are: the measured scene's material ids (one per patch).
    ids = prism.render(str(BOOTH / "materials.gltf"), spp=1, res=args.res, aov="material")
    pixels, masks = {}, {}
    for name in patches:
        if name not in ids.material_names:
            raise SystemExit(f"no patch named '{name}' (patches: {', '.join(ids.material_names[3:])})")
        mask = ids.aov["material"] == ids.material_names.index(name)
        # The patch's inner pixels (a pixel's own spectrum at a few spp is
        # mostly noise; the patch is uniform, so its mean is not).
        inner = mask.copy()
        inner[1:-1, 1:-1] &= mask[:-2, 1:-1] & mask[2:, 1:-1] & mask[1:-1, :-2] & mask[1:-1, 2:]
        masks[name] = inner if inner.any() else mask
        ys, xs = np.nonzero(masks[name])
        pixels[name] = (int(np.median(ys)), int(np.median(xs)))

    renders = {}
    for il in illuminants:
        truth = prism.render(str(BOOTH / "materials.gltf"), illuminant=il, **opts)
        uplift = prism.render(str(BOOTH / "texture.gltf"), illuminant=il, cube=args.cube, **opts)
        renders[il] = (truth, uplift)
        print(f"{il}: {truth.summary.split(':')[0]}")

    fig = plt.figure(figsize=(3.2 * max(len(illuminants), 3), 2.4 + 2.2 * ((len(patches) + 2) // 3)))
    gs = fig.add_gridspec(1 + (len(patches) + 2) // 3, max(len(illuminants), 3))
    for j, il in enumerate(illuminants):
        truth, uplift = renders[il]
        ax = fig.add_subplot(gs[0, j])
        w = truth.width
        # Left half: measured spectra; right half: the uplift.
        img = np.concatenate([truth.rgb[:, : w // 2], uplift.rgb[:, w // 2:]], axis=1)
        ax.imshow(display(img, np.percentile(truth.rgb[..., 1], 99)))
        ax.axvline(w // 2, color="white", lw=0.8)
        for name, (y, x) in pixels.items():
            ax.plot(x, y, "o", ms=3, mfc="none", mec="white")
            ax.annotate(str(list(pixels).index(name) + 1), (x + 2, y - 2), color="white", fontsize=5)
        ax.set_title(f"{il}: measured | {args.cube}", fontsize=8)
        ax.axis("off")
    styles = ["-", "--", ":", "-."]
    for k, (name, (y, x)) in enumerate(pixels.items()):
        ax = fig.add_subplot(gs[1 + k // 3, k % 3])
        des = []
        for j, il in enumerate(illuminants):
            truth, uplift = renders[il]
            white = prism.illuminant(il).white
            m = masks[name]
            lab_t = prism.xyz_to_lab(truth.xyz[m].mean(axis=0), white)
            lab_u = prism.xyz_to_lab(uplift.xyz[m].mean(axis=0), white)
            des.append(prism.ciede2000(lab_t, lab_u))
            ax.plot(truth.wavelengths, truth.spectral[m].mean(axis=0), color="black", ls=styles[j % 4], lw=1.2,
                    label=f"measured, {il}")
            ax.plot(uplift.wavelengths, uplift.spectral[m].mean(axis=0), color="#d62728", ls=styles[j % 4], lw=1.0,
                    label=f"uplift, {il}")
        ax.set_title(f"{k + 1}: {name} ({m.sum()} pixels around {x},{y})\nΔE00 " + ", ".join(f"{il} {d:.2f}" for il, d in zip(illuminants, des)),
                     fontsize=7)
        ax.set_xlabel("nm", fontsize=7), ax.set_ylabel("mean spectral radiance", fontsize=7), ax.tick_params(labelsize=6)
        if k == 0:
            ax.legend(fontsize=5)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
