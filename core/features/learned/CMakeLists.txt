# SuperPoint + LightGlue on libtorch. The only target that includes torch
# headers; torch stays inside superpoint.cpp and lightglue.cpp.
if(EGONAV_WITH_TORCH)
  egonav_add_library(features_learned
    SOURCES state_dict.cpp learned_options.cpp superpoint.cpp lightglue.cpp
    DEPS egonav_features egonav_util ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
  target_link_libraries(egonav_features_learned PRIVATE ${TORCH_LIBRARIES})
  # Torch's CMake exports compile flags through TORCH_CXX_FLAGS (the C++11 ABI define).
  separate_arguments(EGONAV_TORCH_CXX_FLAGS UNIX_COMMAND "${TORCH_CXX_FLAGS}")
  target_compile_options(egonav_features_learned PRIVATE ${EGONAV_TORCH_CXX_FLAGS})
endif()
