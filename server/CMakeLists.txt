# The shoreside planning server: HTTP/JSON (cpp-httplib), a bounded planning job pool and a
# SQLite store. The library holds everything so that tests run the real server in-process.
find_package(SQLite3 REQUIRED)
# Debian ships cpp-httplib as a compiled library with a pkg-config file but no CMake package.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The OpenAPI document is data (server/openapi.json), compiled in.
set(OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_text.cpp)
add_custom_command(
  OUTPUT ${OPENAPI_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${OPENAPI_CPP} -DFILE=${CMAKE_CURRENT_SOURCE_DIR}/openapi.json
          -DNAMESPACE=waverley::server::detail -DFUNCTION=openapi_text
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the OpenAPI document"
  VERBATIM)
add_library(waverley_server STATIC ${SERVER_SOURCES} ${OPENAPI_CPP})
target_include_directories(waverley_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# waverley_optimisation: POST /v1/energy reports the energy-optimal cruise speed as the CLI does.
target_link_libraries(waverley_server PUBLIC waverley_planner waverley_optimisation
                      waverley_protocol PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads
                      PRIVATE waverley_flags)

waverley_regex_sanitizer_workaround(waverley_server)
add_executable(waverley-server main.cpp)
target_link_libraries(waverley-server PRIVATE waverley_server CLI11::CLI11 waverley_flags)
