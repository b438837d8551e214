#!/usr/bin/env python3
"""The HTML report of `prism compare --html` in a real browser (issues 17, 28).

  check_report.py PRISM SCENE_DIR [--keep DIR]

Renders the ColorChecker booth comparison small and loads DIR/index.html in
headless Chromium (Debian's `chromium`), inside a harness page written here
(DIR/harness.html: the report in two iframes, read and driven by the
harness's script with synthetic pointer events; the report's own code is
not changed). Checks
  * the page decoded every embedded image (body data-ready="1");
  * the mean of every decoded ΔE00 map equals table.csv's mean_de00
    (within the 0.001 quantisation of the embedded maps);
  * pinned by the URL (#px=X,Y&il=I), the pixel readout shows, for every
    channel, the sRGB of that pixel in sheet.png (decoded here
    independently);
  * the ΔE00 the readout shows: the pointer swept over every pixel of each
    illuminant's row, the readout's values per channel have table.csv's
    mean_de00 and max_de00 (within the quantisation), and each is, on
    sheet.png's colour scale, the colour of that pixel of the sheet's ΔE00
    map (±1 of 255);
  * the readout follows the pointer: moved from one pixel to another, it
    names the new pixel and shows its sRGB from sheet.png, not the old;
  * the flip control changes the shown image: before, the view canvas holds
    image A (sheet.png's), after one click image B, and A differs from B.
Fails (exit 1) when chromium is absent: a test that cannot run fails.
"""
import html, json, os, re, shutil, struct, subprocess, sys, tempfile, time, zlib


def browser():
    for b in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(b)
        if p:
            return p
    return None


