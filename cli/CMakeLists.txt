# The `vivfarm` program: a thin shell over the libraries. Every cli/*.cpp is one
# subcommand (or shared CLI code) and registers itself.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(vivfarm ${cli_sources})
target_link_libraries(vivfarm PRIVATE vivfarm_solver vivfarm_study vivfarm_storage
  vivfarm_results vivfarm_analysis vivfarm_report vivfarm_coordinator vivfarm_worker vivfarm_launch vivfarm_web CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json vivfarm_warnings)
target_link_libraries(vivfarm PRIVATE vivfarm_version)  # base/version.hpp: --version
install(TARGETS vivfarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # cmake/install.cmake
