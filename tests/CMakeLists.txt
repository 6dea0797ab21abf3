# The shared reference data (VESSELS.md, the benchmark instances) that some tests read: ../shared
# beside the checkout when it is there, else the snapshot in tests/data/shared.
set(waverley_default_shared "${PROJECT_SOURCE_DIR}/../shared")
if(NOT EXISTS "${waverley_default_shared}/VESSELS.md")
  set(waverley_default_shared "${CMAKE_CURRENT_SOURCE_DIR}/data/shared")
endif()
set(WAVERLEY_SHARED_DIR "${waverley_default_shared}" CACHE PATH
    "Directory with VESSELS.md and benchmarks/ (the project's shared reference data)")
if(NOT EXISTS "${WAVERLEY_SHARED_DIR}/VESSELS.md")
  message(FATAL_ERROR "WAVERLEY_SHARED_DIR=${WAVERLEY_SHARED_DIR} has no VESSELS.md")
endif()

# One GoogleTest executable per module; test files are picked up by folder. Each test is its
# own ctest entry (and process), except the suites named after ONE_PROCESS: each is one ctest
# entry that runs all its tests in one process, because they share a costly per-process setup
# (a SetUpTestSuite that simulates flights, or the navigation-error record that every plan in
# flight mode measures once per process) that would otherwise be paid once per test.
function(waverley_test_suite name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "ONE_PROCESS")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main
                        waverley_flags)
  target_compile_definitions(${name} PRIVATE
    WAVERLEY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WAVERLEY_SHARED_DIR="${WAVERLEY_SHARED_DIR}"
    WAVERLEY_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  set(shared "")
  foreach(suite IN LISTS arg_ONE_PROCESS)
    add_test(NAME ${suite}.all COMMAND ${name} --gtest_filter=${suite}.*)
    # The one-process suites are the longest entries: a high cost makes ctest -j start them first
    # on a fresh clone (no cost data yet), instead of leaving them for the tail.
    set_tests_properties(${suite}.all PROPERTIES COST 1000)
    list(APPEND shared "${suite}.*")
  endforeach()
  if(shared)
    list(JOIN shared ":" shared)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${shared}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

waverley_test_suite(protocol_tests protocol waverley_protocol)
waverley_test_suite(core_tests core waverley_core)
waverley_test_suite(agent_tests agent waverley_agent)
waverley_test_suite(forecast_tests forecast waverley_forecast)
set_source_files_properties(forecast/allocation_counter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
waverley_test_suite(simulation_tests simulation waverley_sim)
# The rest need the shoreside libraries.
if(WAVERLEY_BUILD_SHORESIDE)
  waverley_test_suite(energy_model_tests energy_model waverley_energy waverley_identification
                      waverley_optimisation)
  waverley_test_suite(solver_tests solver waverley_solver waverley_protocol)
  waverley_test_suite(planner_tests planner waverley_planner
                      ONE_PROCESS PlanMission Replan FlightPlan)
  # Some planner tests check the planner's private parts (planner/src/*.hpp) directly.
  target_include_directories(planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
  waverley_test_suite(cli_tests cli waverley_protocol waverley_forecast
                      ONE_PROCESS IdentifyCommand ForecastCommand)
  # The server tests (and the link and acceptance tests, through tests/server/test_server.hpp)
  # validate every answer against /openapi.json with valijson, header-only
  # (scripts/install-deps.sh installs libvalijson-dev). Its templates are slow to compile, so the
  # validator is built once, here, not in every test file that starts a server.
  find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
  add_library(waverley_openapi_validator STATIC support/openapi_validator.cpp)
  target_include_directories(waverley_openapi_validator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/server
                             PRIVATE ${VALIJSON_INCLUDE_DIR})
  target_link_libraries(waverley_openapi_validator PUBLIC waverley_server GTest::gtest
                        PRIVATE waverley_flags)
  waverley_regex_sanitizer_workaround(waverley_openapi_validator)
  waverley_test_suite(server_tests server waverley_server waverley_openapi_validator
                      ONE_PROCESS ServerReplan Commands Telemetry)
  # Replicas on PostgreSQL and the store's contract on both databases: each suite one process,
  # so one throwaway cluster (tests/support/postgres_cluster.hpp) serves all its tests.
  waverley_test_suite(replica_tests replicas waverley_server waverley_openapi_validator
                      ONE_PROCESS Backends/StoreContract Replicas ReplicaKill)
  # A fault-injecting TCP proxy (latency, loss, blackouts) for the link tests: this machine's
  # kernel has no netem (issue 11).
  add_library(waverley_fault_proxy STATIC support/fault_proxy.cpp)
  target_link_libraries(waverley_fault_proxy PUBLIC Threads::Threads PRIVATE waverley_flags)
  # The HTTP link against a real in-process server (the link itself links no server code), and
  # the agent flying the simulated plant through the proxy.
  waverley_test_suite(agent_link_tests agent_link waverley_agent_link waverley_server
                      waverley_openapi_validator waverley_fault_proxy waverley_sim)
  waverley_test_suite(acceptance_tests acceptance waverley_mission_sim waverley_agent_link
                      waverley_server waverley_openapi_validator)
  waverley_test_suite(flight_model_tests flight_model waverley_flight_model waverley_mission_sim)
  # One process: the flights share the navigation-error record and a campaign flown once.
  waverley_test_suite(campaign_tests campaign waverley_campaign ONE_PROCESS Campaign)
  # Identification from logs flown by the agent against the simulated plant.
  waverley_test_suite(identification_tests identification waverley_identification
                      waverley_mission_sim ONE_PROCESS Recovery)
endif()
# The CLI tests and some server tests run the real binaries.
if(TARGET cli_tests)
  # Every program's command-line conventions are checked on its binary (conventions_test.cpp).
  add_dependencies(cli_tests waverley waverley-server waverley-agent)
endif()
if(TARGET server_tests)
  add_dependencies(server_tests waverley-server)
  waverley_regex_sanitizer_workaround(server_tests)
endif()
if(TARGET replica_tests)
  add_dependencies(replica_tests waverley-server)
  waverley_regex_sanitizer_workaround(replica_tests)
endif()
if(TARGET agent_link_tests)
  waverley_regex_sanitizer_workaround(agent_link_tests)
  waverley_regex_sanitizer_workaround(acceptance_tests)
endif()
