find_package(CLI11 CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(Threads REQUIRED)
include(GNUInstallDirs)
file(GLOB RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pdtrack_cli ${RUNNER_SOURCES})
set_target_properties(pdtrack_cli PROPERTIES OUTPUT_NAME pdtrack RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_options(pdtrack_cli PRIVATE -Wall -Wextra)
target_link_libraries(pdtrack_cli PRIVATE pdtrack CLI11::CLI11 nlohmann_json::nlohmann_json OpenEXR::OpenEXR Threads::Threads)
target_compile_definitions(pdtrack_cli PRIVATE
  PDTRACK_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PDTRACK_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/pdtrack")
install(TARGETS pdtrack_cli RUNTIME DESTINATION bin)
