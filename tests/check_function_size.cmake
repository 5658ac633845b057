# ctest driver: no function in the libraries, the host or the samples is over
# LIMIT lines (clang-tidy's readability-function-size), so each reads as named
# steps. Inputs: CLANG_TIDY, BUILD_DIR (with compile_commands.json),
# SOURCE_DIR, LIMIT.
file(GLOB_RECURSE all_sources
  "${SOURCE_DIR}/engine/*.cpp" "${SOURCE_DIR}/host/*.cpp" "${SOURCE_DIR}/samples/*.cpp")
# Only what this build compiles (a library switched off is not in the database).
file(READ "${BUILD_DIR}/compile_commands.json" database)
set(sources "")
foreach(f IN LISTS all_sources)
  string(FIND "${database}" "\"file\": \"${f}\"" at)
  if(NOT at EQUAL -1)
    list(APPEND sources "${f}")
  endif()
endforeach()
execute_process(
  COMMAND "${CLANG_TIDY}" -p "${BUILD_DIR}" --quiet
          "--checks=-*,readability-function-size"
          "--config={CheckOptions: [{key: readability-function-size.LineThreshold, value: ${LIMIT}}]}"
          "--header-filter=${SOURCE_DIR}/(engine|host|samples)/.*"
          --warnings-as-errors=*
          ${sources}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCHALL "[^\n]*(exceeds recommended size|lines including whitespace)[^\n]*" long "${out}")
list(LENGTH sources n)
if(NOT rc EQUAL 0)
  string(REPLACE ";" "\n" long "${long}")
  message(FATAL_ERROR "clang-tidy failed on ${n} files; functions over ${LIMIT} lines:\n${long}\n"
                      "(clang-tidy's other output, compile errors included:)\n${out}")
endif()
message(STATUS "${n} files, no function over ${LIMIT} lines")
