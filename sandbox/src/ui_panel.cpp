#include "ui_panel.hpp"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <cmath>
#include <cstdio>

#include "input.hpp"
#include "renderer.hpp"
#include "window.hpp"
#include "control/trajectory.hpp"

namespace sandbox {

namespace {

// ImGui 1.86 has no SeparatorText.
void section(const char* title) {
  ImGui::Separator();
  ImGui::TextDisabled("%s", title);
}

}  // namespace

std::string reported_method(const Simulation& s) {
  return std::string(pdtrack::to_string(s.tracker().settings().error.method));
}

UiPanel::UiPanel(Window& window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working folder
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  window.set_ui_captures_input([] { return ImGui::GetIO().WantCaptureMouse; },
                               [] { return ImGui::GetIO().WantCaptureKeyboard; });
}

UiPanel::~UiPanel() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void UiPanel::begin_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void UiPanel::end_frame() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void UiPanel::draw_help(const ViewToggles& view, std::vector<Command>& commands) {
  if (!view.help) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 10, vp->WorkPos.y + 10), ImGuiCond_Always,
                          ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.85f);
  bool open = true;
  ImGui::Begin("Help (H)", &open, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
  if (!open) commands.push_back({Action::toggle_help});
  if (ImGui::BeginTable("keys", 2)) {
    for (const KeyBinding& b : key_bindings()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(b.key_label);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(b.description);
    }
    ImGui::EndTable();
  }
  ImGui::Separator();
  ImGui::TextUnformatted("left drag: orbit   middle drag: pan   wheel: zoom");
  ImGui::TextUnformatted("left click on a body: push it (size in the panel)");
  ImGui::TextUnformatted("right drag: throw a ball at the pressed point, 0.1 m/s per pixel");
  ImGui::TextUnformatted("right click: throw at the panel's speed");
  ImGui::TextUnformatted("drop BVH / DeepMimic files or rigs (glTF, FBX, Collada, .x) on the window to add clips");
  ImGui::End();
}

namespace {

// A checkbox showing `value` that asks for `toggle` when clicked.
void toggle_box(const char* label, bool value, Action toggle, std::vector<Command>& commands) {
  if (ImGui::Checkbox(label, &value)) commands.push_back({toggle});
}

void draw_throw_drag(const ThrowDrag& drag) {
  if (!drag.active || drag.speed_m_s <= 0) return;
  ImDrawList* d = ImGui::GetForegroundDrawList();
  const ImVec2 from(float(drag.from_x_px), float(drag.from_y_px)), to(float(drag.to_x_px), float(drag.to_y_px));
  const ImU32 colour = IM_COL32(80, 190, 255, 255);
  d->AddLine(from, to, colour, 2.0f);
  d->AddCircle(from, 7.0f, colour, 16, 2.0f);
  char label[32];
  std::snprintf(label, sizeof label, "%.1f m/s", drag.speed_m_s);
  d->AddText(ImVec2(to.x + 10, to.y - 8), colour, label);
}

}  // namespace

