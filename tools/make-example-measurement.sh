#!/bin/sh
# Make docs/examples/servo-si-measured.csv: the run of docs/examples/servo-si.json by
# hydroservo-cli, every 4th sample, converted to s, mm, mm/s and bar with the scales the CLI's
# summary reports for the scenario's physical base (no second conversion table), with Gaussian
# noise (seeded: the file is the same each time) and every 3rd p2 value missing, as a rig logging
# p2 at a lower rate would give.
#   tools/make-example-measurement.sh [path/to/hydroservo-cli]
set -eu
cli=${1:-build/bin/hydroservo-cli}
dir=$(dirname "$0")/../docs/examples
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$cli" --scenario "$dir/servo-si.json" --csv "$tmp/run.csv" --summary "$tmp/run.json" >/dev/null
python3 - "$tmp/run.csv" "$tmp/run.json" "$dir/servo-si-measured.csv" <<'PY'
import csv, json, random, sys
run, summary, target = sys.argv[1:4]
s = json.load(open(summary))["scales"]
rng = random.Random(12)
with open(run) as f, open(target + ".tmp", "w") as out:
    out.write("# servo-si.json by hydroservo-cli, with noise (tools/make-example-measurement.sh)\n")
    out.write("t[s],y[mm],v[mm/s],p1[bar],p2[bar]\n")
    for i, row in enumerate(csv.DictReader(f)):
        if i % 4:
            continue
        t = float(row["t"]) * s["time_s"]
        y = float(row["y"]) * s["length_m"] * 1e3 + rng.gauss(0, 0.002)
        v = float(row["v"]) * s["velocity_m_per_s"] * 1e3 + rng.gauss(0, 0.5)
        p1 = float(row["p1"]) * s["pressure_Pa"] / 1e5 + rng.gauss(0, 0.3)
        p2 = float(row["p2"]) * s["pressure_Pa"] / 1e5 + rng.gauss(0, 0.3)
        p2text = "" if (i // 4) % 3 == 2 else "%.3f" % p2
        out.write("%.6f,%.4f,%.3f,%.3f,%s\n" % (t, y, v, p1, p2text))
import os
os.replace(target + ".tmp", target)
PY
echo "wrote $dir/servo-si-measured.csv"
