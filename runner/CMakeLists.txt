pdtrack_require(cli11 openexr nlohmann_json)
find_package(Threads REQUIRED)  # the system's (libc), no package
include(GNUInstallDirs)
file(GLOB RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pdtrack_cli ${RUNNER_SOURCES})
set_target_properties(pdtrack_cli PROPERTIES OUTPUT_NAME pdtrack RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_options(pdtrack_cli PRIVATE -Wall -Wextra)
target_link_libraries(pdtrack_cli PRIVATE pdtrack::internal pdtrack::cli11 nlohmann_json::nlohmann_json OpenEXR::OpenEXR Threads::Threads)
install(TARGETS pdtrack_cli RUNTIME DESTINATION bin)
