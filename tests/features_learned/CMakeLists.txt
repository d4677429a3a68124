if(EGONAV_WITH_TORCH)
  egonav_add_test(features_learned_test
    SOURCES state_dict_test.cpp superpoint_test.cpp lightglue_test.cpp
    DEPS egonav_features_learned egonav_util)
endif()
