# CLI smoke tests: every command answers --help with an example; bad input
# exits non-zero with a message naming the file and the key.
function(jamscope_cli_test name)
  cmake_parse_arguments(T "" "PASS;FAIL" "ARGS" ${ARGN})
  add_test(NAME cli_${name} COMMAND jamscope ${T_ARGS} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(T_PASS)
    set_tests_properties(cli_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${T_PASS}")
  endif()
  if(T_FAIL)
    set_tests_properties(cli_${name} PROPERTIES WILL_FAIL ON)
  endif()
endfunction()

jamscope_cli_test(help ARGS --help PASS "Examples:.*jamscope demo")
jamscope_cli_test(simulate_help ARGS simulate --help PASS "Examples:.*jamscope simulate --config")
jamscope_cli_test(demo_help ARGS demo --help PASS "Examples:.*jamscope demo --out")
jamscope_cli_test(analyse_help ARGS analyse --help PASS "Examples:")
jamscope_cli_test(simulate_example
  ARGS simulate --quiet --config docs/examples/two_particle_collision.toml --out ${CMAKE_CURRENT_BINARY_DIR}/collision
  PASS "run summary")

# Bad input: the message must name the file and the key; the exit code is non-zero.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_radius.toml
"[run]\nduration = 1e-3\n[domain]\nlower = [0, 0, 0]\nupper = [1e-3, 1e-3, 1e-3]\n"
"[[materials]]\nname = \"sand\"\ndensity = 2650\nyoungs_modulus = 5e7\npoisson_ratio = 0.3\n"
"[[particles]]\nposition = [5e-4, 5e-4, 5e-4]\nradius = -1e-4\nmaterial = \"sand\"\n")
add_test(NAME cli_bad_radius_message
  COMMAND jamscope simulate --quiet --config ${CMAKE_CURRENT_BINARY_DIR}/bad_radius.toml --out ${CMAKE_CURRENT_BINARY_DIR}/bad)
set_tests_properties(cli_bad_radius_message PROPERTIES PASS_REGULAR_EXPRESSION "bad_radius.toml: particles\\[0\\]\\.radius")
add_test(NAME cli_bad_radius_exit
  COMMAND jamscope simulate --quiet --config ${CMAKE_CURRENT_BINARY_DIR}/bad_radius.toml --out ${CMAKE_CURRENT_BINARY_DIR}/bad)
set_tests_properties(cli_bad_radius_exit PROPERTIES WILL_FAIL ON)

# Dump mode (--out RUN.h5): a shortened smoke run writes the dump, its sidecar and checkpoint.
set(JAMSCOPE_SHORT_SMOKE --preset smoke --set spread_length=0.5e-3 --set settle_time=0.002
    --set lift_time=0.002 --set accel_time=0.003)
set(JAMSCOPE_CLI_DUMP ${CMAKE_CURRENT_BINARY_DIR}/smoke.h5)
add_test(NAME cli_simulate_dump
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --out ${JAMSCOPE_CLI_DUMP} --overwrite)
set_tests_properties(cli_simulate_dump PROPERTIES
  PASS_REGULAR_EXPRESSION "run summary.*smoke\\.h5, [0-9.]+ MB: 7 particle frames, 29 contact frames.*smoke\\.xdmf"
  FIXTURES_SETUP jamscope_smoke_dump)
# An existing dump without --overwrite: an error before any work, naming the file.
add_test(NAME cli_simulate_dump_exists_message
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --out ${JAMSCOPE_CLI_DUMP})
set_tests_properties(cli_simulate_dump_exists_message PROPERTIES
  PASS_REGULAR_EXPRESSION "error: .*smoke\\.h5: already exists \\(pass --overwrite"
  FIXTURES_REQUIRED jamscope_smoke_dump)
add_test(NAME cli_simulate_dump_exists_exit
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --out ${JAMSCOPE_CLI_DUMP})
set_tests_properties(cli_simulate_dump_exists_exit PROPERTIES WILL_FAIL ON FIXTURES_REQUIRED jamscope_smoke_dump)
# A path that cannot be written: an error before any work.
add_test(NAME cli_simulate_dump_unwritable
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --out /nonexistent-jamscope-dir/run.h5)
set_tests_properties(cli_simulate_dump_unwritable PROPERTIES
  PASS_REGULAR_EXPRESSION "error: /nonexistent-jamscope-dir/run\\.h5: cannot write the dump: directory")
add_test(NAME cli_simulate_dump_unwritable_exit
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --out /nonexistent-jamscope-dir/run.h5)
set_tests_properties(cli_simulate_dump_unwritable_exit PROPERTIES WILL_FAIL ON)
# Resuming a finished dump does nothing, and says so.
add_test(NAME cli_simulate_resume_finished
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --out ${JAMSCOPE_CLI_DUMP} --resume)
set_tests_properties(cli_simulate_resume_finished PROPERTIES
  PASS_REGULAR_EXPRESSION "already complete" FIXTURES_REQUIRED jamscope_smoke_dump)
# Other inputs than the checkpoint's are refused.
add_test(NAME cli_simulate_resume_other_inputs
  COMMAND jamscope simulate --quiet ${JAMSCOPE_SHORT_SMOKE} --set seed=2 --out ${JAMSCOPE_CLI_DUMP} --resume)
set_tests_properties(cli_simulate_resume_other_inputs PROPERTIES
  PASS_REGULAR_EXPRESSION "smoke\\.h5\\.checkpoint: expected a checkpoint of these inputs"
  FIXTURES_REQUIRED jamscope_smoke_dump)

# SIGTERM (what Ctrl-C does, sent by a script) mid-run, then --resume: the final state has the
# same digest (every bit of every particle) and the dump the same counts as a run never stopped.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/interrupt_resume.sh
[=[set -u
jamscope=$1; dir=$2; shift 2
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$jamscope" simulate --quiet "$@" --out "$dir/ref.h5" > "$dir/ref.txt" || { cat "$dir/ref.txt"; exit 1; }
"$jamscope" simulate --quiet "$@" --out "$dir/run.h5" > "$dir/first.txt" 2>&1 &
pid=$!
sleep 1.5
kill -TERM $pid
wait $pid
status=$?
cat "$dir/first.txt"
if [ $status -eq 0 ]; then echo "SKIP: the run ended before the signal"; exit 0; fi
[ $status -eq 130 ] || { echo "FAIL: exit status $status after SIGTERM, expected 130"; exit 1; }
grep -q -- "--out $dir/run.h5 --resume" "$dir/first.txt" || { echo "FAIL: no resume hint"; exit 1; }
"$jamscope" simulate --quiet "$@" --out "$dir/run.h5" --resume > "$dir/second.txt" || { cat "$dir/second.txt"; exit 1; }
cat "$dir/second.txt"
ref=$(grep -o 'digest [0-9a-f]*' "$dir/ref.txt"); got=$(grep -o 'digest [0-9a-f]*' "$dir/second.txt")
refc=$(grep -o '[0-9]* particle frames.*wall samples' "$dir/ref.txt"); gotc=$(grep -o '[0-9]* particle frames.*wall samples' "$dir/second.txt")
[ -n "$ref" ] && [ "$ref" = "$got" ] || { echo "FAIL: final state $got, uninterrupted $ref"; exit 1; }
[ "$refc" = "$gotc" ] || { echo "FAIL: dump $gotc, uninterrupted $refc"; exit 1; }
echo "PASS: resumed run matches ($got; $gotc)"
]=])
add_test(NAME cli_simulate_interrupt_resume
  COMMAND bash ${CMAKE_CURRENT_BINARY_DIR}/interrupt_resume.sh $<TARGET_FILE:jamscope>
          ${CMAKE_CURRENT_BINARY_DIR}/interrupt --preset smoke --set spread_length=0.5e-3 --set settle_time=0.002)