void UiPanel::draw_contact_section(const Simulation& sim, const ViewToggles& view, std::vector<Command>& commands) {
  const pdtrack::Tracker& tracker = sim.tracker();
  if (!tracker.contact_mode()) {
    ImGui::TextWrapped("isolated (the paper's): no collision shapes; the ground at z = 0 catches props only");
  } else {
    const pdtrack::FloorFit floor = tracker.motion().floor();
    ImGui::Text("floor: z = %.4f m, tilt %.2f deg, rms %.2f cm%s", floor.height_at_origin_m, floor.tilt_deg,
                100 * floor.rms_m, floor.fitted ? "" : " (not fitted)");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", floor.describe().c_str());
    int colliding = 0;
    for (const pdtrack::PairVerdict& p : tracker.motion().self_collision_pairs()) colliding += p.collides();
    ImGui::Text("self-collision: %d pairs of bodies may touch", colliding);
    ImGui::SameLine();
    toggle_box("shapes (L)", view.collision_shapes, Action::toggle_collision_shapes, commands);
  }
  float speed = view.throw_speed_m_s;
  if (ImGui::SliderFloat("ball (m/s)", &speed, float(min_throw_speed_m_s), float(max_throw_speed_m_s), "%.1f"))
    commands.push_back({Action::set_throw_speed, speed});
  float mass = view.ball_mass_kg;
  if (ImGui::SliderFloat("ball (kg)", &mass, float(min_ball_mass_kg), float(max_ball_mass_kg), "%.2f"))
    commands.push_back({Action::set_ball_mass, mass});
  if (ImGui::Button("throw (B)")) commands.push_back({Action::throw_ball});
  ImGui::SameLine();
  if (ImGui::Button("drop box (X)")) commands.push_back({Action::drop_box});
  ImGui::SameLine();
  if (ImGui::Button("clear (K)")) commands.push_back({Action::clear_props});
  ImGui::SameLine();
  ImGui::Text("%d / %d props", int(sim.props().size()), Simulation::max_props);

  const std::optional<ContactMeasures> m = sim.contact_measures();
  if (!m) return;
  const pdtrack::ContactTotals& t = m->totals;
  ImGui::TextDisabled("since the last reset (%lld ticks):", t.ticks);
  if (ImGui::BeginTable("contact", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"", "mean", "max"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    auto row = [](const char* name, const char* mean_format, double mean, const char* max_format, double max) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      ImGui::TableNextColumn();
      ImGui::Text(mean_format, mean);
      ImGui::TableNextColumn();
      if (max_format) ImGui::Text(max_format, max);
    };
    row("foot penetration", "%.2f mm", 1e3 * t.mean_penetration_m(), "%.2f mm", 1e3 * t.penetration_max_m);
    row("foot skating", "%.3f m/s", t.mean_skating_m_s(), nullptr, 0);
    row("  the clip's own", "%.3f m/s", t.mean_desired_skating_m_s(), nullptr, 0);
    row("self contacts", "%.1f /s", t.self_points_per_s(), nullptr, 0);
    row("root force", "%.2f %% mg", 100 * t.mean_root_force(), "%.2f %% mg", 100 * t.root_force_max);
    row("root moment", "%.2f N m", t.mean_root_moment_nm(), "%.2f N m", t.root_moment_max_nm);
    ImGui::EndTable();
  }
  ImGui::TextDisabled("the residual root wrench per tick (last 5 s):");
  char overlay[48];
  m->root_force_percent->read(plot_buffer_);
  std::snprintf(overlay, sizeof overlay, "%.2f %% body weight", m->latest_root_force_percent);
  ImGui::PlotLines("root force", plot_buffer_.data(), int(plot_buffer_.size()), 0, overlay, 0.0f, FLT_MAX, ImVec2(0, 30));
  m->root_moment_nm->read(plot_buffer_);
  std::snprintf(overlay, sizeof overlay, "%.2f N m", m->latest_root_moment_nm);
  ImGui::PlotLines("root moment", plot_buffer_.data(), int(plot_buffer_.size()), 0, overlay, 0.0f, FLT_MAX, ImVec2(0, 30));
}

