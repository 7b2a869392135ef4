# libFuzzer targets (PRISM3D_FUZZ=ON, clang): one per parser, plus fuzz_seeds, which writes their
# seed corpora with the project's own writers. scripts/fuzz.sh builds, seeds and runs them.
set(prism3d_fuzz_targets fuzz_colmap_binary fuzz_colmap_text fuzz_ply fuzz_events_txt fuzz_events_h5
    fuzz_npy fuzz_json fuzz_checkpoint fuzz_image fuzz_scene fuzz_tum fuzz_llff fuzz_exif fuzz_blur_paths)
# The checkpoint and config readers are compiled in directly: linking prism3d_train would build
# the whole trainer (and SfM) with instrumentation.
set(prism3d_fuzz_train_srcs ${PROJECT_SOURCE_DIR}/core/train/checkpoint.cpp
    ${PROJECT_SOURCE_DIR}/core/train/train_config.cpp)
# core/io is compiled here rather than linking prism3d_io, which would pull in prism3d_render:
# the readers only use render's headers, and render's AVX-512 kernels do not build with clang 14
# (`#pragma GCC target`).
file(GLOB prism3d_fuzz_io_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/io/*.cpp)
add_library(prism3d_fuzz_io STATIC ${prism3d_fuzz_io_srcs} ${prism3d_fuzz_train_srcs})
target_include_directories(prism3d_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(prism3d_fuzz_io PUBLIC prism3d_math ${OpenCV_LIBS} HDF5::HDF5)
foreach(t ${prism3d_fuzz_targets})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE prism3d_fuzz_io)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
# The two SfM readers are compiled in (linking prism3d_sfm would instrument all of SfM).
target_sources(fuzz_exif PRIVATE ${PROJECT_SOURCE_DIR}/core/sfm/exif.cpp)
target_sources(fuzz_blur_paths PRIVATE ${PROJECT_SOURCE_DIR}/core/sfm/blur_paths_file.cpp
                                       ${PROJECT_SOURCE_DIR}/core/sfm/cross_blur.cpp)
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE prism3d_fuzz_io)
add_custom_target(prism3d_fuzz DEPENDS ${prism3d_fuzz_targets} fuzz_seeds)
