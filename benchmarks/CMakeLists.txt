# Google Benchmark harness (scripts/benchmark.sh builds and runs it). Outside the test suite; enabled with
# -DEMBEVO_BUILD_BENCHMARKS=ON. Needs Debian's libbenchmark-dev (Google Benchmark 1.7).
#   bench_components: tile coding, RBF potential, one Sarsa(lambda) step (include/embevo)
#   bench_survival:   one arena step, a whole run, runs over threads (examples/survival)
#   bench_math:       the C library's exp, log, sincos, atan2 against embevo::math's portable ones
#   bench_mountain_car: Sarsa(lambda) steps per second on Mountain Car, exact and with trace cutoffs
#   mountain_car_curve (no Google Benchmark): Mountain Car's learning curve, exact and with trace cutoffs
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

if(NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "embevo benchmarks: CMAKE_BUILD_TYPE is '${CMAKE_BUILD_TYPE}', not Release; the figures will "
                  "not be representative")
endif()

foreach(name components survival math mountain_car)
  add_executable(bench_${name} ${name}.cpp)
  # The survival headers are included as "survival/...".
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(bench_${name} PRIVATE embevo::embevo embevo_settings benchmark::benchmark Threads::Threads)
  # arena_step_evolved reads the golden test's evolved population.
  target_compile_definitions(bench_${name} PRIVATE EMBEVO_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
endforeach()

add_executable(mountain_car_curve mountain_car_curve.cpp)
target_link_libraries(mountain_car_curve PRIVATE embevo::embevo embevo_settings)
