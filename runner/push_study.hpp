#pragma once
// `pdtrack stress --pushes N`: the push-recovery study (docs/runner.md,
// docs/recovery.md, docs/results.md). Seeded pushes of increasing size at
// random bodies, times and horizontal directions, on every clip in contact
// mode, for each error method, root mode and controller.
#include <string>

#include "run_options.hpp"

namespace pdtrack::cli {

struct PushStudyOptions {
  RunOptions run;                      // the clips, the methods, the tracker's settings (one scale), the threads
  std::string root_modes = "full,limited,free";
  int pushes = 10;                     // per clip, method, root mode and controller, of increasing size
  double min_ns = 10.0, max_ns = 400.0;  // the first and the last push's impulse
  double push_s = 0.1;                 // each push's duration (a constant force)
  unsigned seed = 1;                   // the bodies, the times, the directions
  double max_seconds = 6.0;            // of each clip (0: whole); pushes fall in [1 s, its end - 1 s]
  double after_s = 8.0;                // simulated after each push
  // Recovered: tracking, and the largest body error (angular and linear,
  // against the desired pose followed) within these of the unpushed run's
  // at the same clip frame, from then to the end, for at least band_hold_s.
  double band_deg = 5.0, band_cm = 5.0, band_hold_s = 0.2;
  double budget_force = 1.2, budget_moment = 0.1;  // the limited root's, fractions of m g and m g x 1 m
  std::string getup_dir;               // the DeepMimic get-up clips; empty: ../shared/mocap/deepmimic-extra if there
  // The state machine's transitions from events (RecoverySettings::events).
  // Off: a limited root keeps tracking through every push, so whether it
  // stays up is the physics', not the 31 N s hit rule's.
  bool state_events = true;
  std::string json_file, markdown_file;
};

// Checks every option before anything is loaded (std::invalid_argument
// naming the option), runs the study, prints its tables, writes the files.
// Returns 0, or 1 when any run had a divergence event.
int run_push_study(const PushStudyOptions& options);

}  // namespace pdtrack::cli
