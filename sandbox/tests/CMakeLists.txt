# Sandbox tests. The core test needs no display; the others run the real
# program in a real window under Xvfb (software GL) and check what it wrote
# with pdtrack-sandbox-check. Kept short: 640x360, few frames.
pdtrack_require(googletest)

add_executable(test_sandbox_core test_sandbox_core.cpp)
target_compile_options(test_sandbox_core PRIVATE -Wall -Wextra)
target_link_libraries(test_sandbox_core PRIVATE pdtrack_sandbox_core GTest::gtest_main)
add_test(NAME sandbox_core COMMAND test_sandbox_core)

add_executable(test_sandbox_contacts test_sandbox_contacts.cpp)
target_compile_options(test_sandbox_contacts PRIVATE -Wall -Wextra)
target_link_libraries(test_sandbox_contacts PRIVATE pdtrack_sandbox_core GTest::gtest_main)
add_test(NAME sandbox_contacts COMMAND test_sandbox_contacts)

add_executable(test_sandbox_recovery test_sandbox_recovery.cpp)
target_compile_options(test_sandbox_recovery PRIVATE -Wall -Wextra)
target_link_libraries(test_sandbox_recovery PRIVATE pdtrack_sandbox_core GTest::gtest_main)
add_test(NAME sandbox_recovery COMMAND test_sandbox_recovery)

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

# 120 frames of each method at scale 1.1 (as the paper's Figure 4, in its
# isolation: in contact mode the larger red character stands on its longer
# legs, above the ghost, and hides most of it): both
# characters show (red simulated, white desired: a larger character cannot
# coincide with the desired one), and Linear Compensation's picture differs
# from the others', as does the feed-forward compensation's from World's
# (its non-leaf bodies turned towards theta* at 1.1). (Local and World differ
# little on a model that inverse dynamics tracks this well, so their pictures
# are not required to differ.)
foreach(method local world lincomp ffcomp)
  add_test(NAME sandbox_screenshot_${method}
    COMMAND ${_run} screenshot_${method} --frames 120 ${_window} --method ${method} --scale 1.1 --hide-panel --isolated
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
  COMMAND ${_run} controls_no_ghost --frames 120 ${_window} --scale 1.1 --hide-panel --isolated --hide-desired
          --screenshot ${_work}/control_no_ghost.png)
add_test(NAME sandbox_control_no_ghost
  COMMAND ${_check} colours-at-most ${_work}/control_no_ghost.png 100000 10)
add_test(NAME sandbox_control_no_red_run
  COMMAND ${_run} controls_no_red --frames 120 ${_window} --scale 1.1 --hide-panel --isolated --hide-simulated
          --screenshot ${_work}/control_no_red.png)
add_test(NAME sandbox_control_no_red
  COMMAND ${_check} colours-at-most ${_work}/control_no_red.png 10 100000)
set_tests_properties(sandbox_control_no_ghost_run PROPERTIES FIXTURES_SETUP control_no_ghost TIMEOUT 120)
set_tests_properties(sandbox_control_no_ghost PROPERTIES FIXTURES_REQUIRED control_no_ghost)
set_tests_properties(sandbox_control_no_red_run PROPERTIES FIXTURES_SETUP control_no_red TIMEOUT 120)
set_tests_properties(sandbox_control_no_red PROPERTIES FIXTURES_REQUIRED control_no_red)

# Mesa's llvmpipe (22.3) can free a fence while its last rasterizer thread
# is still signalling it, a heap corruption that crashed these tests now and
# then on a loaded machine (preempted_fence_signal.cpp); run_sandbox.sh
# therefore runs llvmpipe without rasterizer threads (LP_NUM_THREADS=0).
# This test runs the sandbox under an LD_PRELOAD library that sleeps each
# rasterizer thread 0-8 ms inside the fence's broadcast (the preemption) and
# aborts on the use after free that follows, and checks that no rasterizer
# thread ran (the library's count of delayed broadcasts is 0). With
# rasterizer threads the abort is likely but not certain (measured: a 640x360
# run of 60 frames aborts 4 times in 10, of 120 frames 3 in 4; three runs of
# 200 frames failed 5 times in 5 at 14:31 and 0 in 3 at 14:59 on a quieter
# machine): the count makes the test fail every time then.
# Not under the sanitizers (ASan's runtime must come first in the process
# and refuses an LD_PRELOAD).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT PDTRACK_SANITIZE)
  add_library(pdtrack_preempted_fence MODULE preempted_fence_signal.cpp)
  target_compile_options(pdtrack_preempted_fence PRIVATE -Wall -Wextra)
  target_link_libraries(pdtrack_preempted_fence PRIVATE ${CMAKE_DL_LIBS})
  add_test(NAME sandbox_preempted_fence_signal
    COMMAND ${_run} preempted_fence --frames 200 ${_window} --method world --scale 1.1 --hide-panel --isolated
            --screenshot ${_work}/preempted_fence.png
            --expect-status "grep -q ^preempted-fence:.loaded @LOG@"
            --expect-status "grep -q ^preempted-fence:.0.rasterizer-thread.broadcasts.delayed @LOG@")
  set_tests_properties(sandbox_preempted_fence_signal PROPERTIES
    ENVIRONMENT "LD_PRELOAD=$<TARGET_FILE:pdtrack_preempted_fence>" RESOURCE_LOCK xvfb TIMEOUT 180)
