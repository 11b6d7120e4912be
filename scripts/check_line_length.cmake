# Checks that the C++ sources keep within 120 columns, without any tool beyond CMake:
# cmake -DROOT=<source tree> -P check_line_length.cmake (ctest runs it as source_line_length).
# Every *.hpp, *.cpp and *.h file under include/, examples/, tests/ and benchmarks/ (recursively) is read line by
# line; a line's columns are its characters, a UTF-8 multibyte character ("°", "×") counting as one column.
# Prints one line per longer line (path:line: N columns (at most 120)) and fails if there is any.
cmake_minimum_required(VERSION 3.21)
if(NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source tree> -P check_line_length.cmake")
endif()

include(${CMAKE_CURRENT_LIST_DIR}/text_lines.cmake)  # read_lines

set(max_columns 120)

# The columns of a line as read_lines gives it: each placeholder back to one character, then the UTF-8
# continuation bytes (0x80-0xBF) dropped, so that a multibyte character counts once.
function(line_columns line out)
  foreach(mark ${text_lines_marks})
    string(REPLACE "${mark}" "x" line "${line}")
  endforeach()
  # string(HEX) gives two lower-case hex digits per byte; a continuation byte is 80-bf.
  string(HEX "${line}" hex)
  string(REGEX MATCHALL "[0-9a-f][0-9a-f]" bytes "${hex}")
  list(FILTER bytes EXCLUDE REGEX "^[89ab]")
  list(LENGTH bytes columns)
  set(${out} ${columns} PARENT_SCOPE)
endfunction()

set(globs "")
foreach(dir include examples tests benchmarks)
  foreach(ext hpp cpp h)
    list(APPEND globs "${ROOT}/${dir}/*.${ext}")
  endforeach()
endforeach()
file(GLOB_RECURSE sources ${globs})
list(FILTER sources EXCLUDE REGEX "/node_modules/")  # the viewer test's npm packages (not ours, not in git)
list(SORT sources)

set(long 0)
foreach(source IN LISTS sources)
  read_lines("${source}" lines)
  file(RELATIVE_PATH name "${ROOT}" "${source}")
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    string(LENGTH "${line}" bytes)
    if(bytes LESS_EQUAL max_columns)
      continue()  # never more columns than bytes (a placeholder is longer than its character)
    endif()
    line_columns("${line}" columns)
    if(columns GREATER max_columns)
      message("${name}:${number}: ${columns} columns (at most ${max_columns})")
      math(EXPR long "${long} + 1")
    endif()
  endforeach()
endforeach()

if(long GREATER 0)
  message(FATAL_ERROR "${long} line(s) over ${max_columns} columns")
endif()
list(LENGTH sources count)
message(STATUS "source line length: ${count} files, every line within ${max_columns} columns")
