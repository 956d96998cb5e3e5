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
