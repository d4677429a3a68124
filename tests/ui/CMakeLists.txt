# ui_test: one binary for the UI module. Sources follow the layers that build
# (see ui/CMakeLists.txt); GL tests use a real EGL surfaceless context.
set(UI_TEST_SOURCES gl_harness_test.cpp time_plot_test.cpp video_canvas_test.cpp draw_damage_test.cpp palette_test.cpp)
set(UI_TEST_DEPS egonav_ui_gfx)
if(TARGET egonav_ui_model)
  list(APPEND UI_TEST_SOURCES undo_stack_test.cpp session_commands_test.cpp document_test.cpp review_test.cpp
       vo_info_test.cpp)
  list(APPEND UI_TEST_DEPS egonav_ui_model)
endif()
if(TARGET egonav_ui)
  list(APPEND UI_TEST_SOURCES panels_test.cpp frame_cache_test.cpp script_test.cpp side_panels_test.cpp
       video_panel_test.cpp dialogs_test.cpp ui_scale_test.cpp soft_wrap_test.cpp workers_test.cpp window_test.cpp
       incremental_renderer_test.cpp
       ../video/video_fixtures.cpp)
  list(APPEND UI_TEST_DEPS egonav_ui)
endif()
egonav_add_test(ui_test SOURCES ${UI_TEST_SOURCES} DEPS ${UI_TEST_DEPS})
if(TARGET egonav_ui)
  # window_test runs the real executable (through xvfb-run when available).
  target_compile_definitions(ui_test PRIVATE EGONAV_GUI_EXE="$<TARGET_FILE:egonav-gui>")
  add_dependencies(ui_test egonav-gui)
endif()

# The window presenter needs an X display: ctest runs (and lists) this binary
# through xvfb-run when it is installed; without it the test skips.
# (The emulator variable sets the target's CROSSCOMPILING_EMULATOR, which
# gtest_discover_tests puts in front of the binary.)
if(TARGET egonav_ui)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    set(CMAKE_CROSSCOMPILING_EMULATOR "${XVFB_RUN};-a;-s;-screen 0 1280x800x24")
  endif()
  find_package(X11 REQUIRED)
  egonav_add_test(window_presenter_test SOURCES window_presenter_test.cpp DEPS egonav_ui X11::X11)
  unset(CMAKE_CROSSCOMPILING_EMULATOR)
endif()