# A sanitizer build runs the solver several times slower.
if(JAMSCOPE_SANITIZE)
  set(JAMSCOPE_RESUME_TIMEOUT 900)
else()
  set(JAMSCOPE_RESUME_TIMEOUT 120)
endif()
set_tests_properties(cli_simulate_interrupt_resume PROPERTIES PASS_REGULAR_EXPRESSION "PASS: resumed run matches"
  TIMEOUT ${JAMSCOPE_RESUME_TIMEOUT} COST 16)

# jamscope run / study / import: help with examples; an impossible case is reported without
# stopping the others; a 2 gaps x 2 bases smoke study is interrupted, resumed and reported.
jamscope_cli_test(run_help ARGS run --help PASS "Examples:.*jamscope run")
jamscope_cli_test(study_help ARGS study --help PASS "Examples:.*jamscope study")
jamscope_cli_test(import_help ARGS import --help PASS "Examples:.*jamscope import")
add_test(NAME cli_study_impossible_case
  COMMAND jamscope study ${JAMSCOPE_SHORT_SMOKE} --gaps 300e-6,-1e-4 --bases rough
          --out ${CMAKE_CURRENT_BINARY_DIR}/study_impossible)
set_tests_properties(cli_study_impossible_case PROPERTIES PASS_REGULAR_EXPRESSION
  "gap-100um-rough-seed1: impossible case: .*gap_height: expected a finite value > 0.*1 of 2 cases done, 1 failed"
  TIMEOUT 120)
