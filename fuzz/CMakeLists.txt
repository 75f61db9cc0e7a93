# libFuzzer targets (clang only; opt-in SMCSYNTH_BUILD_FUZZ): the design-file parser, the
# matrix-literal parser and the gains.json loader. smcsynth_synth, where they live, is
# instrumented for coverage (-fsanitize=fuzzer-no-link, synth/CMakeLists.txt); each target
# links libFuzzer's main. Each target is a CTest test (label "fuzz") that fuzzes for
# SMCSYNTH_FUZZ_SECONDS from its seed corpus (fuzz/README.md); scripts/fuzz.sh runs longer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SMCSYNTH_BUILD_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(SMCSYNTH_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs as a CTest test")

function(smcsynth_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE smcsynth::synth)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  smcsynth_strict(${name})
endfunction()

smcsynth_fuzzer(design_file_fuzzer)
smcsynth_fuzzer(matrix_fuzzer)
smcsynth_fuzzer(gains_json_fuzzer)

# Registered whether or not the unit tests are built (the fuzz build needs only these).
foreach(_t design_file matrix gains_json)
  add_test(NAME fuzz.${_t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${_t}_fuzzer> ${_t}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${_t} ${SMCSYNTH_FUZZ_SECONDS})
  # COST: scheduled first, so the fuzzers overlap the long unit tests instead of trailing them.
  set_tests_properties(fuzz.${_t} PROPERTIES LABELS fuzz TIMEOUT 900 COST 10000)
endforeach()
