# VIVFARM_SANITIZE: build everything the project compiles (its libraries, the generated
# protobuf code, the tests and the program) with GCC's or Clang's sanitizers. The presets
# asan and tsan set it (CMakePresets.json); the test presets of the same names run the
# suite with the sanitizers' options.
set(VIVFARM_SANITIZE "" CACHE STRING "Sanitizers to build with: empty (none), address,undefined or thread")
set_property(CACHE VIVFARM_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")

if(VIVFARM_SANITIZE)
  string(REPLACE "," ";" vivfarm_sanitizers "${VIVFARM_SANITIZE}")
  foreach(s ${vivfarm_sanitizers})
    if(NOT s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "VIVFARM_SANITIZE: unknown sanitizer '${s}' (address, undefined or thread)")
    endif()
  endforeach()
  if("thread" IN_LIST vivfarm_sanitizers AND "address" IN_LIST vivfarm_sanitizers)
    message(FATAL_ERROR "VIVFARM_SANITIZE: thread and address cannot be combined")
  endif()
  # Frame pointers give the reports whole stacks at the sanitizers' fast unwinding.
  add_compile_options(-fsanitize=${VIVFARM_SANITIZE} -fno-omit-frame-pointer)
  # GCC 12 reports -Wmaybe-uninitialized inside libstdc++'s <regex> (std::function's
  # move in _NFA::_M_insert_*) once a sanitizer instruments it: a false positive of the
  # instrumented code, which the release build does not see. The release build keeps it.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=${VIVFARM_SANITIZE})
  if("undefined" IN_LIST vivfarm_sanitizers)
    # Undefined behaviour stops the program (and fails its test) instead of printing a line
    # that a passing test would hide.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
