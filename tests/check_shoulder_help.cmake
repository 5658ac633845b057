# `shoulder --help` exits 0 and lists, on stdout, every key the window mode
# handles (window.cpp's on_key; the issue asks for the help, reset, pan and
# the normals / uv / patch-id views besides the older toggles).
# Inputs: SHOULDER (the executable).
execute_process(COMMAND ${SHOULDER} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "shoulder --help exited ${rc}:\n${out}${err}")
endif()
set(keys "H" "Left drag" "Right drag" "Scroll" "Left/Right" "I/K J/L" "R" "Up/Down" "Space" "F" "1" "2" "3" "4" "W" "C"
    "O" "+/-" "Esc/Q")
foreach(key IN LISTS keys)
  string(FIND "${out}" "\n  ${key} " at)
  if(at EQUAL -1)
    message(FATAL_ERROR "shoulder --help does not list the key '${key}':\n${out}")
  endif()
endforeach()
foreach(view "normals" "uv" "patch id" "reset" "pan")
  string(FIND "${out}" "${view}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "shoulder --help does not say which key gives '${view}':\n${out}")
  endif()
endforeach()
