find_package(Catch2 2 REQUIRED)
include(Catch)

# one test file per source file, named after it
add_executable(gearsim_tests
  test_main.cpp
  mesh_test.cpp
  params_test.cpp
  integrator_test.cpp
  metrics_test.cpp
  config_test.cpp
  experiment_test.cpp
  lowpass_test.cpp
  projection_test.cpp
  supervisor_test.cpp
  selection_test.cpp
  learning_test.cpp
  input_response_test.cpp
  random_test.cpp
  perturb_test.cpp
  batch_test.cpp
  pid_test.cpp
)
target_link_libraries(gearsim_tests PRIVATE gearilc::gearilc Catch2::Catch2)
target_compile_definitions(gearsim_tests PRIVATE GEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(gearsim_tests PRIVATE ${GEARSIM_WARNINGS})
catch_discover_tests(gearsim_tests)

# the command line: exit codes, error lines, nothing half-written
add_test(NAME cli_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})

# the batch end to end: GNU parallel shards + merge, kill and resume
add_test(NAME perturb_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/perturb_cli_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})

# the figures and the report (needs numpy, matplotlib, h5py: installed by scripts/bootstrap.sh)
# the python3 first on PATH, the one scripts/bootstrap.sh installs the packages for
find_program(GEARSIM_PYTHON NAMES python3)
if(GEARSIM_PYTHON)
  add_test(NAME plot_report
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
else()
  message(WARNING "no python3 on PATH: the plot_report test is not registered")
endif()
