# SVG plot of four channels over 3 s: a real walk (grey), a model's walk (blue) and the same
# walk with --detail (red), for docs/screenshots/detail_channels.png (docs/BENCHMARKS.md,
# eighth session). Usage: plot_channels.py REAL.csv MODEL.csv DETAIL.csv OUT.svg, the CSVs
# from `dataset export` (one trial) and `generate ... --physics [--detail] --out F.csv`;
# rsvg-convert OUT.svg -o OUT.png makes the PNG.
import csv, sys
def load(path):
    rows = list(csv.reader(open(path)))
    head = rows[0]
    return {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(head) if h != "sequence"}
real, model, detail = load(sys.argv[1]), load(sys.argv[2]), load(sys.argv[3])
channels = [("rtibia.rx", "right knee flexion (deg)"), ("rfoot.rx", "right ankle rx (deg)"),
            ("rwrist.ry", "right wrist ry (deg)"), ("root.TY", "root height (units)")]
n, start = 90, 300
W, H, pad, ph = 900, 880, 60, 190
out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="DejaVu Sans" font-size="13">' % (W, H),
       '<rect width="100%" height="100%" fill="white"/>',
       '<text x="%d" y="24" font-size="15">Real walk 35_02 (grey), conditional DBN seed 1 after cleanup (blue), the same with --detail (red): 3 s at 30 fps</text>' % pad]
series = [(real, 0, "#888888"), (model, start, "#1f5fbf"), (detail, start, "#d62728")]
for k, (ch, title) in enumerate(channels):
    top = 40 + k * (ph + 20)
    vals = [v for s, off, _ in series for v in s[ch][off:off + n]]
    lo, hi = min(vals), max(vals)
    span = hi - lo or 1.0
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#ccc"/>' % (pad, top, W - 2 * pad, ph))
    out.append('<text x="%d" y="%d">%s  [%.1f, %.1f]</text>' % (pad + 6, top + 16, title, lo, hi))
    for s, off, colour in series:
        v = s[ch][off:off + n]
        pts = " ".join("%.1f,%.1f" % (pad + (W - 2 * pad) * i / (n - 1), top + ph - 8 - (ph - 30) * (x - lo) / span) for i, x in enumerate(v))
        out.append('<polyline fill="none" stroke="%s" stroke-width="1.6" points="%s"/>' % (colour, pts))
out.append('<text x="%d" y="%d">frames 0-89 of each (the model walks: frames 300-389)</text>' % (pad, H - 10))
out.append("</svg>")
open(sys.argv[4], "w").write("\n".join(out))
