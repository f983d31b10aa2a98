# Every dependency is a Debian 12 package. A missing one stops configuration with the
# apt-get line that installs it (./run installs them all; see README).

macro(wetcloth_require found pkg what)
  if(NOT ${found})
    message(FATAL_ERROR "wetcloth: ${what} not found. Install it with:\n  sudo apt-get install -y ${pkg}\n(or run ./run, which installs every missing package)")
  endif()
endmacro()

find_package(glm CONFIG QUIET)
wetcloth_require(glm_FOUND libglm-dev "GLM")

find_package(TinyGLTF CONFIG QUIET)
wetcloth_require(TinyGLTF_FOUND "libtinygltf-dev nlohmann-json3-dev libstb-dev" "tinygltf")

find_package(embree 3 CONFIG QUIET)
wetcloth_require(embree_FOUND libembree-dev "Embree 3")

find_package(TBB CONFIG QUIET)
wetcloth_require(TBB_FOUND libtbb-dev "oneTBB")

find_package(hwy CONFIG QUIET)
wetcloth_require(hwy_FOUND libhwy-dev "Highway")

find_package(CLI11 CONFIG QUIET)
wetcloth_require(CLI11_FOUND libcli11-dev "CLI11")

# OpenImageIO's CMake target names /usr/include/opencv4 (see platform notes): use pkg-config.
find_package(PkgConfig QUIET)
wetcloth_require(PkgConfig_FOUND pkg-config "pkg-config")
pkg_check_modules(OIIO QUIET IMPORTED_TARGET OpenImageIO)
wetcloth_require(OIIO_FOUND libopenimageio-dev "OpenImageIO")

if(WETCLOTH_BUILD_TESTS)
  find_package(Catch2 2 CONFIG QUIET)
  wetcloth_require(Catch2_FOUND catch2 "Catch2 (v2)")
endif()