endif()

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
# SimulationSettings): the status line of a no-op key (q is unbound) shows each of them.
add_test(NAME sandbox_settings_from_options
  COMMAND ${_run} settings --frames 3 ${_window} --hide-panel --method world --scale 1.1 --beta 0.3 --kp 400 --isolated --keys "q@1"
          --expect-status "grep -q ^frame.1.key.q.method.world.clip_time.[0-9.]*.scale.1.10.beta.0.30.kp.400.paused.0.*contact.0 @LOG@")

# The contact-aware controller and the planted feet (docs/contact-control.md)
# from the command line, and by their keys live: A at frame 20, F at 40
# (which rebuilds the tracker on the cleaned motion). Before them both off.
add_test(NAME sandbox_contact_aware_and_planted_feet_from_options
  COMMAND ${_run} aware_options --frames 3 ${_window} --hide-panel --contact-aware --plant-feet --keys "q@1"
          --expect-status "grep -q ^frame.1.key.q.method.*contact.1.*aware.1.plant_feet.1$ @LOG@")
add_test(NAME sandbox_contact_aware_and_planted_feet_keys
  COMMAND ${_run} aware_keys --frames 60 ${_window} --hide-panel --keys "q@10,a@20,f@40"
          --expect-status "grep -q ^frame.10.key.q.*aware.0.plant_feet.0$ @LOG@"
          --expect-status "grep -q ^frame.20.key.a.*aware.1.plant_feet.0$ @LOG@"
          --expect-status "grep -q ^frame.40.key.f.*aware.1.plant_feet.1$ @LOG@")

# A number that is not one is refused by name before any window opens
# (pdtrack::cli11::refuse_non_finite_numbers): CLI11's range checks let NaN
# through, and a ball thrown at NaN m/s would have put NaN into Bullet.
# Each: a non-zero exit and the option's name with what was wrong.
foreach(_bad "--throw-speed;nan" "--ball-mass;inf" "--kp;-2")
  list(GET _bad 0 _option)
  list(GET _bad 1 _value)
  string(REPLACE "--" "" _name "${_option}")
  add_test(NAME sandbox_refuses_${_name}_${_value}
    COMMAND sh -c "out=$(\"$0\" \"$1\" \"$2\" 2>&1); rc=$?; echo \"$out\"; [ $rc -ne 0 ] && echo \"$out\" | grep -q -- \"$1: '$2' is not a\""
            $<TARGET_FILE:pdtrack_sandbox> ${_option} ${_value})
endforeach()

# A click on a body pushes it through the picker and the pre-tick callback:
# the linear error rises (key 1 is a no-op that prints the status).
add_test(NAME sandbox_click_push
  COMMAND ${_run} push --frames 32 ${_window} --hide-panel --clicks "320:180@20" --keys "1@20,1@31"
          --expect-status "${_check} pushed @LOG@ 20 31")

# F12 writes an EXR of the window's size with finite colour and depth.
add_test(NAME sandbox_exr_capture
  COMMAND ${_run} exr --frames 40 ${_window} --keys "F12@30" --capture-dir ${_work}/exr
          --expect-exr "${_check} exr @EXR@ 640 360")

# No GL error over 600 frames (debug output + glGetError each frame), with
# props, contact points and contact mode switched off and on.
add_test(NAME sandbox_no_gl_errors
  COMMAND ${_run} gl --frames 600 ${_window} --check-gl --targets --method lincomp
          --keys "B@100,X@120,O@130,S@200,C@250,2@300,C@350,N@400,R@500,H@510,]@520,[@530,G@540,space@550,.@560,space@570,F12@580,K@590"
          --clicks "320:180@450" --drags "320:180-420:180@150" --capture-dir ${_work}/gl_exr)

# Contact mode (docs/sandbox.md): on by default, C switches it off and on at
# the same clip time; the floor is the clip's fitted one in contact mode and
# z = 0 in isolation.
add_test(NAME sandbox_contact_toggle
  COMMAND ${_run} contact_toggle --frames 42 ${_window} --hide-panel --keys "q@5,C@10,q@20,C@30,q@40"
          --expect-status "${_check} fields @LOG@ 5:contact=1 5:floor_z!=0.0000 10:contact=0 10:floor_z=0.0000 20:contact=0 30:contact=1 40:contact=1 40:clip_time=0.40 40:penetration_mm!=0.000")
