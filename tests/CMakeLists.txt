find_package(GTest REQUIRED)
include(GoogleTest)
prism3d_add_tests(core/common prism3d_common)
prism3d_add_tests(core/math prism3d_math Ceres::ceres)
prism3d_add_tests(core/io prism3d_io)
# The CMYK JPEG of tests/core/io/image_test.cpp is written with libjpeg itself (OpenCV writes grey
# and BGR JPEGs only).
find_package(JPEG REQUIRED)
target_link_libraries(test_core_io PRIVATE JPEG::JPEG)
prism3d_add_tests(core/render prism3d_render prism3d_io)
if(PRISM3D_HAVE_VULKAN)
  target_compile_definitions(test_core_render PRIVATE PRISM3D_HAVE_VULKAN=1)  # the Vulkan backend's tests
endif()
prism3d_add_tests(core/eval prism3d_eval)
prism3d_add_tests(core/events prism3d_events)
prism3d_add_tests(core/train prism3d_train)
# The trainer driven from several threads; scripts/test.sh also builds it with ThreadSanitizer.
prism3d_add_tests(concurrency prism3d_train)
prism3d_add_tests(core/sfm prism3d_sfm)
prism3d_add_tests(core/synth prism3d_synth)
prism3d_add_tests(app prism3d_app)
if(TARGET test_app)
  add_dependencies(test_app prism3d)  # tests/app/cli_doc_test.cpp runs the executable
endif()
# The docs and the citations of them in the sources (reads files only, links nothing of ours).
prism3d_add_tests(docs)
# End-to-end reliability (crash safety under SIGKILL, bad inputs through the CLI): they run the
# real `prism3d` executable. The checkpoint reader is compiled in so that the test itself needs
# only io (not the trainer and SfM libraries).
prism3d_add_tests(reliability prism3d_io)
if(TARGET test_reliability)
  target_sources(test_reliability PRIVATE ${PROJECT_SOURCE_DIR}/core/train/checkpoint.cpp)
  add_dependencies(test_reliability prism3d)
endif()
if(PRISM3D_GUI)
  prism3d_add_tests(ui prism3d_ui prism3d_context)
endif()