add_test(NAME cli_study_interrupt_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_resume.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/study_resume)
set_tests_properties(cli_study_interrupt_resume PROPERTIES PASS_REGULAR_EXPRESSION "PASS: study interrupted" TIMEOUT 600
  COST 20)

# The LIGGGHTS example of docs/import.md (tests/data/liggghts): imported, then analysed
# unchanged; its planted short and long force peaks must come out as one of each.
set(JAMSCOPE_LIGGGHTS ${PROJECT_SOURCE_DIR}/tests/data/liggghts)
add_test(NAME cli_import_liggghts_example
  COMMAND jamscope import ${JAMSCOPE_LIGGGHTS}/particles.dump --time-step 1e-5
          --out ${CMAKE_CURRENT_BINARY_DIR}/liggghts.h5 --overwrite
          --pair-contacts ${JAMSCOPE_LIGGGHTS}/pairs.dump
          --pair-columns "x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz fnx fny fnz ftx fty ftz delta"
          --wall-contacts ${JAMSCOPE_LIGGGHTS}/walls.dump --mesh-walls "0=base 1=blade"
          --wall-columns "cpx cpy cpz x y z mesh tri id fx fy fz fnx fny fnz ftx fty ftz delta"
          --signals ${JAMSCOPE_LIGGGHTS}/walls.txt
          --gap-height 1e-4 --blade-speed 5e-3 --blade-thickness 2e-4 --base-type rough --base-top-z 0
          --motion-start-time 0.002 --blade-start-x 1e-4 --layer-x-min 5e-4 --layer-x-max 3.8e-3 --d90 8e-5)
set_tests_properties(cli_import_liggghts_example PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*liggghts\\.h5: 6 particles, 3 particle frames, 3 contact frames \\(21 contacts\\), 1201 wall-signal samples"
  FIXTURES_SETUP jamscope_liggghts_dump)
add_test(NAME cli_analyse_liggghts_example
  COMMAND jamscope analyse ${CMAKE_CURRENT_BINARY_DIR}/liggghts.h5 --out ${CMAKE_CURRENT_BINARY_DIR}/liggghts-analysis)
set_tests_properties(cli_analyse_liggghts_example PROPERTIES
  PASS_REGULAR_EXPRESSION "2 events on base_force_z \\(1 short, 1 long\\).*6 particles, empty 98\\.0"
  FIXTURES_REQUIRED jamscope_liggghts_dump)
# Missing columns are named.
add_test(NAME cli_import_missing_columns
  COMMAND jamscope import ${JAMSCOPE_LIGGGHTS}/particles.dump --time-step 1e-5
          --out ${CMAKE_CURRENT_BINARY_DIR}/liggghts-bad.h5 --overwrite
          --pair-contacts ${JAMSCOPE_LIGGGHTS}/pairs.dump
          --pair-columns "x1 y1 z1 x2 y2 z2 id1 - periodic fx fy fz fnx fny fnz ftx fty - delta")
