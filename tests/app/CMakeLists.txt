egonav_add_test(app_test
  SOURCES cli_test.cpp
  DEPS egonav_util nlohmann_json::nlohmann_json
  LABELS integration)
target_compile_definitions(app_test PRIVATE EGONAV_CLI="$<TARGET_FILE:egonav>")
add_dependencies(app_test egonav)
