# Benchmark programs (numbers go to docs/performance.md; never timed assertions in tests).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(BENCH_SOURCES)
  add_executable(waverley-bench ${BENCH_SOURCES})
  target_link_libraries(waverley-bench PRIVATE waverley_protocol waverley_energy waverley_optimisation
                        waverley_solver waverley_mission_sim CLI11::CLI11 Threads::Threads
                        waverley_flags)
  target_compile_definitions(waverley-bench PRIVATE WAVERLEY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# waverley-loadtest: a simulated fleet against a running waverley-server (issue 4's benchmark).
pkg_check_modules(LOADTEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(waverley-loadtest loadtest/loadtest.cpp loadtest/abuse.cpp)
target_link_libraries(waverley-loadtest PRIVATE waverley_protocol PkgConfig::LOADTEST_HTTPLIB
                      CLI11::CLI11 Threads::Threads waverley_flags)
target_compile_definitions(waverley-loadtest PRIVATE
  WAVERLEY_DEFAULT_MISSION="${PROJECT_SOURCE_DIR}/examples/missions/waverley-medium.geojson")
# The server tests run it (a short smoke run), and the replica tests a fleet through nginx, so
# build it with them.
if(TARGET server_tests)
  add_dependencies(server_tests waverley-loadtest)
endif()
if(TARGET replica_tests)
  add_dependencies(replica_tests waverley-loadtest)
endif()
# The CLI tests run the calibration benchmark at small N.
if(TARGET cli_tests AND TARGET waverley-bench)
  add_dependencies(cli_tests waverley-bench)
endif()
