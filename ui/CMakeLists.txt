# egonav studio UI, in three layers:
#   egonav_ui_gfx   GL context/FBO, ImGui host, textures, plots (no core beyond util)
#   egonav_ui_model document, undo stack and session commands, review queue (no GL)
#   egonav_ui       panels, timeline lanes, frame cache, app, script runner
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL GLX)

egonav_add_library(ui_gfx
  SOURCES gfx/offscreen_gl.cpp gfx/imgui_host.cpp gfx/texture.cpp gfx/palette.cpp gfx/theme.cpp
          gfx/shader_program.cpp gfx/video_canvas.cpp gfx/draw_damage.cpp gfx/incremental_renderer.cpp
          gfx/texture_registry.cpp gfx/window_presenter.cpp plot/time_plot.cpp
  DEPS egonav_util PkgConfig::IMGUI glfw OpenGL::OpenGL OpenGL::EGL OpenGL::GLX ${OpenCV_LIBS})
# GLSL from shaders/ embedded into a generated header (regenerated when a shader changes).
file(GLOB EGONAV_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag)
set(EGONAV_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/egonav_shaders.h)
add_custom_command(OUTPUT ${EGONAV_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders -DOUTPUT=${EGONAV_SHADER_HEADER}
          -P ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  DEPENDS ${EGONAV_SHADER_FILES} ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  COMMENT "Embedding GLSL from shaders/")
target_sources(egonav_ui_gfx PRIVATE ${EGONAV_SHADER_HEADER})
target_include_directories(egonav_ui_gfx PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

if(TARGET egonav_dataset AND TARGET egonav_motion)
  egonav_add_library(ui_model
    SOURCES commands/undo_stack.cpp commands/session_commands.cpp model/autosave_writer.cpp model/document.cpp
            model/review.cpp
            model/vo_info.cpp
    DEPS egonav_dataset egonav_motion egonav_util)
else()
  message(WARNING "egonav_ui_model needs egonav_dataset and egonav_motion; not built")
endif()

if(TARGET egonav_ui_model AND TARGET egonav_pipeline AND TARGET egonav_video AND TARGET egonav_vo)
  egonav_add_library(ui
    SOURCES app/app_state.cpp app/studio_app.cpp app/script.cpp app/frame_cache.cpp app/inspection_cache.cpp
            app/workers.cpp app/offscreen_app.cpp app/thumbnail_cache.cpp
            timeline/lanes.cpp timeline/timeline.cpp
            panels/registry.cpp panels/layout.cpp panels/video_panel.cpp panels/timeline_panel.cpp
            panels/side_panels.cpp panels/soft_wrap.cpp
    DEPS egonav_ui_model egonav_ui_gfx egonav_pipeline egonav_video egonav_vo egonav_features)
else()
  message(WARNING "egonav_ui needs egonav_ui_model, egonav_pipeline, egonav_video, egonav_vo; not built")
endif()
