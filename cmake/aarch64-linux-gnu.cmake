# Cross build for 64-bit Arm Linux with Debian 12's own packages (tests/arm64/install.sh
# installs them): crossbuild-essential-arm64 (aarch64-linux-gnu-gcc/g++ 12), the arm64
# multiarch -dev packages (libhwy-dev:arm64 in /usr/lib/aarch64-linux-gnu), the header-only
# GLM and Catch2 v2 of the host, and qemu-user to run what it builds:
#   cmake -S . -B build/arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
# Test executables run through CMAKE_CROSSCOMPILING_EMULATOR (catch_discover_tests and ctest
# both use it): qemu-aarch64 with -cpu max, which offers NEON, SVE and SVE2, so every
# Highway target of the build runs. WETCLOTH_QEMU_CPU overrides the CPU string, e.g.
# "max,sve-default-vector-length=32" for 256-bit SVE (Highway's SVE_256 target).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(WETCLOTH_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${WETCLOTH_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${WETCLOTH_CROSS_TRIPLE}-g++)
# Debian multiarch: arm64 libraries live in /usr/lib/aarch64-linux-gnu, their CMake packages
# in /usr/lib/aarch64-linux-gnu/cmake, the (shared) headers in /usr/include.
set(CMAKE_LIBRARY_ARCHITECTURE ${WETCLOTH_CROSS_TRIPLE})

# Highway's default target policy drops every target below the static (baseline) one: on
# aarch64 the baseline is NEON, so the SCALAR fallback, which x86 builds always have (their
# baseline is SCALAR) and which the project treats as a target (supported_simd_targets() ends
# with it; "SCALAR" runs the scalar references), would be missing. Compiling all attainable
# targets keeps it: SVE2, SVE, (SVE_256, SVE2_128,) NEON, SCALAR. Every SIMD module must see
# the same list, so it is set here for the whole build.
set(CMAKE_CXX_FLAGS_INIT "-DHWY_COMPILE_ALL_ATTAINABLE")

# Search the target's sysroot (/usr/aarch64-linux-gnu: libc, libstdc++) and the multiarch
# tree under /, never the host's programs for the target.
set(CMAKE_FIND_ROOT_PATH /usr/${WETCLOTH_CROSS_TRIPLE} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config: the arm64 .pc files and the architecture-independent ones, not the host's.
set(_wc_pkg_config_libdir /usr/lib/${WETCLOTH_CROSS_TRIPLE}/pkgconfig:/usr/share/pkgconfig)

# The private sysroot of tests/arm64/install.sh: the arm64 packages that cannot be installed
# beside the host's (OpenImageIO and the GDAL it reaches through OpenCV's codecs), unpacked
# there. Searched before the rest; its library folders are the executables' run path (so they
# run under qemu as they are) and the linker's -rpath-link (for the libraries those need).
if(NOT DEFINED WETCLOTH_ARM64_SYSROOT)
  set(WETCLOTH_ARM64_SYSROOT "$ENV{WETCLOTH_ARM64_SYSROOT}")
endif()
if(WETCLOTH_ARM64_SYSROOT STREQUAL "")
  get_filename_component(WETCLOTH_ARM64_SYSROOT ${CMAKE_CURRENT_LIST_DIR}/../build/arm64-sysroot ABSOLUTE)
endif()
if(IS_DIRECTORY ${WETCLOTH_ARM64_SYSROOT}/usr)
  list(PREPEND CMAKE_FIND_ROOT_PATH ${WETCLOTH_ARM64_SYSROOT})
  set(_wc_pkg_config_libdir ${WETCLOTH_ARM64_SYSROOT}/usr/lib/${WETCLOTH_CROSS_TRIPLE}/pkgconfig:${_wc_pkg_config_libdir})
  set(_wc_private_libs ${WETCLOTH_ARM64_SYSROOT}/usr/lib/${WETCLOTH_CROSS_TRIPLE} ${WETCLOTH_ARM64_SYSROOT}/usr/lib)
  set(CMAKE_BUILD_RPATH ${_wc_private_libs})
  list(JOIN _wc_private_libs ":" _wc_rpath_link)
  # An old-style RPATH (--disable-new-dtags): a RUNPATH would serve the executable's own
  # libraries only, not OpenImageIO's OpenCV and GDAL.
  set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${_wc_rpath_link} -Wl,--disable-new-dtags")
  set(CMAKE_SHARED_LINKER_FLAGS_INIT "-Wl,-rpath-link,${_wc_rpath_link} -Wl,--disable-new-dtags")
endif()
set(ENV{PKG_CONFIG_LIBDIR} ${_wc_pkg_config_libdir})
set(ENV{PKG_CONFIG_SYSROOT_DIR} "")

# Run target executables under user-mode emulation. "-L /": the loader and every library come
# from the arm64 multiarch packages (libc6:arm64 and the rest, /lib/aarch64-linux-gnu), one
# glibc build. Not "-L /usr/aarch64-linux-gnu": its loader is libc6-arm64-cross's (2.36-8 here),
# while the libraries, libc.so.6 included, are still found in /lib/aarch64-linux-gnu through the
# host's ld.so.cache (which lists the multiarch arm64 folders): that loader with
# libc6:arm64's libc.so.6 (2.36-9+deb12u15) spins for ever, without a system call, inside
# libc in liblog4cplus's initializer, before main (log4cplus is pulled in by OpenImageIO ->
# OpenVDB). A hello world linked to log4cplus alone hangs the same way; it runs with "-L /",
# and with the cross loader when LD_LIBRARY_PATH gives it the cross libc too (a matched pair).
if(NOT DEFINED WETCLOTH_QEMU_CPU)
  set(WETCLOTH_QEMU_CPU "$ENV{WETCLOTH_QEMU_CPU}")
endif()
if(WETCLOTH_QEMU_CPU STREQUAL "")
  set(WETCLOTH_QEMU_CPU max)
endif()
find_program(WETCLOTH_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(NOT WETCLOTH_QEMU_AARCH64)
  set(WETCLOTH_QEMU_AARCH64 qemu-aarch64)
endif()
set(CMAKE_CROSSCOMPILING_EMULATOR ${WETCLOTH_QEMU_AARCH64} -cpu ${WETCLOTH_QEMU_CPU} -L /)
