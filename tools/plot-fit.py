#!/usr/bin/env python3
"""Draws the fit's example figure (docs/fit/fit-demo.svg) without plotting libraries: the measured
record (s, mm, bar) as dots, the run of the start scenario dashed and the fitted run as a line, for
y, p1 and p2. The runs are hydroservo-cli CSVs (nondimensional), converted with the default
physical base (as tools/make-demo-rig.py).

    tools/plot-fit.py docs/fit/rig-demo.csv START.csv FITTED.csv docs/fit/fit-demo.svg
"""
import csv, math, sys

measured_path, start_path, fitted_path, out_path = sys.argv[1:5]
bv = 0.61 * math.pi * 5e-3 * math.sqrt(2 / 870.0)
tc = math.sqrt(2) * 10e-4 / (bv * math.sqrt(70e5))
signals = [("y", "y [mm]", 0.5), ("p1", "p1 [bar]", 70.0), ("p2", "p2 [bar]", 70.0)]

with open(measured_path) as f:
    rows = list(csv.reader(line for line in f if not line.startswith("#")))
head = rows[0]
measured = {name: [(float(r[0]), float(r[head.index(name + ("[mm]" if name == "y" else "[bar]"))])) for r in rows[1:]]
            for name, _, _ in signals}

def run(path):
    with open(path) as f:
        rs = list(csv.DictReader(f))
    return {name: [(float(r["t"]) * tc, float(r[name]) * k) for r in rs] for name, _, k in signals}

start, fitted = run(start_path), run(fitted_path)
W, H, left, right, top, gap, ph = 900, 620, 70, 20, 40, 30, 160
svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="DejaVu Sans, sans-serif" font-size="12">' % (W, H),
       '<rect width="100%" height="100%" fill="white"/>',
       '<text x="%d" y="22" font-size="14">Fit of coulomb, stiction, viscous to a rig record (s, mm, bar): '
       'dots measured, dashed start, line fitted</text>' % left]
t1 = max(t for t, _ in measured["y"])
for i, (name, label, _) in enumerate(signals):
    y0 = top + i * (ph + gap)
    values = [v for _, v in measured[name]] + [v for _, v in start[name]] + [v for _, v in fitted[name]]
    lo, hi = min(values), max(values)
    pad = 0.05 * (hi - lo or 1)
    lo, hi = lo - pad, hi + pad
    X = lambda t: left + (W - left - right) * t / t1
    Y = lambda v: y0 + ph - ph * (v - lo) / (hi - lo)
    svg.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#888"/>' % (left, y0, W - left - right, ph))
    svg.append('<text x="8" y="%d">%s</text>' % (y0 + ph / 2, label))
    for v in (lo + pad, hi - pad):
        svg.append('<text x="%d" y="%.1f" text-anchor="end" fill="#555">%.3g</text>' % (left - 4, Y(v) + 4, v))
    svg.append("".join('<circle cx="%.1f" cy="%.1f" r="1.3" fill="#999"/>' % (X(t), Y(v)) for t, v in measured[name][::2]))
    for series, style in ((start[name], 'stroke="#e08020" stroke-dasharray="5,4"'), (fitted[name], 'stroke="#1f5fbf"')):
        pts = " ".join("%.1f,%.1f" % (X(t), Y(v)) for t, v in series if t <= t1)
        svg.append('<polyline fill="none" stroke-width="1.6" %s points="%s"/>' % (style, pts))
yb = top + 3 * (ph + gap) - gap + 18
for k in range(0, 11):
    t = t1 * k / 10
    svg.append('<text x="%.1f" y="%d" text-anchor="middle" fill="#555">%.3g</text>' % (left + (W - left - right) * k / 10, yb, t))
svg.append('<text x="%d" y="%d" text-anchor="middle">t [s]</text>' % ((W + left) / 2, yb + 18))
svg.append("</svg>")
open(out_path, "w").write("\n".join(svg) + "\n")
