egonav_add_test(util_test
  SOURCES atomic_file_test.cpp json_io_test.cpp progress_test.cpp npy_test.cpp
  DEPS egonav_util)