def read_png(path):
    """8-bit RGB, non-interlaced PNG (what stb writes) -> (w, h, rows of bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype == 2 and interlace == 0, "unexpected PNG format"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * 3, [], bytearray(w * 3)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b, c = prev[i], prev[i - 3] if i >= 3 else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, rows


# The harness: the report in two iframes (file:// pages may read each other
# with --allow-file-access-from-files). The first is pinned by the URL; the
# second is driven: pointer moves over the grid's canvases, a click on the
# flip button. The findings go into <pre id="result"> as JSON, which
# --dump-dom prints.
HARNESS = r"""<!DOCTYPE html><html><body><pre id="result">pending</pre>
<iframe id="pinned" src="index.html#px=%(X)d,%(Y)d&il=%(IL)d" width="1400" height="1100"></iframe>
<iframe id="live" src="index.html" width="1400" height="1100"></iframe>
<script>
const out = {};
function ready(f) { try { const d = f.contentDocument; return d && d.body && d.body.dataset.ready === '1' ? d : null; } catch (e) { out.error = e.message; return null; } }
function text(d, id) { const e = d.getElementById(id); return e ? e.textContent.trim() : null; }
function readout(d, C) {
  const r = {head: (d.querySelector('#readout b') || {}).textContent, pixel: (text(d, 'readout').match(/pixel \((\d+), (\d+)\)/) || []).slice(1).map(Number), srgb: [], de: []};
  for (let c = 0; c < C; ++c) { r.srgb.push(text(d, 'ro-srgb-' + c)); r.de.push(text(d, 'ro-de-' + c)); }
  return r;
}
// The canvases' boxes, measured once: a layout per event would dominate the
// sweep's time (the readout above the grid keeps its height, and a shifted
// grid would show as a readout naming the wrong pixel).
const boxes = new Map();
function move(w, cv, x, y, W, H) {
  if (!boxes.has(cv)) boxes.set(cv, cv.getBoundingClientRect());
  const b = boxes.get(cv);
  cv.dispatchEvent(new w.MouseEvent('mousemove', {bubbles: true, clientX: b.left + (x + 0.5) * b.width / W, clientY: b.top + (y + 0.5) * b.height / H}));
}
function run(pd, d, w) {
  const t0 = performance.now();
  const D = JSON.parse(d.getElementById('data').textContent), W = D.w, H = D.h, C = D.channels.length, I = D.illuminants.length;
  out.ready = pd.body.dataset.ready; out.maxDe = D.maxDe;
  out.means = [...pd.querySelectorAll('tr[data-page-mean]')].map(t => +t.dataset.pageMean);
  out.pinned = readout(pd, C);
  // Grid rows: per illuminant C sRGB canvases, then the ΔE maps.
  const rows = [...d.querySelectorAll('#grid tr')].slice(1).map(tr => [...tr.querySelectorAll('canvas')]);
  out.rows = rows.map(r => r.length);
  // The pointer from A to B over channel 1's image under illuminant 0.
  const cv = rows[0][1];
  move(w, cv, %(AX)d, %(AY)d, W, H); out.at_a = readout(d, C);
  move(w, cv, %(BX)d, %(BY)d, W, H); out.at_b = readout(d, C);
  // Every pixel, every illuminant: the readout's ΔE00 per channel.
  out.sweep = [];
  for (let il = 0; il < I; ++il) {
    const s = []; for (let c = 0; c < C; ++c) s.push({values: [], bad: 0, wrong_pixel: 0});
    for (let y = 0; y < H; ++y) for (let x = 0; x < W; ++x) {
      move(w, rows[il][0], x, y, W, H);
      const r = readout(d, C);
      for (let c = 0; c < C; ++c) {
        if (r.pixel[0] !== x || r.pixel[1] !== y) s[c].wrong_pixel++;
        const v = parseFloat(r.de[c]);
        if (!/^\d+\.\d{3}$/.test(r.de[c] || '')) { s[c].bad++; continue; }
        s[c].values.push(v);
      }
    }
    out.sweep.push(s);
  }
  // Flip: the view canvas before and after one click.
  const view = d.getElementById('viewc'), g = view.getContext('2d');
  out.va = +d.getElementById('va').value; out.vb = +d.getElementById('vb').value;
  out.before = Array.from(g.getImageData(0, 0, W, H).data); out.showing_before = text(d, 'showing');
  d.getElementById('flip').click();
  out.after = Array.from(g.getImageData(0, 0, W, H).data); out.showing_after = text(d, 'showing');
  out.ready_ms = Math.round(t0); out.run_ms = Math.round(performance.now() - t0);
  document.getElementById('result').textContent = JSON.stringify(out);
}
function wait() {
  const pd = ready(document.getElementById('pinned')), f = document.getElementById('live'), d = ready(f);
  if (out.error) { document.getElementById('result').textContent = JSON.stringify(out); return; }
  if (!pd || !d) { setTimeout(wait, 50); return; }
  try { run(pd, d, f.contentWindow); } catch (e) { out.error = 'harness: ' + e.message; document.getElementById('result').textContent = JSON.stringify(out); }
}
setTimeout(wait, 50);
</script></body></html>
"""


def ramp(v, max_de):
    """The sheet's and the page's ΔE00 colour scale (black, blue, cyan, green, yellow, red over 0..max_de)."""
    stops = [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0), (1, 1, 0), (1, 0, 0)]
    t = min(1.0, max(0.0, v / max_de)) * 5
    k = min(4, int(t))
    f = t - k
    return tuple(int(255 * (stops[k][c] * (1 - f) + stops[k + 1][c] * f) + 0.5) for c in range(3))


def main():
    prism, scenes = sys.argv[1], sys.argv[2]
    keep = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
    chrome = browser()
    if not chrome:
        print("FAIL: chromium is not installed (apt-get install chromium; tools/setup.sh test installs it): "
              "the HTML report cannot be tested in a browser")
        return 1
    out = keep or tempfile.mkdtemp(prefix="prism_html_")
    W, H = 60, 40
    ils = ["D65", "FL11"]
    chans = ["truth", "moment", "sigmoid"]
    subprocess.run([prism, "compare", os.path.join(scenes, "colorchecker-booth/texture.gltf"), "--truth",
                    os.path.join(scenes, "colorchecker-booth/materials.gltf"), "--illuminant", ",".join(ils),
                    "--channels", ",".join(chans), "--res", "%dx%d" % (W, H), "--spp", "4", "--html", "-o", out],
                   check=True, stdout=subprocess.DEVNULL)
    page = os.path.join(out, "index.html")
    size = os.path.getsize(page)
    sw, sh, sheet = read_png(os.path.join(out, "sheet.png"))

    def sheet_rgb(il, c, x, y):
        """sRGB of pixel (x, y) of channel c under illuminant il in sheet.png (its layout: 90 px of labels,
        6 px gaps, a 22 px title row, 22 px above each image)."""
        x0, y0 = 90 + c * (W + 6) + x, 34 + il * (H + 22 + 6) + 22 + y
        return tuple(sheet[y0][3 * x0:3 * x0 + 3])

    X, Y, IL = 31, 17, 1
    # Two pixels of different colour for the pointer (the chart's patches).
    A, B = (8, 8), (45, 28)
    assert sheet_rgb(0, 1, *A) != sheet_rgb(0, 1, *B), "pick pointer pixels of different colour"
    harness = os.path.join(out, "harness.html")
    with open(harness, "w") as f:
        f.write(HARNESS % {"X": X, "Y": Y, "IL": IL, "AX": A[0], "AY": A[1], "BX": B[0], "BY": B[1]})
    common = [chrome, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run", "--hide-scrollbars",
              "--allow-file-access-from-files", "--user-data-dir=" + os.path.join(out, ".chromium")]
    t0 = time.time()
    dom = subprocess.run(common + ["--virtual-time-budget=20000", "--dump-dom", "file://" + os.path.abspath(harness)],
                         check=True, capture_output=True, text=True, timeout=150).stdout
    t_dom = time.time() - t0
    m = re.search(r'<pre id="result">(.*?)</pre>', dom, re.S)
    failures = []
    try:
        r = json.loads(html.unescape(m.group(1))) if m else {}
    except ValueError:
        r = {}
    if not r or "error" in r or "after" not in r:
        print("FAIL: the harness did not finish:", (m.group(1)[:300] if m else dom[:300]), r.get("error", "") if r else "")
        return 1
    if r.get("ready") != "1":
        failures.append("the page did not finish decoding (no data-ready on <body>)")
    # table.csv against the page's own decoded maps.
    rows = [l.split(",") for l in open(os.path.join(out, "table.csv")).read().split("\n")[1:] if l]
    if len(r["means"]) != len(rows):
        failures.append("the page's table has %d rows, table.csv %d" % (len(r["means"]), len(rows)))
    for row, mean in zip(rows, r["means"]):
        if abs(float(row[2]) - mean) > 6e-4:
            failures.append("%s/%s: decoded ΔE map mean %.4f, table.csv %s" % (row[0], row[1], mean, row[2]))
    # Pinned by the URL: pixel (X, Y) under illuminant IL against sheet.png.
    for c, name in enumerate(chans):
        want = "%d, %d, %d" % sheet_rgb(IL, c, X, Y)
        if r["pinned"]["srgb"][c] != want:
            failures.append("pinned readout sRGB of %s at (%d, %d) is '%s', sheet.png has '%s'" %
                            (name, X, Y, r["pinned"]["srgb"][c], want))
    if r["pinned"]["pixel"] != [X, Y]:
        failures.append("pinned readout names pixel %s, the URL %s" % (r["pinned"]["pixel"], [X, Y]))
    # The ΔE00 the readout shows, every pixel, against table.csv.
    table = {(row[0], row[1]): (float(row[2]), float(row[4])) for row in rows}
    for il, il_name in enumerate(ils):
        for c, name in enumerate(chans):
            s = r["sweep"][il][c]
            if s["wrong_pixel"]:
                failures.append("%s: the readout named another pixel than the pointer's %d times" % (il_name, s["wrong_pixel"]))
            if name == "truth":
                if s["values"]:
                    failures.append("the reference channel shows a ΔE00 (%d pixels)" % len(s["values"]))
                continue
            v = s["values"]
            if s["bad"] or len(v) != W * H:
                failures.append("%s/%s: %d readout ΔE00 values are not numbers" % (name, il_name, s["bad"]))
                continue
            mean, mx = sum(v) / len(v), max(v)
            t_mean, t_max = table[(name, il_name)]
            if abs(mean - t_mean) > 6e-4 or abs(mx - t_max) > 6e-4 or min(v) < 0:
                failures.append("%s/%s: the readout's ΔE00 over every pixel: mean %.4f max %.3f min %.3f; table.csv "
                                "mean %.4f max %.4f" % (name, il_name, mean, mx, min(v), t_mean, t_max))
            # Pixel by pixel against sheet.png's ΔE00 map of that channel
            # (its colour scale, written by the C++ sheet, not the page).
            col = len(chans) + [n for n in chans if n != "truth"].index(name)
            off = sum(1 for p in range(W * H)
                      if max(abs(a - b) for a, b in zip(ramp(v[p], r["maxDe"]), sheet_rgb(il, col, p % W, p // W))) > 1)
            if off:
                failures.append("%s/%s: at %d of %d pixels the readout's ΔE00 is not the one sheet.png's ΔE00 map "
                                "shows there" % (name, il_name, off, W * H))
    # The readout follows the pointer from A to B.
    for key, (px, py) in (("at_a", A), ("at_b", B)):
        got = r[key]
        if got["pixel"] != [px, py]:
            failures.append("pointer at %s: the readout names pixel %s" % ((px, py), got["pixel"]))
        for c, name in enumerate(chans):
            want = "%d, %d, %d" % sheet_rgb(0, c, px, py)
            if got["srgb"][c] != want:
                failures.append("pointer at %s: readout sRGB of %s is '%s', sheet.png has '%s'" %
                                ((px, py), name, got["srgb"][c], want))
    if r["at_a"]["srgb"] == r["at_b"]["srgb"]:
        failures.append("the readout did not change when the pointer moved")
    # Flip: image A before the click, image B after, and they differ.
    def image(idx):
        il, c = divmod(idx, len(chans))
        return [v for y in range(H) for x in range(W) for v in sheet_rgb(il, c, x, y) + (255,)]
    if r["before"] != image(r["va"]):
        failures.append("before the flip the view does not show image A (%d) of sheet.png" % r["va"])
    if r["after"] != image(r["vb"]):
        failures.append("after the flip the view does not show image B (%d) of sheet.png" % r["vb"])
    if r["before"] == r["after"] or (r["showing_before"], r["showing_after"]) != ("A", "B"):
        failures.append("the flip control did not change the shown image (showing %s -> %s)" %
                        (r["showing_before"], r["showing_after"]))
    print("index.html %.2f MB; chromium --dump-dom of the harness %.2f s (process wall time); both pages ready "
          "%s ms after the harness's navigation start; %d pointer moves and the checks %s ms" %
          (size / 1048576, t_dom, r.get("ready_ms"), 2 + len(ils) * W * H, r.get("run_ms")))
    for f in failures:
        print("FAIL:", f)
    if not keep:
        shutil.rmtree(out, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
