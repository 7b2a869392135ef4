# prism3d_add_core_lib(NAME [DEPS targets...]): one static library per core/<NAME>/ folder,
# built from every .cpp below it (new files are picked up at the next build).
function(prism3d_add_core_lib name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "/cuda/")
  if(NOT PRISM3D_HAVE_VULKAN)  # core/<name>/vulkan/ (relative: the checkout's own path may say vulkan)
    list(FILTER srcs EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/${name}/vulkan/")
  endif()
  if(NOT srcs)
    set(srcs ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
  endif()
  add_library(prism3d_${name} STATIC ${srcs})
  target_include_directories(prism3d_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(prism3d_${name} PUBLIC ${ARG_DEPS})
endfunction()

# prism3d_add_tests(FOLDER LIBS...): one GoogleTest binary per tests/<FOLDER>, from its *_test.cpp.
function(prism3d_add_tests folder)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  string(REPLACE "/" "_" tname "test_${folder}")
  add_executable(${tname} ${srcs})
  target_link_libraries(${tname} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  # The folder itself, not a data/ subfolder: git keeps no empty folders, so a path through a
  # missing tests/data/.. did not resolve on a clean clone and every golden looked absent.
  target_compile_definitions(${tname} PRIVATE PRISM3D_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                              PRISM3D_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${tname} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()
