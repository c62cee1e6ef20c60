# A project that uses an installed gearsim: find_package, one trial, the learner.
cmake_minimum_required(VERSION 3.25)
project(gearilc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gearilc 0.2 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gearilc::gearilc)
