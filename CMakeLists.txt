cmake_minimum_required(VERSION 3.20)
# PCL's CMake config needs the C language enabled as well as C++.
project(articulate VERSION 0.1.0 DESCRIPTION "Interactive perception of articulated objects"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# PCL's link interface drags in VTK and Qt, which no stage calls; without --as-needed every
# program would load them at start-up (about a second per CLI call).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  add_link_options(-Wl,--as-needed)
endif()

# Release unless the user asks for something else; we do not override an explicit choice.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ARTICULATE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ARTICULATE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CompilerOptions)
include(Dependencies)
include(ArticulateTargets)

# One static library per stage; a stage exists once its folder has a CMakeLists.txt.
# The order is the dependency order: a stage may only use the ones before it.
set(ARTICULATE_STAGES core io tracking segmentation motion kinematics shape interaction
    pipeline sim eval report)
foreach(stage IN LISTS ARTICULATE_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/CMakeLists.txt)
    add_subdirectory(src/${stage})
  endif()
endforeach()

add_subdirectory(apps)
add_subdirectory(examples)

if(ARTICULATE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARTICULATE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
