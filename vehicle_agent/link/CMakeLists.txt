# The agent's HTTP link to the shoreside server (cpp-httplib) and the Wi-Fi range model. Links the
# agent library and httplib only: no server, planner or solver code, so the agent binary stays
# small enough for the vehicle's embedded computer.
find_package(PkgConfig REQUIRED)
# Debian ships cpp-httplib as a compiled library with a pkg-config file but no CMake package.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

file(GLOB AGENT_LINK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(waverley_agent_link STATIC ${AGENT_LINK_SOURCES})
target_include_directories(waverley_agent_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(waverley_agent_link PUBLIC waverley_agent PkgConfig::HTTPLIB
                      Threads::Threads PRIVATE waverley_flags)
# httplib's client parses URLs with std::regex: the same GCC 12 false positive under sanitizers.
waverley_regex_sanitizer_workaround(waverley_agent_link)
