# Example programs on the public headers. The survival task (Sections 3-5) lives in survival/; its headers are
# included as "survival/...". The survival programs' command lines use CLI11 (Debian's libcli11-dev, header-only).
find_package(Threads REQUIRED)
# The survival programs read and write JSON (configs, populations, summaries), and parse their command lines
# with CLI11; the library does neither.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)

add_executable(rl_demo rl_demo.cpp)
target_link_libraries(rl_demo PRIVATE embevo::embevo embevo_settings)

foreach(program survival transfer analyze scene bounds learning_curves config_doc)
  add_executable(${program} survival/${program}.cpp)
  target_include_directories(${program} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${program} PRIVATE embevo::embevo embevo_settings nlohmann_json::nlohmann_json Threads::Threads CLI11::CLI11)
endforeach()

# survival over MPI ranks (docs/CLUSTER.md), built when an MPI is found (Debian: openmpi-bin, libopenmpi-dev;
# scripts/install-deps.sh installs them).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(survival_mpi survival/survival_mpi.cpp)
  target_include_directories(survival_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(survival_mpi PRIVATE embevo::embevo embevo_settings nlohmann_json::nlohmann_json Threads::Threads
    CLI11::CLI11 MPI::MPI_CXX)
else()
  message(STATUS "embevo: no MPI found, survival_mpi is not built")
endif()
