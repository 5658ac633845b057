# ctest driver: the Vulkan layer's library (LIBRARY, a static archive or a
# shared object) leaves no vk* symbol undefined, so it needs no loader: every
# Vulkan call goes through the table it loads from the host's
# vkGetInstanceProcAddr (engine/vulkan/src/vk_functions.h).
# Inputs: LIBRARY, READELF.
execute_process(COMMAND ${READELF} -sW "${LIBRARY}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${READELF} -sW ${LIBRARY} failed (${rc})")
endif()
# readelf -sW rows: Num: Value Size Type Bind Vis Ndx Name
string(REGEX MATCHALL "[^\n]* UND [^\n]*" undefined "${symbols}")
list(LENGTH undefined undefined_count)
if(undefined_count EQUAL 0)
  # Even a library that needs no loader references the C++ runtime; none at
  # all means readelf's output was not read.
  message(FATAL_ERROR "no undefined symbols read from ${LIBRARY}; is it an ELF library?")
endif()
set(vulkan_symbols "")
foreach(row IN LISTS undefined)
  if(row MATCHES " UND (vk[A-Za-z0-9_]*)")
    list(APPEND vulkan_symbols ${CMAKE_MATCH_1})
  endif()
endforeach()
if(vulkan_symbols)
  list(REMOVE_DUPLICATES vulkan_symbols)
  list(JOIN vulkan_symbols ", " listed)
  message(FATAL_ERROR "${LIBRARY} references the loader's global symbols: ${listed}")
endif()
message(STATUS "${LIBRARY}: ${undefined_count} undefined symbols, none vk*")