# B throws a ball at the centre of the view (the character): it hits, with
# no GL error; a right drag throws at the pressed point, 0.1 m/s a pixel.
# The control: a drag at the sky hits nothing.
set(_near_pelvis pelvis,abdomen,left_thigh,right_thigh,left_hand,right_hand,left_forearm,right_forearm,thorax)
add_test(NAME sandbox_throw_key
  COMMAND ${_run} throw_key --frames 60 ${_window} --check-gl --contacts --keys "B@20"
          --expect-status "${_check} line @LOG@ frame 20 throw key speed_m_s 10.0 at"
          --expect-status "${_check} hits @LOG@ 1 20 ${_near_pelvis}")
add_test(NAME sandbox_throw_drag
  COMMAND ${_run} throw_drag --frames 60 ${_window} --hide-panel --drags "320:200-470:200@20"
          --expect-status "${_check} line @LOG@ frame 20 throw drag speed_m_s 15.0 at"
          --expect-status "${_check} hits @LOG@ 1 20 ${_near_pelvis}")
add_test(NAME sandbox_throw_miss
  COMMAND ${_run} throw_miss --frames 60 ${_window} --hide-panel --drags "320:4-470:4@20"
          --expect-status "${_check} line @LOG@ frame 20 throw drag speed_m_s 15.0 at nothing"
          --expect-status "${_check} hits @LOG@ 0 0")
# X drops a box above the shoulders: it lands on the upper body.
add_test(NAME sandbox_box_drop
  COMMAND ${_run} box_drop --frames 70 ${_window} --hide-panel --keys "X@20"
          --expect-status "${_check} line @LOG@ frame 20 drop box props 1"
          --expect-status "${_check} hits @LOG@ 1 20 head,thorax,left_clavicle,right_clavicle,left_upper_arm,right_upper_arm,left_forearm,right_forearm,left_hand,right_hand")
# O draws the contact points: the ground's green markers under the feet
# show; without O none. The ball shows, and its cyan contact as it hits
# (frame 45: the status line "hit body").
add_test(NAME sandbox_contact_points_run
  COMMAND ${_run} contact_points --frames 46 ${_window} --hide-panel --contacts --keys "B@20" --screenshot ${_work}/contact_points.png)
add_test(NAME sandbox_contact_points
  COMMAND ${_check} count ${_work}/contact_points.png ground_contact 25)
add_test(NAME sandbox_contact_points_ball
  COMMAND ${_check} count ${_work}/contact_points.png ball 250)
add_test(NAME sandbox_contact_points_ball_contact
  COMMAND ${_check} count ${_work}/contact_points.png prop_contact 10)
add_test(NAME sandbox_contact_points_control_run
  COMMAND ${_run} contact_points_control --frames 46 ${_window} --hide-panel --screenshot ${_work}/contact_points_control.png)
add_test(NAME sandbox_contact_points_control
  COMMAND ${_check} count ${_work}/contact_points_control.png ground_contact 0 2)
set_tests_properties(sandbox_contact_points_run PROPERTIES FIXTURES_SETUP contact_points TIMEOUT 120)
set_tests_properties(sandbox_contact_points sandbox_contact_points_ball sandbox_contact_points_ball_contact PROPERTIES FIXTURES_REQUIRED contact_points)
set_tests_properties(sandbox_contact_points_control_run PROPERTIES FIXTURES_SETUP contact_points_control TIMEOUT 120)
set_tests_properties(sandbox_contact_points_control PROPERTIES FIXTURES_REQUIRED contact_points_control)
# The ground is drawn (both characters hidden: the unlit ground fills the
# lower part of the view); at x1.1 the feet stand on it in contact mode and
# sink through it in isolation (a low camera at the feet, the red character only).
add_test(NAME sandbox_ground_run
  COMMAND ${_run} ground --frames 10 ${_window} --hide-panel --hide-simulated --hide-desired --screenshot ${_work}/ground.png)
add_test(NAME sandbox_ground
  COMMAND ${_check} count ${_work}/ground.png ground 60000)
set_tests_properties(sandbox_ground_run PROPERTIES FIXTURES_SETUP ground TIMEOUT 120)
set_tests_properties(sandbox_ground PROPERTIES FIXTURES_REQUIRED ground)
foreach(mode contact isolated)
  set(_flag "")
  if(mode STREQUAL "isolated")
    set(_flag --isolated)
  endif()
  add_test(NAME sandbox_feet_${mode}_run
    COMMAND ${_run} feet_${mode} --frames 60 ${_window} --hide-panel --hide-desired --scale 1.1 --camera 106:4:1.2:0.15 ${_flag}
            --screenshot ${_work}/feet_${mode}.png)
  set_tests_properties(sandbox_feet_${mode}_run PROPERTIES FIXTURES_SETUP feet_${mode} TIMEOUT 120)
