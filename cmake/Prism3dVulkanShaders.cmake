# prism3d_vulkan_shaders(TARGET DIR): compiles every DIR/*.comp to SPIR-V with glslc at build
# time and embeds them in TARGET through one generated header, vulkan_shaders.hpp, holding a
# uint32_t array per shader (named after the file: project_forward.comp -> kProjectForward).
function(prism3d_vulkan_shaders target dir)
  file(GLOB comps CONFIGURE_DEPENDS ${dir}/*.comp)
  file(GLOB incs CONFIGURE_DEPENDS ${dir}/*.glsl)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(spvs)
  foreach(comp ${comps})
    get_filename_component(name ${comp} NAME_WE)
    set(spv ${gen}/spirv/${name}.spv)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/spirv
      COMMAND ${PRISM3D_GLSLC} --target-env=vulkan1.2 -O -Werror -I ${dir} -o ${spv} ${comp}
      DEPENDS ${comp} ${incs}
      COMMENT "glslc ${name}.comp"
      VERBATIM)
    list(APPEND spvs ${spv})
  endforeach()
  set(header ${gen}/core/render/vulkan/vulkan_shaders.hpp)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -DOUT=${header} "-DSPVS=${spvs}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_spirv.cmake
    DEPENDS ${spvs} ${PROJECT_SOURCE_DIR}/cmake/embed_spirv.cmake
    COMMENT "embedding SPIR-V in vulkan_shaders.hpp"
    VERBATIM)
  add_custom_target(${target}_shaders DEPENDS ${header})
  add_dependencies(${target} ${target}_shaders)
  target_include_directories(${target} PRIVATE ${gen})
endfunction()
