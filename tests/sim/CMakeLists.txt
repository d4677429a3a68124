egonav_add_test(sim_test
  SOURCES walker_test.cpp renderer_test.cpp simulate_test.cpp head_worn_labels_test.cpp
    step_along_sight_vo_test.cpp
  DEPS egonav_sim egonav_dataset egonav_motion egonav_vo egonav_features ${OpenCV_LIBS})
