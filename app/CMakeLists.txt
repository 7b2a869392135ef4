file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
# Commands register themselves statically, so they are linked as objects, not from an archive.
add_executable(prism3d ${app_srcs})
target_include_directories(prism3d PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(prism3d PRIVATE prism3d_core)
if(TARGET benchmark::benchmark)
  target_link_libraries(prism3d PRIVATE benchmark::benchmark)
endif()
