# Sandbox tests. The core test needs no display; the others run the real
# program in a real window under Xvfb (software GL) and check what it wrote
# with pdtrack-sandbox-check. Kept short: 640x360, few frames.
pdtrack_require(googletest)

add_executable(test_sandbox_core test_sandbox_core.cpp)
target_compile_options(test_sandbox_core PRIVATE -Wall -Wextra)
target_link_libraries(test_sandbox_core PRIVATE pdtrack_sandbox_core GTest::gtest_main)
add_test(NAME sandbox_core COMMAND test_sandbox_core)

add_executable(pdtrack_sandbox_check check_capture.cpp)
target_compile_options(pdtrack_sandbox_check PRIVATE -Wall -Wextra)
target_link_libraries(pdtrack_sandbox_check PRIVATE pdtrack_sandbox_core)

pdtrack_find_optional(_no_xvfb xvfb)  # XVFB_RUN
if(_no_xvfb)
  message(STATUS "pdtrack: xvfb-run not found, the sandbox's window tests are not registered")
  return()
endif()

set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_run bash ${CMAKE_CURRENT_SOURCE_DIR}/run_sandbox.sh $<TARGET_FILE:pdtrack_sandbox> ${_work})
set(_check $<TARGET_FILE:pdtrack_sandbox_check>)
set(_window --width 640 --height 360)

# 120 frames of each method at scale 1.1 (as the paper's Figure 4): both
# characters show (red simulated, white desired: a larger character cannot
# coincide with the desired one), and Linear Compensation's picture differs
# from the others', as does the feed-forward compensation's from World's
# (its non-leaf bodies turned towards theta* at 1.1). (Local and World differ
# little on a model that inverse dynamics tracks this well, so their pictures
# are not required to differ.)
foreach(method local world lincomp ffcomp)
  add_test(NAME sandbox_screenshot_${method}
    COMMAND ${_run} screenshot_${method} --frames 120 ${_window} --method ${method} --scale 1.1 --hide-panel
            --screenshot ${_work}/screenshot_${method}.png)
  add_test(NAME sandbox_screenshot_${method}_colours
    COMMAND ${_check} colours ${_work}/screenshot_${method}.png 1500 60)
  set_tests_properties(sandbox_screenshot_${method} PROPERTIES FIXTURES_SETUP screenshot_${method} TIMEOUT 120)
  set_tests_properties(sandbox_screenshot_${method}_colours PROPERTIES FIXTURES_REQUIRED screenshot_${method})
endforeach()
# Controls for the colour classes: with one character hidden, the scene has
# next to none of that character's colour (the ground, grid, shadows and
# highlights are neither red nor white).
add_test(NAME sandbox_control_no_ghost_run
  COMMAND ${_run} controls_no_ghost --frames 120 ${_window} --scale 1.1 --hide-panel --hide-desired
          --screenshot ${_work}/control_no_ghost.png)
add_test(NAME sandbox_control_no_ghost
  COMMAND ${_check} colours-at-most ${_work}/control_no_ghost.png 100000 10)
add_test(NAME sandbox_control_no_red_run
  COMMAND ${_run} controls_no_red --frames 120 ${_window} --scale 1.1 --hide-panel --hide-simulated
          --screenshot ${_work}/control_no_red.png)
add_test(NAME sandbox_control_no_red
  COMMAND ${_check} colours-at-most ${_work}/control_no_red.png 10 100000)
set_tests_properties(sandbox_control_no_ghost_run PROPERTIES FIXTURES_SETUP control_no_ghost TIMEOUT 120)
set_tests_properties(sandbox_control_no_ghost PROPERTIES FIXTURES_REQUIRED control_no_ghost)
set_tests_properties(sandbox_control_no_red_run PROPERTIES FIXTURES_SETUP control_no_red TIMEOUT 120)
set_tests_properties(sandbox_control_no_red PROPERTIES FIXTURES_REQUIRED control_no_red)

foreach(other local world)
  add_test(NAME sandbox_screenshots_differ_lincomp_${other}
    COMMAND ${_check} differ ${_work}/screenshot_lincomp.png ${_work}/screenshot_${other}.png 200)
  set_tests_properties(sandbox_screenshots_differ_lincomp_${other} PROPERTIES
    FIXTURES_REQUIRED "screenshot_lincomp;screenshot_${other}")
endforeach()

add_test(NAME sandbox_screenshots_differ_ffcomp_world
  COMMAND ${_check} differ ${_work}/screenshot_ffcomp.png ${_work}/screenshot_world.png 200)
set_tests_properties(sandbox_screenshots_differ_ffcomp_world PROPERTIES
  FIXTURES_REQUIRED "screenshot_ffcomp;screenshot_world")

# Live switching by scripted keys: the reported method follows, the clip time goes on.
add_test(NAME sandbox_key_switching
  COMMAND ${_run} keys --frames 110 ${_window} --keys "2@40,4@60,3@80,1@100"
          --expect-status "${_check} status @LOG@ 40:world 60:ffcomp 80:lincomp 100:local")

# The command line's settings reach the simulation (options.hpp embeds the
# SimulationSettings): the status line of a no-op key shows each of them.
add_test(NAME sandbox_settings_from_options
  COMMAND ${_run} settings --frames 3 ${_window} --hide-panel --method world --scale 1.1 --beta 0.3 --kp 400 --keys "c@1"
          --expect-status "grep -q ^frame.1.key.c.method.world.clip_time.[0-9.]*.scale.1.10.beta.0.30.kp.400.paused.0 @LOG@")

# A click on a body pushes it through the picker and the pre-tick callback:
# the linear error rises (key 1 is a no-op that prints the status).
add_test(NAME sandbox_click_push
  COMMAND ${_run} push --frames 32 ${_window} --hide-panel --clicks "320:180@20" --keys "1@20,1@31"
          --expect-status "${_check} pushed @LOG@ 20 31")

# F12 writes an EXR of the window's size with finite colour and depth.
add_test(NAME sandbox_exr_capture
  COMMAND ${_run} exr --frames 40 ${_window} --keys "F12@30" --capture-dir ${_work}/exr
          --expect-exr "${_check} exr @EXR@ 640 360")

# No GL error over 600 frames (debug output + glGetError each frame).
add_test(NAME sandbox_no_gl_errors
  COMMAND ${_run} gl --frames 600 ${_window} --check-gl --targets --method lincomp --keys "S@200,2@300,N@400,R@500,H@510,]@520,[@530,G@540,space@550,.@560,space@570,F12@580"
          --clicks "320:180@450" --capture-dir ${_work}/gl_exr)

set_tests_properties(sandbox_key_switching sandbox_settings_from_options sandbox_click_push sandbox_exr_capture sandbox_no_gl_errors PROPERTIES TIMEOUT 180)

# One Xvfb at a time: concurrent `xvfb-run -a` can race for a display number.
set_tests_properties(sandbox_screenshot_local sandbox_screenshot_world sandbox_screenshot_lincomp sandbox_screenshot_ffcomp
  sandbox_control_no_ghost_run sandbox_control_no_red_run
  sandbox_key_switching sandbox_settings_from_options sandbox_click_push sandbox_exr_capture sandbox_no_gl_errors
  PROPERTIES RESOURCE_LOCK xvfb)