set_tests_properties(cli_import_missing_columns PROPERTIES
  PASS_REGULAR_EXPRESSION "pairs\\.dump: .*lack.*id2.*ftz")

# notebooks_data: the example notebook runs top to bottom on the example dump and its
# analysis (scripts/deps.sh installs h5py, matplotlib and nbconvert from Debian).
find_program(JAMSCOPE_JUPYTER jupyter)
if(JAMSCOPE_JUPYTER)
  add_test(NAME notebook_example_runs
    COMMAND ${JAMSCOPE_JUPYTER} nbconvert --to notebook --execute jamscope_dump.ipynb
            --output ${CMAKE_CURRENT_BINARY_DIR}/jamscope_dump_executed.ipynb
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/notebooks_data)
  set_tests_properties(notebook_example_runs PROPERTIES ENVIRONMENT "MPLBACKEND=Agg;PYDEVD_DISABLE_FILE_VALIDATION=1"
    TIMEOUT 300)
else()
  message(WARNING "jupyter not found: the notebook test is left out (scripts/deps.sh installs it)")
endif()

# jamscope pool: help with examples; fewer than 2 usable cases is an error (exit 2) that names the
# folder left out, and no pooled.json is written.
jamscope_cli_test(pool_help ARGS pool --help PASS "Examples:.*jamscope pool")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/pool_too_few.sh
[=[set -u
jamscope=$1; dir=$2
rm -rf "$dir" && mkdir -p "$dir/not-an-analysis" || exit 1
"$jamscope" pool "$dir/not-an-analysis" --out "$dir/out" > "$dir/log.txt" 2>&1
status=$?
cat "$dir/log.txt"
[ $status -eq 2 ] || { echo "FAIL: exit status $status, expected 2"; exit 1; }
grep -q "not-an-analysis: left out: no summary.json" "$dir/log.txt" || { echo "FAIL: the folder is not named"; exit 1; }
grep -q "expected at least 2 usable cases, got 0" "$dir/log.txt" || { echo "FAIL: no error"; exit 1; }
[ ! -e "$dir/out/pooled.json" ] || { echo "FAIL: a pooled.json was written"; exit 1; }
echo "PASS: too few cases refused"
]=])
add_test(NAME cli_pool_too_few_cases
  COMMAND bash ${CMAKE_CURRENT_BINARY_DIR}/pool_too_few.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/pool_too_few)
set_tests_properties(cli_pool_too_few_cases PROPERTIES PASS_REGULAR_EXPRESSION "PASS: too few cases refused")

# A file-size limit, a full disk (a small tmpfs, where root may mount one) and read-only
# output folders: one message, nothing half-written, the dump readable, --resume bit-exact.
add_test(NAME cli_faults
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/faults
          ${JAMSCOPE_SHORT_SMOKE})
set_tests_properties(cli_faults PROPERTIES PASS_REGULAR_EXPRESSION "PASS: faults handled" TIMEOUT 300 RUN_SERIAL ON)

# jamscope export lammps: help with an example; what LAMMPS cannot express is refused by
# name before any folder is written; an existing folder is not replaced without --overwrite.
jamscope_cli_test(export_lammps_help ARGS export lammps --help PASS "Examples:.*jamscope export lammps --preset quick")
add_test(NAME cli_export_lammps_friction_limit
  COMMAND jamscope export lammps --preset smoke --set friction_limit=hertz --out ${CMAKE_CURRENT_BINARY_DIR}/export_refused)
set_tests_properties(cli_export_lammps_friction_limit PROPERTIES
  PASS_REGULAR_EXPRESSION "error: --set: friction_limit: the LAMMPS export cannot express \"hertz\": LAMMPS caps friction on .*friction_limit=offset")