endforeach()
add_test(NAME sandbox_feet_on_the_ground
  COMMAND ${_check} more ${_work}/feet_contact.png ${_work}/feet_isolated.png red 500 0.7)
set_tests_properties(sandbox_feet_on_the_ground PROPERTIES FIXTURES_REQUIRED "feet_contact;feet_isolated")

# Root and muscle strength, the recovery states (issue 15, docs/recovery.md):
# scripted keys through the one dispatch. U cycles the root full -> limited
# -> free, - / = step the limited root's moment budget, 9 / 0 every joint's
# strength.
add_test(NAME sandbox_recovery_keys
  COMMAND ${_run} recovery_keys --frames 12 ${_window} --hide-panel --keys "q@0,U@1,U@2,U@3,-@4,=@5,=@6,9@7,9@8,0@9,q@10"
          --expect-status "${_check} fields @LOG@ 0:root=full 1:root=limited 2:root=free 3:root=full 4:root_moment_budget=0.05 6:root_moment_budget=0.15 7:muscles=0.90 8:muscles=0.80 9:muscles=0.90 10:state=tracking")
# A click's push (the panel's 40 N s) is Tracker::push: a hit that knocks a
# limited root down (sandbox_click_push: under the full root it only moves
# the character off the desired motion).
add_test(NAME sandbox_recovery_click
  COMMAND ${_run} recovery_click --frames 41 ${_window} --hide-panel --keys "U@5,q@19,q@40" --clicks "320:180@20"
          --expect-status "${_check} fields @LOG@ 19:state=tracking 40:state=unpinned 40:knockdowns=1"
          --expect-status "${_check} line @LOG@ state tracking -> unpinned tick 21 reason hit: 40.0 N s on")
# A 5 kg ball at 20 m/s at the abdomen (a right drag) knocks a limited root
# down: unpinned by the hit (42.9 N s on the abdomen measured, past the
# 31 N s of RecoverySettings::unpin_speed_m_s for 77 kg), drawn yellow, no
# red left. The control: the same throw under the full root (the default)
# stays tracking and red. (A 0.45 kg football gives at most 18 N s at
# 40 m/s: it cannot knock the character down, and a limited root with
# 0.05 m g x 1 m of moment does not fall from it either.)
foreach(root limited full)
  set(_keys "q@60")
  if(root STREQUAL "limited")
    set(_keys "U@5,q@60")
  endif()
  add_test(NAME sandbox_recovery_throw_${root}_run
    COMMAND ${_run} recovery_throw_${root} --frames 61 ${_window} --hide-panel --hide-desired --ball-mass 5 --keys "${_keys}"
            --drags "320:150-520:150@20" --screenshot ${_work}/recovery_throw_${root}.png
            --expect-status "${_check} line @LOG@ frame 20 throw drag speed_m_s 20.0 at abdomen")
  set_tests_properties(sandbox_recovery_throw_${root}_run PROPERTIES FIXTURES_SETUP recovery_throw_${root} TIMEOUT 120)
endforeach()
add_test(NAME sandbox_recovery_throw_limited
  COMMAND ${_check} fields ${_work}/recovery_throw_limited.log 60:root=limited 60:state=unpinned 60:knockdowns=1)
add_test(NAME sandbox_recovery_throw_limited_hit
  COMMAND ${_check} line ${_work}/recovery_throw_limited.log state tracking -> unpinned)
add_test(NAME sandbox_recovery_throw_limited_yellow
  COMMAND ${_check} count ${_work}/recovery_throw_limited.png unpinned 2500)
add_test(NAME sandbox_recovery_throw_limited_no_red
  COMMAND ${_check} count ${_work}/recovery_throw_limited.png red 0 50)
add_test(NAME sandbox_recovery_throw_full
  COMMAND ${_check} fields ${_work}/recovery_throw_full.log 60:root=full 60:state=tracking 60:knockdowns=0)
add_test(NAME sandbox_recovery_throw_full_red
  COMMAND ${_check} count ${_work}/recovery_throw_full.png red 4000)
add_test(NAME sandbox_recovery_throw_full_no_yellow
  COMMAND ${_check} count ${_work}/recovery_throw_full.png unpinned 0 50)
set_tests_properties(sandbox_recovery_throw_limited sandbox_recovery_throw_limited_hit sandbox_recovery_throw_limited_yellow
  sandbox_recovery_throw_limited_no_red PROPERTIES FIXTURES_REQUIRED recovery_throw_limited)
set_tests_properties(sandbox_recovery_throw_full sandbox_recovery_throw_full_red sandbox_recovery_throw_full_no_yellow
  PROPERTIES FIXTURES_REQUIRED recovery_throw_full)
