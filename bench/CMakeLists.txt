# Benchmark programs (numbers go to docs/performance.md; never timed assertions in tests).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(BENCH_SOURCES)
  add_executable(waverley-bench ${BENCH_SOURCES})
  target_link_libraries(waverley-bench PRIVATE waverley_protocol waverley_energy waverley_optimisation waverley_solver CLI11::CLI11 Threads::Threads
                        waverley_flags)
endif()
