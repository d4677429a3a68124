# cmake -DSHADER_DIR=... -DOUTPUT=... -P embed_shaders.cmake
# Writes a header with each GLSL file of SHADER_DIR as a string constant:
# frame.vert -> kShaderSource_frame_vert, plus a name -> source lookup table.
file(GLOB shader_files RELATIVE ${SHADER_DIR} ${SHADER_DIR}/*.vert ${SHADER_DIR}/*.frag)
list(SORT shader_files)
set(body "// Generated from shaders/ by shaders/embed_shaders.cmake; do not edit.\n#pragma once\n\n")
string(APPEND body "namespace egonav::ui::embedded {\n\nstruct ShaderFile {\n  const char* name;\n  const char* source;\n};\n\n")
set(table "")
foreach(f ${shader_files})
  file(READ ${SHADER_DIR}/${f} src)
  string(MAKE_C_IDENTIFIER ${f} id)
  string(APPEND body "inline constexpr const char kShaderSource_${id}[] = R\"egonav_glsl(${src})egonav_glsl\";\n")
  string(APPEND table "    {\"${f}\", kShaderSource_${id}},\n")
endforeach()
string(APPEND body "\ninline constexpr ShaderFile kShaderFiles[] = {\n${table}};\n\n}  // namespace egonav::ui::embedded\n")
file(WRITE ${OUTPUT}.tmp "${body}")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
