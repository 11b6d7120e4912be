# A downstream project using embevo in one of the three usual ways (EMBEVO_CONSUME). It has only Eigen: the
# tests configure it with CMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON, so a package config that still asked for
# nlohmann_json fails here, and main.cpp fails to compile if an embevo header includes it.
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
if(TARGET nlohmann_json::nlohmann_json)
  message(FATAL_ERROR "embevo brought nlohmann_json into a project that does not use it")
endif()
get_target_property(embevo_links embevo::embevo INTERFACE_LINK_LIBRARIES)
if(embevo_links MATCHES "nlohmann")
  message(FATAL_ERROR "embevo::embevo links ${embevo_links}: the library needs Eigen alone")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE embevo::embevo)
