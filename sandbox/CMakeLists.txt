# pdtrack-sandbox: the GLFW / OpenGL 3.3 core / Dear ImGui demo (docs/sandbox.md).
# Depends on the library, never the reverse: nothing here leaks GL into pdtrack.
# imgui.pc pulls in stb, which also gives us stb_image_write / stb_image.
pdtrack_find_optional(_sandbox_missing glfw cli11 openexr epoxy imgui stb)
if(_sandbox_missing)
  if(PDTRACK_BUILD_SANDBOX STREQUAL "ON")
    message(FATAL_ERROR "pdtrack-sandbox: missing ${_sandbox_missing} (third_party/<name>/README.md; tools/install-deps.sh installs them)")
  endif()
  message(STATUS "pdtrack: sandbox not built, missing ${_sandbox_missing}")
  return()
endif()

# The display-free part: meshes, camera, picking, statistics, key scripts,
# image files, the simulation (tracker, props, contact measures), aiming, the floor's geometry. Unit-tested without a window (sandbox/tests).
add_library(pdtrack_sandbox_core STATIC
  src/camera.cpp
  src/clip_loader.cpp
  src/collision_meshes.cpp
  src/error_monitor.cpp
  src/floor_geometry.cpp
  src/image_files.cpp
  src/key_script.cpp
  src/meshes.cpp
  src/picking.cpp
  src/simulation.cpp
  src/throwing.cpp)
target_include_directories(pdtrack_sandbox_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(pdtrack_sandbox_core PRIVATE -Wall -Wextra)
target_link_libraries(pdtrack_sandbox_core PUBLIC pdtrack::internal PkgConfig::STB OpenEXR::OpenEXR)
# The library keeps PDTRACK_DATA_DIR private: the sandbox names its own
# default data folder (overridden at run time by --data DIR).
target_compile_definitions(pdtrack_sandbox_core PUBLIC PDTRACK_SANDBOX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# GLFW's header only, for the key codes the key scripts name.
target_include_directories(pdtrack_sandbox_core PUBLIC $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)

add_executable(pdtrack_sandbox
  src/main.cpp
  src/app.cpp
  src/gl_debug.cpp
  src/input.cpp
  src/options.cpp
  src/renderer.cpp
  src/ui_panel.cpp
  src/window.cpp)
set_target_properties(pdtrack_sandbox PROPERTIES OUTPUT_NAME pdtrack-sandbox
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_options(pdtrack_sandbox PRIVATE -Wall -Wextra)
target_link_libraries(pdtrack_sandbox PRIVATE pdtrack_sandbox_core glfw PkgConfig::EPOXY PkgConfig::IMGUI pdtrack::cli11)
install(TARGETS pdtrack_sandbox RUNTIME DESTINATION bin)

if(PDTRACK_BUILD_TESTS)
  # The top level enables testing after it adds this folder; tests added
  # before that would be dropped.
  enable_testing()
  add_subdirectory(tests)
endif()
