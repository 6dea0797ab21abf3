# The shoreside planning server: HTTP/JSON (cpp-httplib), a bounded planning job pool and a
# SQLite store. The library holds everything so that tests run the real server in-process.
find_package(SQLite3 REQUIRED)
# Debian ships cpp-httplib as a compiled library with a pkg-config file but no CMake package.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_server STATIC ${SERVER_SOURCES})
target_include_directories(waverley_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# waverley_optimisation: POST /v1/energy reports the energy-optimal cruise speed as the CLI does.
target_link_libraries(waverley_server PUBLIC waverley_planner waverley_optimisation
                      waverley_protocol PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads
                      PRIVATE waverley_flags)

waverley_regex_sanitizer_workaround(waverley_server)
# The OpenAPI document (src/openapi*.cpp) is built once per process from nested initializer lists, which take the
# optimiser a long time to compile (about 45 s at -O3 against 13 s unoptimised) for no run-time
# gain; it is compiled on its own, unoptimised.
file(GLOB OPENAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/openapi*.cpp)
set_source_files_properties(${OPENAPI_SOURCES} PROPERTIES COMPILE_OPTIONS -O0
                            SKIP_UNITY_BUILD_INCLUSION ON)

add_executable(waverley-server main.cpp)
target_link_libraries(waverley-server PRIVATE waverley_server CLI11::CLI11 waverley_flags)