PanelOutput UiPanel::draw(const Simulation& sim, const ViewToggles& view, const PanelContext& ctx) {
  PanelOutput out;
  std::vector<Command>& commands = out.commands;
  draw_help(view, commands);
  draw_throw_drag(ctx.throw_drag);
  draw_state_label(sim);
  if (!view.panel) return out;
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowSizeConstraints(ImVec2(330, 0), ImVec2(420, std::max(100.0f, vp->WorkSize.y - 20)));
  ImGui::SetNextWindowBgAlpha(0.85f);
  bool open = true;
  ImGui::Begin("pdtrack", &open, ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysAutoResize);
  if (!open) commands.push_back({Action::toggle_panel});
  out.panel_right_px = ImGui::GetWindowPos().x + ImGui::GetWindowSize().x;

  // Clip picker.
  const char* current = ctx.clips.empty() ? "(none)" : ctx.clips[size_t(ctx.current_clip)].label.c_str();
  if (ImGui::BeginCombo("clip", current)) {
    for (int k = 0; k < int(ctx.clips.size()); ++k)
      if (ImGui::Selectable(ctx.clips[size_t(k)].label.c_str(), k == ctx.current_clip))
        commands.push_back({Action::select_clip, double(k)});
    ImGui::EndCombo();
  }
  if (!ctx.clip_error.empty()) ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", ctx.clip_error.c_str());
  const auto& tracker = sim.tracker();
  ImGui::Text("clip time %.2f / %.2f s   frame %d", sim.clip_time_s(), tracker.trajectory().duration_s(), tracker.frame());
  const RealTimeReport& rt = sim.real_time();
  if (view.paused)
    ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "paused (Space)");
  else if (ctx.fixed_step_s > 0)
    ImGui::Text("fixed step: %.1f ms of clip per frame (--frames)", 1e3 * ctx.fixed_step_s);
  else if (rt.ticks_run == 0)
    ImGui::TextUnformatted("real time: measuring...");
  else if (rt.real_time)
    ImGui::Text("real time: %d ticks/s, %.2f ms/tick, %.0f fps", rt.ticks_run, rt.physics_ms_per_tick, ctx.frames_per_s);
  else
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "NOT real time: %d ticks dropped/s (%.0f ms frames)", rt.ticks_dropped,
                       rt.frame_ms);
  if (tracker.status().divergence_events > 0)
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "divergences: %d", tracker.status().divergence_events);

  section("controller");
  const pdtrack::TrackerSettings& settings = sim.settings().tracker;
  ImGui::Text("method: %s", reported_method(sim).c_str());
  int method = int(settings.error.method);
  const std::pair<const char*, pdtrack::ErrorMethod> methods[] = {{"Local", pdtrack::ErrorMethod::local},
                                                                  {"World", pdtrack::ErrorMethod::world},
                                                                  {"Lin. Comp.", pdtrack::ErrorMethod::linear_compensation},
                                                                  {"FF Comp.", pdtrack::ErrorMethod::feedforward_compensation}};
  for (const auto& [label, m] : methods) {
    if (m != methods[0].second) ImGui::SameLine();
    if (ImGui::RadioButton(label, &method, int(m))) commands.push_back({method_action(m)});
  }
  float beta = float(settings.error.beta);
  if (ImGui::SliderFloat("beta", &beta, 0.0f, 1.0f, "%.2f")) commands.push_back({Action::set_beta, beta});
  int reference = int(settings.error.reference);
  const char* references[] = {"world (l = 0)", "root (l = 1)"};
  if (ImGui::Combo("reference", &reference, references, 2)) commands.push_back({Action::set_reference, double(reference)});
  char kp_label[64];
  std::snprintf(kp_label, sizeof kp_label, "kp %.0f, kv %.2f", settings.gains.kp, 2 * std::sqrt(settings.gains.kp));
  if (ImGui::BeginCombo("gains", kp_label)) {
    for (double kp : ctx.kp_choices) {
      char l[32];
      std::snprintf(l, sizeof l, "kp %.0f", kp);
      if (ImGui::Selectable(l, kp == settings.gains.kp)) commands.push_back({Action::set_kp, kp});
    }
    ImGui::EndCombo();
  }
  toggle_box("model scale 1.1", sim.settings().scale != 1.0, Action::toggle_scale, commands);
  ImGui::SameLine();
  ImGui::Text("(now %.2f)", sim.settings().scale);
  ImGui::SameLine();
  toggle_box("contact mode (C)", sim.settings().contact, Action::toggle_contact, commands);
  toggle_box("contact-aware (A)", sim.settings().tracker.contact.aware, Action::toggle_contact_aware, commands);
  ImGui::SameLine();
  toggle_box("planted feet (F)", sim.settings().plant_feet, Action::toggle_plant_feet, commands);
  float impulse = view.push_impulse_ns;
  if (ImGui::SliderFloat("push (N s)", &impulse, 0.0f, 200.0f, "%.0f")) commands.push_back({Action::set_push_impulse, impulse});

  section("view");
  toggle_box("simulated", view.simulated, Action::toggle_simulated, commands);
  ImGui::SameLine();
  toggle_box("desired", view.desired, Action::toggle_desired, commands);
  ImGui::SameLine();
  toggle_box("shadows", view.shadows, Action::toggle_shadows, commands);
  if (ctx.has_rig) toggle_box("skinned mesh (M)", view.skin, Action::toggle_skin, commands);
  toggle_box("targets z, theta' (T)", view.targets, Action::toggle_targets, commands);
  ImGui::SameLine();
  toggle_box("contacts (O)", view.contacts, Action::toggle_contact_points, commands);
  ImGui::SameLine();
  toggle_box("follow", view.follow, Action::toggle_follow, commands);
  if (ImGui::Button(view.paused ? "run" : "pause")) commands.push_back({Action::toggle_pause});
  ImGui::SameLine();
  if (ImGui::Button("restart")) commands.push_back({Action::restart});
  ImGui::SameLine();
  if (ImGui::Button("reset stats")) commands.push_back({Action::reset_stats});
  ImGui::SameLine();
  if (ImGui::Button("save EXR")) commands.push_back({Action::save_exr});
  if (!ctx.last_capture.empty()) ImGui::TextDisabled("saved %s", ctx.last_capture.c_str());

  // The measures in two tabs (the panel would outgrow a 720-pixel window).
  if (!ImGui::BeginTabBar("measures")) {
    ImGui::End();
    return out;
  }
  if (ImGui::BeginTabItem("tracking error")) {
    draw_error_tab(sim);
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("contacts", nullptr, select_contacts_tab_ ? ImGuiTabItemFlags_SetSelected : 0)) {
    draw_contact_section(sim, view, commands);
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("strength", nullptr, select_strength_tab_ ? ImGuiTabItemFlags_SetSelected : 0)) {
    draw_strength_tab(sim, commands);
    ImGui::EndTabItem();
  }
  select_contacts_tab_ = select_strength_tab_ = false;
  ImGui::EndTabBar();
  ImGui::TextDisabled("H: help");
  ImGui::End();
  return out;
}

