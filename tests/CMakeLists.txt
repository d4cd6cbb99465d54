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
      if(origin AND IS_DIRECTORY ${origin} AND EXISTS ${origin}/../shared/reference)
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
file(GLOB test_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${test_areas})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
