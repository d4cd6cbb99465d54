# Tests by area: tests/<area>/ has its own CMakeLists.txt.
include(GoogleTest)
# Where the read-only reference data lives (MoorDyn v2.7.1 runs): ../shared beside the
# checkout; else $VIVFARM_SHARED_DIR; else, for a clone of a local checkout, ../shared
# beside that checkout. -DVIVFARM_SHARED_DIR=... overrides all three.
if(NOT VIVFARM_SHARED_DIR)
  get_filename_component(shared_guess ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
  if(NOT EXISTS ${shared_guess}/reference AND DEFINED ENV{VIVFARM_SHARED_DIR})
    set(shared_guess $ENV{VIVFARM_SHARED_DIR})
  endif()
  if(NOT EXISTS ${shared_guess}/reference)
    find_package(Git QUIET)
    if(GIT_FOUND)
      execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} remote get-url origin
                      OUTPUT_VARIABLE origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(origin AND IS_DIRECTORY "${origin}" AND EXISTS "${origin}/../shared/reference")
        get_filename_component(shared_guess ${origin}/../shared ABSOLUTE)
      endif()
    endif()
  endif()
  set(VIVFARM_SHARED_DIR ${shared_guess} CACHE PATH "shared/ folder with reference data")
endif()
if(NOT EXISTS ${VIVFARM_SHARED_DIR}/reference)
  message(WARNING "No reference data at ${VIVFARM_SHARED_DIR}/reference: the tests that compare "
                  "with MoorDyn's runs will fail. Set -DVIVFARM_SHARED_DIR=/path/to/shared.")
endif()

# vivfarm_add_tests(PREFIX LIBS...): every *_test.cpp of the calling folder is one
# GoogleTest program linked with LIBS. Every test knows the source tree, the shared
# reference data and the built `vivfarm` program (VIVFARM_BIN), which it may run.
function(vivfarm_add_tests prefix)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(src ${sources})
    get_filename_component(file ${src} NAME_WE)
    set(name ${prefix}${file})
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main vivfarm_warnings)
    target_compile_definitions(${name} PRIVATE
      VIVFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      VIVFARM_SHARED_DIR="${VIVFARM_SHARED_DIR}"
      VIVFARM_BIN="$<TARGET_FILE:vivfarm>")
    add_dependencies(${name} vivfarm)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endforeach()
endfunction()

foreach(area architecture solver study storage results analysis report farm launch cli robust slurm web)
  add_subdirectory(${area})
endforeach()
