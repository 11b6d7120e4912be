# Example programs. Each is a small program on the public headers; the survival task lives in survival/.
add_executable(rl_demo rl_demo.cpp)
target_link_libraries(rl_demo PRIVATE embevo::embevo embevo_settings)
