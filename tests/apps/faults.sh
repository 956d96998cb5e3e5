# Faults of the machine, not of the input, on the shortened smoke case:
#   1. a file-size limit (ulimit -f) in the middle of a dump run,
#   2. a full file system (a small tmpfs; needs root to mount, else skipped with a note)
#      in the middle of a dump run, and then in the middle of an analysis,
#   3. read-only output folders for simulate, analyse, run, study and pool.
# A stopped run: exit 2, one error naming the cause and the resume command, no temporary
# checkpoint left, a dump that `analyse` reads; then --resume with room again ends in the
# same state (digest) and the same dump counts as a run never stopped. An analysis that
# meets a full disk leaves no summary.json and no temporaries. A read-only folder is
# refused before any work (in well under a second), naming the folder, creating nothing.
set -u
jamscope=$1; dir=$2; shift 2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
mounts=()
cleanup() { for m in "${mounts[@]}"; do umount "$m" 2>/dev/null; done; }
trap cleanup EXIT

"$jamscope" simulate --quiet "$@" --out "$dir/ref.h5" > "$dir/ref.txt" 2>&1 || { cat "$dir/ref.txt"; fail "reference run"; }
ref=$(grep -o 'digest [0-9a-f]*' "$dir/ref.txt")
refc=$(grep -o '[0-9]* particle frames.*wall samples' "$dir/ref.txt")
case_args=("$@")

# stopped_run LOG DUMP CAUSE: the checks on a run stopped by a fault, then its resume.
stopped_run() {
  local log=$1 dump=$2 cause=$3 status=$4
  cat "$log"
  [ "$status" -eq 2 ] || fail "exit status $status, expected 2"
  [ "$(grep -c 'error:' "$log")" -eq 1 ] || fail "expected exactly one error line"
  grep -q "$cause" "$log" || fail "the cause ($cause) is not named"
  grep -q -- "--out $dump --resume" "$log" || fail "no resume command"
  ! ls -A "$(dirname "$dump")" | grep -q '\.tmp' || fail "a temporary file was left: $(ls -A "$(dirname "$dump")" | grep '\.tmp')"
  "$jamscope" analyse "$dump" --out "$dir/analysis-of-stopped" > "$dir/analysis-of-stopped.txt" 2>&1 ||
    { cat "$dir/analysis-of-stopped.txt"; fail "the dump left by the stopped run is not readable"; }
}
# resume_matches DUMP LABEL: --resume with room again ends where the uninterrupted run did.
resume_matches() {
  local dump=$1 log=$1.resume.txt got gotc
  "$jamscope" simulate --quiet "${case_args[@]}" --out "$dump" --resume > "$log" 2>&1 || { cat "$log"; fail "resume"; }
  got=$(grep -o 'digest [0-9a-f]*' "$log"); gotc=$(grep -o '[0-9]* particle frames.*wall samples' "$log")
  [ "$got" = "$ref" ] || fail "$2: resumed final state $got, uninterrupted $ref"
  [ "$gotc" = "$refc" ] || fail "$2: resumed dump $gotc, uninterrupted $refc"
  echo "$2: stopped, readable, resumed bit-exact ($got; $gotc)"
}

# 1. ulimit -f: 1200 KiB, most of the way through the 1.9 MB dump.
mkdir -p "$dir/limit"
( ulimit -f 1200; exec "$jamscope" simulate --quiet "$@" --out "$dir/limit/run.h5" ) > "$dir/limit.txt" 2>&1
stopped_run "$dir/limit.txt" "$dir/limit/run.h5" "File too large" $?
resume_matches "$dir/limit/run.h5" "file-size limit"

# 2. A full file system.
mkdir -p "$dir/full"
if mount -t tmpfs -o size=1600k tmpfs "$dir/full" 2>/dev/null; then
  mounts+=("$dir/full")
  "$jamscope" simulate --quiet "$@" --out "$dir/full/run.h5" > "$dir/full.txt" 2>&1
  stopped_run "$dir/full.txt" "$dir/full/run.h5" "No space left on device" $?
  mount -o remount,size=64m "$dir/full" || fail "remount"
  resume_matches "$dir/full/run.h5" "full disk"
  # The analysis of the reference run into a 200 KiB file system: its figures do not fit.
  mkdir -p "$dir/small"
  mount -t tmpfs -o size=200k tmpfs "$dir/small" && mounts+=("$dir/small") || fail "mount"
  "$jamscope" analyse "$dir/ref.h5" --out "$dir/small/analysis" > "$dir/small.txt" 2>&1
  status=$?
  cat "$dir/small.txt"
  [ $status -eq 2 ] || fail "analyse on a full disk: exit $status, expected 2"
  grep -q "No space left on device" "$dir/small.txt" || fail "analyse does not name the cause"
  [ -z "$(ls -A "$dir/small/analysis")" ] || fail "analyse left files: $(ls -A "$dir/small/analysis")"
  echo "full disk during analyse: refused, nothing left"
else
  echo "note: cannot mount a tmpfs here (root only): the full-disk cases are skipped"
fi

# 3. Read-only output folders: a read-only tmpfs as root (root writes through chmod), else chmod.
ro=$dir/ro
mkdir -p "$ro"
if mount -t tmpfs -o ro,size=64k tmpfs "$ro" 2>/dev/null; then
  mounts+=("$ro")
else
  chmod a-w "$ro"
fi
"$jamscope" analyse "$dir/ref.h5" --out "$dir/an" > /dev/null 2>&1 || fail "analysis for pool"
mkdir -p "$dir/an2" && cp -r "$dir/an/." "$dir/an2/"
for c in "simulate --quiet $* --out $ro/run.h5" "analyse $dir/ref.h5 --out $ro" "analyse $dir/ref.h5 --out $ro/analysis" \
         "run --preset smoke --out $ro/case" "study --preset smoke --gaps 300e-6 --bases rough --out $ro" \
         "pool $dir/an $dir/an2 --out $ro/pooled"; do
  start=$(date +%s%N)
  # shellcheck disable=SC2086
  "$jamscope" $c > "$dir/ro.txt" 2>&1
  status=$?
  took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
  [ $status -eq 2 ] || { cat "$dir/ro.txt"; fail "jamscope $c: exit $status, expected 2"; }
  grep -q "error: $ro" "$dir/ro.txt" || { cat "$dir/ro.txt"; fail "jamscope $c: the folder is not named"; }
  [ $took_ms -lt 1000 ] || fail "jamscope $c: refused after $took_ms ms, not before the work"
  [ -z "$(ls -A "$ro")" ] || fail "jamscope $c: created $(ls -A "$ro")"
  echo "read-only: jamscope ${c%% *}: $(grep error: "$dir/ro.txt") ($took_ms ms)"
done
echo "PASS: faults handled"
