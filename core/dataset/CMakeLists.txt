egonav_add_library(dataset
  SOURCES session_json.cpp session_labels.cpp episodes.cpp actions_csv.cpp
          export_common.cpp hdf5_io.cpp export_hdf5.cpp export_folder.cpp export_tum.cpp
          time_gaps.cpp
  DEPS egonav_motion egonav_vo egonav_video egonav_geometry egonav_util ${HDF5_C_LIBRARIES}
       ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(egonav_dataset PUBLIC ${HDF5_INCLUDE_DIRS})
