# `jamscope repose --preset funnel-smoke`: the funnel test simulates until the heap is at
# rest, measures it, and records the cost; a rerun does nothing; a test stopped (SIGTERM, as Ctrl-C)
# continues from its checkpoint to the same heap; a folder of another test, a bad --set
# and a dump given with --preset are named errors.
set -u
jamscope=$1; dir=$2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$jamscope" repose --preset funnel-smoke --threads 1 --quiet --out "$dir/a" > "$dir/a.txt" 2>&1 ||
  { cat "$dir/a.txt"; fail "the funnel test"; }
tail -n 4 "$dir/a.txt"
for f in run.h5 funnel_run.json repose.json repose_profile.png repose.html; do
  [ -s "$dir/a/$f" ] || fail "no $f"
done
python3 - "$dir/a" <<'PY' || exit 1
import json, sys
r = json.load(open(f"{sys.argv[1]}/funnel_run.json"))
j = json.load(open(f"{sys.argv[1]}/repose.json"))
print(f"end {r['end']} at t = {r['repose']['time']:.3f} s, {r['steps']} steps, {r['particle_steps_per_second']:.3g} p-steps/s; "
      f"angle {j['angle_deg']:.1f} deg, {r['retained_in_funnel']} left in the funnel")
ok = r["state"] == "done" and r["end"] in ("at_rest", "max_time") and r["steps"] > 0
ok = ok and r["particle_steps_per_second"] > 0 and j["geometry"] == "cone" and len(j["angle_by_direction"]) == 8
# The sand's density is the funnel test's own (the smoke heap is too small for a core).
ok = ok and r["repose"]["angle_deg"] == j["angle_deg"] and not any("density is unknown" in n for n in j["notes"])
# The rest test's history ends below its speed when the heap came to rest.
ok = ok and (r["end"] != "at_rest" or r["rest_history"][-1][2] < r["rest_speed"])
raise SystemExit(0 if ok else 1)
PY
# A rerun of a finished test does nothing.
"$jamscope" repose --preset funnel-smoke --threads 1 --quiet --out "$dir/a" > "$dir/again.txt" 2>&1 || fail "rerun"
grep -q "resuming\|to simulate" "$dir/again.txt" && { cat "$dir/again.txt"; fail "a finished test ran again"; }
# Stopped by Ctrl-C after a few seconds, then continued: the same heap as without the stop.
"$jamscope" repose --preset funnel-smoke --threads 1 --quiet --out "$dir/b" > "$dir/b1.txt" 2>&1 &
pid=$!
sleep 4
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || { cat "$dir/b1.txt"; fail "an interrupted test exits with $rc, expected 130"; }
grep -q "jamscope repose --preset funnel-smoke --out" "$dir/b1.txt" || { cat "$dir/b1.txt"; fail "no resume hint"; }
"$jamscope" repose --preset funnel-smoke --threads 1 --quiet --out "$dir/b" > "$dir/b2.txt" 2>&1 ||
  { cat "$dir/b2.txt"; fail "the continued test"; }
grep -q "resuming" "$dir/b2.txt" || { cat "$dir/b2.txt"; fail "the test did not resume"; }
da=$(grep -o "digest [0-9a-f]*" "$dir/a.txt"); db=$(grep -o "digest [0-9a-f]*" "$dir/b2.txt")
[ -n "$da" ] && [ "$da" = "$db" ] || fail "the continued test ended in another state ($da, $db)"
cmp -s <(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['angle_deg'])" "$dir/a/repose.json") \
       <(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['angle_deg'])" "$dir/b/repose.json") ||
  fail "the continued test measured another angle"
# Bad input.
"$jamscope" repose --preset funnel-smoke --set rolling_friction=0.5 --quiet --out "$dir/a" > "$dir/bad1.txt" 2>&1 &&
  fail "a folder of another test was reused"
grep -q "funnel_run.json: the folder holds another funnel test" "$dir/bad1.txt" || { cat "$dir/bad1.txt"; fail "no clear message for another test"; }
"$jamscope" repose --preset funnel-smoke --set rolling_fricton=0.5 --quiet --out "$dir/c" > "$dir/bad2.txt" 2>&1 &&
  fail "a misspelt key was accepted"
grep -q "rolling_fricton: unknown key; expected one of" "$dir/bad2.txt" || { cat "$dir/bad2.txt"; fail "no clear message for a bad key"; }
[ -e "$dir/c" ] && fail "a bad --set wrote a folder"
"$jamscope" repose "$dir/a/run.h5" --preset funnel-smoke --out "$dir/d" > "$dir/bad3.txt" 2>&1 && fail "a dump and --preset"
grep -q "either a dump or --preset" "$dir/bad3.txt" || { cat "$dir/bad3.txt"; fail "no clear message for a dump and --preset"; }
echo "PASS: the funnel test ran, resumed and measured its heap"
