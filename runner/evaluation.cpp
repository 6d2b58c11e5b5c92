#include "evaluation.hpp"

#include <atomic>
#include <optional>

#include "parallel.hpp"

namespace pdtrack::cli {

TrackerSettings run_settings(ErrorMethod method, const EvaluationConfig& c) {
  TrackerSettings s = c.settings;
  s.error.method = method;
  return s;
}

TrackedMotionOptions motion_options(double scale, const EvaluationConfig& c) {
  TrackedMotionOptions m = c.motion;
  m.scale = scale;
  return m;
}

Run simulate(const std::shared_ptr<const TrackedMotion>& motion, size_t clip_index, ErrorMethod method,
             const EvaluationConfig& c) {
  const double scale = motion->options().scale;
  PhysicsWorld world(1.0 / motion->rate_hz(), motion->options().gravity_world_m_s2);
  world.set_contact_solver(c.solver);
  if (motion->contact_mode()) world.set_ground(ground_on(motion->floor()));
  Tracker tracker(world, motion, run_settings(method, c));
  std::optional<ContactMonitor> contact;
  if (motion->contact_mode()) contact.emplace(tracker);
  const Model& model = tracker.simulated_model();
  const auto bodies = static_cast<size_t>(model.body_count());

  Run run;
  run.clip = clip_index;
  run.method = method;
  run.scale = scale;
  run.steps = tracker.trajectory().frame_count() - 1;
  if (c.keep_errors) {
    run.angular_deg.resize(static_cast<size_t>(run.steps) * bodies);
    run.linear_cm.resize(run.angular_deg.size());
  }
  std::vector<BodyPose> actual(bodies);
  std::vector<double> angular(bodies), linear(bodies);
  for (int s = 0; s < run.steps; ++s) {
    world.step();
    if (contact) contact->add_tick(tracker);
    tracker.read_poses(actual);
    // Always against theta, the unmodified desired motion (Tables 1-2 footnote).
    body_errors(tracker.trajectory().sample(tracker.frame()).poses, actual, angular, linear);
    for (size_t i = 0; i < bodies; ++i) {
      if (angular[i] > run.stats.all.max_angular_deg) run.max_angular_at = {clip_index, s + 1, static_cast<int>(i)};
      if (linear[i] > run.stats.all.max_linear_cm) run.max_linear_at = {clip_index, s + 1, static_cast<int>(i)};
    }
    accumulate(model, angular, linear, run.stats);
    if (c.keep_errors)
      for (size_t i = 0; i < bodies; ++i) {
        run.angular_deg[static_cast<size_t>(s) * bodies + i] = static_cast<float>(angular[i]);
        run.linear_cm[static_cast<size_t>(s) * bodies + i] = static_cast<float>(linear[i]);
      }
  }
  run.divergence_events = tracker.status().divergence_events;
  run.angular_speed_clamped_ticks = tracker.status().angular_speed_clamped_ticks;
  if (contact) run.contact = contact->totals();
  return run;
}

std::vector<Run> evaluate(const std::vector<Clip>& clips, const EvaluationConfig& c,
                          const std::function<void(size_t, size_t)>& progress,
                          std::vector<std::shared_ptr<const TrackedMotion>>* prepared_out) {
  if (c.methods.empty() || c.scales.empty() || clips.empty()) return {};
  // One prepared motion (models, trajectory) per clip and scale, shared by
  // the methods' runs; prepared here, where a bad clip's exception reaches
  // the caller (a worker thread's would end the process).
  std::vector<std::shared_ptr<const TrackedMotion>> prepared;
  for (double scale : c.scales)
    for (const Clip& clip : clips) prepared.push_back(prepare_motion(clip.motion, motion_options(scale, c)));
  // The runs in their fixed order (scale, method, clip); a run's scale is its motion's.
  struct Job {
    size_t clip;
    ErrorMethod method;
    const std::shared_ptr<const TrackedMotion>* motion;
  };
  std::vector<Job> jobs;
  for (size_t s = 0; s < c.scales.size(); ++s)
    for (ErrorMethod m : c.methods)
      for (size_t k = 0; k < clips.size(); ++k) jobs.push_back({k, m, &prepared[s * clips.size() + k]});
  std::vector<Run> runs(jobs.size());
  std::atomic<size_t> done{0};
  parallel_for(jobs.size(), c.threads, [&](size_t j) {
    runs[j] = simulate(*jobs[j].motion, jobs[j].clip, jobs[j].method, c);
    const size_t d = done.fetch_add(1) + 1;
    if (progress) progress(d, jobs.size());
  });
  if (prepared_out) *prepared_out = std::move(prepared);
  return runs;
}

std::vector<Aggregate> aggregate(const std::vector<Run>& runs, const EvaluationConfig& c) {
  std::vector<Aggregate> out;
  for (double scale : c.scales)
    for (ErrorMethod m : c.methods) {
      Aggregate a{m, scale, {}, 0, {}, {}, {}};
      for (const Run& r : runs)  // runs are in clip order within (scale, method)
        if (r.method == m && r.scale == scale) {
          // Strictly greater: the first clip holding the maximum names it.
          if (r.stats.all.max_angular_deg > a.stats.all.max_angular_deg) a.max_angular_at = r.max_angular_at;
          if (r.stats.all.max_linear_cm > a.stats.all.max_linear_cm) a.max_linear_at = r.max_linear_at;
          a.stats.merge(r.stats);
          a.contact.merge(r.contact);
          a.steps += r.steps;
        }
      out.push_back(a);
    }
  return out;
}

}  // namespace pdtrack::cli
