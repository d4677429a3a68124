egonav_add_test(motion_test
  SOURCES action_test.cpp motion_options_test.cpp filters_test.cpp project_test.cpp
          mounting_test.cpp discretize_test.cpp label_eval_test.cpp presets_test.cpp
          synthetic_walk.cpp synthetic_walk_test.cpp yaw_source_test.cpp transition_timing_test.cpp
  DEPS egonav_motion)
