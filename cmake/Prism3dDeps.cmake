# Every dependency comes from Debian 12 packages (scripts/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs video videoio calib3d features2d optflow)
find_package(Ceres 2.1 REQUIRED QUIET)
find_package(PkgConfig REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nanoflann QUIET)
if(NOT TARGET nanoflann::nanoflann)
  find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
  add_library(nanoflann::nanoflann INTERFACE IMPORTED)
  set_target_properties(nanoflann::nanoflann PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${NANOFLANN_INCLUDE_DIR})
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)

# CUDA is optional: only when a toolkit is found (AUTO) or demanded (ON). Nothing requires a GPU.
set(PRISM3D_HAVE_CUDA OFF)
if(NOT PRISM3D_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit)
    set(PRISM3D_HAVE_CUDA ON)
  elseif(PRISM3D_CUDA STREQUAL "ON")
    message(FATAL_ERROR "PRISM3D_CUDA=ON but no CUDA compiler was found")
  endif()
endif()

# Vulkan compute (core/render/vulkan/): the loader and glslc, only when found (AUTO) or demanded
# (ON). Without them the build has no Vulkan backend and `--backend vulkan` says so.
set(PRISM3D_HAVE_VULKAN OFF)
if(NOT PRISM3D_VULKAN STREQUAL "OFF")
  find_package(Vulkan QUIET)
  find_program(PRISM3D_GLSLC glslc)
  if(Vulkan_FOUND AND PRISM3D_GLSLC)
    set(PRISM3D_HAVE_VULKAN ON)
  elseif(PRISM3D_VULKAN STREQUAL "ON")
    message(FATAL_ERROR "PRISM3D_VULKAN=ON but the Vulkan loader (libvulkan-dev) or glslc was not found")
  endif()
endif()
message(STATUS "PRISM3D: GUI=${PRISM3D_GUI} CUDA=${PRISM3D_HAVE_CUDA} VULKAN=${PRISM3D_HAVE_VULKAN}")

# VTK (Debian's build renders through X only; synth runs under xvfb-run when there is no display).
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms FiltersSources
  FiltersTexture FiltersCore FiltersGeneral ImagingSources ImagingCore IOImage IOImport IOGeometry IOPLY
  RenderingCore RenderingOpenGL2 InteractionStyle RenderingFreeType)
# Xlib: synth opens the X connection itself (with retries) and hands it to VTK.
find_package(X11 REQUIRED)
