# Reading a text file line by line in CMake, for the checks that run as ctest scripts (check_links.cmake,
# check_line_length.cmake): include(${CMAKE_CURRENT_LIST_DIR}/text_lines.cmake).
#
# CMake lists are ';'-separated strings, so the characters that would break a file's lines apart or glue them
# together are replaced by placeholders first: ';' (a separator), '[' and ']' (a bracket hides the separators
# after it) and '\' (one ending a line escapes its separator). Each placeholder stands for one character.
set(text_lines_marks "<backslash>" "<semicolon>" "<lbracket>" "<rbracket>")

# The lines of the file at `path` as a list, with the placeholders in them.
function(read_lines path out)
  file(READ "${path}" text)
  string(REPLACE "\\" "<backslash>" text "${text}")
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REPLACE "[" "<lbracket>" text "${text}")
  string(REPLACE "]" "<rbracket>" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

# A line of read_lines with its characters back (for messages; not for further list operations).
function(restore_line line out)
  string(REPLACE "<semicolon>" ";" line "${line}")
  string(REPLACE "<lbracket>" "[" line "${line}")
  string(REPLACE "<rbracket>" "]" line "${line}")
  string(REPLACE "<backslash>" "\\" line "${line}")
  set(${out} "${line}" PARENT_SCOPE)
endfunction()