namespace {

// The state's colour as the screen shows it (the renderer's linear colour,
// sRGB-encoded), lightened a third towards white to read as text on the
// dark panel.
ImVec4 state_display_colour(pdtrack::RecoveryState state) {
  const glm::vec3 c = state_colour(state);
  const auto encode = [](float v) {
    const float srgb = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
    return srgb + (1.0f - srgb) / 3.0f;
  };
  return ImVec4(encode(c.r), encode(c.g), encode(c.b), 1.0f);
}

}  // namespace

void UiPanel::draw_state_label(const Simulation& sim) {
  // Over the scene, whether the panel shows or not: nothing while tracking
  // (the default picture stays the paper's), else the state and why.
  const pdtrack::TrackerStatus& status = sim.tracker().status();
  if (status.state == pdtrack::RecoveryState::tracking) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  char label[200];
  std::snprintf(label, sizeof label, "%s: %s", pdtrack::to_string(status.state), status.last_change.reason.c_str());
  const ImVec2 size = ImGui::CalcTextSize(label);
  const ImVec2 at(vp->WorkPos.x + 0.5f * (vp->WorkSize.x - size.x), vp->WorkPos.y + 12.0f);
  ImDrawList* d = ImGui::GetForegroundDrawList();
  d->AddRectFilled(ImVec2(at.x - 6, at.y - 3), ImVec2(at.x + size.x + 6, at.y + size.y + 3), IM_COL32(0, 0, 0, 160), 3.0f);
  d->AddText(at, ImGui::ColorConvertFloat4ToU32(state_display_colour(status.state)), label);
}

