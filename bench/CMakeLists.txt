# Opt-in benchmarks (SMCSYNTH_BUILD_BENCH=ON); nothing here is registered with CTest.
# runtime_bench: one Google Benchmark per runtime controller's step() and per C API step,
# with an allocation counter. Run through bench/run_runtime_bench.sh (Release build).
find_package(benchmark REQUIRED)

add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE smcsynth::runtime benchmark::benchmark)
# The seed-004 gain fixture of the runtime tests (tests/runtime/electropneumatic_fixture.hpp).
target_include_directories(runtime_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
smcsynth_strict(runtime_bench)

# synthesis_growth_bench: LMI (common Lyapunov function of N vertices) and DARE solve times on
# problems read from a file, run through bench/synthesis_growth_bench.py against CVXOPT and SciPy.
if(NOT SMCSYNTH_RUNTIME_ONLY)
  add_executable(synthesis_growth_bench synthesis_growth_bench.cpp)
  target_link_libraries(synthesis_growth_bench PRIVATE smcsynth::synth)
  smcsynth_strict(synthesis_growth_bench)
endif()
