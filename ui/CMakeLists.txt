# libprism3d_ui (the studio): OpenGL 3.3 core + Dear ImGui, drawing into whatever context the
# app made current. Nothing here creates a context (app/context/ does).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# glad2 loader, generated at configure time into the build tree (never committed).
# --reproducible makes glad use its bundled gl.xml instead of downloading it.
set(PRISM3D_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
if(NOT EXISTS ${PRISM3D_GLAD_DIR}/src/gl.c)
  find_program(GLAD_EXECUTABLE glad REQUIRED)
  execute_process(
    COMMAND ${GLAD_EXECUTABLE} --quiet --reproducible --api gl:core=4.5 --out-path ${PRISM3D_GLAD_DIR} c
    RESULT_VARIABLE glad_rc ERROR_VARIABLE glad_err)
  if(NOT glad_rc EQUAL 0)
    message(FATAL_ERROR "glad generation failed (${glad_rc}): ${glad_err}")
  endif()
endif()
add_library(prism3d_glad STATIC ${PRISM3D_GLAD_DIR}/src/gl.c)
target_include_directories(prism3d_glad SYSTEM PUBLIC ${PRISM3D_GLAD_DIR}/include)
target_compile_options(prism3d_glad PRIVATE -w)

# Shaders: embedded as string literals at build time, so the binary needs no files next to it.
file(GLOB shader_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
     ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(shaders_cpp ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)
add_custom_command(
  OUTPUT ${shaders_cpp}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders -DOUTPUT=${shaders_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders")

file(GLOB_RECURSE ui_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ui_srcs EXCLUDE REGEX "/third_party/")

# ImGui's OpenGL3 backend (vendored, MIT), built against glad instead of its own imgl3w loader,
# which cannot find functions under OSMesa. Linked before libimgui.a so it wins over the
# prebuilt member of the archive.
set(imgui_gl3 ${CMAKE_CURRENT_SOURCE_DIR}/third_party/imgui_impl_opengl3.cpp)
set_source_files_properties(${imgui_gl3} PROPERTIES COMPILE_OPTIONS "-w;-include;glad/gl.h"
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM)

add_library(prism3d_ui STATIC ${ui_srcs} ${imgui_gl3} ${shaders_cpp})
target_include_directories(prism3d_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(prism3d_ui PRIVATE /usr/include/imgui/backends)
target_link_libraries(prism3d_ui PUBLIC prism3d_glad PkgConfig::IMGUI prism3d_render prism3d_io
  ${OpenCV_LIBS} Threads::Threads)
# The trainer is part of prism3d_ui itself, so every user of the ui (prism3d view/screenshot, the
# tests) gets live training.
target_link_libraries(prism3d_ui PUBLIC prism3d_train)
