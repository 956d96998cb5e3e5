# `jamscope repose` on another code's heap: a LAMMPS text dump of a 35 degree cone of the
# paper's sand sizes, imported, measured back within 1.5 degrees with all its outputs; and
# bad input (no base, a heap too small, a frame that is not there) named, with no output.
set -u
jamscope=$1; dir=$2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
here=$(cd "$(dirname "$0")" && pwd)
python3 "$here/synthetic_heap.py" "$dir/heap.dump" 35 5e-3 24000 35 || fail "writing the heap's LAMMPS dump"
python3 "$here/synthetic_heap.py" "$dir/tiny.dump" 35 5e-3 3 || fail "writing the tiny heap's LAMMPS dump"
"$jamscope" import "$dir/heap.dump" --time-step 1e-6 --base-top-z 0 --quiet --out "$dir/heap.h5" > "$dir/import.txt" 2>&1 ||
  { cat "$dir/import.txt"; fail "import of the heap"; }
"$jamscope" repose "$dir/heap.h5" --particle-density 2650 --out "$dir/repose" > "$dir/repose.txt" 2>&1 ||
  { cat "$dir/repose.txt"; fail "repose"; }
cat "$dir/repose.txt"
for f in repose.json repose_profile.csv repose_profile.png repose.html; do
  [ -s "$dir/repose/$f" ] || fail "no $f"
done
python3 - "$dir" <<'PY' || exit 1
import json, sys
j = json.load(open(f"{sys.argv[1]}/repose/repose.json"))
a, s = j["angle_deg"], j["spread_deg"]
print(f"measured {a:.2f} +/- {s:.2f} deg on a 35 deg cone; solid fraction {j['solid_fraction']:.3f}, bulk density {j['bulk_density']:.0f}")
ok = abs(a - 35.0) <= 1.5 and j["geometry"] == "cone" and len(j["angle_by_direction"]) == 8
ok = ok and abs(j["axis"]["x"] - 2e-3) < 3e-4 and abs(j["axis"]["y"] + 1e-3) < 3e-4
ok = ok and abs(j["bulk_density"] - 2650 * j["solid_fraction"]) < 1e-6 and j["base_from"] == "/parameters/base_top_z"
raise SystemExit(0 if ok else 1)
PY
# Bad input.
"$jamscope" import "$dir/heap.dump" --time-step 1e-6 --quiet --out "$dir/nobase.h5" > /dev/null 2>&1 || fail "import without a base"
"$jamscope" repose "$dir/nobase.h5" --out "$dir/bad1" > "$dir/bad1.txt" 2>&1 && fail "a dump without a base was measured"
grep -q "nobase.h5: /parameters/base_top_z: expected" "$dir/bad1.txt" || { cat "$dir/bad1.txt"; fail "no clear message for no base"; }
"$jamscope" repose "$dir/nobase.h5" --base-z lowest --out "$dir/lowest" > "$dir/lowest.txt" 2>&1 ||
  { cat "$dir/lowest.txt"; fail "--base-z lowest"; }
"$jamscope" import "$dir/tiny.dump" --time-step 1e-6 --base-top-z 0 --quiet --out "$dir/tiny.h5" > /dev/null 2>&1 || fail "import of tiny"
"$jamscope" repose "$dir/tiny.h5" --out "$dir/bad2" > "$dir/bad2.txt" 2>&1 && fail "a three-grain heap was measured"
grep -q "tiny.h5: heap too small to fit" "$dir/bad2.txt" || { cat "$dir/bad2.txt"; fail "no clear message for a tiny heap"; }
"$jamscope" repose "$dir/heap.h5" --frame 3 --out "$dir/bad3" > "$dir/bad3.txt" 2>&1 && fail "frame 3 of 1 accepted"
grep -q -- "--frame: expected a particle frame" "$dir/bad3.txt" || { cat "$dir/bad3.txt"; fail "no clear message for --frame"; }
"$jamscope" repose "$dir/heap.h5" --base-z 1mm --out "$dir/bad4" > "$dir/bad4.txt" 2>&1 && fail "--base-z 1mm accepted"
grep -q -- "--base-z: expected a height" "$dir/bad4.txt" || { cat "$dir/bad4.txt"; fail "no clear message for --base-z"; }
for b in bad1 bad2 bad3 bad4; do [ -e "$dir/$b" ] && fail "$b: an output folder was written"; done
echo "PASS: repose measured an imported heap"
