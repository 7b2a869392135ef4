prism3d_add_core_lib(common DEPS Eigen3::Eigen Threads::Threads)
prism3d_add_core_lib(math DEPS prism3d_common Eigen3::Eigen ${OpenCV_LIBS})
prism3d_add_core_lib(render DEPS prism3d_math OpenMP::OpenMP_CXX)
prism3d_add_core_lib(io DEPS prism3d_render prism3d_math ${OpenCV_LIBS} HDF5::HDF5)
prism3d_add_core_lib(eval DEPS prism3d_math prism3d_io)
prism3d_add_core_lib(events DEPS prism3d_io prism3d_eval)
prism3d_add_core_lib(sfm DEPS prism3d_io prism3d_eval prism3d_events Ceres::ceres ${OpenCV_LIBS} OpenMP::OpenMP_CXX)
prism3d_add_core_lib(train DEPS prism3d_render prism3d_io prism3d_eval prism3d_sfm nanoflann::nanoflann)
prism3d_add_core_lib(synth DEPS prism3d_io prism3d_events ${VTK_LIBRARIES} X11::X11)
vtk_module_autoinit(TARGETS prism3d_synth MODULES ${VTK_LIBRARIES})

add_library(prism3d_core INTERFACE)
target_link_libraries(prism3d_core INTERFACE prism3d_common prism3d_math prism3d_render prism3d_io
  prism3d_eval prism3d_events prism3d_train prism3d_sfm prism3d_synth)
