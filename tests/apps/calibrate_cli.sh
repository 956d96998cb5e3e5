# `jamscope calibrate` on the smoke funnel: two points of rolling friction, one seed, two
# at a time; the map and its figure are written, a rerun runs nothing, and a misspelt key
# or a bad range is named before any test runs.
set -u
jamscope=$1; dir=$2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$jamscope" calibrate --preset funnel-smoke --vary rolling_friction=0.2,1.2 --seeds 1 --jobs 2 --threads 1 \
  --out "$dir/cal" > "$dir/cal.txt" 2>&1 || { cat "$dir/cal.txt"; cat "$dir"/cal/points/*/seed-1/log.txt; fail "calibrate"; }
cat "$dir/cal.txt"
for f in calibration.json calibration_runs.csv calibration.png; do [ -s "$dir/cal/$f" ] || fail "no $f"; done
python3 - "$dir/cal" <<'PY' || exit 1
import json, sys
j = json.load(open(f"{sys.argv[1]}/calibration.json"))
pts = j["points"]
ok = j["format"] == "jamscope.calibration/1" and len(pts) == 2 and j["varied"] == ["rolling_friction"]
ok = ok and [p["values"]["rolling_friction"] for p in pts] == [0.2, 1.2]
ok = ok and all(p["n"] == 1 and p["angle_deg"]["mean"] is not None and p["reproduces_target"] is None for p in pts)
ok = ok and all(p["seeds"][0]["particle_steps_per_second"] > 0 for p in pts)
rows = open(f"{sys.argv[1]}/calibration_runs.csv").read().splitlines()
ok = ok and len(rows) == 3 and rows[0].startswith("rolling_friction,seed,done,angle_deg")
raise SystemExit(0 if ok else 1)
PY
"$jamscope" calibrate --preset funnel-smoke --vary rolling_friction=0.2,1.2 --seeds 1 --jobs 2 --threads 1 \
  --out "$dir/cal" > "$dir/again.txt" 2>&1 || { cat "$dir/again.txt"; fail "rerun"; }
grep -q "(2 done before, 0 to run" "$dir/again.txt" || { cat "$dir/again.txt"; fail "a rerun ran tests again"; }
"$jamscope" calibrate --preset funnel-smoke --vary rolling_fricton=0.2,1.2 --out "$dir/bad1" > "$dir/bad1.txt" 2>&1 &&
  fail "a misspelt key was accepted"
grep -q "rolling_fricton: unknown key" "$dir/bad1.txt" || { cat "$dir/bad1.txt"; fail "no clear message for a bad key"; }
"$jamscope" calibrate --preset funnel-smoke --vary rolling_friction=1.2:0.2 --out "$dir/bad2" > "$dir/bad2.txt" 2>&1 &&
  fail "a reversed range was accepted"
grep -q "rolling_friction: expected lo < hi" "$dir/bad2.txt" || { cat "$dir/bad2.txt"; fail "no clear message for a range"; }
for b in bad1 bad2; do [ -e "$dir/$b" ] && fail "$b: a folder was written"; done
echo "PASS: calibrate swept the smoke funnel and resumed"
