#!/usr/bin/env python3
# Mean, 95th percentile and max |Δα| between the A channels of two EXRs
# (issue 32's alpha target: mean ≤ 0.02), read with the OpenEXR Python
# module (python3-openexr). usage: compare_alpha.py A.exr B.exr
import sys

try:
    import OpenEXR
    import Imath
except ImportError:
    sys.exit("compare_alpha.py: needs python3-openexr (apt-get install python3-openexr)")
import array


def alpha(path):
    f = OpenEXR.InputFile(path)
    dw = f.header()["dataWindow"]
    w, h = dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1
    if "A" not in f.header()["channels"]:
        sys.exit(path + ": no A channel")
    return w, h, array.array("f", f.channel("A", Imath.PixelType(Imath.PixelType.FLOAT)))


wa, ha, a = alpha(sys.argv[1])
wb, hb, b = alpha(sys.argv[2])
if (wa, ha) != (wb, hb):
    sys.exit("sizes differ")
d = sorted(abs(x - y) for x, y in zip(a, b))
print("mean |dalpha| %.4f p95 %.4f max %.4f" % (sum(d) / len(d), d[int(0.95 * len(d))], d[-1]))
