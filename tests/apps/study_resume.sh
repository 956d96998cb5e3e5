#!/usr/bin/env bash
# A 2 gaps x 2 bases study at a shortened smoke size, interrupted (SIGINT, as
# Ctrl-C) once its first case is done and continued by the same command. Checks:
# the interrupted study exits 130 and says how to continue; the rerun skips the
# finished case, resumes the interrupted one from its checkpoint, and ends with
# 4 of 4 cases done; the interrupted case's final state equals that of the same
# case run without interruption; the report embeds every study figure (paper
# Figs. 3-8) and the events table; the JSON and CSV hold one row per case.
#   study_resume.sh JAMSCOPE WORKDIR
set -uo pipefail
jam="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

short=(--preset smoke --set spread_length=0.5e-3 --set settle_time=0.002 --set lift_time=0.002
       --set accel_time=0.003)
args=(study "${short[@]}" --gaps 300e-6,600e-6 --bases rough,smooth --jobs 1 --threads 1)

"$jam" "${args[@]}" --out "$work/s" > "$work/first.log" 2>&1 &
pid=$!
# Wait for one finished case and another one under way (past its first checkpoint).
running_with_checkpoint() {
  for c in "$work"/s/cases/*/; do
    [ -f "$c/run.h5.checkpoint" ] && ! grep -qs '"state": "done"' "$c/case.json" && return 0
  done
  return 1
}
for _ in $(seq 2400); do
  grep -qs '"state": "done"' "$work"/s/cases/*/case.json && running_with_checkpoint && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
cat "$work/first.log"
[ "$rc" -eq 130 ] || fail "the interrupted study exited $rc, expected 130"
grep -q "interrupted: run the same command again" "$work/first.log" || fail "no hint how to continue"
done_first=$(grep -l '"state": "done"' "$work"/s/cases/*/case.json | wc -l)
[ "$done_first" -ge 1 ] && [ "$done_first" -lt 4 ] || fail "$done_first cases done before the interruption"
# The case that was running when the signal came (its checkpoint is there).
stopped=""
for c in "$work"/s/cases/*/; do
  if [ -f "$c/run.h5.checkpoint" ] && ! grep -qs '"state": "done"' "$c/case.json"; then stopped="$c/run.h5.checkpoint"; fi
done

"$jam" "${args[@]}" --out "$work/s" > "$work/second.log" 2>&1
rc=$?
cat "$work/second.log"
[ "$rc" -eq 0 ] || fail "the continued study exited $rc"
grep -qF "($done_first done before" "$work/second.log" || fail "the rerun did not skip the $done_first finished case(s)"
grep -q "4 of 4 cases done, 0 failed" "$work/second.log" || fail "the rerun did not finish all 4 cases"

if [ -n "$stopped" ]; then
  case_dir=$(dirname "$stopped")
  name=$(basename "$case_dir")
  grep -q "resuming" "$case_dir/log.txt" || fail "$name was not resumed from its checkpoint"
  # The same case without interruption: the same final state, bit for bit.
  gap=$(sed -n 's/.*"gap_height": \([^,]*\),.*/\1/p' "$case_dir/case.json")
  base=$(sed -n 's/.*"base": "\([a-z]*\)".*/\1/p' "$case_dir/case.json")
  "$jam" run "${short[@]}" --gap "$gap" --base "$base" --quiet --out "$work/straight" > "$work/straight.log" 2>&1 ||
    fail "the uninterrupted run of $name failed"
  a=$(grep -o 'digest [0-9a-f]*' "$case_dir/log.txt" | tail -1)
  b=$(grep -o 'digest [0-9a-f]*' "$work/straight.log" | tail -1)
  [ -n "$a" ] && [ "$a" = "$b" ] || fail "$name resumed to '$a', uninterrupted to '$b'"
  echo "resumed $name: $a, as the uninterrupted run"
else
  echo "note: the signal came between cases; no case was resumed mid-run"
fi

report="$work/s/report.html"
[ -s "$report" ] || fail "no report"
for caption in "paper Fig. 3" "paper Fig. 4" "paper Fig. 5" "paper Fig. 6" "paper Fig. 7" "paper Fig. 8" \
               "Events of every case"; do
  grep -q "$caption" "$report" || fail "the report lacks '$caption'"
done
images=$(grep -o 'data:image/png;base64' "$report" | wc -l)
[ "$images" -ge 10 ] || fail "the report embeds $images figures, expected at least 10"
grep -q 'src="[^d]' "$report" && fail "the report links a file instead of embedding it"
[ "$(wc -l < "$work/s/study.csv")" -eq 5 ] || fail "study.csv should hold a header and 4 cases"
[ "$(grep -c '"name": "gap' "$work/s/study.json")" -eq 4 ] || fail "study.json should list 4 cases"

# --reanalyse: every finished case analysed again (its dump untouched), then skipped on a rerun;
# --study-scale: once more on one noise sigma, pooled beside.
dump_sum=$(md5sum "$work"/s/cases/*/run.h5 | md5sum)
"$jam" study --reanalyse "$work/s" > "$work/re1.log" 2>&1 || { cat "$work/re1.log"; fail "--reanalyse failed"; }
grep -q "4 cases: 4 analysed, 0 done before" "$work/re1.log" || { cat "$work/re1.log"; fail "--reanalyse did not analyse 4 cases"; }
"$jam" study --reanalyse "$work/s" > "$work/re2.log" 2>&1 || fail "the second --reanalyse failed"
grep -q "4 cases: 0 analysed, 4 done before" "$work/re2.log" || { cat "$work/re2.log"; fail "the rerun of --reanalyse did not skip the 4 cases"; }
[ "$(md5sum "$work"/s/cases/*/run.h5 | md5sum)" = "$dump_sum" ] || fail "--reanalyse changed a dump"
for c in "$work"/s/cases/*/; do [ -s "$c/analysis/layer_mask.png" ] || fail "$c: no layer_mask.png after --reanalyse"; done
"$jam" study --reanalyse "$work/s" --study-scale > "$work/re3.log" 2>&1 || { cat "$work/re3.log"; fail "--study-scale failed"; }
grep -q "study scale sigma" "$work/re3.log" || fail "--study-scale did not say its sigma"
grep -q "study scale: every case analysed with noise sigma" "$work/s/pooled_study_scale/pooled.json" ||
  fail "pooled_study_scale/pooled.json lacks the study scale's note"
for c in "$work"/s/cases/*/; do
  grep -q '"noise"' "$c/analysis_study_scale/summary.json" || fail "$c: no study-scale analysis"
done
"$jam" study --reanalyse "$work/nothing" > "$work/re4.log" 2>&1 && fail "--reanalyse of a missing folder succeeded"
grep -q "not a study folder" "$work/re4.log" || { cat "$work/re4.log"; fail "--reanalyse of a missing folder: no named error"; }
echo "reanalysed 4 cases, skipped them on the rerun, study scale pooled"
echo "PASS: study interrupted after $done_first case(s), resumed, $images figures in the report"
