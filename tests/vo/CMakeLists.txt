egonav_add_test(vo_test
  SOURCES visual_odometry_test.cpp two_view_test.cpp match_refinement_test.cpp tracking_refinement_test.cpp floor_plane_test.cpp speed_chain_test.cpp relpose_eval_test.cpp feature_log_test.cpp
  DEPS egonav_vo egonav_video egonav_sim ${OpenCV_LIBS})
# SIFT on every TUM pair against the published relative-pose AUC (about 20 s).
egonav_add_test(vo_relpose_test
  SOURCES relpose_reference_test.cpp
  DEPS egonav_vo ${OpenCV_LIBS}
  LABELS slow)
