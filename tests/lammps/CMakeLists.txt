# LAMMPS as an independent solver (issue 13): the exported deck run by Debian's lmp, its
# contact law on one pair and the smoke case on 2 MPI ranks against jamscope. Skipped, with
# the reason, where lmp or mpirun is missing (scripts/deps.sh installs both).
add_test(NAME lammps_contact_law
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/contact_law.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/contact_law)
set_tests_properties(lammps_contact_law PROPERTIES
  PASS_REGULAR_EXPRESSION "PASS: LAMMPS contact law matches" SKIP_RETURN_CODE 77 TIMEOUT 120)
add_test(NAME lammps_smoke_mpi
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke_mpi.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/smoke_mpi)
# Two ranks and two threads: alone on the machine.
set_tests_properties(lammps_smoke_mpi PROPERTIES
  PASS_REGULAR_EXPRESSION "PASS: LAMMPS smoke case agrees" SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON)
add_test(NAME lammps_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume.sh $<TARGET_FILE:jamscope> ${CMAKE_CURRENT_BINARY_DIR}/resume)
set_tests_properties(lammps_resume PROPERTIES
  PASS_REGULAR_EXPRESSION "PASS: the resumed LAMMPS run imports whole|SKIP: the run ended" SKIP_RETURN_CODE 77
  TIMEOUT 300 RUN_SERIAL ON)
