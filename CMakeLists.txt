cmake_minimum_required(VERSION 3.22)
project(waverley VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WAVERLEY_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(WAVERLEY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WAVERLEY_BUILD_TESTS "Build the GoogleTest suites" ON)
option(WAVERLEY_BUILD_BENCH "Build the benchmark programs" ON)
# OFF: only what runs on the vehicle (protocol, core, the energy model without identification and
# optimisation, the agent, the simulator and the agent program), and neither Ceres nor NLopt is
# needed. The planner, solver, server, CLI and benchmarks are shoreside.
option(WAVERLEY_BUILD_SHORESIDE "Build the shoreside libraries and programs (Ceres, NLopt)" ON)
# ON (clang only; scripts/fuzz.sh): every target is instrumented for libFuzzer, ASan and UBSan,
# and fuzz/ builds the harnesses as libFuzzer programs instead of corpus replays.
option(WAVERLEY_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; see scripts/fuzz.sh)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(cmake/Warnings.cmake)
if(WAVERLEY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WAVERLEY_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  # All code, not only the harnesses, so that libFuzzer sees the parsers' coverage and the
  # sanitizers check them. -fno-sanitize-recover: a UBSan report is a crash libFuzzer keeps.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package found here; nothing is downloaded at build time.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
if(WAVERLEY_BUILD_SHORESIDE)
  find_package(Ceres REQUIRED)
  # Debian's Ceres target is the static libceres.a. Linked statically into a sanitizer build, its
  # code and ours share one copy of each out-of-line Eigen template, compiled both ways, and ASan
  # stops on a buffer one copy allocates and the other frees. The shared library keeps its own.
  if(WAVERLEY_SANITIZE OR WAVERLEY_FUZZ)
    get_target_property(waverley_ceres_static Ceres::ceres IMPORTED_LOCATION_RELEASE)
    string(REGEX REPLACE "\\.a$" ".so" waverley_ceres_shared "${waverley_ceres_static}")
    if(EXISTS "${waverley_ceres_shared}")
      set_target_properties(Ceres::ceres PROPERTIES IMPORTED_LOCATION_RELEASE
                                                    "${waverley_ceres_shared}")
    endif()
  endif()
  find_package(NLopt REQUIRED)
endif()
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)

add_subdirectory(core)
add_subdirectory(protocol)
add_subdirectory(energy_model)
add_subdirectory(vehicle_agent)
add_subdirectory(simulation)
if(WAVERLEY_BUILD_SHORESIDE)
  add_subdirectory(solver)
  add_subdirectory(planner)
  add_subdirectory(flight_model)
  add_subdirectory(mission_sim)
  add_subdirectory(campaign)
  add_subdirectory(server)
  add_subdirectory(cli)
endif()

if(WAVERLEY_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# The fuzz harnesses: corpus replays registered as tests, or (WAVERLEY_FUZZ) libFuzzer programs.
if(WAVERLEY_BUILD_TESTS OR WAVERLEY_FUZZ)
  add_subdirectory(fuzz)
endif()

if(WAVERLEY_BUILD_BENCH AND WAVERLEY_BUILD_SHORESIDE)
  add_subdirectory(bench)
endif()
