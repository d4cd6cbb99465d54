cmake_minimum_required(VERSION 3.25)
project(vivfarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Presets for the usual builds (release, debug, asan, tsan): CMakePresets.json.
include(cmake/sanitizers.cmake)

# Every dependency comes from Debian's packages (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(cppzmq REQUIRED)
find_package(Protobuf REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# Warnings on and clean for the project's own code.
add_library(vivfarm_warnings INTERFACE)
target_compile_options(vivfarm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion -Werror=return-type)
# CI builds with warnings as errors (scripts/test.sh); off by default, so that a newer
# compiler's new warning does not stop a user's build.
option(VIVFARM_WERROR "Treat the project's own warnings as errors" OFF)
if(VIVFARM_WERROR)
  target_compile_options(vivfarm_warnings INTERFACE -Werror)
endif()

# One include root: every include is written from the project's top folder
# ("storage/study_db.hpp"); headers under a room's internal/ are that room's own
# (docs/architecture.md, checked by tests/architecture).
add_library(vivfarm_root INTERFACE)
target_include_directories(vivfarm_root INTERFACE ${PROJECT_SOURCE_DIR})

include(cmake/version.cmake)
# Install folders (bin, share/doc/vivfarm, ...) as GNU and Debian lay them out.
include(GNUInstallDirs)

enable_testing()

# Each part of the system is one folder, listed from the ground up. Every part is
# required: one that fails to configure or build fails the whole build.
foreach(part base solver proto study storage results analysis report coordinator worker launch web cli tests bench)
  add_subdirectory(${part})
endforeach()

include(cmake/farm_tests.cmake)
include(cmake/install.cmake)
# The build's own products, checked (the version header; the install rules).
add_subdirectory(tests/packaging)
