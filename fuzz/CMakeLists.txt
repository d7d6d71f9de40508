# Fuzz harnesses (docs/reliability.md). Each is built in every build:
#   with MIRAGE_FUZZ=ON (clang), linked with libFuzzer: fuzz/run_fuzzers.sh runs them;
#   otherwise with standalone_main.cc, which runs each input it is given once.
# Either way, ctest runs every harness over its seed corpus (made by mirage-fuzz-seeds from a
# real drive and the real pipeline) and its regression inputs (fuzz/regressions/NAME: inputs that
# once failed, and hand-made hostile ones), so a fixed finding stays fixed.
set(MIRAGE_FUZZERS plan_request hallucinate_request model_file data_file config)
set(plan_request_DEPS mirage::server_lib)
set(hallucinate_request_DEPS mirage::server_lib)
set(model_file_DEPS mirage::proto_convert mirage::planning)
set(data_file_DEPS mirage::data)
set(config_DEPS mirage::server_lib mirage::robot_bridge_core)

add_executable(mirage-fuzz-seeds make_seeds.cc)
target_link_libraries(mirage-fuzz-seeds PRIVATE mirage::robot_bridge_core mirage::robot_bridge_sim
                                                mirage::server_lib mirage::hallucination)
target_compile_definitions(mirage-fuzz-seeds PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mirage_set_warnings(mirage-fuzz-seeds)

set(MIRAGE_FUZZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
if(MIRAGE_BUILD_TESTS)
  add_test(NAME fuzz_seeds
           COMMAND mirage-fuzz-seeds ${MIRAGE_FUZZ_SEEDS}
                   ${PROJECT_SOURCE_DIR}/data/barn/worlds/world_001.txt
                   ${PROJECT_SOURCE_DIR}/data/barn/containment_walls.txt)
  set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds TIMEOUT 300)
endif()

foreach(f ${MIRAGE_FUZZERS})
  add_executable(${f}_fuzzer ${f}_fuzzer.cc)
  target_link_libraries(${f}_fuzzer PRIVATE ${${f}_DEPS})
  target_compile_definitions(${f}_fuzzer PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mirage_set_warnings(${f}_fuzzer)
  if(MIRAGE_FUZZ)
    target_link_options(${f}_fuzzer PRIVATE -fsanitize=fuzzer)
    set(runs_once -runs=0)
  else()
    target_sources(${f}_fuzzer PRIVATE standalone_main.cc)
    set(runs_once)
  endif()
  if(MIRAGE_BUILD_TESTS)
    add_test(NAME fuzz_${f}_corpus
             COMMAND ${f}_fuzzer ${runs_once} ${MIRAGE_FUZZ_SEEDS}/${f}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${f})
    set_tests_properties(fuzz_${f}_corpus PROPERTIES FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300)
  endif()
endforeach()
