# The study database (SQLite), the Pareto archive and the CSV exports.
# Consumers include "storage/<header>.hpp".
file(GLOB storage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_storage STATIC ${storage_sources})
target_include_directories(vivfarm_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(vivfarm_storage PRIVATE VIVFARM_VERSION="${PROJECT_VERSION}")
# solver/ for common/expected.hpp only: storage does not need the solver library.
target_include_directories(vivfarm_storage PUBLIC ${PROJECT_SOURCE_DIR}/solver)
target_link_libraries(vivfarm_storage PUBLIC SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json vivfarm_warnings)
