cmake_minimum_required(VERSION 3.20)
project(jamfarm VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# -O3 without -march=native by default: a binary built on one node of a cluster
# must run on the others, and FMA contraction would change results between builds.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(JAMFARM_NATIVE "Tune for this CPU (-march=native)" OFF)
if(JAMFARM_NATIVE)
  add_compile_options(-march=native)
endif()
# Same numbers on every build of one source: no fused multiply-add contraction.
add_compile_options(-ffp-contract=off)
# sqrt without errno, so loops over it vectorise; results are unchanged.
add_compile_options(-fno-math-errno)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
# MPI (OpenMPI) is optional: AUTO uses it when found, ON requires it, OFF skips it.
set(JAMFARM_MPI AUTO CACHE STRING "Build the MPI farm: AUTO, ON or OFF")
set(JAMFARM_WITH_MPI OFF)
if(NOT JAMFARM_MPI STREQUAL "OFF")
  if(JAMFARM_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(JAMFARM_WITH_MPI ON)
  endif()
endif()
message(STATUS "jamfarm: MPI farm ${JAMFARM_WITH_MPI}")

set(JAMFARM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

function(jamfarm_library name)
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${JAMFARM_WARNINGS})
endfunction()

add_subdirectory(engine)
add_subdirectory(protocols)
add_subdirectory(catalog)
add_subdirectory(scheduler)
add_subdirectory(aggregator)
add_subdirectory(app)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
