# The memory test of `jamscope analyse`: a 1.3 GB dump written frame by frame, analysed
# under /usr/bin/time; its peak RSS must stay below 25 % of the file. scripts/bench-memory
# measures three sizes for docs/analysis.md.
add_executable(write_big_dump write_big_dump.cpp)
target_link_libraries(write_big_dump PRIVATE jamscope::schema)
if(TARGET jamscope)
  add_test(NAME memory_bounded_analyse
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/memory_bounded.sh $<TARGET_FILE:write_big_dump> $<TARGET_FILE:jamscope>
            ${CMAKE_CURRENT_BINARY_DIR}/big 0.25 20000 200 250 40000)
  set_tests_properties(memory_bounded_analyse PROPERTIES PASS_REGULAR_EXPRESSION "PASS: bounded memory"
    TIMEOUT 900 COST 60)  # started first: the longest test; its peak RSS does not depend on what runs beside it
endif()
