# The libFuzzer build of the config fuzzer: a project of its own, configured with clang (tests/fuzz/run.sh):
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz
# The ordinary build replays the seed corpus instead (tests/CMakeLists.txt, test_fuzz_config_corpus).
cmake_minimum_required(VERSION 3.21)
project(embevo_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzzer needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(config_fuzzer config_fuzzer.cpp)
target_compile_features(config_fuzzer PRIVATE cxx_std_20)
target_include_directories(config_fuzzer PRIVATE ${root}/include ${root}/examples ${root}/tests)
target_link_libraries(config_fuzzer PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(config_fuzzer PRIVATE -Wall -Wextra -Wpedantic -Werror
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(config_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
