# Settings for the project's own targets (tests, examples, benchmarks): warnings as errors and the optional
# sanitizers. Never linked into the public embevo target.
add_library(embevo_settings INTERFACE)
target_compile_options(embevo_settings INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(EMBEVO_SANITIZE)
  target_compile_options(embevo_settings INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(embevo_settings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
