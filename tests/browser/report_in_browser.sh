# The reports in a real browser (issue 15): headless Chromium opens a case report, a study
# report and a pooled page inside tests/browser/report_check.html, which counts the marks
# of the Vega figures, hovers and clicks a jam and reads the numbers the page then shows,
# and counts the marks of a `jamscope repose` page. The page must log nothing to the
# console and load nothing but itself. Screenshots of the reports as opened, and of the
# case report after the clicks, go to OUT.
#   report_in_browser.sh JAMSCOPE DUMP OUT [STUDY_DIR]
set -u
jamscope=$1; dump=$2; out=$3; study=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
browser=$(command -v chromium-headless-shell || command -v chromium || true)
if [ -z "$browser" ]; then
  # scripts/deps.sh installs Debian's chromium-headless-shell: only a machine where it cannot
  # be installed gets here.
  echo "SKIP: no chromium-headless-shell or chromium (apt-get install chromium-headless-shell)"
  exit 77
fi
rm -rf "$out" && mkdir -p "$out/case" || exit 1

# A case folder from the committed smoke dump: analysed now, so every figure input is current.
cp "$(dirname "$dump")/case.json" "$out/case/" || exit 1
"$jamscope" analyse "$dump" --out "$out/case/analysis" --quiet > "$out/analyse.txt" 2>&1 || { cat "$out/analyse.txt"; fail "analyse"; }
"$jamscope" report "$out/case" > "$out/report.txt" 2>&1 || { cat "$out/report.txt"; fail "report"; }
events=$(($(wc -l < "$out/case/analysis/events.csv") - 1))

# --host-resolver-rules: no name resolves, so a page that reached for the network would fail.
chrome() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --host-resolver-rules="MAP * ~NOTFOUND" --allow-file-access-from-files --enable-logging=stderr --v=0 \
    --virtual-time-budget=20000 "$@"
}
check_page() {  # check_page NAME QUERY
  local name=$1 query=$2
  chrome --window-size=1280,2000 --dump-dom "file://$here/report_check.html?$query" \
    > "$out/$name.dom.html" 2> "$out/$name.console.txt"
  sed -n '/<pre id="result">/,/<\/pre>/p' "$out/$name.dom.html" | sed 's/<[^>]*>//g'
  grep -q '<pre id="result">PASS' "$out/$name.dom.html" || fail "$name: the checks in the browser failed"
  if grep -a 'CONSOLE' "$out/$name.console.txt"; then fail "$name: the page logged to the console"; fi
  chrome --window-size=1280,2000 --screenshot="$out/$name-after-clicks.png" "file://$here/report_check.html?$query" \
    > /dev/null 2>&1 || fail "$name: no screenshot"
}
check_page case "kind=case&events=$events&report=file://$out/case/report.html"
chrome --window-size=1280,1900 --screenshot="$out/case-report.png" "file://$out/case/report.html" > /dev/null 2>&1 ||
  fail "no screenshot of the case report"
# A study: the given folder, else one made of the case above as seeds 1 and 2 (the same
# layer twice: the page is under test here, not the physics), with two layers "measured":
# one as a number, one as the `jamscope layer-image` output of the case's own render.
if [ -z "$study" ]; then
  study=$out/study
  mkdir -p "$study/cases" || exit 1
  for seed in 1 2; do
    cp -r "$out/case" "$study/cases/seed$seed"
    python3 - "$study/cases/seed$seed/case.json" "$seed" <<'PY' || exit 1
import json, sys
c = json.load(open(sys.argv[1])); c["spec"]["seed"] = int(sys.argv[2]); c["name"] = c["name"].replace("seed1", "seed" + sys.argv[2])
json.dump(c, open(sys.argv[1], "w"), indent=2)
PY
  done
  px=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['layer']['render']['pixel_size'])" "$out/case/analysis/summary.json")
  "$jamscope" layer-image "$out/case/analysis/layer_render.png" --pixel-size "$px" --out "$study/photo1" > "$out/photo.txt" 2>&1 ||
    { cat "$out/photo.txt"; fail "layer-image"; }
  printf 'base,gap_height,empty_area_fraction,layer_image,source\nrough,4e-4,0.62,,bench photo 1\nrough,4e-4,,photo1,\n' > "$study/measured.csv"
  printf '{"schema": "jamscope.study/1", "title": "browser test study", "cases": [{"folder": "cases/seed1"}, {"folder": "cases/seed2"}]}\n' > "$study/study.json"
  "$jamscope" report "$study" --measured "$study/measured.csv" > "$out/study-report.txt" 2>&1 || { cat "$out/study-report.txt"; fail "study report"; }
fi
points=$(python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(sum(1 for c in s['cases'] if c.get('layer',{}).get('empty_area_fraction') is not None))" "$study/study.json")
measured=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1])).get('measured', [])))" "$study/study.json")
check_page study "kind=study&points=$points&measured=$measured&report=file://$study/report.html"
chrome --window-size=1280,1500 --screenshot="$out/study-report.png" "file://$study/report.html" > /dev/null 2>&1 ||
  fail "no screenshot of the study report"
# The pooled page of the same cases draws the same figure, with the measured layers given.
if [ -e "$study/measured.csv" ]; then
  "$jamscope" pool "$study" --measured "$study/measured.csv" --out "$out/pooled" > "$out/pool.txt" 2>&1 ||
    { cat "$out/pool.txt"; fail "pool"; }
  check_page pooled "kind=study&points=$points&measured=$measured&report=file://$out/pooled/pooled.html"
fi
# The repose page of a synthetic heap (another code's dump, imported).
python3 "$here/../apps/synthetic_heap.py" "$out/heap.dump" 38 4e-3 12000 || fail "the heap's dump"
"$jamscope" import "$out/heap.dump" --time-step 1e-6 --base-top-z 0 --quiet --out "$out/heap.h5" > "$out/import.txt" 2>&1 ||
  { cat "$out/import.txt"; fail "import of the heap"; }
"$jamscope" repose "$out/heap.h5" --out "$out/repose" > "$out/repose.txt" 2>&1 || { cat "$out/repose.txt"; fail "repose"; }
rows=$(($(wc -l < "$out/repose/repose_profile.csv") - 1))
fits=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['directions_fitted'])" "$out/repose/repose.json")
check_page repose "kind=repose&points=$rows&fits=$fits&report=file://$out/repose/repose.html"
chrome --window-size=1280,1500 --screenshot="$out/repose-page.png" "file://$out/repose/repose.html" > /dev/null 2>&1 ||
  fail "no screenshot of the repose page"
echo "PASS: the reports work in a browser"
