// data/maps/cmu_motionbuilder.json verbatim (regenerate: see plugin/src/maps/README.md; tests check they are equal).
R"json({
  "format": "pdtrack-skeleton-map",
  "version": 1,
  "name": "CMU MotionBuilder (31 joints)",
  "description": "The CMU Graphics Lab database in the cgspeed.com MotionBuilder-friendly BVH release: per-subject skeletons in CMU units (1 unit = 1/0.45 inch), Y up, facing +Z. The pelvis origin is the midpoint of the hip joints (LeftUpLeg, RightUpLeg), 1.8 units below the Hips root; the lower back joint sits on the root. Spine1 has no body of its own: the neck and both shoulders hang from it with zero offset, so its rotation reaches the head and the clavicles through their own joints. LHipJoint, RHipJoint, LeftShoulder and RightShoulder carry zero rotations in the CMU data.",
  "unit_m": 0.056444444444444444,
  "skeleton_joints": ["Hips", "LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RHipJoint", "RightUpLeg",
                      "RightLeg", "RightFoot", "RightToeBase", "LowerBack", "Spine", "Spine1", "Neck", "Neck1", "Head",
                      "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "LeftFingerBase", "LeftHandIndex1", "LThumb",
                      "RightShoulder", "RightArm", "RightForeArm", "RightHand", "RightFingerBase", "RightHandIndex1", "RThumb"],
  "bodies": {
    "pelvis": {"origin": ["LeftUpLeg", "RightUpLeg"], "rotation": "Hips", "merged": ["LHipJoint", "RHipJoint"]},
    "abdomen": {"origin": "LowerBack", "rotation": "LowerBack"},
    "thorax": {"origin": "Spine", "rotation": "Spine", "merged": ["Spine1"]},
    "head": {"origin": "Neck", "rotation": "Neck1", "merged": ["Neck", "Head"], "tip": {"end_site": "Head"}},
    "left_clavicle": {"origin": "LeftShoulder", "rotation": "LeftShoulder"},
    "left_upper_arm": {"origin": "LeftArm", "rotation": "LeftArm"},
    "left_forearm": {"origin": "LeftForeArm", "rotation": "LeftForeArm"},
    "left_hand": {"origin": "LeftHand", "rotation": "LeftHand", "merged": ["LeftFingerBase", "LeftHandIndex1", "LThumb"],
                  "tip": {"end_site": "LeftHandIndex1"}},
    "right_clavicle": {"origin": "RightShoulder", "rotation": "RightShoulder"},
    "right_upper_arm": {"origin": "RightArm", "rotation": "RightArm"},
    "right_forearm": {"origin": "RightForeArm", "rotation": "RightForeArm"},
    "right_hand": {"origin": "RightHand", "rotation": "RightHand", "merged": ["RightFingerBase", "RightHandIndex1", "RThumb"],
                   "tip": {"end_site": "RightHandIndex1"}},
    "left_thigh": {"origin": "LeftUpLeg", "rotation": "LeftUpLeg"},
    "left_shank": {"origin": "LeftLeg", "rotation": "LeftLeg"},
    "left_foot": {"origin": "LeftFoot", "rotation": "LeftFoot", "merged": ["LeftToeBase"], "tip": {"end_site": "LeftToeBase"}},
    "right_thigh": {"origin": "RightUpLeg", "rotation": "RightUpLeg"},
    "right_shank": {"origin": "RightLeg", "rotation": "RightLeg"},
    "right_foot": {"origin": "RightFoot", "rotation": "RightFoot", "merged": ["RightToeBase"], "tip": {"end_site": "RightToeBase"}}
  }
}
)json"