# D kills (dead at the next tick, grey, and stays dead); V revives
# (recovering, green) and the character is back to tracking (red) within
# two seconds: revived 0.5 s after the kill it has folded down (pelvis
# about 0.2 m over its feet, below half the clip's), so it is lifted back
# over the 1.5 s lift, not blended up as if on its feet.
add_test(NAME sandbox_recovery_dead_run
  COMMAND ${_run} recovery_dead --frames 61 ${_window} --hide-panel --hide-desired --keys "q@10,D@10,q@11,q@60"
          --screenshot ${_work}/recovery_dead.png
          --expect-status "${_check} fields @LOG@ 10:state=tracking 11:state=dead 60:state=dead")
add_test(NAME sandbox_recovery_dead_grey COMMAND ${_check} count ${_work}/recovery_dead.png dead 2000)
add_test(NAME sandbox_recovery_dead_no_red COMMAND ${_check} count ${_work}/recovery_dead.png red 0 50)
add_test(NAME sandbox_recovery_revive_run
  COMMAND ${_run} recovery_revive --frames 90 ${_window} --hide-panel --hide-desired --keys "D@10,V@60,q@61,q@89"
          --screenshot ${_work}/recovery_revive.png
          --expect-status "${_check} fields @LOG@ 61:state=recovering 89:state=recovering")
add_test(NAME sandbox_recovery_revive_green COMMAND ${_check} count ${_work}/recovery_revive.png recovering 2000)
add_test(NAME sandbox_recovery_revive_no_red COMMAND ${_check} count ${_work}/recovery_revive.png red 0 50)
add_test(NAME sandbox_recovery_back_run
  COMMAND ${_run} recovery_back --frames 240 ${_window} --hide-panel --hide-desired --keys "D@10,q@55,V@60,q@200,q@239"
          --screenshot ${_work}/recovery_back.png
          --expect-status "${_check} fields @LOG@ 55:state=dead 200:state=recovering 239:state=tracking"
          --expect-status "${_check} line @LOG@ state recovering -> tracking")
add_test(NAME sandbox_recovery_back_red COMMAND ${_check} count ${_work}/recovery_back.png red 4000)
add_test(NAME sandbox_recovery_back_no_tint COMMAND ${_check} count ${_work}/recovery_back.png recovering 0 50)
add_test(NAME sandbox_recovery_back_no_slate COMMAND ${_check} count ${_work}/recovery_back.png dead 0 50)
foreach(t dead revive back)
  set_tests_properties(sandbox_recovery_${t}_run PROPERTIES FIXTURES_SETUP recovery_${t} TIMEOUT 120)
endforeach()
set_tests_properties(sandbox_recovery_dead_grey sandbox_recovery_dead_no_red PROPERTIES FIXTURES_REQUIRED recovery_dead)
set_tests_properties(sandbox_recovery_revive_green sandbox_recovery_revive_no_red PROPERTIES FIXTURES_REQUIRED recovery_revive)
set_tests_properties(sandbox_recovery_back_red sandbox_recovery_back_no_tint sandbox_recovery_back_no_slate PROPERTIES FIXTURES_REQUIRED recovery_back)
# With the DeepMimic get-up clips (--getup-dir; tools/fetch_deepmimic.sh
# puts them in ../shared): contact mode off and on again (C C: two rebuilt
# trackers keep the clips), killed, then revived lying face down, the
# character tracks the face-down get-up clip (from its best-matching frame)
# and is back in tracking, got up, not lifted (without the clips kept
# through the rebuilds: lifted, measured). Skipped, saying so, when the
# clips are absent. A folder without them is refused before any window
# opens, naming the missing file.
get_filename_component(_getup_dir ${PROJECT_SOURCE_DIR}/../shared/mocap/deepmimic-extra ABSOLUTE)
if(EXISTS ${_getup_dir}/humanoid3d_getup_facedown.txt AND EXISTS ${_getup_dir}/humanoid3d_getup_faceup.txt)
  add_test(NAME sandbox_recovery_getup_run
    COMMAND ${_run} recovery_getup --frames 300 ${_window} --hide-panel --hide-desired --getup-dir ${_getup_dir}
            --keys "C@3,C@4,D@10,V@60,q@61,q@299" --screenshot ${_work}/recovery_getup.png
            --expect-status "${_check} fields @LOG@ 61:state=recovering 61:getups=0 299:state=tracking 299:getups=1 299:lifts=0"
            --expect-status "${_check} line @LOG@ state dead -> recovering tick 57 reason forced, lying face down: humanoid3d_getup_facedown")
  add_test(NAME sandbox_recovery_getup_red COMMAND ${_check} count ${_work}/recovery_getup.png red 4000)
  set_tests_properties(sandbox_recovery_getup_run PROPERTIES FIXTURES_SETUP recovery_getup TIMEOUT 120)
  set_tests_properties(sandbox_recovery_getup_red PROPERTIES FIXTURES_REQUIRED recovery_getup)
