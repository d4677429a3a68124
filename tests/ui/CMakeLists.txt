# ui_test: one binary for the UI module. Sources follow the layers that build
# (see ui/CMakeLists.txt); GL tests use a real EGL surfaceless context.
set(UI_TEST_SOURCES gl_harness_test.cpp time_plot_test.cpp)
set(UI_TEST_DEPS egonav_ui_gfx)
if(TARGET egonav_ui_model)
  list(APPEND UI_TEST_SOURCES undo_stack_test.cpp session_commands_test.cpp document_test.cpp review_test.cpp)
  list(APPEND UI_TEST_DEPS egonav_ui_model)
endif()
if(TARGET egonav_ui)
  list(APPEND UI_TEST_SOURCES panels_test.cpp frame_cache_test.cpp script_test.cpp)
  list(APPEND UI_TEST_DEPS egonav_ui)
endif()
egonav_add_test(ui_test SOURCES ${UI_TEST_SOURCES} DEPS ${UI_TEST_DEPS})
