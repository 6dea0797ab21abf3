# The shoreside planning server: HTTP/JSON (cpp-httplib), planning job workers and a SQLite
# store, or a PostgreSQL one (libpq) that replicas share. The library holds everything so that
# tests run the real server in-process.
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)
# Debian ships cpp-httplib as a compiled library with a pkg-config file but no CMake package.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The HTTP/1.1 connection layer (epoll loop, request parser, limits): a library of its own, with
# no Eigen and no planner, so that its tests and fuzz harness link only it. Its system headers
# (netdb.h defines a _res macro) must not share a unity batch with Eigen either.
# The bounded worker pool (job_pool.cpp) serves both the HTTP workers and the planning jobs.
file(GLOB HTTP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/http/*.cpp)
add_library(waverley_http STATIC ${HTTP_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/src/job_pool.cpp)
target_include_directories(waverley_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(OpenSSL REQUIRED)
target_link_libraries(waverley_http PUBLIC waverley_protocol PkgConfig::HTTPLIB Threads::Threads
                      PRIVATE OpenSSL::SSL waverley_flags)

file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/job_pool.cpp)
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
# waverley_campaign: POST /v1/campaigns runs the CLI's outcome campaigns as jobs.
target_link_libraries(waverley_server PUBLIC waverley_planner waverley_optimisation
                      waverley_campaign waverley_protocol waverley_http PkgConfig::HTTPLIB SQLite::SQLite3
                      PostgreSQL::PostgreSQL
                      Threads::Threads
                      PRIVATE waverley_flags)

waverley_regex_sanitizer_workaround(waverley_server)
add_executable(waverley-server main.cpp)
target_link_libraries(waverley-server PRIVATE waverley_server CLI11::CLI11 waverley_flags)
