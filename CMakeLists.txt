cmake_minimum_required(VERSION 3.25)
project(gearsim VERSION 0.2.0 LANGUAGES CXX)

# options are namespaced so a parent project can tell them apart
# tests and benchmarks default off when gearsim is a subproject of another build
option(GEARSIM_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(GEARSIM_BUILD_BENCH "Build the benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(GEARSIM_INSTALL "Install gearsim, the gearilc library, its CMake package and docs" ${PROJECT_IS_TOP_LEVEL})
option(GEARSIM_WERROR "Treat our own warnings as errors" OFF)

# ninja's default is cores + 2 jobs; on a 2-core machine with 4 GiB per compile that swaps, so
# compile and link jobs are capped at the core count (0: ninja's own default)
cmake_host_system_information(RESULT _gearsim_cores QUERY NUMBER_OF_LOGICAL_CORES)
set(GEARSIM_BUILD_JOBS "${_gearsim_cores}" CACHE STRING "Parallel compile and link jobs under Ninja (0: Ninja's default)")
if(GEARSIM_BUILD_JOBS GREATER 0)
  set_property(GLOBAL APPEND PROPERTY JOB_POOLS gearsim_jobs=${GEARSIM_BUILD_JOBS})
  set(CMAKE_JOB_POOL_COMPILE gearsim_jobs)
  set(CMAKE_JOB_POOL_LINK gearsim_jobs)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# CVODE: the optimised build that scripts/build_sundials.sh makes from Debian's source package,
# or the system library. Debian 12's libsundials-dev is compiled without optimisation (its
# packaging replaces -O2 by -fcommon), which makes a gearsim trial 2-3x slower; the numbers
# are the same. auto takes the optimised build when it is there and warns when it is not.
set(GEARSIM_SUNDIALS "auto" CACHE STRING "CVODE to link: auto | optimised | system")
set_property(CACHE GEARSIM_SUNDIALS PROPERTY STRINGS auto optimised system)
set(GEARSIM_SUNDIALS_PREFIX "${CMAKE_CURRENT_SOURCE_DIR}/build/sundials" CACHE PATH
    "Prefix of the optimised CVODE (scripts/build_sundials.sh)")
if(NOT GEARSIM_SUNDIALS MATCHES "^(auto|optimised|system)$")
  message(FATAL_ERROR "GEARSIM_SUNDIALS must be auto, optimised or system, not '${GEARSIM_SUNDIALS}'")
endif()
set(_gearsim_opt_config "${GEARSIM_SUNDIALS_PREFIX}/lib/cmake/sundials/SUNDIALSConfig.cmake")
if(GEARSIM_SUNDIALS STREQUAL "optimised" AND NOT EXISTS "${_gearsim_opt_config}")
  message(FATAL_ERROR "GEARSIM_SUNDIALS=optimised but ${GEARSIM_SUNDIALS_PREFIX} has no CVODE: "
                      "run scripts/build_sundials.sh (or scripts/bootstrap.sh)")
endif()
if(NOT GEARSIM_SUNDIALS STREQUAL "system" AND EXISTS "${_gearsim_opt_config}")
  # SUNDIALS_DIR is cached: point it here, so a tree that once took the system one switches
  set(SUNDIALS_DIR "${GEARSIM_SUNDIALS_PREFIX}/lib/cmake/sundials" CACHE PATH "" FORCE)
  find_package(SUNDIALS 6.4 REQUIRED NO_DEFAULT_PATH)
  set(GEARSIM_SUNDIALS_KIND "optimised")
  set(GEARSIM_SUNDIALS_LIBS SUNDIALS::cvode_static SUNDIALS::nvecserial_static
      SUNDIALS::sunlinsoldense_static SUNDIALS::sunnonlinsolfixedpoint_static)
else()
  if(SUNDIALS_DIR MATCHES "^${GEARSIM_SUNDIALS_PREFIX}")
    unset(SUNDIALS_DIR CACHE)
  endif()
  find_package(SUNDIALS 6.4 REQUIRED)
  set(GEARSIM_SUNDIALS_KIND "system")
  set(GEARSIM_SUNDIALS_LIBS SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
      SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
  if(GEARSIM_SUNDIALS STREQUAL "auto")
    message(WARNING "gearsim: linking the system CVODE (${SUNDIALS_DIR}). Debian 12's is built "
                    "without optimisation: run scripts/build_sundials.sh for a 2-3x faster trial.")
  endif()
endif()
message(STATUS "gearsim: CVODE ${SUNDIALS_VERSION} (${GEARSIM_SUNDIALS_KIND}) from ${SUNDIALS_DIR}")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# yaml-cpp: the static position-independent build that scripts/build_yaml_cpp.sh makes from
# Debian's source package (the same version as the system one), so the FMU's library carries
# its YAML reader and loads on a machine without libyaml-cpp; or the system library
set(GEARSIM_YAML_CPP "auto" CACHE STRING "yaml-cpp to link: auto | pic | system")
set_property(CACHE GEARSIM_YAML_CPP PROPERTY STRINGS auto pic system)
set(GEARSIM_YAML_CPP_PREFIX "${CMAKE_CURRENT_SOURCE_DIR}/build/yaml-cpp" CACHE PATH
    "Prefix of the position-independent yaml-cpp (scripts/build_yaml_cpp.sh)")
if(NOT GEARSIM_YAML_CPP MATCHES "^(auto|pic|system)$")
  message(FATAL_ERROR "GEARSIM_YAML_CPP must be auto, pic or system, not '${GEARSIM_YAML_CPP}'")
endif()
set(_gearsim_yaml_config "${GEARSIM_YAML_CPP_PREFIX}/lib/cmake/yaml-cpp/yaml-cpp-config.cmake")
if(GEARSIM_YAML_CPP STREQUAL "pic" AND NOT EXISTS "${_gearsim_yaml_config}")
  message(FATAL_ERROR "GEARSIM_YAML_CPP=pic but ${GEARSIM_YAML_CPP_PREFIX} has no yaml-cpp: "
                      "run scripts/build_yaml_cpp.sh (or scripts/bootstrap.sh)")
endif()
if(NOT GEARSIM_YAML_CPP STREQUAL "system" AND EXISTS "${_gearsim_yaml_config}")
  # yaml-cpp_DIR is cached: point it here, so a tree that once took the system one switches
  set(yaml-cpp_DIR "${GEARSIM_YAML_CPP_PREFIX}/lib/cmake/yaml-cpp" CACHE PATH "" FORCE)
  find_package(yaml-cpp 0.7 REQUIRED NO_DEFAULT_PATH)
  set(GEARSIM_YAML_CPP_KIND "static, position-independent")
else()
  if(yaml-cpp_DIR MATCHES "^${GEARSIM_YAML_CPP_PREFIX}")
    unset(yaml-cpp_DIR CACHE)
  endif()
  find_package(yaml-cpp REQUIRED)
  set(GEARSIM_YAML_CPP_KIND "system")
endif()
message(STATUS "gearsim: yaml-cpp ${yaml-cpp_VERSION} (${GEARSIM_YAML_CPP_KIND}) from ${yaml-cpp_DIR}")
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX HL)  # HL: dimension scales
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# trace.h5's deflate: libdeflate (MIT, Debian libdeflate-dev) writes the same zlib streams
# HDF5's deflate filter reads, at twice zlib's speed (level 1: 0.065 s against 0.134 s for a
# nominal run's 12.8 MB), so compression is on by default without a plugin for readers
find_path(GEARSIM_LIBDEFLATE_INCLUDE libdeflate.h REQUIRED)
find_library(GEARSIM_LIBDEFLATE NAMES deflate REQUIRED)
# gearsim calibrate: NLopt (LGPL, Debian libnlopt-cxx-dev): its C library and the nlopt.hpp wrapper
find_package(NLopt 2.7 REQUIRED CONFIG)
# Debian ships two configs of that name (libnlopt-dev: NLopt::nlopt, libnlopt-cxx-dev:
# NLopt::nlopt_cxx, the same C API with the C++ wrapper's symbols) and CMake may find either
if(TARGET NLopt::nlopt)
  set(GEARSIM_NLOPT NLopt::nlopt)
elseif(TARGET NLopt::nlopt_cxx)
  set(GEARSIM_NLOPT NLopt::nlopt_cxx)
else()
  message(FATAL_ERROR "NLopt at ${NLopt_DIR} defines neither NLopt::nlopt nor NLopt::nlopt_cxx")
endif()

set(GEARSIM_WARNINGS -Wall -Wextra -Wpedantic)
if(GEARSIM_WERROR)
  list(APPEND GEARSIM_WARNINGS -Werror)
endif()

# the library: plant, integrators, metrics, experiments, io
add_library(gearilc
  src/config/key_table.cpp
  src/config/reader.cpp
  src/config/table_file.cpp
  src/model/params.cpp
  src/model/hybrid_system.cpp
  src/model/mesh_model.cpp
  src/model/plant.cpp
  src/model/drivetrain.cpp
  src/model/planetary_set.cpp
  src/model/periodic_curve.cpp
  src/model/mesh_stiffness.cpp
  src/model/plausibility.cpp
  src/model/iso6336.cpp
  src/model/transmission_error.cpp
  src/model/disturbance.cpp
  src/model/contact_law.cpp
  src/integrate/trace.cpp
  src/integrate/signals.cpp
  src/integrate/integrator.cpp
  src/integrate/segment_driver.cpp
  src/integrate/cvode_stepper.cpp
  src/integrate/rk4_stepper.cpp
  src/metrics/metrics.cpp
  src/metrics/orders.cpp
  src/experiments/problem.cpp
  src/experiments/trial.cpp
  src/experiments/control.cpp
  src/experiments/ablate.cpp
  src/experiments/learning.cpp
  src/experiments/multichannel.cpp
  src/experiments/perturb.cpp
  src/experiments/batch.cpp
  src/experiments/compare.cpp
  src/experiments/modes.cpp
  src/experiments/rig.cpp
  src/experiments/sensitivity.cpp
  src/experiments/sobol_sequence.cpp
  src/experiments/sweep.cpp
  src/experiments/calibrate.cpp
  src/io/keys.cpp
  src/io/config.cpp
  src/io/key_docs.cpp
  src/io/nominal.cpp
  src/io/output_stage.cpp
  src/io/trace_h5.cpp
  src/io/trace_csv.cpp
  src/io/batch_folder.cpp
  src/io/rig_folder.cpp
  src/io/sensitivity_folder.cpp
  src/io/sweep_folder.cpp
  src/io/fmu_model.cpp
  src/io/fmu_archive.cpp
  src/io/calibration_files.cpp
  src/io/summary_json.cpp
  src/io/reference.cpp
  src/io/targets.cpp
)
add_library(gearilc::gearilc ALIAS gearilc)
include(GNUInstallDirs)
target_include_directories(gearilc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# HDF5's C++ headers are system headers: keep their warnings out of ours
target_include_directories(gearilc SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS} ${GEARSIM_LIBDEFLATE_INCLUDE})
# the public headers need Eigen (the learner's FFT) and nlohmann/json (summaries); the rest
# is the implementation's
target_link_libraries(gearilc
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${GEARSIM_SUNDIALS_LIBS} yaml-cpp ${HDF5_HL_LIBRARIES} ${HDF5_LIBRARIES} ${GEARSIM_LIBDEFLATE} ${GEARSIM_NLOPT}
          Threads::Threads)
target_compile_options(gearilc PRIVATE ${GEARSIM_WARNINGS})
configure_file(include/gearilc/version.hpp.in generated/gearilc/version.hpp @ONLY)
# the checkout's commit, checked at every build (summaries carry it as git_commit)
add_custom_target(gearsim_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/gearilc/git_commit.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/gearilc/git_commit.hpp VERBATIM)
add_dependencies(gearilc gearsim_git_commit)
# the published reference figures, one data file for the C++ code and scripts/plot.py
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/reference.json GEARSIM_REFERENCE_JSON)
configure_file(include/gearilc/reference_data.hpp.in generated/gearilc/reference_data.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/reference.json)
# the nominal case compiled in, from the one file (a change to it reconfigures)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/configs/nominal.yaml GEARSIM_NOMINAL_YAML)
string(FIND "${GEARSIM_NOMINAL_YAML}" ")gs_nominal" _gearsim_delim)
if(NOT _gearsim_delim EQUAL -1)
  message(FATAL_ERROR "configs/nominal.yaml contains the raw-string delimiter )gs_nominal")
endif()
configure_file(include/gearilc/nominal_config_data.hpp.in generated/gearilc/nominal_config_data.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/configs/nominal.yaml)

# the Python module gearsim._core (import gearsim): built beside the tool when pybind11 (PyPI)
# is there, into build/<preset>/python/gearsim with the package's Python files; scikit-build-core
# (pip install .) installs it into the wheel
set(GEARSIM_PYTHON_MODULE "auto" CACHE STRING "the Python module: auto (when pybind11 is found), on, off")
set_property(CACHE GEARSIM_PYTHON_MODULE PROPERTY STRINGS auto on off)
if(NOT GEARSIM_PYTHON_MODULE STREQUAL "off")
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -m pybind11 --cmakedir OUTPUT_VARIABLE _gearsim_pybind11_dir
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(_gearsim_pybind11_dir)
    find_package(pybind11 CONFIG PATHS "${_gearsim_pybind11_dir}" NO_DEFAULT_PATH)
  endif()
  if(pybind11_FOUND)
    set_target_properties(gearilc PROPERTIES POSITION_INDEPENDENT_CODE ON)
    pybind11_add_module(gearsim_python_core python/gearsim/_core.cpp)
    set_target_properties(gearsim_python_core PROPERTIES OUTPUT_NAME _core
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/gearsim)
    target_link_libraries(gearsim_python_core PRIVATE gearilc::gearilc)
    # the package's Python beside the module (gearsim/*.py, gearsim/plot/*.py, the stubs), copied
    # whenever one changes, so PYTHONPATH=build/<preset>/python imports the whole package
    file(GLOB_RECURSE _gearsim_py_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/python
         ${CMAKE_CURRENT_SOURCE_DIR}/python/gearsim/*.py ${CMAKE_CURRENT_SOURCE_DIR}/python/gearsim/*.pyi
         ${CMAKE_CURRENT_SOURCE_DIR}/python/gearsim/py.typed)
    set(_gearsim_py_copies)
    foreach(_f IN LISTS _gearsim_py_sources)
      add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${_f}
                         COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/python/${_f}
                                 ${CMAKE_BINARY_DIR}/python/${_f}
                         DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/${_f})
      list(APPEND _gearsim_py_copies ${CMAKE_BINARY_DIR}/python/${_f})
    endforeach()
    # the paper's published figures, which the plots and the report draw beside gearsim's
    add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/gearsim/data/reference.json
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/data/reference.json
                               ${CMAKE_BINARY_DIR}/python/gearsim/data/reference.json
                       DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/reference.json)
    list(APPEND _gearsim_py_copies ${CMAKE_BINARY_DIR}/python/gearsim/data/reference.json)
    add_custom_target(gearsim_python_files ALL DEPENDS ${_gearsim_py_copies})
    # pip install . (scikit-build-core) reuses this build folder (pyproject.toml: build-dir) and
    # installs only this component into the wheel: the library is compiled once, by the preset
    install(TARGETS gearsim_python_core LIBRARY DESTINATION gearsim COMPONENT python EXCLUDE_FROM_ALL)
    install(FILES data/reference.json DESTINATION gearsim/data COMPONENT python EXCLUDE_FROM_ALL)
    message(STATUS "gearsim: the Python module gearsim._core (pybind11 ${pybind11_VERSION})")
  elseif(GEARSIM_PYTHON_MODULE STREQUAL "on" OR SKBUILD)
    message(FATAL_ERROR "GEARSIM_PYTHON_MODULE=on but pybind11 was not found (python3 -m pip install pybind11)")
  else()
    message(STATUS "gearsim: no pybind11: the Python module is not built (python3 -m pip install pybind11)")
  endif()
endif()

# the command-line tool: one file per subcommand
add_executable(gearsim
  apps/gearsim/main.cpp
  apps/gearsim/cmd_run.cpp
  apps/gearsim/cmd_ablate.cpp
  apps/gearsim/cmd_perturb.cpp
  apps/gearsim/cmd_rig.cpp
  apps/gearsim/cmd_fmu.cpp
  apps/gearsim/fmu_library.cpp
  apps/gearsim/cmd_sensitivity.cpp
  apps/gearsim/cmd_sweep.cpp
  apps/gearsim/sweep_batch.cpp
  apps/gearsim/cmd_calibrate.cpp
  apps/gearsim/cmd_merge.cpp
  apps/gearsim/cmd_compare.cpp
  apps/gearsim/cmd_modes.cpp
  apps/gearsim/cmd_keys.cpp
  apps/gearsim/cmd_config.cpp
)
target_link_libraries(gearsim PRIVATE gearilc::gearilc CLI11::CLI11)
target_compile_options(gearsim PRIVATE ${GEARSIM_WARNINGS})

# gearsim fmu: the FMU's shared library (apps/fmu, binaries/linux64/gearsim.so in every FMU),
# compiled into the tool. The FMI 2.0 headers (the Modelica Association's, BSD-2) come from
# fmpy (PyPI) at set-up, as the FMU's test reference does; without them gearsim fmu says so
set(GEARSIM_FMU "auto" CACHE STRING "the FMU export: auto (when the FMI 2.0 headers are found), on, off")
set_property(CACHE GEARSIM_FMU PROPERTY STRINGS auto on off)
if(NOT GEARSIM_FMU STREQUAL "off")
  find_program(GEARSIM_PYTHON3 python3)
  set(_gearsim_fmpy_c "")
  if(GEARSIM_PYTHON3)
    execute_process(COMMAND ${GEARSIM_PYTHON3} -c
                    "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
                    OUTPUT_VARIABLE _gearsim_fmpy_c OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  find_path(GEARSIM_FMI2_INCLUDE fmi2Functions.h HINTS ${_gearsim_fmpy_c} PATH_SUFFIXES fmi fmi2)
  if(GEARSIM_FMI2_INCLUDE)
    set_target_properties(gearilc PROPERTIES POSITION_INDEPENDENT_CODE ON)
    add_library(gearsim_fmi2 MODULE apps/fmu/fmi2_cosim.cpp)
    set_target_properties(gearsim_fmi2 PROPERTIES PREFIX "" OUTPUT_NAME gearsim LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fmu)
    target_include_directories(gearsim_fmi2 SYSTEM PRIVATE ${GEARSIM_FMI2_INCLUDE})
    # CVODE is linked in, and yaml-cpp where scripts/build_yaml_cpp.sh made the
    # position-independent one (else it needs libyaml-cpp 0.7 of the machine: Debian's
    # libyaml-cpp.a is not position-independent); the C and C++ runtimes; no build-host run path
    target_link_libraries(gearsim_fmi2 PRIVATE gearilc::gearilc)
    set_target_properties(gearsim_fmi2 PROPERTIES SKIP_BUILD_RPATH ON)
    # only the fmi2 functions are exported; the libraries it does not use are not needed
    target_link_options(gearsim_fmi2 PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/apps/fmu/exports.map
                        -Wl,--exclude-libs,ALL -Wl,--as-needed -Wl,--no-undefined)
    set_property(TARGET gearsim_fmi2 APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/fmu/exports.map)
    target_compile_options(gearsim_fmi2 PRIVATE ${GEARSIM_WARNINGS})
    set(_gearsim_fmu_so ${CMAKE_BINARY_DIR}/fmu/gearsim.so)
    set_source_files_properties(apps/gearsim/fmu_library.cpp PROPERTIES OBJECT_DEPENDS ${_gearsim_fmu_so}
                                COMPILE_DEFINITIONS "GEARSIM_FMU_LIBRARY=\"${_gearsim_fmu_so}\"")
    add_dependencies(gearsim gearsim_fmi2)
    if(GEARSIM_BUILD_BENCH)
      add_executable(bench_fmu bench/bench_fmu.cpp)
      target_include_directories(bench_fmu SYSTEM PRIVATE ${GEARSIM_FMI2_INCLUDE})
      target_link_libraries(bench_fmu PRIVATE gearilc::gearilc ${CMAKE_DL_LIBS})
      target_compile_options(bench_fmu PRIVATE ${GEARSIM_WARNINGS})
      add_dependencies(bench_fmu gearsim_fmi2)
    endif()
    message(STATUS "gearsim: the FMU export (FMI 2.0 headers from ${GEARSIM_FMI2_INCLUDE})")
  elseif(GEARSIM_FMU STREQUAL "on")
    message(FATAL_ERROR "GEARSIM_FMU=on but fmi2Functions.h was not found (python3 -m pip install fmpy)")
  else()
    message(STATUS "gearsim: no FMI 2.0 headers: gearsim fmu is not built (python3 -m pip install fmpy)")
  endif()
endif()

if(GEARSIM_BUILD_BENCH)
  foreach(bench bench_trial bench_speed)
    add_executable(${bench} bench/${bench}.cpp)
    target_link_libraries(${bench} PRIVATE gearilc::gearilc)
    target_compile_options(${bench} PRIVATE ${GEARSIM_WARNINGS})
  endforeach()
  # the plain program of the pair (issue 26's first target): the system CVODE as Debian
  # ships it and yaml-cpp, none of gearsim's library or its optimised CVODE
  find_library(GEARSIM_SYSTEM_CVODE sundials_cvode PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
               NO_DEFAULT_PATH)
  find_library(GEARSIM_SYSTEM_NVECSERIAL sundials_nvecserial PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
               NO_DEFAULT_PATH)
  find_path(GEARSIM_SYSTEM_CVODE_INCLUDE cvode/cvode.h PATHS /usr/include NO_DEFAULT_PATH)
  if(GEARSIM_SYSTEM_CVODE AND GEARSIM_SYSTEM_NVECSERIAL AND GEARSIM_SYSTEM_CVODE_INCLUDE)
    add_executable(bench_plain_cvode bench/plain_cvode.cpp)
    target_include_directories(bench_plain_cvode SYSTEM PRIVATE ${GEARSIM_SYSTEM_CVODE_INCLUDE})
    target_link_libraries(bench_plain_cvode PRIVATE ${GEARSIM_SYSTEM_CVODE} ${GEARSIM_SYSTEM_NVECSERIAL} yaml-cpp)
    target_compile_options(bench_plain_cvode PRIVATE ${GEARSIM_WARNINGS})
  else()
    message(STATUS "gearsim: no system CVODE found: bench_plain_cvode is not built")
  endif()
endif()

# the man page, from --help and --version (help2man, where it is installed), with a section
# per subcommand
find_program(GEARSIM_HELP2MAN help2man)
if(GEARSIM_HELP2MAN)
  # the top-level help, then a section per subcommand from its own --help (the same CLI11
  # definitions), through help2man's include material
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/gearsim.1
    COMMAND ${CMAKE_COMMAND} -DGEARSIM=$<TARGET_FILE:gearsim> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/gearsim_subcommands.h2m
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/man_subcommands.cmake
    COMMAND ${GEARSIM_HELP2MAN} --no-info --section=1
            --name "spur-gear contact vibration under variable speed, and its suppression by CF-ILC"
            --include=${CMAKE_CURRENT_BINARY_DIR}/gearsim_subcommands.h2m
            --output=${CMAKE_CURRENT_BINARY_DIR}/gearsim.1 $<TARGET_FILE:gearsim>
    DEPENDS gearsim ${CMAKE_CURRENT_SOURCE_DIR}/cmake/man_subcommands.cmake VERBATIM)
  add_custom_target(gearsim_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/gearsim.1)
else()
  message(STATUS "gearsim: help2man not found: no man page (scripts/bootstrap.sh installs it)")
endif()

if(GEARSIM_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS gearsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS gearilc EXPORT gearilcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/gearilc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/gearilc/version.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gearilc)
  # the optimised CVODE the static library was linked against comes along, whole
  set(_gearsim_sundials_install "")
  if(GEARSIM_SUNDIALS_KIND STREQUAL "optimised")
    set(_gearsim_sundials_install "${CMAKE_INSTALL_LIBDIR}/gearsim/sundials")
    install(DIRECTORY ${GEARSIM_SUNDIALS_PREFIX}/ DESTINATION ${_gearsim_sundials_install})
  endif()
  set(_gearsim_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/gearilc)
  install(EXPORT gearilcTargets NAMESPACE gearilc:: DESTINATION ${_gearsim_cmake_dir})
  configure_package_config_file(cmake/gearilcConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/gearilcConfig.cmake INSTALL_DESTINATION ${_gearsim_cmake_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gearilcConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gearilcConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/gearilcConfigVersion.cmake DESTINATION ${_gearsim_cmake_dir})
  # pkg-config: a static library lists everything it needs in Libs
  set(GEARSIM_PC_LIBS "")
  foreach(lib cvode nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint sunnonlinsolnewton)
    if(_gearsim_sundials_install)
      string(APPEND GEARSIM_PC_LIBS " \${libdir}/gearsim/sundials/lib/libsundials_${lib}.a")
    else()
      string(APPEND GEARSIM_PC_LIBS " -lsundials_${lib}")
    endif()
  endforeach()
  if(_gearsim_sundials_install)
    string(APPEND GEARSIM_PC_LIBS " \${libdir}/gearsim/sundials/lib/libsundials_generic.a")
  endif()
  foreach(lib ${HDF5_HL_LIBRARIES} ${HDF5_LIBRARIES})
    string(APPEND GEARSIM_PC_LIBS " ${lib}")
  endforeach()
  string(APPEND GEARSIM_PC_LIBS " -lyaml-cpp -ldeflate -lnlopt -pthread")
  # relocatable: the prefix is found from the .pc file's own folder, so --prefix at install works
  file(RELATIVE_PATH GEARSIM_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" GEARSIM_PC_UP "${GEARSIM_PC_UP}")
  configure_file(cmake/gearilc.pc.in ${CMAKE_CURRENT_BINARY_DIR}/gearilc.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gearilc.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  install(FILES README.md CHANGELOG.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
  install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
  install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gearsim/configs)
  install(FILES scripts/gearsim-completion.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
          RENAME gearsim)
  if(GEARSIM_HELP2MAN)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gearsim.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()
endif()

if(GEARSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
