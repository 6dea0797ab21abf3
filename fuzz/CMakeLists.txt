# Fuzz harnesses (fuzz/README.md). Each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput and is
# built one of two ways:
#   - normally (any compiler): linked with replay_main.cpp and registered as the test
#     fuzz_replay.<name>, which runs every file in corpus/<name> through it: CI replays the
#     corpus in the Release and the sanitizer builds;
#   - WAVERLEY_FUZZ=ON (clang): linked with libFuzzer, for scripts/fuzz.sh.
# A new harness is one more fuzz_<name>.cpp, its corpus/<name>/ and one waverley_fuzz_harness
# line.
if(NOT WAVERLEY_FUZZ)
  add_library(waverley_fuzz_replay_main STATIC replay_main.cpp)
  target_link_libraries(waverley_fuzz_replay_main PRIVATE waverley_flags)
endif()

function(waverley_fuzz_harness name)
  set(target fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp)
  target_link_libraries(${target} PRIVATE ${ARGN} waverley_flags)
  if(WAVERLEY_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${target} PRIVATE waverley_fuzz_replay_main)
    add_test(NAME fuzz_replay.${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz)
  endif()
endfunction()

waverley_fuzz_harness(mission waverley_protocol)
waverley_fuzz_harness(vessel waverley_protocol)
waverley_fuzz_harness(replan waverley_protocol)
waverley_fuzz_harness(telemetry waverley_protocol)
waverley_fuzz_harness(command waverley_protocol)
if(WAVERLEY_BUILD_SHORESIDE)
  # Chao / OP text (solver) and the matrix JSON (planner).
  waverley_fuzz_harness(top waverley_planner waverley_solver)
  # Raw HTTP requests through the server in process (Server::answer_raw).
  waverley_fuzz_harness(http_request waverley_server)
endif()
