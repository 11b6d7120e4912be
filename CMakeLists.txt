cmake_minimum_required(VERSION 3.21)
project(embevo VERSION 0.1.0 DESCRIPTION "Embodied evolution of the learning ability" LANGUAGES CXX)

include(GNUInstallDirs)

# Tests, examples and install rules default to ON only when embevo is the top-level project, so that
# add_subdirectory and FetchContent users get the library target alone.
option(EMBEVO_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(EMBEVO_BUILD_EXAMPLES "Build the example programs (the survival task)" ${PROJECT_IS_TOP_LEVEL})
option(EMBEVO_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" OFF)
option(EMBEVO_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(EMBEVO_SANITIZE "Build the project's own targets with AddressSanitizer and UBSan" OFF)
option(EMBEVO_PORTABLE_MATH "Components and the survival task on embevo::math (the same bits on every platform)" OFF)
# Checks of how the code builds, not of what it does: every public header compiled alone, and the packaging
# consumers (install + find_package, add_subdirectory, FetchContent). The sanitizer stage of CI turns them off:
# the Release stage has run them, and under the sanitizers they would find nothing more.
option(EMBEVO_BUILD_CHECKS "With the tests: build the headers-alone and packaging checks" ON)

# The library needs Eigen alone. nlohmann_json is the examples' and tests' (configuration and output files), found
# where they are built.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The public, header-only target. It carries no warning flags or sanitizers: those are the project's own.
add_library(embevo INTERFACE)
add_library(embevo::embevo ALIAS embevo)
target_include_directories(embevo INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(embevo INTERFACE cxx_std_20)
# Reproducibility, not optimization: without it GCC (and Clang with -ffp-contract=fast) fuses a*b + c into one
# rounding where the target has FMA (aarch64, x86 with -march=haswell), and results then differ between platforms
# (docs/math.md). On targets without FMA (x86-64's baseline) it changes nothing.
target_compile_options(embevo INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
target_link_libraries(embevo INTERFACE Eigen3::Eigen)
# A portable build (docs/math.md), for every user of the target so that all translation units agree: a seed then
# gives the same outputs on any IEEE-754 platform, compiler and CPU, not only with this C library and CPU.
# - DefaultMath = PortableMath (embevo/math/backend.hpp);
# - Eigen without its SIMD code, whose sums are ordered by the vector width (SSE2 pairs, AVX quadruples) and fused
#   by FMA intrinsics where the target has FMA (a precaution: the survival task's outputs do not change with it);
# - GCC without its vectorizer: GCC 12 fuses a rotation's c*x - s*y, s*x + c*y into vfmaddsub where the target has
#   FMA (-march=haswell), -ffp-contract=off notwithstanding.
if(EMBEVO_PORTABLE_MATH)
  target_compile_definitions(embevo INTERFACE EMBEVO_PORTABLE_MATH EIGEN_DONT_VECTORIZE)
  target_compile_options(embevo INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU>:-fno-tree-vectorize>)
endif()

if(EMBEVO_BUILD_TESTS OR EMBEVO_BUILD_EXAMPLES OR EMBEVO_BUILD_BENCHMARKS)
  include(cmake/embevo_settings.cmake)
endif()

if(EMBEVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(EMBEVO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(EMBEVO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(EMBEVO_INSTALL)
  include(CMakePackageConfigHelpers)
  set(EMBEVO_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/cmake/embevo)
  install(TARGETS embevo EXPORT embevoTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT embevoTargets NAMESPACE embevo:: DESTINATION ${EMBEVO_CONFIG_DIR})
  configure_package_config_file(cmake/embevoConfig.cmake.in
    ${PROJECT_BINARY_DIR}/embevoConfig.cmake INSTALL_DESTINATION ${EMBEVO_CONFIG_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/embevoConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/embevoConfig.cmake ${PROJECT_BINARY_DIR}/embevoConfigVersion.cmake
    DESTINATION ${EMBEVO_CONFIG_DIR})
endif()
