# SuperPoint + LightGlue on libtorch. The only target that includes torch
# headers; torch stays inside superpoint*.cpp and lightglue.cpp.
if(EGONAV_WITH_TORCH)
  egonav_add_library(features_learned
    SOURCES state_dict.cpp learned_options.cpp superpoint.cpp superpoint_dnnl.cpp lightglue.cpp
    DEPS egonav_features egonav_util ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
  # oneDNN itself (the library Debian's libtorch calls) for Winograd convolutions.
  find_path(DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp REQUIRED)
  find_library(DNNL_LIBRARY dnnl REQUIRED)
  target_include_directories(egonav_features_learned PRIVATE ${DNNL_INCLUDE_DIR})
  target_link_libraries(egonav_features_learned PRIVATE ${TORCH_LIBRARIES} ${DNNL_LIBRARY})
  # Torch's CMake exports compile flags through TORCH_CXX_FLAGS (the C++11 ABI define).
  separate_arguments(EGONAV_TORCH_CXX_FLAGS UNIX_COMMAND "${TORCH_CXX_FLAGS}")
  target_compile_options(egonav_features_learned PRIVATE ${EGONAV_TORCH_CXX_FLAGS})
endif()