add_test(NAME cli_export_lammps_writes_deck
  COMMAND jamscope export lammps --preset smoke --base smooth --out ${CMAKE_CURRENT_BINARY_DIR}/export_deck --overwrite)
set_tests_properties(cli_export_lammps_writes_deck PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*export_deck/ \\(300 particles, [0-9]+ steps" FIXTURES_SETUP jamscope_export_deck)
# The model choices are case keys: the convention reaches the deck's mapping table and its
# manifest (the default's, work_of_adhesion), and a bad word is named.
add_test(NAME cli_case_adhesion_convention
  COMMAND bash -c "\"$1\" export lammps --preset smoke --set adhesion_convention=edem --set rolling_stiffness_factor=2.25 --out \"$2\" --overwrite >/dev/null && grep -h 'read as\\|EPSD2' \"$2\"/README.txt && \"$1\" export lammps --preset smoke --out \"$2\" --overwrite >/dev/null && grep -o '\"surface_energy_convention\": *\"[a-z_]*\"' \"$2\"/jamscope-export.json"
          _ $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/export_edem)
set_tests_properties(cli_case_adhesion_convention PROPERTIES
  PASS_REGULAR_EXPRESSION "read as EDEM's \\(w = 2 Gamma\\): w = 0\\.016.*k_r = 2\\.25 S_n.*\"surface_energy_convention\": *\"work_of_adhesion\"")
add_test(NAME cli_case_adhesion_convention_bad
  COMMAND jamscope run --preset smoke --set adhesion_convention=jkr --out ${CMAKE_CURRENT_BINARY_DIR}/convention_refused)
set_tests_properties(cli_case_adhesion_convention_bad PROPERTIES
  PASS_REGULAR_EXPRESSION "error: --set: adhesion_convention: expected edem or work_of_adhesion, got 'jkr'")
add_test(NAME cli_export_lammps_exists
  COMMAND jamscope export lammps --preset smoke --out ${CMAKE_CURRENT_BINARY_DIR}/export_deck)
set_tests_properties(cli_export_lammps_exists PROPERTIES
  PASS_REGULAR_EXPRESSION "export_deck: already exists \\(pass --overwrite" FIXTURES_REQUIRED jamscope_export_deck)
add_test(NAME cli_import_deck_not_run
  COMMAND jamscope import ${CMAKE_CURRENT_BINARY_DIR}/export_deck --out ${CMAKE_CURRENT_BINARY_DIR}/export_deck.h5)
set_tests_properties(cli_import_deck_not_run PROPERTIES
  PASS_REGULAR_EXPRESSION "particles.dump: missing: the LAMMPS run did not write it" FIXTURES_REQUIRED jamscope_export_deck)

# jamscope layer-image: help with examples; the render of a simulated layer measured back as
# a photo agrees with the analysis within 0.5 point; bad photos and options leave nothing.
jamscope_cli_test(layer_image_help ARGS layer-image --help PASS "Examples:.*jamscope layer-image layer.jpg")
add_test(NAME cli_layer_image_render
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layer_image_render.sh $<TARGET_FILE:jamscope>
          ${PROJECT_SOURCE_DIR}/notebooks_data/smoke-rough-400um/run.h5 ${CMAKE_CURRENT_BINARY_DIR}/layer_image)
set_tests_properties(cli_layer_image_render PROPERTIES PASS_REGULAR_EXPRESSION "PASS: layer-image of the render agrees"
  TIMEOUT 120)

# jamscope repose: help with examples; another code's heap (a LAMMPS text dump, imported)
# measured back at its known angle; no base, a tiny heap and bad options named, nothing written.
jamscope_cli_test(repose_help ARGS repose --help PASS "Examples:.*jamscope repose funnel1/run.h5")
add_test(NAME cli_repose_imported_heap
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repose_cli.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/repose)
set_tests_properties(cli_repose_imported_heap PROPERTIES PASS_REGULAR_EXPRESSION "PASS: repose measured an imported heap"
  TIMEOUT 120)
add_test(NAME cli_repose_funnel_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/funnel_cli.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/funnel)
set_tests_properties(cli_repose_funnel_test PROPERTIES PASS_REGULAR_EXPRESSION
  "PASS: the funnel test ran, resumed and measured its heap" TIMEOUT 300)
jamscope_cli_test(calibrate_help ARGS calibrate --help PASS "Examples:.*jamscope calibrate --vary rolling_friction")
add_test(NAME cli_calibrate_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_cli.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/calibrate)
set_tests_properties(cli_calibrate_smoke PROPERTIES PASS_REGULAR_EXPRESSION
  "PASS: calibrate swept the smoke funnel and resumed" TIMEOUT 300)

# ParaView's XDMF readers on the sidecars of the smoke dump: the XDMF 3 readers on .xdmf,
# the legacy XDMF Reader on .xdmf2, bit-equal to the HDF5 file. Skipped without ParaView.
add_test(NAME paraview_xdmf_readers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_xdmf.sh ${JAMSCOPE_CLI_DUMP})
set_tests_properties(paraview_xdmf_readers PROPERTIES FIXTURES_REQUIRED jamscope_smoke_dump
  PASS_REGULAR_EXPRESSION "PASS: ParaView reads both sidecars" SKIP_RETURN_CODE 77 TIMEOUT 300)

# The MDAnalysis recipe of docs/dump-format.md on the smoke dump. Debian's Python (the one
# with python3-h5py and python3-mdanalysis); skipped without MDAnalysis.
add_test(NAME mdanalysis_recipe
  COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/mdanalysis_recipe.py ${JAMSCOPE_CLI_DUMP})
set_tests_properties(mdanalysis_recipe PROPERTIES FIXTURES_REQUIRED jamscope_smoke_dump
  PASS_REGULAR_EXPRESSION "PASS: MDAnalysis reads the dump" SKIP_RETURN_CODE 77 TIMEOUT 120)

# jamscope report: its help; a folder that is neither a case nor a study; --measured on a
# case folder; a measured-layers CSV with a bad row stops `study` before any case runs.
jamscope_cli_test(report_help ARGS report --help PASS "Examples:.*jamscope report paper-matrix --measured")
jamscope_cli_test(report_not_a_case ARGS report docs
  PASS "docs: neither case.json nor study.json in it")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/measured_bad.csv "base,gap_height,empty_area_fraction\nrough,3e-4,0.6\nRough,3e-4,0.5\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/study_measured_bad.sh [=[
jamscope=$1; dir=$2
rm -rf "$dir/s"
"$jamscope" study --preset smoke --gaps 3e-4 --bases rough --measured "$dir/measured_bad.csv" --out "$dir/s" > "$dir/s.txt" 2>&1 &&
  { echo "FAIL: accepted"; exit 1; }
grep -q "measured_bad.csv:3: column 'base' holds 'Rough', expected rough or smooth" "$dir/s.txt" || { cat "$dir/s.txt"; exit 1; }
[ -e "$dir/s" ] && { echo "FAIL: the study folder was created"; exit 1; }
echo "PASS: a bad measured row stops the study before any case"
]=])
add_test(NAME cli_study_measured_bad_row
  COMMAND bash ${CMAKE_CURRENT_BINARY_DIR}/study_measured_bad.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_study_measured_bad_row PROPERTIES
  PASS_REGULAR_EXPRESSION "PASS: a bad measured row stops the study before any case")

# jamscope report --beside: another study's means in the table and figures, kept for the
# next report; bad folders named.
add_test(NAME cli_report_beside
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_beside.sh $<TARGET_FILE:jamscope>
          ${PROJECT_SOURCE_DIR}/notebooks_data/smoke-rough-400um ${CMAKE_CURRENT_BINARY_DIR}/report_beside)
set_tests_properties(cli_report_beside PROPERTIES PASS_REGULAR_EXPRESSION "PASS: another study drawn beside" TIMEOUT 300)

# C++ tests of the command line's own code.
jamscope_test(apps_tests apps test_analyse_options.cpp test_study_text.cpp test_case_options.cpp LIBS jamscope::cli)
