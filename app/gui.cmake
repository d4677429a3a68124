# egonav-gui: included from app/CMakeLists.txt when EGONAV_BUILD_GUI is on.
if(TARGET egonav_ui)
  add_executable(egonav-gui ${CMAKE_CURRENT_LIST_DIR}/gui_main.cpp ${CMAKE_CURRENT_LIST_DIR}/unknown_flag.cpp)
  target_include_directories(egonav-gui PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(egonav-gui PRIVATE egonav_ui CLI11::CLI11)
  target_compile_options(egonav-gui PRIVATE -Wall -Wextra)
endif()
