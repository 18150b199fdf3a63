#!/usr/bin/env python3
"""Writes docs/fit/rig-demo.csv: a stand-in for rig data in s, mm and bar, for the fit's example
(README, docs/fitting.md). It is the model itself (hydroservo-cli, the default system with
stiction 0.24 and viscous 0.3 over 5 cycles) with Gaussian noise of 1 % of each signal's range,
converted with the default physical base of model/units.hpp (Z_max = 0.5 mm, P_s = 70 bar,
T_c from C_d, D, rho, A_p, P_s).

    tools/make-demo-rig.py build/bin/hydroservo-cli docs/fit/rig-demo.csv
"""
import csv, io, math, random, subprocess, sys

cli, target = sys.argv[1], sys.argv[2]
run = subprocess.run([cli, "--cycles", "5", "--set", "stiction=0.24", "--set", "viscous=0.3", "--csv", "-"],
                     check=True, capture_output=True, text=True).stdout
rows = list(csv.DictReader(io.StringIO(run)))
bv = 0.61 * math.pi * 5e-3 * math.sqrt(2 / 870.0)
tc = math.sqrt(2) * 10e-4 / (bv * math.sqrt(70e5))
scale = {"y": 0.5, "p1": 70.0, "p2": 70.0}  # mm per Z_max, bar per P_s
rng = random.Random(12)
noise = {k: 0.01 * (max(float(r[k]) for r in rows) - min(float(r[k]) for r in rows)) for k in scale}
with open(target, "w", newline="") as f:
    f.write("# Rig stand-in: the model with 1 % noise (tools/make-demo-rig.py). Times in s, travel in mm, gauge bar.\n")
    f.write("t[s],y[mm],p1[bar],p2[bar]\n")
    for r in rows:
        values = [float(r[k]) + rng.gauss(0, noise[k]) for k in scale]
        f.write("%.6f,%s\n" % (float(r["t"]) * tc, ",".join("%.5f" % (v * scale[k]) for v, k in zip(values, scale))))
