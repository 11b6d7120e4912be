# Three downstream clients of the installed embevo package, written as a researcher would write them: from the
# README and docs/ alone, through the public headers, with Eigen the only other dependency (issue 13). Each is a
# plain program that prints one line and exits non-zero if a check fails. tests/CMakeLists.txt builds this
# project against the installed package and runs its tests (packaging_clients).
cmake_minimum_required(VERSION 3.21)
project(embevo_clients LANGUAGES CXX)

find_package(embevo CONFIG REQUIRED)
if(TARGET nlohmann_json::nlohmann_json)
  message(FATAL_ERROR "embevo brought nlohmann_json into a project that does not use it")
endif()

enable_testing()
foreach(client IN ITEMS custom_world mountain_car algorithm3_reference)
  add_executable(${client} ${client}.cpp)
  target_link_libraries(${client} PRIVATE embevo::embevo)
  target_compile_options(${client} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  add_test(NAME ${client} COMMAND ${client})
endforeach()
