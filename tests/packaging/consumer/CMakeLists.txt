# A downstream project using embevo in one of the three usual ways (EMBEVO_CONSUME).
cmake_minimum_required(VERSION 3.21)
project(embevo_consumer LANGUAGES CXX)

set(EMBEVO_CONSUME "find_package" CACHE STRING "find_package, add_subdirectory or fetchcontent")
if(EMBEVO_CONSUME STREQUAL "find_package")
  find_package(embevo CONFIG REQUIRED)
elseif(EMBEVO_CONSUME STREQUAL "add_subdirectory")
  add_subdirectory(${EMBEVO_SOURCE_DIR} embevo)
elseif(EMBEVO_CONSUME STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(embevo SOURCE_DIR ${EMBEVO_SOURCE_DIR})
  FetchContent_MakeAvailable(embevo)
else()
  message(FATAL_ERROR "EMBEVO_CONSUME must be find_package, add_subdirectory or fetchcontent")
endif()

if(TARGET embevo_settings OR TARGET embevo_catch_main)
  message(FATAL_ERROR "a consumer must get the embevo target alone, not the project's own targets")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE embevo::embevo)