void UiPanel::draw_strength_tab(const Simulation& sim, std::vector<Command>& commands) {
  const pdtrack::Tracker& tracker = sim.tracker();
  const pdtrack::TrackerStatus& status = tracker.status();
  const double tick_s = sim.world().tick_s();
  ImGui::TextColored(state_display_colour(status.state), "state: %s", pdtrack::to_string(status.state));
  ImGui::SameLine();
  ImGui::TextDisabled("for %.1f s", tick_s * double(status.ticks - status.state_since_tick));
  if (!status.last_change.reason.empty()) ImGui::TextWrapped("last change: %s", status.last_change.reason.c_str());
  ImGui::Text("knockdowns %d, get-ups %d, lifts %d", status.knockdowns, status.getups, status.lifts);
  ImGui::TextDisabled(tracker.has_getup_clips() ? "get-up clips: loaded (--getup-dir)"
                                                : "no get-up clips: the root lifts a fallen character (--getup-dir)");
  if (ImGui::Button("kill (D)")) commands.push_back({Action::kill});
  ImGui::SameLine();
  if (ImGui::Button("revive (V)")) commands.push_back({Action::revive});

  section("root (U)");
  const pdtrack::RootStrength& root = sim.settings().tracker.root;
  int mode = int(root.mode);
  for (const pdtrack::RootMode m : {pdtrack::RootMode::full, pdtrack::RootMode::limited, pdtrack::RootMode::free}) {
    if (m != pdtrack::RootMode::full) ImGui::SameLine();
    if (ImGui::RadioButton(root_mode_name(m), &mode, int(m))) commands.push_back({Action::set_root_mode, double(m)});
  }
  float force = float(root.max_force), moment = float(root.max_moment);
  if (ImGui::SliderFloat("force (x m g)", &force, 0.0f, 2.0f, "%.2f"))
    commands.push_back({Action::set_root_force_budget, force});
  if (ImGui::SliderFloat("moment (x m g 1 m) (- =)", &moment, 0.0f, 1.0f, "%.2f"))
    commands.push_back({Action::set_root_moment_budget, moment});
  ImGui::TextDisabled("asked: %.0f N, %.0f N m; held on %lld ticks", status.requested_root_force_n,
                      status.requested_root_moment_nm, status.root_limited_ticks);

  section("muscles (9 0)");
  float all = float(sim.mean_muscle_strength());
  if (ImGui::SliderFloat("every joint", &all, 0.0f, 1.0f, "%.2f")) commands.push_back({Action::set_muscle_strength, all, -1});
  if (ImGui::CollapsingHeader("per body")) {
    const pdtrack::Model& model = tracker.simulated_model();
    for (int b = 1; b < model.body_count(); ++b) {
      float v = float(sim.muscle_strength(b));
      if (ImGui::SliderFloat(model.body(b).name.c_str(), &v, 0.0f, 1.0f, "%.2f"))
        commands.push_back({Action::set_muscle_strength, v, b});
    }
  }
}

void UiPanel::draw_error_tab(const Simulation& sim) {
  ImGui::TextDisabled("the paper's sec. 4.1: running mean / max");
  const ErrorMonitor& e = sim.errors();
  ImGui::Text("%lld ticks (reset by any change)", e.ticks());
  if (ImGui::BeginTable("stats", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame)) {
    for (const char* h : {"", "mean ang", "mean lin", "max ang", "max lin"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    const std::pair<const char*, std::pair<ErrorMonitor::Series, ErrorMonitor::Series>> rows[] = {
        {"all", {ErrorMonitor::angular_all, ErrorMonitor::linear_all}},
        {"leaf", {ErrorMonitor::angular_leaf, ErrorMonitor::linear_leaf}}};
    for (const auto& [name, s] : rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f deg", e.stat(s.first).mean());
      ImGui::TableNextColumn();
      ImGui::Text("%.2f cm", e.stat(s.second).mean());
      ImGui::TableNextColumn();
      ImGui::Text("%.2f deg", e.stat(s.first).max);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f cm", e.stat(s.second).max);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("per tick, mean over the bodies (last 5 s):");
  struct Plot {
    ErrorMonitor::Series series;
    const char* label;
    const char* unit;
  };
  const Plot plots[] = {{ErrorMonitor::linear_all, "linear all", "cm"},
                        {ErrorMonitor::linear_leaf, "linear leaf", "cm"},
                        {ErrorMonitor::angular_all, "angular all", "deg"},
                        {ErrorMonitor::angular_leaf, "angular leaf", "deg"}};
  for (const Plot& p : plots) {
    e.history(p.series).read(plot_buffer_);
    char overlay[48];
    std::snprintf(overlay, sizeof overlay, "%.2f %s", plot_buffer_.empty() ? 0.0f : plot_buffer_.back(), p.unit);
    ImGui::PlotLines(p.label, plot_buffer_.data(), int(plot_buffer_.size()), 0, overlay, 0.0f, FLT_MAX, ImVec2(0, 30));
  }
}

}  // namespace sandbox
