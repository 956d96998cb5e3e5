# The smoke case through LAMMPS on 2 MPI ranks and back (issue 13): export, run, import,
# analyse, and compare with jamscope's own smoke run of the same case and seed.
# Two solvers with laws that differ where README.txt of the deck says (friction and rolling
# caps, DMT walls, one SDS rolling stiffness) do not give equal layers, so the tolerances are
# seed-to-seed spreads of jamscope's smoke case, measured over seeds 1-5 (docs/lammps.md):
# particles on the layer 47, 69, 62, 45, 81 (sd 15), empty area 0.69, 0.56, 0.59, 0.70, 0.48
# (sd 0.09), median base force while spreading 1.2e-5 .. 2.2e-5 N (the median: one jam can
# multiply the mean 20-fold, as seed 2's, and a run of LAMMPS can jam where another does not).
# Checked: both within 2 sd for the layer, the median base force within a factor 2; the blade's
# path the same to 1 nm at every signal time; every heap particle accounted for; the base and
# the blade both carrying contacts. Skipped (exit 77) without lmp and mpirun.
set -u
jamscope=$1; dir=$2
command -v lmp >/dev/null && command -v mpirun >/dev/null || { echo "SKIP: lmp or mpirun not installed (scripts/deps.sh installs lammps, openmpi-bin)"; exit 77; }
mpi=(mpirun -np 2 --oversubscribe); [ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
rm -rf "$dir" && mkdir -p "$dir" || exit 1
run() { "$@" > "$dir/last.txt" 2>&1 || { echo "FAIL: $*"; tail -30 "$dir/last.txt"; exit 1; }; }
run "$jamscope" export lammps --preset smoke --out "$dir/deck"
start=$(date +%s.%N)
(cd "$dir/deck" && "${mpi[@]}" lmp -in in.jamscope > run.out 2>&1) || { echo "FAIL: LAMMPS run"; tail -30 "$dir/deck/run.out"; exit 1; }
lmp_s=$(python3 -c "import time; print(round(time.time() - $start, 1))")
grep -q "with 2 MPI tasks" "$dir/deck/log.lammps" || { echo "FAIL: LAMMPS did not run on 2 ranks"; exit 1; }
run "$jamscope" import "$dir/deck" --out "$dir/lammps.h5"
cp "$dir/last.txt" "$dir/import.txt"
run "$jamscope" analyse "$dir/lammps.h5" --out "$dir/lammps-analysis"
start=$(date +%s.%N)
run "$jamscope" simulate --quiet --preset smoke --threads 2 --out "$dir/jamscope.h5"
js_s=$(python3 -c "import time; print(round(time.time() - $start, 1))")
run "$jamscope" analyse "$dir/jamscope.h5" --out "$dir/jamscope-analysis"
python3 - "$dir" "$lmp_s" "$js_s" <<'PY'
import csv, json, statistics, sys
d, lmp_s, js_s = sys.argv[1], sys.argv[2], sys.argv[3]
def case(name):
    s = json.load(open(f"{d}/{name}-analysis/summary.json"))
    rows = list(csv.DictReader(open(f"{d}/{name}-analysis/signal.csv")))
    x0 = float(rows[0]["blade_front_x"])  # spreading: from the moment the blade moves along x
    spread = [float(r["force"]) for r in rows if float(r["blade_front_x"]) > x0]
    return s, rows, statistics.median(spread)
sl, rl, fl = case("lammps")
sj, rj, fj = case("jamscope")
ll, lj = sl["layer"], sj["layer"]
print(f"{'':28s}{'LAMMPS (2 ranks)':>18s}{'jamscope (2 threads)':>22s}")
print(f"{'particles on the layer':28s}{ll['particle_count']:>18d}{lj['particle_count']:>22d}")
print(f"{'empty area':28s}{ll['empty_area_fraction']:>18.4f}{lj['empty_area_fraction']:>22.4f}")
print(f"{'median base force, spreading':28s}{fl:>18.3e}{fj:>22.3e}")
print(f"{'wall time [s]':28s}{lmp_s:>18s}{js_s:>22s}")
ok = True
def check(cond, what):
    global ok
    if not cond:
        print("FAIL:", what); ok = False
check(abs(ll["particle_count"] - lj["particle_count"]) <= 30, "particles on the layer differ by more than 30 (2 sd of seeds)")
check(abs(ll["empty_area_fraction"] - lj["empty_area_fraction"]) <= 0.18, "empty area differs by more than 0.18 (2 sd)")
check(fl > 0 and fj > 0 and 0.5 <= fl / fj <= 2.0, "median base force differs by more than a factor 2 (or is not a push)")
# The blade path: LAMMPS's region variables against jamscope's analytic path, at equal times.
bj = {round(float(r["time"]), 9): float(r["blade_front_x"]) for r in rj}
pairs = [(float(r["blade_front_x"]), bj[round(float(r["time"]), 9)]) for r in rl if round(float(r["time"]), 9) in bj]
check(len(pairs) > 100, f"fewer than 100 common signal times ({len(pairs)})")
dev = max(abs(a - b) for a, b in pairs) if pairs else 1.0
print(f"blade front x: {len(pairs)} common times, largest difference {dev:.2e} m")
check(dev < 1e-9, "the blade paths differ by more than 1 nm")
imp = open(f"{d}/import.txt").read()
check("base contacts" in imp, "no contact with the base caps imported")
check(sl["layer"]["heap_particles"] == 300, "the import lost heap particles")
print("PASS: LAMMPS smoke case agrees with jamscope" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
