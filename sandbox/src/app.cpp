#include "app.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <GLFW/glfw3.h>

#include "clip_loader.hpp"
#include "collision_meshes.hpp"
#include "picking.hpp"
#include "tracker/contact_model.hpp"
#include "throwing.hpp"

namespace sandbox {
namespace {

// G cycles through these (the paper's kp = 200 among them).
constexpr double kp_choices[] = {50.0, 100.0, 200.0, 400.0, 800.0};

std::vector<Mesh> body_meshes(const pdtrack::Model& model) {
  std::vector<Mesh> meshes;
  for (const pdtrack::Body& b : model.bodies()) meshes.push_back(solid_mesh(b.solid));
  return meshes;
}

WindowSettings window_settings(const Options& o) {
  WindowSettings w;
  w.width = o.width;
  w.height = o.height;
  w.debug_context = o.check_gl;
  w.vsync = o.vsync;
  return w;
}

}  // namespace

App::App(const Options& options)
    : options_(options),
      window_(window_settings(options)),
      gl_check_(options.check_gl),
      ui_(window_),
      input_(*this, camera_, window_) {
  window_.set_sink(&input_);
  script_ = parse_key_script(options_.keys);
  clicks_ = parse_click_script(options_.clicks);
  drags_ = parse_drag_script(options_.drags);
  drops_ = parse_drop_script(options_.drops);
  if (!options_.camera.empty()) camera_.set_start(parse_camera_start(options_.camera));
  view_.panel = !options_.hide_panel;
  view_.contacts = options_.show_contacts;
  view_.collision_shapes = options_.show_collision_shapes;
  if (options_.contacts_tab) ui_.select_contacts_tab();
  if (options_.strength_tab) ui_.select_strength_tab();
  if (options_.throw_speed_m_s > 0) view_.throw_speed_m_s = float(options_.throw_speed_m_s);
  if (options_.ball_mass_kg > 0) view_.ball_mass_kg = float(options_.ball_mass_kg);
  view_.targets = options_.show_targets;
  view_.desired = !options_.hide_desired;
  view_.simulated = !options_.hide_simulated;
  view_.skin = !options_.solids;
  if (!options_.character.empty()) character_ = rigs_.get(options_.character);
  if (options_.motions.empty()) {
    clips_.push_back({default_motion_file(options_.data_dir), "", ""});
    clips_.back().label = clip_label(clips_.back().file);
  } else {
    for (const auto& m : options_.motions)
      for (ClipEntry& e : clip_entries(m, rigs_)) clips_.push_back(std::move(e));
  }
  LoadedClip first = load_clip(clips_.front(), rigs_, character_);  // the first clip must load
  sim_ = std::make_unique<Simulation>(first.motion, options_.simulation);
  if (!options_.getup_dir.empty())  // both files there: options.cpp
    sim_->set_getup_clips(pdtrack::load_getup_clips(options_.getup_dir, 1.0 / sim_->world().tick_s()));
  use_clip(std::move(first));
}

void App::use_clip(LoadedClip clip) {
  rig_ = std::move(clip.rig);
  rig_animation_ = clip.animation;
  renderer_.set_skin(rig_.get());
  rig_pose_ = rig_ ? pdtrack::make_rig_pose(*rig_) : pdtrack::RigPose{};
  character_changed();
}

App::~App() = default;

void App::character_changed() {
  const pdtrack::Tracker& t = sim_->tracker();
  simulated_meshes_ = body_meshes(t.simulated_model());
  desired_meshes_ = body_meshes(t.trajectory_model());
  renderer_.set_character(Renderer::Character::simulated, t.simulated_model(), simulated_meshes_);
  renderer_.set_character(Renderer::Character::desired, t.trajectory_model(), desired_meshes_);
  std::vector<Mesh> shapes;
  if (const pdtrack::ContactModel* contact = t.motion().contact_model())
    for (const pdtrack::CollisionGeometry& g : contact->geometry) shapes.push_back(collision_mesh(g));
  renderer_.set_collision_shapes(shapes);
  simulated_poses_.resize(simulated_meshes_.size());
  desired_poses_.resize(desired_meshes_.size());
  camera_snapped_ = false;
}

bool App::select_clip(int index) {
  if (clips_.empty()) return false;
  index = (index % int(clips_.size()) + int(clips_.size())) % int(clips_.size());
  try {
    LoadedClip clip = load_clip(clips_[size_t(index)], rigs_, character_);
    sim_->replace_motion(clip.motion);
    use_clip(std::move(clip));
  } catch (const std::exception& e) {
    clip_error_ = e.what();
    std::fprintf(stderr, "pdtrack-sandbox: %s\n", e.what());
    return false;
  }
  clip_error_.clear();
  current_clip_ = index;
  return true;
}

void App::add_clips(const std::vector<std::filesystem::path>& files) {
  const size_t first = clips_.size();
  for (const auto& f : files) {
    try {
      // A rig: each of its animations. Each entry is loaded once here, so
      // that a file that cannot play (missing, malformed) names itself now
      // and stays out of the picker.
      std::vector<ClipEntry> entries = clip_entries(f, rigs_);
      for (const ClipEntry& e : entries) load_clip(e, rigs_, character_);
      for (ClipEntry& e : entries) clips_.push_back(std::move(e));
    } catch (const std::exception& e) {
      clip_error_ = e.what();
      std::fprintf(stderr, "pdtrack-sandbox: %s\n", e.what());
    }
  }
  const bool played = clips_.size() > first && select_clip(int(first));  // play the first dropped clip
  // One line a test can read: what the picker gained and what plays now.
  std::printf("frame %lld drop files %d added %d clips %d playing %d %s\n", frame_, int(files.size()),
              int(clips_.size() - first), int(clips_.size()), played ? 1 : 0, clips_[size_t(current_clip_)].label.c_str());
  std::fflush(stdout);
}

void App::set_scale(double scale) {
  sim_->set_scale(scale);
  character_changed();
}

void App::perform(const Command& command) {
  const pdtrack::TrackerSettings& live = sim_->settings().tracker;
  switch (command.action) {
    case Action::toggle_help: view_.help = !view_.help; break;
    case Action::method_local: sim_->set_method(pdtrack::ErrorMethod::local); break;
    case Action::method_world: sim_->set_method(pdtrack::ErrorMethod::world); break;
    case Action::method_lincomp: sim_->set_method(pdtrack::ErrorMethod::linear_compensation); break;
    case Action::method_ffcomp: sim_->set_method(pdtrack::ErrorMethod::feedforward_compensation); break;
    case Action::beta_down: sim_->set_beta(std::round((live.error.beta - 0.1) * 10) / 10); break;
    case Action::beta_up: sim_->set_beta(std::round((live.error.beta + 0.1) * 10) / 10); break;
    case Action::set_beta: sim_->set_beta(command.value); break;
    case Action::toggle_scale: set_scale(sim_->settings().scale == 1.0 ? 1.1 : 1.0); break;
    case Action::toggle_pause: view_.paused = !view_.paused; break;
    case Action::single_tick:
      view_.paused = true;  // a single step only makes sense on a paused clip
      sim_->single_tick();
      print_state_changes();
      break;
    case Action::restart: sim_->restart(); break;
    case Action::next_clip: select_clip(current_clip_ + 1); break;
    case Action::previous_clip: select_clip(current_clip_ - 1); break;
    case Action::select_clip: select_clip(int(command.value)); break;
    case Action::cycle_gains: {
      const auto* it = std::find(std::begin(kp_choices), std::end(kp_choices), live.gains.kp);
      sim_->set_kp(it == std::end(kp_choices) || it + 1 == std::end(kp_choices) ? kp_choices[0] : *(it + 1));
      break;
    }
    case Action::set_kp: sim_->set_kp(command.value); break;
    case Action::set_reference: sim_->set_reference(pdtrack::ReferenceFrame(int(command.value))); break;
    case Action::save_exr: exr_pending_ = true; break;  // written once the scene is next drawn
    case Action::toggle_targets: view_.targets = !view_.targets; break;
    case Action::toggle_panel: view_.panel = !view_.panel; break;
    case Action::toggle_skin: view_.skin = !view_.skin; break;
    case Action::reset_camera:
      camera_.reset();
      camera_snapped_ = false;
      break;
    case Action::quit: quit_ = true; break;
    case Action::toggle_contact:
      sim_->set_contact(!sim_->settings().contact);
      character_changed();
      break;
    case Action::toggle_contact_aware: sim_->set_contact_aware(!sim_->settings().tracker.contact.aware); break;
    case Action::toggle_plant_feet:
      sim_->set_plant_feet(!sim_->settings().plant_feet);
      character_changed();  // a new tracker, as for contact mode
      break;
    case Action::throw_ball:
      // At the point the camera looks at: the centre of the view (of the
      // part the panel leaves free).
      throw_along({camera_.eye_world_m(), glm::normalize(camera_.target_world_m() - camera_.eye_world_m())},
                  view_.throw_speed_m_s, "key");
      break;
    case Action::drop_box:
      sim_->drop_box();
      std::printf("frame %lld drop box props %d\n", frame_, int(sim_->props().size()));
      std::fflush(stdout);
      break;
    case Action::clear_props: sim_->clear_props(); break;
    case Action::toggle_contact_points: view_.contacts = !view_.contacts; break;
    case Action::toggle_collision_shapes: view_.collision_shapes = !view_.collision_shapes; break;
    case Action::set_throw_speed:
      view_.throw_speed_m_s = float(std::clamp(command.value, min_throw_speed_m_s, max_throw_speed_m_s));
      break;
    case Action::set_ball_mass:
      view_.ball_mass_kg = float(std::clamp(command.value, min_ball_mass_kg, max_ball_mass_kg));
      break;
    case Action::set_push_impulse: view_.push_impulse_ns = float(command.value); break;
    case Action::reset_stats: sim_->reset_measures(); break;
    case Action::toggle_simulated: view_.simulated = !view_.simulated; break;
    case Action::toggle_desired: view_.desired = !view_.desired; break;
    case Action::toggle_shadows: view_.shadows = !view_.shadows; break;
    case Action::toggle_follow: view_.follow = !view_.follow; break;
    case Action::cycle_root_mode: {
      pdtrack::RootStrength root = live.root;
      root.mode = root.mode == pdtrack::RootMode::full      ? pdtrack::RootMode::limited
                  : root.mode == pdtrack::RootMode::limited ? pdtrack::RootMode::free
                                                            : pdtrack::RootMode::full;
      sim_->set_root(root);
      break;
    }
    case Action::set_root_mode: {
      pdtrack::RootStrength root = live.root;
      root.mode = pdtrack::RootMode(std::clamp(int(command.value), 0, 2));
      sim_->set_root(root);
      break;
    }
    case Action::root_budget_down:
    case Action::root_budget_up:
    case Action::set_root_moment_budget: {
      pdtrack::RootStrength root = live.root;
      const double step = command.action == Action::root_budget_up ? 0.05 : -0.05;
      root.max_moment = command.action == Action::set_root_moment_budget ? command.value
                                                                         : std::round((root.max_moment + step) * 100) / 100;
      sim_->set_root(root);
      break;
    }
    case Action::set_root_force_budget: {
      pdtrack::RootStrength root = live.root;
      root.max_force = command.value;
      sim_->set_root(root);
      break;
    }
    case Action::muscles_down:
    case Action::muscles_up: {
      const double step = command.action == Action::muscles_up ? 0.1 : -0.1;
      sim_->set_muscle_strength(-1, std::round((sim_->mean_muscle_strength() + step) * 10) / 10);
      break;
    }
    case Action::set_muscle_strength: sim_->set_muscle_strength(command.body, command.value); break;
    case Action::kill: sim_->kill(); break;
    case Action::revive: sim_->revive(); break;
  }
}

void App::click(double x, double y) {
  int w = 0, h = 0;
  window_.window_size(w, h);
  if (w <= 0 || h <= 0) return;
  const Ray ray = camera_.ray_through(x, y, w, h);
  const pdtrack::Model& model = sim_->tracker().simulated_model();
  const auto hit = pick_body(ray, model, simulated_meshes_, simulated_poses_);
  if (!hit) {
    std::printf("frame %lld push missed at %.0f %.0f\n", frame_, x, y);
    return;
  }
  sim_->push(hit->body, hit->point_world_m, ray.direction_world, view_.push_impulse_ns);
  pushed_body_ = hit->body;
  std::printf("frame %lld push body %s impulse_ns %.1f over %d ticks\n", frame_, model.body(hit->body).name.c_str(),
              double(view_.push_impulse_ns), sim_->push_ticks);
  std::fflush(stdout);
}

void App::throw_at(double x, double y, double speed_m_s) {
  int w = 0, h = 0;
  window_.window_size(w, h);
  if (w <= 0 || h <= 0) return;
  throw_along(camera_.ray_through(x, y, w, h), speed_m_s > 0 ? speed_m_s : view_.throw_speed_m_s,
              speed_m_s > 0 ? "drag" : "click");
}

FloorPlane App::floor() const {
  const pdtrack::FloorFit f = sim_->tracker().motion().floor();  // z = 0 in isolation
  return {f.normal_world, f.offset_m};
}

void App::throw_along(const Ray& ray, double speed_m_s, const char* how) {
  glm::dvec3 target = ray.origin_world_m + 10.0 * ray.direction_world;
  const char* at = "nothing";
  const FloorPlane plane = floor();
  if (const auto hit = pick_body(ray, sim_->tracker().simulated_model(), simulated_meshes_, simulated_poses_)) {
    target = hit->point_world_m;
    at = sim_->tracker().simulated_model().body(hit->body).name.c_str();
  } else if (const double towards = glm::dot(plane.normal_world, ray.direction_world); towards < -1e-6) {
    const double s = (plane.offset_m - glm::dot(plane.normal_world, ray.origin_world_m)) / towards;
    if (s > 0 && s < 50) {
      target = ray.origin_world_m + s * ray.direction_world;
      at = "floor";
    }
  }
  // Half a metre in front of the eye: not inside the near plane.
  const glm::dvec3 from = ray.origin_world_m + 0.5 * ray.direction_world;
  const glm::dvec3 velocity = aim_velocity(from, target, speed_m_s, sim_->gravity_world());
  sim_->add_prop(pdtrack::projectile(from, velocity, ball_radius_m, view_.ball_mass_kg));
  std::printf("frame %lld throw %s speed_m_s %.1f at %s target %.3f %.3f %.3f props %d mass_kg %.2f\n", frame_, how,
              speed_m_s, at, target.x, target.y, target.z, int(sim_->props().size()), double(view_.ball_mass_kg));
  std::fflush(stdout);
}

void App::print_hits() {
  for (const PropHit& h : sim_->take_hits())
    std::printf("frame %lld hit body %s by prop impulse_ns %.3f depth_mm %.2f tick %lld\n", frame_,
                sim_->tracker().simulated_model().body(h.body).name.c_str(), h.normal_impulse_ns, 1e3 * h.depth_m, h.tick);
  std::fflush(stdout);
}

void App::print_state_changes() {
  for (const pdtrack::StateChange& c : sim_->take_state_changes())
    std::printf("frame %lld state %s -> %s tick %lld reason %s\n", frame_, pdtrack::to_string(c.from),
                pdtrack::to_string(c.to), c.tick, c.reason.c_str());
  std::fflush(stdout);
}

void App::print_status(const std::string& event) const {
  // One machine-readable line per scripted event; the tests read it. The
  // method is the one the panel shows (reported_method).
  const auto contact = sim_->contact_measures();
  const pdtrack::RootStrength& root = sim_->tracker().settings().root;  // what the tracker uses
  std::printf("frame %lld key %s method %s clip_time %.2f scale %.2f beta %.2f kp %.0f paused %d ticks %lld linear_cm %.3f "
              "contact %d props %d floor_z %.4f penetration_mm %.3f root_force_pct %.3f skin %d "
              "state %s root %s root_force_budget %.2f root_moment_budget %.2f muscles %.2f knockdowns %d shapes %d clips %d clip %d "
              "getups %d lifts %d aware %d plant_feet %d\n",
              frame_, event.c_str(), reported_method(*sim_).c_str(), sim_->clip_time_s(), sim_->settings().scale,
              sim_->settings().tracker.error.beta, sim_->settings().tracker.gains.kp, view_.paused ? 1 : 0, sim_->ticks(),
              sim_->errors().latest(ErrorMonitor::linear_all), sim_->tracker().contact_mode() ? 1 : 0,
              int(sim_->props().size()), sim_->tracker().motion().floor().height_at_origin_m,
              contact ? 1e3 * contact->totals.mean_penetration_m() : 0.0,
              contact ? 100 * contact->totals.mean_root_force() : 0.0, rig_ && view_.skin ? 1 : 0,
              pdtrack::to_string(sim_->state()), root_mode_name(root.mode), root.max_force, root.max_moment,
              sim_->mean_muscle_strength(), sim_->tracker().status().knockdowns,
              view_.collision_shapes && sim_->tracker().motion().contact_model() ? 1 : 0, int(clips_.size()), current_clip_,
              sim_->tracker().status().getups, sim_->tracker().status().lifts,
              sim_->tracker().settings().contact.aware ? 1 : 0, sim_->tracker().motion().options().contact.plant_feet ? 1 : 0);
  std::fflush(stdout);
}

void App::save_exr() {
  exr_pending_ = false;
  const ExrFrame frame = renderer_.read_scene_frame();
  std::error_code ec;
  std::filesystem::create_directories(options_.capture_dir, ec);
  char name[160];
  std::snprintf(name, sizeof name, "pdtrack-%s-%s-t%.2f-f%lld.exr", std::filesystem::path(clips_[size_t(current_clip_)].label).stem().c_str(),
                reported_method(*sim_).c_str(), sim_->clip_time_s(), frame_);
  const std::filesystem::path file = options_.capture_dir / name;
  try {
    write_exr(file, frame);
    last_capture_ = file.string();
    std::printf("capture %s %dx%d\n", file.c_str(), frame.width, frame.height);
    std::fflush(stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdtrack-sandbox: %s\n", e.what());
  }
}

void App::render_frame(double elapsed_s) {
  int fb_w = 0, fb_h = 0;
  window_.framebuffer_size(fb_w, fb_h);
  // Paused: show the current state itself, not a blend towards it.
  const double alpha = view_.paused ? 1.0 : sim_->interpolation_alpha();
  sim_->simulated_poses(alpha, simulated_poses_);
  sim_->desired_poses(alpha, desired_poses_);

  if (view_.follow) {
    // The camera follows the desired pelvis on the ground plane, eased so
    // that the clip's root motion does not shake the view.
    const glm::dvec3 pelvis = desired_poses_[pdtrack::pelvis].origin_world_m;
    const glm::dvec3 goal(pelvis.x, pelvis.y, floor().height_at(pelvis.x, pelvis.y) + camera_.start().follow_height_m);
    const glm::dvec3 eased = goal + (camera_.follow_point_world_m() - goal) * std::exp(-3.0 * elapsed_s);
    camera_.set_follow_point(camera_snapped_ ? eased : goal);
    camera_snapped_ = true;
  }
  if (!sim_->pushing()) pushed_body_ = -1;

  SceneView v;
  v.view_from_world = camera_.view_from_world();
  v.clip_from_view = camera_.clip_from_view(fb_h > 0 ? double(fb_w) / fb_h : 1.0);
  v.eye_world_m = glm::vec3(camera_.eye_world_m());
  v.near_m = camera_.near_m();
  v.far_m = camera_.far_m();
  v.simulated_poses = simulated_poses_;
  v.desired_poses = desired_poses_;
  v.show_simulated = view_.simulated;
  v.show_desired = view_.desired;
  v.show_shadows = view_.shadows;
  if (view_.targets && sim_->settings().tracker.error.method == pdtrack::ErrorMethod::linear_compensation)
    v.compensation = sim_->tracker().compensation();
  v.highlighted_body = pushed_body_;
  v.state = sim_->state();
  v.floor = floor();
  prop_draws_.clear();
  for (const PropEntry& p : sim_->props())
    prop_draws_.push_back({p.prop.shape, p.prop.half_extents_m, p.prop.radius_m, p.prop.length_m, sim_->prop_pose(p, alpha)});
  v.props = prop_draws_;
  if (view_.contacts) v.contacts = sim_->contact_points();
  if (rig_ && view_.skin) {
    // The rig's bones from the simulated bodies; the others (fingers, face)
    // as its own animation moves them at this clip time.
    const double t = sim_->motion().info.start_s + sim_->clip_time_s();
    pdtrack::pose_rig(*rig_, simulated_poses_, rig_animation_, t, rig_pose_);
    v.skinning = rig_pose_.skinning;
  }
  v.show_collision_shapes = view_.collision_shapes;
  renderer_.render(v, fb_w, fb_h);
  if (exr_pending_) save_exr();
}

void App::deliver_scripted_events() {
  // Through the same handlers as real events (after the UI's filter).
  while (next_scripted_ < script_.size() && script_[next_scripted_].frame <= frame_) {
    input_.on_key(script_[next_scripted_].glfw_key, 0);
    print_status(script_[next_scripted_].name);
    ++next_scripted_;
  }
  while (next_click_ < clicks_.size() && clicks_[next_click_].frame <= frame_) {
    const ScriptedClick& c = clicks_[next_click_++];
    input_.on_mouse_button(GLFW_MOUSE_BUTTON_LEFT, true, c.x_px, c.y_px);
    input_.on_mouse_button(GLFW_MOUSE_BUTTON_LEFT, false, c.x_px, c.y_px);
  }
  // The handler the window's GLFW drop callback calls (window.cpp).
  while (next_drop_ < drops_.size() && drops_[next_drop_].frame <= frame_) input_.on_drop(drops_[next_drop_++].files);
  while (next_drag_ < drags_.size() && drags_[next_drag_].frame <= frame_) {
    const ScriptedDrag& d = drags_[next_drag_++];
    input_.on_cursor(d.from_x_px, d.from_y_px);
    input_.on_mouse_button(GLFW_MOUSE_BUTTON_RIGHT, true, d.from_x_px, d.from_y_px);
    input_.on_cursor(d.to_x_px, d.to_y_px);
    input_.on_mouse_button(GLFW_MOUSE_BUTTON_RIGHT, false, d.to_x_px, d.to_y_px);
  }
}

int App::run() {
  using clock = std::chrono::steady_clock;
  const bool bounded = options_.frames > 0;
  // A bounded run is deterministic: each frame advances a fixed time (one
  // tick unless --frame-dt), however slowly software GL draws it.
  const double fixed_dt =
      options_.frame_dt_s > 0 ? options_.frame_dt_s : (bounded && !options_.wall_clock ? 0.01 : 0.0);
  auto last = clock::now();
  Rgba8Image screenshot;
  while (!quit_ && !window_.should_close()) {
    window_.poll_events();
    deliver_scripted_events();
    const auto now = clock::now();
    const double wall_s = std::chrono::duration<double>(now - last).count();
    last = now;
    frames_per_s_ = frames_per_s_ == 0 ? 1.0 / std::max(wall_s, 1e-6) : 0.95 * frames_per_s_ + 0.05 / std::max(wall_s, 1e-6);
    // A long stall (a dragged window, a breakpoint) is not physics time.
    const double elapsed_s = fixed_dt > 0 ? fixed_dt : std::min(wall_s, 0.25);
    if (!view_.paused) sim_->advance(elapsed_s);
    print_hits();
    print_state_changes();
    const RealTimeReport& rt = sim_->real_time();
    if (fixed_dt == 0 && !rt.real_time && !reported_slow_)
      std::fprintf(stderr,
                   "pdtrack-sandbox: not real time: %d ticks dropped in the last second (frames take %.1f ms; "
                   "physics %.2f ms per tick; at most %d ticks per frame)\n",
                   rt.ticks_dropped, rt.frame_ms, rt.physics_ms_per_tick, Simulation::max_ticks_per_frame);
    reported_slow_ = !rt.real_time;

    render_frame(elapsed_s);
    const bool last_frame = bounded && frame_ + 1 >= options_.frames;
    if (last_frame && !options_.screenshot.empty() && !options_.screenshot_with_ui) screenshot = renderer_.read_scene_colour();

    ui_.begin_frame();
    PanelContext ctx;
    ctx.clips = clips_;
    ctx.current_clip = current_clip_;
    ctx.clip_error = clip_error_;
    ctx.last_capture = last_capture_;
    ctx.kp_choices = kp_choices;
    ctx.frames_per_s = frames_per_s_;
    ctx.fixed_step_s = fixed_dt;
    ctx.throw_drag = input_.throw_drag();
    ctx.has_rig = rig_ != nullptr;
    const PanelOutput panel = ui_.draw(*sim_, view_, ctx);
    int win_w = 0, win_h = 0;
    window_.window_size(win_w, win_h);
    // Centre the character in what the panel leaves of the window.
    camera_.set_lens_shift(view_.panel && win_w > 0 ? std::min(0.45, panel.panel_right_px / win_w) : 0.0);
    ui_.end_frame();
    if (last_frame && !options_.screenshot.empty() && options_.screenshot_with_ui) {
      int w = 0, h = 0;
      window_.framebuffer_size(w, h);
      screenshot = renderer_.read_window(w, h);
    }
    gl_check_.end_frame(frame_);
    window_.swap_buffers();

    for (const Command& c : panel.commands) perform(c);
    ++frame_;
    if (bounded && frame_ >= options_.frames) break;
  }
  if (!options_.screenshot.empty() && screenshot.width > 0) {
    write_png(options_.screenshot, screenshot);
    std::printf("screenshot %s %dx%d\n", options_.screenshot.c_str(), screenshot.width, screenshot.height);
  }
  const RealTimeReport& rt = sim_->real_time();
  std::printf("done frames %lld ticks %lld method %s clip_time %.2f gl_errors %d divergences %d "
              "physics_ms_per_tick %.3f frame_ms %.1f ticks_dropped_per_s %d contact %d props %d\n",
              frame_, sim_->ticks(), reported_method(*sim_).c_str(), sim_->clip_time_s(), gl_check_.errors(),
              sim_->tracker().status().divergence_events, rt.physics_ms_per_tick, rt.frame_ms, rt.ticks_dropped,
              sim_->tracker().contact_mode() ? 1 : 0, int(sim_->props().size()));
  if (options_.check_gl && gl_check_.errors() > 0) {
    std::fprintf(stderr, "pdtrack-sandbox: %d GL errors\n", gl_check_.errors());
    return 3;
  }
  return 0;
}

}  // namespace sandbox
