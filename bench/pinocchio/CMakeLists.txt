# The Pinocchio speed reference: NOT part of pdtrack's build (it depends on
# PyPI's `pin`). tools/pinocchio_bench.sh configures it with
#   CMAKE_PREFIX_PATH = <pdtrack install tree>;<site-packages>/cmeel.prefix
cmake_minimum_required(VERSION 3.22)
project(pdtrack_pinocchio_bench LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pdtrack CONFIG REQUIRED)
find_package(pinocchio CONFIG REQUIRED)
find_package(benchmark REQUIRED)

get_filename_component(PDTRACK_BENCH_DIR ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
# Two builds of the same benchmark, each timing ours against one Pinocchio:
#  pinocchio_bench          Pinocchio's templates compiled here, with the same
#                           compiler and flags as pdtrack (header-only use);
#  pinocchio_bench_shipped  the algorithms precompiled in the wheel's
#                           libpinocchio_default (explicit instantiations).
foreach(variant headers shipped)
  set(target pinocchio_bench)
  set(pin_target pinocchio::pinocchio_headers)
  if(variant STREQUAL "shipped")
    set(target pinocchio_bench_shipped)
    set(pin_target pinocchio::pinocchio_default)
  endif()
  add_executable(${target} main.cpp pinocchio_model.cpp ${PDTRACK_BENCH_DIR}/bench_support.cpp)
  # The RNEA is internal to the library: its headers come from the source tree.
  target_include_directories(${target} PRIVATE ${PDTRACK_BENCH_DIR} ${PDTRACK_BENCH_DIR}/../plugin/src)
  target_link_libraries(${target} PRIVATE pdtrack::pdtrack ${pin_target} benchmark::benchmark)
  target_compile_definitions(${target} PRIVATE PDTRACK_PINOCCHIO_VARIANT="${variant}"
    PDTRACK_SOURCE_DIR="${PDTRACK_BENCH_DIR}/.." PDTRACK_SHARED_DIR="${PDTRACK_BENCH_DIR}/../../shared")
endforeach()
