egonav_add_library(pipeline
  SOURCES process.cpp outputs.cpp assets.cpp summary.cpp batch.cpp export.cpp export_manifest.cpp evaluate.cpp inspect.cpp
          episode_check.cpp
  DEPS egonav_dataset egonav_vo egonav_features egonav_video egonav_motion egonav_util)
target_compile_definitions(egonav_pipeline PRIVATE EGONAV_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
                                                   EGONAV_VERSION="${PROJECT_VERSION}")
if(EGONAV_WITH_TORCH)
  target_link_libraries(egonav_pipeline PUBLIC egonav_features_learned)
  target_compile_definitions(egonav_pipeline PRIVATE EGONAV_HAVE_TORCH)
endif()
