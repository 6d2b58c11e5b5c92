// data/maps/deepmimic.json verbatim (regenerate: see plugin/src/maps/README.md; tests check they are equal).
R"json({
  "format": "pdtrack-skeleton-map",
  "version": 1,
  "name": "DeepMimic humanoid (15 links)",
  "description": "The humanoid of pybullet's DeepMimic clips (humanoid.urdf, loaded at a global scaling of 0.25), Y up, facing +X. It has no abdomen and no clavicles: the abdomen joint is put on the root-to-chest segment at the default subject's pelvis-to-abdomen proportion and the clavicles halfway between the thorax axis and each shoulder; all three keep their rest pose relative to their parent, so the chest and shoulders stay where the clip has them. Tips (URDF units): the head at the top of its collision sphere (centre 0.70, radius 0.41), the hand 0.40 below the wrist (10 cm; the URDF's hand is a collision sphere on the fixed wrist), the foot at the front face of its collision box.",
  "unit_m": 0.25,
  "skeleton_joints": ["root", "chest", "neck", "right_hip", "right_knee", "right_ankle", "right_shoulder", "right_elbow",
                      "right_wrist", "left_hip", "left_knee", "left_ankle", "left_shoulder", "left_elbow", "left_wrist"],
  "bodies": {
    "pelvis": {"origin": ["right_hip", "left_hip"], "rotation": "root"},
    "abdomen": {"synthesize": true},
    "thorax": {"origin": "chest", "rotation": "chest"},
    "head": {"origin": "neck", "rotation": "neck", "tip": {"offset": [0, 1.11, 0]}},
    "left_clavicle": {"synthesize": true},
    "left_upper_arm": {"origin": "left_shoulder", "rotation": "left_shoulder"},
    "left_forearm": {"origin": "left_elbow", "rotation": "left_elbow"},
    "left_hand": {"origin": "left_wrist", "rotation": "left_wrist", "tip": {"offset": [0, -0.4, 0]}},
    "right_clavicle": {"synthesize": true},
    "right_upper_arm": {"origin": "right_shoulder", "rotation": "right_shoulder"},
    "right_forearm": {"origin": "right_elbow", "rotation": "right_elbow"},
    "right_hand": {"origin": "right_wrist", "rotation": "right_wrist", "tip": {"offset": [0, -0.4, 0]}},
    "left_thigh": {"origin": "left_hip", "rotation": "left_hip"},
    "left_shank": {"origin": "left_knee", "rotation": "left_knee"},
    "left_foot": {"origin": "left_ankle", "rotation": "left_ankle", "tip": {"offset": [0.534, -0.09, 0]}},
    "right_thigh": {"origin": "right_hip", "rotation": "right_hip"},
    "right_shank": {"origin": "right_knee", "rotation": "right_knee"},
    "right_foot": {"origin": "right_ankle", "rotation": "right_ankle", "tip": {"offset": [0.534, -0.09, 0]}}
  }
}
)json"
