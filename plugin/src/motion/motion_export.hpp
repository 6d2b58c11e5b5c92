#pragma once
// Writing a retargeted motion's body transforms for other tools (plots,
// checks): one row or object per frame, world poses by the model's forward
// kinematics plus the configuration itself (docs/motion.md, export formats).
#include <string>

#include "pdtrack/motion.hpp"

namespace pdtrack {

// CSV, one row per frame and body:
// frame,time_s,body,parent,origin_x_m,origin_y_m,origin_z_m,world_qw,world_qx,world_qy,world_qz,local_qw,local_qx,local_qy,local_qz
// (local: the State's rotation, world_from_pelvis for the pelvis, parent_from_body otherwise).
std::string motion_csv(const RetargetedMotion& motion);

// JSON {"format": "pdtrack-body-transforms", "version": 1, "rate_hz", "bodies",
// "frames": [{"t_s", "origin_m": [[x, y, z] x 18], "world_wxyz": [...], "local_wxyz": [...]}]}.
std::string motion_json(const RetargetedMotion& motion);

}  // namespace pdtrack
