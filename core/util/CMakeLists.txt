egonav_add_library(util
  SOURCES error.cpp atomic_file.cpp json_io.cpp progress.cpp npy.cpp folder_lock.cpp
  DEPS nlohmann_json::nlohmann_json Threads::Threads)
