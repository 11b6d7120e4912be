find_package(Catch2 2.13 REQUIRED)
# Only the survival example's tests read or write JSON; the library's tests build without it.
find_package(nlohmann_json 3.11 REQUIRED)

# One Catch2 main for every test executable, compiled once.
add_library(embevo_catch_main STATIC main.cpp)
target_link_libraries(embevo_catch_main PUBLIC Catch2::Catch2 embevo::embevo embevo_settings)
# main.cpp holds only Catch2's own implementation, in which GCC 12 with -O2 and the sanitizers reports a false
# -Wmaybe-uninitialized inside <regex>; that one warning stays a warning there (the tests themselves keep -Werror).
target_compile_options(embevo_catch_main PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized>)
target_include_directories(embevo_catch_main PUBLIC ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(embevo_catch_main PUBLIC EMBEVO_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
find_package(Threads REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
target_link_libraries(embevo_catch_main PUBLIC Threads::Threads CLI11::CLI11)

# Tests mirror the headers: tests/<concern>/<component>.cpp tests include/embevo/<concern>/<component>.hpp
# (and tests/survival/... the survival example's headers). Each file is its own executable and ctest test.
file(GLOB_RECURSE EMBEVO_TEST_SOURCES CONFIGURE_DEPENDS
  RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER EMBEVO_TEST_SOURCES EXCLUDE REGEX "^(packaging|support|fuzz|clients)/|/golden/|^survival/programs/")
foreach(source IN LISTS EMBEVO_TEST_SOURCES)
  string(REGEX REPLACE "\\.cpp$" "" name ${source})
  string(REPLACE "/" "_" name "test_${name}")
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE embevo_catch_main)
  if(source MATCHES "^survival/")
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# The config fuzzer's seed corpus (tests/fuzz/corpus/config), replayed through the fuzz target without libFuzzer:
# the target's oracle holds for every seed, in this build and under the sanitizers (tests/fuzz/run.sh fuzzes).
add_executable(test_fuzz_config_corpus fuzz/config_fuzzer.cpp fuzz/replay_main.cpp)
target_include_directories(test_fuzz_config_corpus PRIVATE ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_fuzz_config_corpus PRIVATE embevo::embevo embevo_settings)
add_test(NAME test_fuzz_config_corpus COMMAND test_fuzz_config_corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/config)

# The survival programs run end to end on a tiny size (outputs, determinism across threads, errors).
include(${CMAKE_CURRENT_SOURCE_DIR}/survival/programs.cmake)
# The same programs recording replays, and the replay viewer's browser tests (label viewer).
include(${CMAKE_CURRENT_SOURCE_DIR}/survival/replay/replay_programs.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.cmake)

if(EMBEVO_BUILD_CHECKS)
  # Every public header compiles on its own (it carries its own includes), and two translation units that
  # include all of them link together (no missing inline, no ODR violation).
  file(GLOB_RECURSE EMBEVO_PUBLIC_HEADERS CONFIGURE_DEPENDS
    RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/embevo/*.hpp)
  set(header_sources "")
  foreach(header IN LISTS EMBEVO_PUBLIC_HEADERS)
    string(MAKE_C_IDENTIFIER ${header} id)
    set(generated ${CMAKE_CURRENT_BINARY_DIR}/headers_alone/${id}.cpp)
    file(CONFIGURE OUTPUT ${generated} CONTENT "#include <${header}>\n#include <${header}>\n")
    list(APPEND header_sources ${generated})
  endforeach()
  add_executable(test_headers_alone ${header_sources} support/headers_main.cpp support/headers_second_tu.cpp)
  target_link_libraries(test_headers_alone PRIVATE embevo::embevo embevo_settings)
  add_test(NAME test_headers_alone COMMAND test_headers_alone)

  # The three ways a downstream project consumes embevo: find_package after install, add_subdirectory and
  # FetchContent (from this source tree, nothing downloaded). Each consumer is a project with only Eigen: it
  # configures with nlohmann_json hidden from find_package, and fails if embevo's target or headers bring it.
  set(consumer_dir ${CMAKE_CURRENT_SOURCE_DIR}/packaging/consumer)
  set(pkg_dir ${CMAKE_CURRENT_BINARY_DIR}/packaging)
  add_test(NAME packaging_install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${pkg_dir}/prefix)
  add_test(NAME packaging_find_package COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${consumer_dir} ${pkg_dir}/find_package --build-generator ${CMAKE_GENERATOR}
    --build-options -DEMBEVO_CONSUME=find_package -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DCMAKE_PREFIX_PATH=${pkg_dir}/prefix
    --test-command consumer)
  add_test(NAME packaging_add_subdirectory COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${consumer_dir} ${pkg_dir}/add_subdirectory --build-generator ${CMAKE_GENERATOR}
    --build-options -DEMBEVO_CONSUME=add_subdirectory -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DEMBEVO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    --test-command consumer)
  add_test(NAME packaging_fetchcontent COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${consumer_dir} ${pkg_dir}/fetchcontent --build-generator ${CMAKE_GENERATOR}
    --build-options -DEMBEVO_CONSUME=fetchcontent -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DEMBEVO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    --test-command consumer)
  # Three clients written from the docs alone against the installed package (tests/clients: a custom world under
  # the scheduler, Mountain Car, a naive Algorithm 3 beside SarsaLambda), built in Release whatever this build is
  # (they are programs of a user's, timed in seconds) and run by that project's own ctest.
  add_test(NAME packaging_clients COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/clients ${pkg_dir}/clients --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DCMAKE_PREFIX_PATH=${pkg_dir}/prefix
    --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
  set_tests_properties(packaging_clients PROPERTIES FIXTURES_REQUIRED embevo_installed)
  set_tests_properties(packaging_install PROPERTIES FIXTURES_SETUP embevo_installed)
  set_tests_properties(packaging_find_package PROPERTIES FIXTURES_REQUIRED embevo_installed)
endif()

# embevo::math gives the same bits whatever the instruction set: the fingerprint program built for the baseline and
# with -march=haswell (FMA, AVX2 gathers) prints the same. With GCC, a third build without -ffp-contract=off must
# differ (WILL_FAIL), which shows that the comparison can fail and that the embevo target's flag is what matters.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=haswell EMBEVO_HAVE_MARCH_HASWELL)
set(embevo_cpu_has_fma FALSE)
if(EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo embevo_cpuinfo)
  if(embevo_cpuinfo MATCHES "[ \t]fma[ \t\n]" AND embevo_cpuinfo MATCHES "[ \t]avx2[ \t\n]")
    set(embevo_cpu_has_fma TRUE)
  endif()
endif()
add_executable(math_fingerprint support/math_fingerprint.cpp)
target_link_libraries(math_fingerprint PRIVATE embevo::embevo embevo_settings)
if(EMBEVO_HAVE_MARCH_HASWELL AND embevo_cpu_has_fma)
  add_executable(math_fingerprint_haswell support/math_fingerprint.cpp)
  target_link_libraries(math_fingerprint_haswell PRIVATE embevo::embevo embevo_settings)
  target_compile_options(math_fingerprint_haswell PRIVATE -march=haswell)
  add_test(NAME test_math_same_bits_with_fma COMMAND ${CMAKE_COMMAND} -DFIRST=$<TARGET_FILE:math_fingerprint>
    -DSECOND=$<TARGET_FILE:math_fingerprint_haswell> -P ${CMAKE_CURRENT_SOURCE_DIR}/support/compare_outputs.cmake)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Without the embevo target (whose interface option -ffp-contract=off would come last and win): the headers
    # only, as a user who copies them would compile them.
    add_executable(math_fingerprint_contracted support/math_fingerprint.cpp)
    target_include_directories(math_fingerprint_contracted PRIVATE ${PROJECT_SOURCE_DIR}/include)
    target_compile_features(math_fingerprint_contracted PRIVATE cxx_std_20)
    target_link_libraries(math_fingerprint_contracted PRIVATE embevo_settings)
    # -O2 whatever the build type: GCC fuses only when optimizing (the sanitizer stage builds at -O0).
    target_compile_options(math_fingerprint_contracted PRIVATE -O2 -march=haswell -ffp-contract=fast)
    add_test(NAME test_math_contraction_changes_bits COMMAND ${CMAKE_COMMAND}
      -DFIRST=$<TARGET_FILE:math_fingerprint> -DSECOND=$<TARGET_FILE:math_fingerprint_contracted>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/support/compare_outputs.cmake)
    set_tests_properties(test_math_contraction_changes_bits PROPERTIES WILL_FAIL TRUE)
  endif()
else()
  message(STATUS "embevo: no -march=haswell build of the math fingerprint (compiler or CPU without FMA/AVX2)")
endif()

# The analysis scripts (scripts/*.py) on hand-made inputs, with Debian's python3 (standard library only).
find_program(EMBEVO_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(EMBEVO_DEBIAN_PYTHON)
  add_test(NAME test_analysis_scripts COMMAND ${EMBEVO_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_analysis_scripts.py)
endif()

# Every relative link of README.md and docs/*.md, and every docs/ path named in the sources, resolves
# (scripts/check_links.cmake: CMake alone, no other tool).
add_test(NAME docs_links
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/scripts/check_links.cmake)

# Every line of the C++ sources (include/, examples/, tests/, benchmarks/) is at most 120 columns, a UTF-8 character
# counting as one (scripts/check_line_length.cmake: CMake alone, no other tool).
add_test(NAME source_line_length
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/scripts/check_line_length.cmake)
