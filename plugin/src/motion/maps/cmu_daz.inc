// data/maps/cmu_daz.json verbatim (regenerate: see plugin/src/maps/README.md; tests check they are equal).
R"json({
  "format": "pdtrack-skeleton-map",
  "version": 1,
  "name": "CMU Daz (43 joints)",
  "description": "The CMU Graphics Lab database in the cgspeed.com Daz-friendly BVH release: one generic Daz figure for every subject, in centimetres, Y up, facing +Z. The pelvis origin is the midpoint of the hip joints (lThigh, rThigh), 2.6 cm above the hip root. The figure has no head-top site: the head's tip is put 19 cm above the head joint (its eyes are 8 cm above it), which gives a neck-plus-head length of 26 cm. The buttock and collar joints carry zero rotations in the CMU data; fingers and eyes are ignored.",
  "unit_m": 0.01,
  "skeleton_joints": ["hip", "abdomen", "chest", "neck", "head", "leftEye", "rightEye", "rCollar", "rShldr", "rForeArm", "rHand",
                      "rThumb1", "rThumb2", "rIndex1", "rIndex2", "rMid1", "rMid2", "rRing1", "rRing2", "rPinky1", "rPinky2",
                      "lCollar", "lShldr", "lForeArm", "lHand", "lThumb1", "lThumb2", "lIndex1", "lIndex2", "lMid1", "lMid2",
                      "lRing1", "lRing2", "lPinky1", "lPinky2", "rButtock", "rThigh", "rShin", "rFoot", "lButtock", "lThigh",
                      "lShin", "lFoot"],
  "bodies": {
    "pelvis": {"origin": ["lThigh", "rThigh"], "rotation": "hip", "merged": ["lButtock", "rButtock"]},
    "abdomen": {"origin": "abdomen", "rotation": "abdomen"},
    "thorax": {"origin": "chest", "rotation": "chest"},
    "head": {"origin": "neck", "rotation": "head", "merged": ["neck"], "tip": {"offset": [0, 19, 0]}},
    "left_clavicle": {"origin": "lCollar", "rotation": "lCollar"},
    "left_upper_arm": {"origin": "lShldr", "rotation": "lShldr"},
    "left_forearm": {"origin": "lForeArm", "rotation": "lForeArm"},
    "left_hand": {"origin": "lHand", "rotation": "lHand", "tip": {"joint": "lMid1"}},
    "right_clavicle": {"origin": "rCollar", "rotation": "rCollar"},
    "right_upper_arm": {"origin": "rShldr", "rotation": "rShldr"},
    "right_forearm": {"origin": "rForeArm", "rotation": "rForeArm"},
    "right_hand": {"origin": "rHand", "rotation": "rHand", "tip": {"joint": "rMid1"}},
    "left_thigh": {"origin": "lThigh", "rotation": "lThigh"},
    "left_shank": {"origin": "lShin", "rotation": "lShin"},
    "left_foot": {"origin": "lFoot", "rotation": "lFoot", "tip": {"end_site": "lFoot"}},
    "right_thigh": {"origin": "rThigh", "rotation": "rThigh"},
    "right_shank": {"origin": "rShin", "rotation": "rShin"},
    "right_foot": {"origin": "rFoot", "rotation": "rFoot", "tip": {"end_site": "rFoot"}}
  }
}
)json"
