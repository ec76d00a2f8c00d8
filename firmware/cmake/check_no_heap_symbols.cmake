# cmake -DNM=<arm-none-eabi-nm> -DFILE=<archive or ELF> -P check_no_heap_symbols.cmake
#
# Fails if FILE defines or references any heap, exception or unwinder symbol: malloc, free, calloc,
# realloc (and newlib's _malloc_r family), operator new / delete, __cxa_* (C++ runtime:
# exceptions, guards, pure virtuals, atexit) or _Unwind_* / __aeabi_unwind_cpp_pr* (the unwinder).
# Symbols are read demangled (nm -C), so operator new appears as "operator new(unsigned int)".
if(NOT NM OR NOT FILE)
  message(FATAL_ERROR "usage: cmake -DNM=<nm> -DFILE=<file> -P check_no_heap_symbols.cmake")
endif()
execute_process(COMMAND ${NM} -C ${FILE}
  RESULT_VARIABLE rc OUTPUT_VARIABLE symbols ERROR_VARIABLE errors)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} -C ${FILE} failed (${rc}): ${errors}")
endif()

# One nm line: "<address or blanks> <type> <name>"; the name is the rest of the line.
set(forbidden
  "^_?(malloc|free|calloc|realloc)(_r)?$"
  "^operator (new|delete)"
  "^__cxa_"
  "^_Unwind_"
  "^__aeabi_unwind_cpp_pr"
  "^__gxx_personality")
string(REPLACE "\n" ";" lines "${symbols}")
set(found "")
set(count 0)
foreach(line IN LISTS lines)
  if(NOT line MATCHES "^[0-9a-fA-F ]* [A-Za-z] (.+)$")
    continue()  # archive member headers ("foo.o:") and blank lines
  endif()
  set(name "${CMAKE_MATCH_1}")
  math(EXPR count "${count} + 1")
  foreach(pattern IN LISTS forbidden)
    if(name MATCHES "${pattern}")
      string(APPEND found "  ${line}\n")
      break()
    endif()
  endforeach()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "no symbols read from ${FILE}: wrong file?")
endif()
if(found)
  message(FATAL_ERROR "heap / exception / unwinder symbols in ${FILE}:\n${found}")
endif()
message(STATUS "${FILE}: ${count} symbols, none for heap, exceptions or unwinding")
