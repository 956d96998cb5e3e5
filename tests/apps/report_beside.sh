# jamscope report STUDY --beside OTHER: the other study's (base, gap) means +- sd in the
# headline table and the gap figures, kept in study.json for the next report; a folder
# without study.json and a damaged group are refused with the file named, and the report
# then stays as it was.
#   report_beside.sh JAMSCOPE CASE_DIR OUT
set -u
jamscope=$1; case_dir=$2; out=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out" && mkdir -p "$out" || exit 1
# Two studies of the committed smoke case: "main" as seed 1, "other" as seeds 1 and 2 whose
# empty areas are moved to 0.60 and 0.70 (mean 65 %, sd 7.1 points).
make_study() {  # folder title seed:empty...
  local dir=$1 title=$2; shift 2
  mkdir -p "$dir/cases" || exit 1
  local folders=""
  for se in "$@"; do
    local seed=${se%%:*} empty=${se#*:}
    cp -r "$case_dir" "$dir/cases/seed$seed" || exit 1
    /usr/bin/python3 - "$dir/cases/seed$seed" "$seed" "$empty" <<'PY' || exit 1
import json, sys
d, seed, empty = sys.argv[1], int(sys.argv[2]), sys.argv[3]
c = json.load(open(d + "/case.json")); c["spec"]["seed"] = seed; c["name"] = c["name"].replace("seed1", f"seed{seed}")
json.dump(c, open(d + "/case.json", "w"), indent=2)
if empty != "-":
    s = json.load(open(d + "/analysis/summary.json")); s["layer"]["empty_area_fraction"] = float(empty)
    json.dump(s, open(d + "/analysis/summary.json", "w"))
PY
    folders="$folders${folders:+, }{\"folder\": \"cases/seed$seed\"}"
  done
  printf '{"schema": "jamscope.study/1", "title": "%s", "cases": [%s]}\n' "$title" "$folders" > "$dir/study.json"
  "$jamscope" report "$dir" > "$dir.txt" 2>&1 || { cat "$dir.txt"; fail "report of $dir"; }
}
make_study "$out/main" "main study" 1:-
make_study "$out/other" "other study, 2 seeds" 1:0.60 2:0.70
"$jamscope" report "$out/main" --beside "$out/other" > "$out/beside.txt" 2>&1 || { cat "$out/beside.txt"; fail "--beside"; }
grep -q "empty \[%\] other study, 2 seeds (seeds)" "$out/main/report.html" || fail "no column of the other study"
grep -q "65.0 +- 7.1 (2)" "$out/main/report.html" || fail "the other study's mean +- sd (65.0 +- 7.1, 2 seeds) not in the table"
grep -q "dashed: other study, 2 seeds" "$out/main/report.html" || fail "the figure does not name the other study"
/usr/bin/python3 - "$out/main/study.json" <<'PY' || fail "study.json does not keep the other study"
import json, sys
r = json.load(open(sys.argv[1]))["reference"]
g = r["groups"][0]
assert r["label"] == "other study, 2 seeds" and g["cases"] == 2, r
assert abs(g["empty_area_fraction_mean"] - 0.65) < 1e-12 and abs(g["empty_area_fraction_sd"] - 0.0707107) < 1e-6, g
PY
# A later report without --beside draws it again.
"$jamscope" report "$out/main" > "$out/again.txt" 2>&1 || { cat "$out/again.txt"; fail "report again"; }
grep -q "65.0 +- 7.1 (2)" "$out/main/report.html" || fail "a later report lost the other study"
# Bad input: named, and the report is left as it was.
cp "$out/main/report.html" "$out/kept.html"
mkdir -p "$out/empty"
"$jamscope" report "$out/main" --beside "$out/empty" > "$out/bad1.txt" 2>&1 && fail "a folder without study.json accepted"
grep -q "empty/study.json: no such file" "$out/bad1.txt" || { cat "$out/bad1.txt"; fail "no clear message for a missing study.json"; }
/usr/bin/python3 - "$out/other/study.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1])); del s["groups"][0]["gap_height"]; json.dump(s, open(sys.argv[1], "w"))
PY
"$jamscope" report "$out/main" --beside "$out/other" > "$out/bad2.txt" 2>&1 && fail "a group without gap_height accepted"
grep -q "other/study.json: a group lacks 'gap_height'" "$out/bad2.txt" || { cat "$out/bad2.txt"; fail "no clear message for a bad group"; }
cmp -s "$out/kept.html" "$out/main/report.html" || fail "a refused --beside changed the report"
echo "PASS: another study drawn beside"
