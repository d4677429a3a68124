egonav_add_test(pipeline_test
  SOURCES process_test.cpp batch_test.cpp inspect_test.cpp
  DEPS egonav_pipeline egonav_sim
  LABELS integration)
