# Tests by area: tests/<area>/ has its own CMakeLists.txt.
include(GoogleTest)
# Where the read-only reference data lives (MoorDyn v2.7.1 runs): ../shared beside the checkout.
get_filename_component(VIVFARM_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
set(VIVFARM_SHARED_DIR ${VIVFARM_SHARED_DIR} CACHE PATH "shared/ folder with reference data")
file(GLOB test_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${test_areas})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
