cmake_minimum_required(VERSION 3.25)
project(gearsim VERSION 0.2.0 LANGUAGES CXX)

# options are namespaced so a parent project can tell them apart
option(GEARSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(GEARSIM_BUILD_BENCH "Build the benchmark programs" ON)
option(GEARSIM_WERROR "Treat our own warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(SUNDIALS REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

set(GEARSIM_WARNINGS -Wall -Wextra -Wpedantic)
if(GEARSIM_WERROR)
  list(APPEND GEARSIM_WARNINGS -Werror)
endif()

# the library: plant, integrators, metrics, experiments, io
add_library(gearilc
  src/config/config.cpp
  src/config/key_table.cpp
  src/config/docs.cpp
  src/model/params.cpp
  src/model/plant.cpp
  src/model/contact_law.cpp
  src/integrate/trace.cpp
  src/integrate/integrator.cpp
  src/integrate/segment_driver.cpp
  src/integrate/cvode_stepper.cpp
  src/integrate/rk4_stepper.cpp
  src/metrics/metrics.cpp
  src/experiments/trial.cpp
  src/experiments/ablate.cpp
  src/experiments/learning.cpp
  src/experiments/perturb.cpp
  src/experiments/batch.cpp
  src/experiments/compare.cpp
  src/io/output_stage.cpp
  src/io/trace_h5.cpp
  src/io/trace_csv.cpp
  src/io/batch_folder.cpp
  src/io/summary_json.cpp
  src/io/reference.cpp
)
add_library(gearilc::gearilc ALIAS gearilc)
target_include_directories(gearilc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
# HDF5's C++ headers are system headers: keep their warnings out of ours
target_include_directories(gearilc SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(gearilc PUBLIC
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunnonlinsolfixedpoint_shared
  Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json ${HDF5_LIBRARIES} Threads::Threads)
target_compile_options(gearilc PRIVATE ${GEARSIM_WARNINGS})
configure_file(include/gearilc/version.hpp.in generated/gearilc/version.hpp @ONLY)
# the published reference figures, one data file for the C++ code and scripts/plot.py
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/reference.json GEARSIM_REFERENCE_JSON)
configure_file(include/gearilc/reference_data.hpp.in generated/gearilc/reference_data.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/reference.json)

# the command-line tool: one file per subcommand
add_executable(gearsim
  apps/gearsim/main.cpp
  apps/gearsim/cmd_run.cpp
  apps/gearsim/cmd_ablate.cpp
  apps/gearsim/cmd_perturb.cpp
  apps/gearsim/cmd_merge.cpp
  apps/gearsim/cmd_compare.cpp
  apps/gearsim/cmd_keys.cpp
)
target_link_libraries(gearsim PRIVATE gearilc::gearilc CLI11::CLI11)
target_compile_options(gearsim PRIVATE ${GEARSIM_WARNINGS})

if(GEARSIM_BUILD_BENCH)
  add_executable(bench_trial bench/bench_trial.cpp)
  target_link_libraries(bench_trial PRIVATE gearilc::gearilc)
  target_compile_options(bench_trial PRIVATE ${GEARSIM_WARNINGS})
endif()

if(GEARSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
