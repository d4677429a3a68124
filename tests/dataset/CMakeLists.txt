egonav_add_test(dataset_test
  SOURCES session_test.cpp labels_test.cpp episodes_test.cpp actions_csv_test.cpp export_test.cpp
          time_gaps_test.cpp
          dataset_fixtures.cpp
  DEPS egonav_dataset ${OpenCV_LIBS})
