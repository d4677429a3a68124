# One GoogleTest binary per module, mirroring core/ and ui/.
foreach(dir util geometry video features features_learned vo motion dataset sim pipeline app ui)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
