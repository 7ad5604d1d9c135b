cmake_minimum_required(VERSION 3.25)
project(brake-gateway VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "closed-loop deceleration control for metro train brakes on SocketCAN")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)
include(CTest)

find_package(Boost 1.74 REQUIRED)            # Asio is header-only
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the adaptive mode's Kalman filter, fixed-size
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Warnings are errors in our own code only; third-party headers come in as SYSTEM.
add_library(brake_warnings INTERFACE)
target_compile_options(brake_warnings INTERFACE -Wall -Wextra -Werror -Wshadow -Wconversion -Wno-sign-conversion)
# Every program's --version (and so its man page's header).
target_compile_definitions(brake_warnings INTERFACE BRAKE_VERSION="${PROJECT_VERSION}")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(BrakeVcanTest)

# libFuzzer targets in a clang build with sanitizers (scripts/fuzz); else corpus replays.
option(BRAKE_FUZZ "Build the fuzz targets as libFuzzer binaries (clang)" OFF)
# Link-time optimisation in optimised builds: the codec, the controller and the
# plant are separate libraries, and the per-frame and per-step calls between
# them are much of a cycle (measured: brake-sim 10 % faster, the whole cycle 8 %).
# Not with the sanitizers and libFuzzer, which want every call kept.
option(BRAKE_LTO "Link-time optimisation in Release and RelWithDebInfo builds" ON)
if(BRAKE_LTO AND NOT BRAKE_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT lto_supported OUTPUT lto_error LANGUAGES CXX)
  if(lto_supported)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
  else()
    message(STATUS "No link-time optimisation with this toolchain: ${lto_error}")
  endif()
endif()

add_subdirectory(proto)
add_subdirectory(daemon)
add_subdirectory(plant)
add_subdirectory(systemd)
add_subdirectory(man)
add_subdirectory(bench)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
include(BrakePackaging)
