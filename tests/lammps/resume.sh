# A LAMMPS run of the exported deck killed mid-way (SIGKILL: no clean stop) and continued
# with the deck's resume.sh imports like an uninterrupted run: every contact-interval frame
# once (the restart step's repeat skipped) and every signal sample, and the import refuses
# the killed run before it is resumed. Skipped (exit 77) without lmp and mpirun.
set -u
jamscope=$1; dir=$2
command -v lmp >/dev/null && command -v mpirun >/dev/null || { echo "SKIP: lmp or mpirun not installed (scripts/deps.sh installs lammps, openmpi-bin)"; exit 77; }
extra=(--oversubscribe); [ "$(id -u)" -eq 0 ] && extra+=(--allow-run-as-root)
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$jamscope" export lammps --preset smoke --set spread_length=0.5e-3 --set settle_time=0.002 --out "$dir/deck" > "$dir/export.txt" 2>&1 || { cat "$dir/export.txt"; exit 1; }
cd "$dir/deck"
mpirun -np 2 "${extra[@]}" lmp -in in.jamscope > run1.out 2>&1 &
pid=$!
# Kill once two restart files exist (a few seconds in), well before the end.
for _ in $(seq 1 600); do
  [ "$(ls restart.*.bin 2>/dev/null | wc -l)" -ge 2 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
kill -9 $pid 2>/dev/null; pkill -9 -f "lmp -in in.jamscope" 2>/dev/null; wait $pid 2>/dev/null
[ -f run-complete.txt ] && { echo "SKIP: the run ended before it was killed"; exit 0; }
"$jamscope" import . --out ../killed.h5 > ../killed.txt 2>&1 && { echo "FAIL: the killed run imported without --drop-incomplete-last"; exit 1; }
grep -q "run-complete.txt: missing: the LAMMPS run did not finish" ../killed.txt || { cat ../killed.txt; echo "FAIL: no clear message"; exit 1; }
NP="2 ${extra[*]}" ./resume.sh > run2.out 2>&1 || { tail -20 run2.out; echo "FAIL: resume.sh"; exit 1; }
"$jamscope" import . --out ../resumed.h5 > ../import.txt 2>&1 || { cat ../import.txt; echo "FAIL: import"; exit 1; }
python3 - <<'PY' || exit 1
import json, re
m = json.load(open("jamscope-export.json"))
steps, ce = m["steps"], None
deck = open("in.jamscope").read()
ce = int(re.search(r"dump\s+particles grains custom (\d+)", deck).group(1))
se = int(re.search(r"fix\s+signals all print (\d+)", deck).group(1))
text = open("../import.txt").read()
got = re.search(r"(\d+) particle frames, (\d+) contact frames .*?, (\d+) wall-signal samples", text)
frames, samples = int(got.group(1)), int(got.group(3))
want_frames, want_samples = steps // ce + 1, steps // se + 1
print(f"resumed run: {frames} particle frames (uninterrupted: {want_frames}), {samples} signal samples ({want_samples})")
ok = frames == want_frames and samples == want_samples and "repeating the previous step" in text
print("PASS: the resumed LAMMPS run imports whole" if ok else "FAIL")
raise SystemExit(0 if ok else 1)
PY
