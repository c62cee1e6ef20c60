find_package(Catch2 2 REQUIRED)
include(Catch)

# one test file per source file, named after it
add_executable(gearsim_tests
  test_main.cpp
  config/key_table_test.cpp
  config/reader_test.cpp
  config/table_file_test.cpp
  model/mesh_test.cpp
  model/params_test.cpp
  model/plausibility_test.cpp
  model/contact_law_test.cpp
  model/hybrid_system_test.cpp
  model/mesh_model_test.cpp
  model/plant_test.cpp
  model/drivetrain_test.cpp
  model/planetary_set_test.cpp
  model/periodic_curve_test.cpp
  model/mesh_stiffness_test.cpp
  model/iso6336_test.cpp
  model/transmission_error_test.cpp
  model/disturbance_test.cpp
  integrate/integrator_test.cpp
  integrate/input_response_test.cpp
  integrate/segment_driver_test.cpp
  integrate/stepped_trial_test.cpp
  integrate/cvode_stepper_test.cpp
  integrate/rk4_stepper_test.cpp
  integrate/trace_test.cpp
  integrate/signals_test.cpp
  integrate/closed_form_test.cpp
  metrics/metrics_test.cpp
  metrics/orders_test.cpp
  learner/lowpass_test.cpp
  learner/projection_test.cpp
  learner/dc_removal_test.cpp
  learner/window_test.cpp
  learner/update_test.cpp
  learner/options_test.cpp
  learner/supervisor_test.cpp
  learner/multichannel_test.cpp
  learner/selection_test.cpp
  experiments/problem_test.cpp
  experiments/trial_test.cpp
  experiments/ablate_test.cpp
  experiments/learning_test.cpp
  experiments/angle_domain_test.cpp
  experiments/multichannel_test.cpp
  experiments/random_test.cpp
  experiments/perturb_test.cpp
  experiments/batch_test.cpp
  experiments/pid_test.cpp
  experiments/compare_test.cpp
  experiments/modes_test.cpp
  experiments/own_gear_test.cpp
  experiments/control_test.cpp
  experiments/rig_test.cpp
  experiments/sensitivity_test.cpp
  experiments/sobol_sequence_test.cpp
  experiments/sweep_test.cpp
  experiments/calibrate_test.cpp
  io/keys_test.cpp
  io/config_test.cpp
  io/config_fuzz_test.cpp
  io/key_docs_test.cpp
  io/nominal_test.cpp
  io/batch_folder_test.cpp
  io/rig_folder_test.cpp
  io/sensitivity_folder_test.cpp
  io/sweep_folder_test.cpp
  io/fmu_model_test.cpp
  io/fmu_archive_test.cpp
  io/calibration_files_test.cpp
  io/output_stage_test.cpp
  io/reference_test.cpp
  io/summary_json_test.cpp
  io/trace_csv_test.cpp
  io/trace_h5_test.cpp
  io/targets_test.cpp
)
target_link_libraries(gearsim_tests PRIVATE gearilc::gearilc Catch2::Catch2 ${HDF5_HL_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(gearsim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the HDF5 tests open the files themselves
target_include_directories(gearsim_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(gearsim_tests PRIVATE GEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(gearsim_tests PRIVATE ${GEARSIM_WARNINGS})
catch_discover_tests(gearsim_tests)

# the tree mirrors the flow: a header and a test for every source file
add_test(NAME layout COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh ${PROJECT_SOURCE_DIR})

# the command line: exit codes, error lines, nothing half-written
add_test(NAME cli_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})

# the bash completion knows every flag of every --help
add_test(NAME completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/completion_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
# a sanitized build (the debug preset): its static library needs the sanitizers in what
# links it, and the Python module needs their runtimes preloaded into the interpreter
string(REGEX MATCHALL "-fsanitize=[^ ]+" _gearsim_sanitizers "${CMAKE_CXX_FLAGS}")
string(JOIN " " _gearsim_sanitizers ${_gearsim_sanitizers})
set(_gearsim_preload "")
if(_gearsim_sanitizers)
  foreach(_rt libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_rt} OUTPUT_VARIABLE _p OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(EXISTS "${_p}")
      list(APPEND _gearsim_preload "${_p}")
    endif()
  endforeach()
  string(JOIN ":" _gearsim_preload ${_gearsim_preload})
endif()
# cmake --install into a temporary prefix, and projects that use it
if(GEARSIM_INSTALL)
  add_test(NAME install_find_package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            "${_gearsim_sanitizers}")
  set_tests_properties(install_find_package PROPERTIES TIMEOUT 900)
endif()
# the README's cluster examples as written: GNU parallel, and a job array on a real
# one-node Slurm started by the test (skipped where slurmctld, slurmd, munge are missing;
# .ci/run installs them); label "cluster" to select or exclude them
add_test(NAME readme_parallel
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/parallel_readme_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
add_test(NAME readme_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/slurm_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(readme_parallel readme_slurm PROPERTIES SKIP_RETURN_CODE 77 LABELS cluster TIMEOUT 600)
# ctest shows no output of a skipped test: say here, once, why readme_slurm will skip
set(_gearsim_slurm_missing "")
foreach(_tool slurmctld slurmd munged sbatch)
  find_program(_gearsim_${_tool}_path ${_tool} PATHS /usr/sbin /sbin)
  if(NOT _gearsim_${_tool}_path)
    list(APPEND _gearsim_slurm_missing ${_tool})
  endif()
endforeach()
if(_gearsim_slurm_missing)
  string(JOIN ", " _gearsim_slurm_missing ${_gearsim_slurm_missing})
  message(STATUS "readme_slurm will be skipped: no ${_gearsim_slurm_missing} (it starts a one-node Slurm of "
                 "Debian's daemons; apt-get install slurmctld slurmd slurm-client munge, as .ci/run does, then "
                 "ctest --preset release -R readme_slurm)")
endif()
# --out never costs a user a file; stdout errors are exit 4
add_test(NAME output_folders
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/output_folder_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
# a full disk (a 2 MiB tmpfs, where mounting one is allowed): exit 4, nothing left, no crash
add_test(NAME full_disk
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/full_disk_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(full_disk PROPERTIES SKIP_RETURN_CODE 77)
# the batch end to end: GNU parallel shards + merge, kill and resume
add_test(NAME perturb_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cmd_perturb_test.sh $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})

# the figures and the report (needs numpy, matplotlib, h5py: installed by scripts/bootstrap.sh)
# the python3 first on PATH, the one scripts/bootstrap.sh installs the packages for
find_program(GEARSIM_PYTHON NAMES python3)
if(GEARSIM_PYTHON)
  # behaviour unchanged: every number of the stored pre-redesign summaries, bit for bit
  add_test(NAME regression_summaries
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/regression/regression_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  # every command's summary.json against docs/summary.schema.json
  add_test(NAME sweep_cli
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/sweep_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  # global sensitivity against SALib (a test-only PyPI reference; skipped without it)
  add_test(NAME sensitivity_cli
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/sensitivity_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sensitivity_cli PROPERTIES SKIP_RETURN_CODE 77)
  # several channels end to end: u_exec/<actuator> in trace.h5 within bounds, joint acceptance
  add_test(NAME multichannel_cli
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/multichannel_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  # the memory rule end to end: no record kept (--kept-records-mib 0), the same files written
  add_test(NAME memory_rule_cli
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/memory_rule_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  # a varied task in the angle domain end to end: every trial's trace.h5 group its own task's
  add_test(NAME angle_domain_cli
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/angle_domain_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  add_test(NAME calibrate_cli
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/calibrate_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  if(TARGET gearsim_python_core)
    add_test(NAME python_api COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_api.py)
    set(_gearsim_py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GEARSIM_EXE=$<TARGET_FILE:gearsim>;GEARSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    if(_gearsim_preload)
      # the interpreter is not sanitized: its leaks are not ours to report
      list(APPEND _gearsim_py_env "LD_PRELOAD=${_gearsim_preload}" "ASAN_OPTIONS=detect_leaks=0")
    endif()
    set_tests_properties(python_api PROPERTIES ENVIRONMENT "${_gearsim_py_env}")
    # the rig learner in a loop with gearsim.simulate as the rig: gearsim run's decisions and inputs
    add_test(NAME rig_cli
      COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/rig_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
    set_tests_properties(rig_cli PROPERTIES ENVIRONMENT "${_gearsim_py_env}")
    # the FMU in fmpy (PyPI) against gearsim.simulate; skipped without fmpy or the FMI headers
    add_test(NAME fmu_cli
      COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/fmu_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
    # the yaml-cpp the build linked: inside the library (pic) or the machine's (system)
    set(_gearsim_yaml_kind system)
    if(GEARSIM_YAML_CPP_KIND MATCHES "position-independent")
      set(_gearsim_yaml_kind pic)
    endif()
    set_tests_properties(fmu_cli PROPERTIES ENVIRONMENT "${_gearsim_py_env};GEARSIM_YAML_CPP_KIND=${_gearsim_yaml_kind}"
                         SKIP_RETURN_CODE 77)
  endif()
  add_test(NAME summary_schema
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/io/summary_schema_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  # trace.h5 as h5py and xarray (h5netcdf) users open it
  add_test(NAME trace_h5_tools
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/io/trace_h5_tools_test.py $<TARGET_FILE:gearsim>)
  add_test(NAME plot_report
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  # every figure: no two texts overlap, no label leaves its axes, legible at column width
  add_test(NAME plot_layout
    COMMAND ${GEARSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_layout_test.py $<TARGET_FILE:gearsim> ${PROJECT_SOURCE_DIR})
  if(_gearsim_preload)
    # python3 -m gearsim.plot imports the package, and so the sanitized module: its runtimes first
    set_tests_properties(plot_report plot_layout PROPERTIES
                         ENVIRONMENT "LD_PRELOAD=${_gearsim_preload};ASAN_OPTIONS=detect_leaks=0")
  endif()
else()
  message(WARNING "no python3 on PATH: the plot_report and plot_layout tests are not registered")
endif()
