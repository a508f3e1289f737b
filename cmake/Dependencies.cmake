# Finds every third-party dependency (all from Debian 12 packages) and works
# around the packaging quirks documented in docs/DEPENDENCIES.md.

find_package(Threads REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
# JSON output (pattern, inspect, --stats): the library's own use, besides
# the copy tinygltf includes for itself.
find_package(nlohmann_json 3 REQUIRED)

# OpenImageIO: Debian's CMake package is unusable as shipped. Its target
# lists /usr/include/opencv4 (installed by nothing) as an include directory,
# and its config file checks for command-line tools (/usr/bin/iconvert, ...)
# from the separate openimageio-tools package, failing when they are absent.
# The library itself needs neither, so find it directly.
find_path(FSDIFF_OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(FSDIFF_OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(FSDIFF_OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(fsdiff_oiio INTERFACE)
target_include_directories(fsdiff_oiio SYSTEM INTERFACE ${FSDIFF_OIIO_INCLUDE_DIR})
target_link_libraries(fsdiff_oiio INTERFACE ${FSDIFF_OIIO_LIBRARY} ${FSDIFF_OIIO_UTIL_LIBRARY})

# Debian's tinygltf is a shared library (README.Debian): link TinyGLTF::TinyGLTF, never
# define TINYGLTF_IMPLEMENTATION. Its header includes stb_image.h and
# json.hpp without directory prefixes.
add_library(fsdiff_tinygltf INTERFACE)
target_link_libraries(fsdiff_tinygltf INTERFACE TinyGLTF::TinyGLTF)
target_include_directories(fsdiff_tinygltf SYSTEM INTERFACE /usr/include/stb /usr/include/nlohmann)

# Google Highway (SIMD with runtime dispatch, src/diffraction/lobe_simd.cpp).
# Debian's libhwy-dev ships a CMake config with hwy::hwy; without it, the
# pkg-config file (libhwy.pc) serves. Only hwy itself is needed: the contrib
# math used is header-only (hwy/contrib/math/math-inl.h).
find_package(hwy CONFIG QUIET)
add_library(fsdiff_hwy INTERFACE)
if(TARGET hwy::hwy)
  target_link_libraries(fsdiff_hwy INTERFACE hwy::hwy)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FSDIFF_HWY REQUIRED IMPORTED_TARGET libhwy)
  target_link_libraries(fsdiff_hwy INTERFACE PkgConfig::FSDIFF_HWY)
endif()