else()
  add_test(NAME sandbox_recovery_getup_run
    COMMAND ${CMAKE_COMMAND} -E echo "SKIP: ${_getup_dir} has no get-up clips (tools/fetch_deepmimic.sh fetches them)")
  set_tests_properties(sandbox_recovery_getup_run PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()
add_test(NAME sandbox_getup_dir_refused
  COMMAND bash -c "! \"$1\" --getup-dir \"$2\" 2>\"$3\" && grep -q 'does not hold humanoid3d_getup_facedown.txt' \"$3\""
          bash $<TARGET_FILE:pdtrack_sandbox> ${_work}/no_such_dir ${_work}/getup_refused.err)

set(_recovery_runs sandbox_drop_bad_file sandbox_recovery_getup_run sandbox_recovery_keys sandbox_recovery_click sandbox_recovery_throw_limited_run sandbox_recovery_throw_full_run
  sandbox_recovery_dead_run sandbox_recovery_revive_run sandbox_recovery_back_run)

# A dropped file that cannot play (missing) names itself on stderr and stays
# out of the picker; the clip playing goes on; the run ends normally.
add_test(NAME sandbox_drop_bad_file
  COMMAND ${_run} drop_bad --frames 25 ${_window} --hide-panel --drops "${_work}/no_such_clip.bvh@10" --keys "q@9,q@11"
          --expect-status "${_check} fields @LOG@ 9:clips=1 11:clips=1 11:clip=0 11:clip_time=0.11"
          --expect-status "${_check} line @LOG@ frame 10 drop files 1 added 0 clips 1 playing 0"
          --expect-status "grep -q no_such_clip.bvh:.cannot.open.motion.file ${_work}/drop_bad.err")

# The collision shapes (L, contact mode; sandbox/src/collision_meshes.hpp):
# teal in place of the red solids, where the bodies are (at the same
# instant, 92.1 % of the shapes' pixels are red in the solids' picture,
# measured; the shapes are slimmer than the solids, girth_fraction 0.8); L
# again brings the solids back; in isolation there are no shapes and L
# draws the solids. Measured at 640x360: 7638 teal pixels with L, 0 red;
# 8155 red and 0 teal without.
add_test(NAME sandbox_shapes_run
  COMMAND ${_run} shapes --frames 60 ${_window} --hide-panel --hide-desired --keys "q@9,L@10,q@11"
          --screenshot ${_work}/shapes.png --expect-status "${_check} fields @LOG@ 9:shapes=0 11:shapes=1")
add_test(NAME sandbox_shapes_teal COMMAND ${_check} count ${_work}/shapes.png shapes 4000)
add_test(NAME sandbox_shapes_no_red COMMAND ${_check} count ${_work}/shapes.png red 0 50)
add_test(NAME sandbox_shapes_solids_run
  COMMAND ${_run} shapes_solids --frames 60 ${_window} --hide-panel --hide-desired --screenshot ${_work}/shapes_solids.png)
add_test(NAME sandbox_shapes_where_the_bodies_are
  COMMAND ${_check} overlap ${_work}/shapes.png shapes ${_work}/shapes_solids.png red 0.85)
add_test(NAME sandbox_shapes_off_run
  COMMAND ${_run} shapes_off --frames 60 ${_window} --hide-panel --hide-desired --keys "L@10,q@11,L@30,q@31"
          --screenshot ${_work}/shapes_off.png --expect-status "${_check} fields @LOG@ 11:shapes=1 31:shapes=0")
add_test(NAME sandbox_shapes_off_red COMMAND ${_check} count ${_work}/shapes_off.png red 4000)
add_test(NAME sandbox_shapes_off_no_teal COMMAND ${_check} count ${_work}/shapes_off.png shapes 0 50)
add_test(NAME sandbox_shapes_isolated_run
  COMMAND ${_run} shapes_isolated --frames 60 ${_window} --hide-panel --hide-desired --isolated --keys "L@10,q@11"
          --screenshot ${_work}/shapes_isolated.png --expect-status "${_check} fields @LOG@ 11:shapes=0 11:contact=0")
add_test(NAME sandbox_shapes_isolated_no_teal COMMAND ${_check} count ${_work}/shapes_isolated.png shapes 0 50)
foreach(t shapes shapes_solids shapes_off shapes_isolated)
  set_tests_properties(sandbox_${t}_run PROPERTIES FIXTURES_SETUP ${t} TIMEOUT 120)
endforeach()
set_tests_properties(sandbox_shapes_teal sandbox_shapes_no_red PROPERTIES FIXTURES_REQUIRED shapes)
set_tests_properties(sandbox_shapes_where_the_bodies_are PROPERTIES FIXTURES_REQUIRED "shapes;shapes_solids")
set_tests_properties(sandbox_shapes_off_red sandbox_shapes_off_no_teal PROPERTIES FIXTURES_REQUIRED shapes_off)
set_tests_properties(sandbox_shapes_isolated_no_teal PROPERTIES FIXTURES_REQUIRED shapes_isolated)
set(_shape_runs sandbox_shapes_run sandbox_shapes_solids_run sandbox_shapes_off_run sandbox_shapes_isolated_run)

set_tests_properties(sandbox_key_switching sandbox_settings_from_options sandbox_click_push sandbox_exr_capture sandbox_no_gl_errors
  sandbox_contact_toggle sandbox_throw_key sandbox_throw_drag sandbox_throw_miss sandbox_box_drop PROPERTIES TIMEOUT 180)

# A rig (issue 16, docs/rigs.md): Debian's assimp-testmodels human, read
# where the package puts it. Its skinned mesh replaces the red solids (violet
# pixels, next to no red, no GL error); M brings the solids back (red, no
# violet); --character puts the default motion on its fitted body, drawn
# skinned. Measured at 640x360 (contact mode, on the fitted floor): 9827 violet
# pixels with the mesh, 8043 red with the solids, 0 of the other colour.
set(_rig_models "/usr/share/assimp/models")
if(DEFINED ENV{PDTRACK_ASSIMP_MODELS})
  set(_rig_models "$ENV{PDTRACK_ASSIMP_MODELS}")
endif()
set(_bcn "${_rig_models}/X/BCN_Epileptic.X")
set(_rig_tests "")
if(EXISTS "${_bcn}")
  add_test(NAME sandbox_rig_mesh_run
    COMMAND ${_run} rig_mesh ${_bcn} --frames 60 ${_window} --hide-panel --hide-desired --check-gl
            --screenshot ${_work}/rig_mesh.png)
  add_test(NAME sandbox_rig_mesh COMMAND ${_check} mesh ${_work}/rig_mesh.png 5000 10)
  add_test(NAME sandbox_rig_solids_run
    COMMAND ${_run} rig_solids ${_bcn} --frames 60 ${_window} --hide-panel --hide-desired --check-gl --keys "M@10"
            --screenshot ${_work}/rig_solids.png)
  add_test(NAME sandbox_rig_solids COMMAND ${_check} solids ${_work}/rig_solids.png 4000 10)
  add_test(NAME sandbox_rig_character_run
    COMMAND ${_run} rig_character --character ${_bcn} --frames 60 ${_window} --hide-panel --hide-desired --check-gl
            --screenshot ${_work}/rig_character.png)
  add_test(NAME sandbox_rig_character COMMAND ${_check} mesh ${_work}/rig_character.png 5000 10)
  # A rig dropped on the window (issue 16): its animations join the clip
  # picker and the first plays, skinned. --drops delivers the files to
  # Input::on_drop, the handler the window's GLFW drop callback calls (an
  # XDND drop itself is not synthesised: docs/sandbox.md says what this
  # covers). Measured: 10362 violet pixels at 640x360, 0 red.
  add_test(NAME sandbox_drop_rig_run
    COMMAND ${_run} drop_rig --frames 60 ${_window} --hide-panel --hide-desired --check-gl --drops "${_bcn}@10"
            --keys "q@9,q@11" --screenshot ${_work}/drop_rig.png
            --expect-status "${_check} fields @LOG@ 9:clips=1 9:clip=0 9:skin=0 11:clips=2 11:clip=1 11:skin=1"
            --expect-status "${_check} line @LOG@ frame 10 drop files 1 added 1 clips 2 playing 1 BCN_Epileptic.X: Epileptisch")
  add_test(NAME sandbox_drop_rig COMMAND ${_check} mesh ${_work}/drop_rig.png 5000 10)
  set_tests_properties(sandbox_drop_rig_run PROPERTIES FIXTURES_SETUP drop_rig TIMEOUT 120)
  set_tests_properties(sandbox_drop_rig PROPERTIES FIXTURES_REQUIRED drop_rig)
  list(APPEND _rig_tests sandbox_drop_rig_run)
  # The same through a real drop: pdtrack-xdnd-drop drags the file onto the
  # window over X's drag-and-drop protocol (XDND), as a file manager does,
  # while the sandbox runs, so that GLFW's own drop callback (window.cpp)
  # receives it. Its frame depends on when the window maps: the checks do
  # not name it. Needs Xlib (libx11-dev, third_party/xvfb/README.md).
  find_package(X11 QUIET)
  if(X11_FOUND)
    add_executable(pdtrack_xdnd_drop xdnd_drop.cpp)
    target_compile_options(pdtrack_xdnd_drop PRIVATE -Wall -Wextra)
    target_link_libraries(pdtrack_xdnd_drop PRIVATE X11::X11)
    add_test(NAME sandbox_xdnd_drop_rig_run
      COMMAND ${_run} xdnd_drop_rig --frames 200 ${_window} --hide-panel --hide-desired --check-gl --keys "q@199"
              --screenshot ${_work}/xdnd_drop_rig.png
              --alongside "$<TARGET_FILE:pdtrack_xdnd_drop> 'pdtrack sandbox' ${_bcn}"
              --expect-status "${_check} fields @LOG@ 199:clips=2 199:clip=1 199:skin=1"
              --expect-status "${_check} line @LOG@ drop files 1 added 1 clips 2 playing 1 BCN_Epileptic.X: Epileptisch")
    add_test(NAME sandbox_xdnd_drop_rig COMMAND ${_check} mesh ${_work}/xdnd_drop_rig.png 5000 10)
    set_tests_properties(sandbox_xdnd_drop_rig_run PROPERTIES FIXTURES_SETUP xdnd_drop_rig TIMEOUT 120)
    set_tests_properties(sandbox_xdnd_drop_rig PROPERTIES FIXTURES_REQUIRED xdnd_drop_rig)
    list(APPEND _rig_tests sandbox_xdnd_drop_rig_run)
  else()
    message(STATUS "pdtrack: Xlib not found (libx11-dev), the sandbox's real drag-and-drop test is not registered")
  endif()
  # L draws the collision shapes in place of the skinned mesh too.
  add_test(NAME sandbox_rig_shapes_run
    COMMAND ${_run} rig_shapes ${_bcn} --frames 60 ${_window} --hide-panel --hide-desired --check-gl --keys "L@10"
            --screenshot ${_work}/rig_shapes.png)
  add_test(NAME sandbox_rig_shapes COMMAND ${_check} count ${_work}/rig_shapes.png shapes 4000)
  add_test(NAME sandbox_rig_shapes_no_skin COMMAND ${_check} count ${_work}/rig_shapes.png skin 0 10)
  set_tests_properties(sandbox_rig_shapes_run PROPERTIES FIXTURES_SETUP rig_shapes TIMEOUT 120)
  set_tests_properties(sandbox_rig_shapes sandbox_rig_shapes_no_skin PROPERTIES FIXTURES_REQUIRED rig_shapes)
  list(APPEND _rig_tests sandbox_rig_shapes_run)
  # Driven by the simulation: 1.5 s in (the animation lifts the body 41 cm,
  # the legs tucked), the mesh lies where the solids are at that instant:
  # 76.5 % of its violet pixels are red in the solids picture (measured; a
  # mesh left in its bind pose: 23.2 %).
  add_test(NAME sandbox_rig_air_mesh_run
    COMMAND ${_run} rig_air_mesh ${_bcn} --frames 150 ${_window} --hide-panel --hide-desired --screenshot ${_work}/rig_air_mesh.png)
  add_test(NAME sandbox_rig_air_solids_run
    COMMAND ${_run} rig_air_solids ${_bcn} --solids --frames 150 ${_window} --hide-panel --hide-desired --screenshot ${_work}/rig_air_solids.png)
  add_test(NAME sandbox_rig_air COMMAND ${_check} overlap ${_work}/rig_air_mesh.png skin ${_work}/rig_air_solids.png red 0.5)
  foreach(t air_mesh air_solids)
    set_tests_properties(sandbox_rig_${t}_run PROPERTIES FIXTURES_SETUP rig_${t} TIMEOUT 120)
    list(APPEND _rig_tests sandbox_rig_${t}_run)
  endforeach()
  set_tests_properties(sandbox_rig_air PROPERTIES FIXTURES_REQUIRED "rig_air_mesh;rig_air_solids")
  foreach(t mesh solids character)
    set_tests_properties(sandbox_rig_${t}_run PROPERTIES FIXTURES_SETUP rig_${t} TIMEOUT 120)
    set_tests_properties(sandbox_rig_${t} PROPERTIES FIXTURES_REQUIRED rig_${t})
    list(APPEND _rig_tests sandbox_rig_${t}_run)
  endforeach()
else()
  message(STATUS "pdtrack: ${_bcn} not found (assimp-testmodels), the sandbox's rig tests are not registered")
endif()

# One Xvfb at a time: concurrent `xvfb-run -a` can race for a display number.
set_tests_properties(sandbox_screenshot_local sandbox_screenshot_world sandbox_screenshot_lincomp sandbox_screenshot_ffcomp
  sandbox_control_no_ghost_run sandbox_control_no_red_run
  sandbox_key_switching sandbox_settings_from_options sandbox_click_push sandbox_exr_capture sandbox_no_gl_errors
  sandbox_contact_toggle sandbox_throw_key sandbox_throw_drag sandbox_throw_miss sandbox_box_drop
  sandbox_contact_points_run sandbox_contact_points_control_run sandbox_ground_run sandbox_feet_contact_run sandbox_feet_isolated_run
  ${_recovery_runs} ${_shape_runs} ${_rig_tests} PROPERTIES RESOURCE_LOCK xvfb)
