#include "options.hpp"

#include <CLI/CLI.hpp>

#include "cli11_numbers.hpp"

#include "pdtrack/tracker.hpp"
#include "throwing.hpp"

namespace sandbox {

std::optional<int> parse_options(int argc, char** argv, Options& o) {
  CLI::App app{"pdtrack-sandbox: watch the state-error methods track motion capture, live"};
  pdtrack::TrackerSettings& tracker = o.simulation.tracker;
  std::string method(pdtrack::to_string(tracker.error.method)), reference(pdtrack::to_string(tracker.error.reference));
  double kp = tracker.gains.kp;
  o.data_dir = PDTRACK_SANDBOX_DATA_DIR;
  app.add_option("motions", o.motions,
                 "BVH / DeepMimic / keyframe clips or rigs (glTF, FBX, Collada, .x: each animation a clip) for the picker "
                 "(default: the project's default motion)");
  app.add_option("--character", o.character, "a rig whose fitted character the other clips drive, drawn skinned");
  app.add_flag("--solids", o.solids, "start with the model's solids instead of a rig's skinned mesh (M toggles)");
  app.add_option("--frames", o.frames, "run this many frames, then exit 0 (headless use)")->check(CLI::NonNegativeNumber);
  app.add_option("--screenshot", o.screenshot, "save the last frame as this PNG (with --frames)");
  app.add_flag("--screenshot-ui", o.screenshot_with_ui, "include the panel in the screenshot");
  app.add_option("--method", method, "local | world | lincomp | ffcomp")
      ->check(CLI::IsMember({"local", "world", "lincomp", "linear_compensation", "ffcomp", "feedforward_compensation"}));
  app.add_option("--reference", reference, "World method's reference frame: world | root")->check(CLI::IsMember({"world", "root"}));
  app.add_option("--scale", o.simulation.scale, "the simulated model's kinematic scale (paper: 1.0, 1.1)")->check(CLI::Range(0.5, 2.0));
  app.add_option("--beta", tracker.error.beta, "compensation weight beta (Linear and feed-forward Compensation)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--kp", kp, "proportional gain kp (1/s^2); kv = 2 sqrt(kp)")->check(pdtrack::cli11::positive_number);
  app.add_option("--keys", o.keys, "scripted keys KEY@FRAME,... e.g. \"2@50,3@100,F12@110\"");
  app.add_option("--clicks", o.clicks, "scripted left clicks X:Y@FRAME,... (window coordinates): push the body there");
  app.add_option("--drops", o.drops,
                 "scripted file drops FILE[;FILE...]@FRAME,...: as if dropped on the window (the drop callback's handler)");
  app.add_option("--drags", o.drags, "scripted right drags X0:Y0-X1:Y1@FRAME,...: throw a ball at X0:Y0, 0.1 m/s per pixel");
  bool isolated = false;
  app.add_flag("--isolated", isolated, "the paper's isolated character: no collision shapes, no fitted floor (C toggles)");
  app.add_flag("--contact-aware", tracker.contact.aware,
               "the contact-aware controller: the ground carries the body, the root the residual (A toggles)");
  app.add_flag("--plant-feet", o.simulation.plant_feet,
               "contact mode: the desired feet held still and flat on the floor while planted (F toggles)");
  app.add_flag("--contacts", o.show_contacts, "show contact points and normals (O)");
  app.add_flag("--shapes", o.show_collision_shapes, "draw the simulated character's collision shapes (L)");
  app.add_flag("--contacts-tab", o.contacts_tab, "open the panel on its contacts tab (floor, props, contact measures)");
  app.add_flag("--strength-tab", o.strength_tab, "open the panel on its strength tab (state, root, muscles)");
  app.add_option("--throw-speed", o.throw_speed_m_s, "the speed of B's balls and right clicks (m/s)")
      ->check(CLI::Range(min_throw_speed_m_s, max_throw_speed_m_s));
  app.add_option("--ball-mass", o.ball_mass_kg, "the thrown balls' mass (kg; default 0.45, a football)")
      ->check(CLI::Range(min_ball_mass_kg, max_ball_mass_kg));
  app.add_option("--camera", o.camera, "YAW:PITCH:DISTANCE:HEIGHT (degrees, m; HEIGHT above the floor of the point looked at)");
  app.add_option("--width", o.width, "window width")->check(CLI::Range(64, 8192));
  app.add_option("--height", o.height, "window height")->check(CLI::Range(64, 8192));
  app.add_option("--data", o.data_dir, "the project's data folder (for the default motion)");
  app.add_option("--getup-dir", o.getup_dir,
                 "a folder with humanoid3d_getup_facedown.txt and humanoid3d_getup_faceup.txt (tools/fetch_deepmimic.sh): "
                 "a fallen character gets up with them (default: none, the root lifts it back)")
      ->check([](const std::string& dir) {
        const std::string missing = pdtrack::missing_getup_clip(dir);
        return missing.empty() ? missing : dir + " does not hold " + missing + " (tools/fetch_deepmimic.sh fetches the get-up clips)";
      });
  app.add_option("--capture-dir", o.capture_dir, "folder for F12's EXR files");
  app.add_flag("--check-gl", o.check_gl, "count GL errors (debug output + glGetError per frame); exit 3 if any");
  app.add_option("--frame-dt", o.frame_dt_s, "simulated seconds per frame (default: wall clock; with --frames one 10 ms tick)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--wall-clock", o.wall_clock, "with --frames: advance by the wall clock, as interactively (real-time check)");
  app.add_flag("--hide-panel", o.hide_panel, "start with the panel hidden (Tab)");
  app.add_flag("--hide-desired", o.hide_desired, "do not draw the desired (white) character");
  app.add_flag("--hide-simulated", o.hide_simulated, "do not draw the simulated (red) character");
  app.add_flag("--targets", o.show_targets, "show Linear Compensation's targets (T)");
  bool no_vsync = false;
  app.add_flag("--no-vsync", no_vsync, "do not wait for the display's refresh");
  pdtrack::cli11::refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  tracker.error.method = pdtrack::parse_error_method(method);
  tracker.error.reference = pdtrack::parse_reference_frame(reference);
  tracker.gains = pdtrack::Gains::critically_damped(kp);
  o.simulation.contact = !isolated;
  o.vsync = !no_vsync && o.frames == 0;  // a bounded run goes as fast as it can
  return std::nullopt;
}

}  // namespace sandbox
