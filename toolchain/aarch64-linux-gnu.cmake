# CMake toolchain file: aarch64 Linux (the robot computer), with Debian 12's
# crossbuild-essential-arm64 (aarch64-linux-gnu-gcc/g++ 12) and arm64 -dev
# packages installed through multiarch (dpkg --add-architecture arm64).
#
#   cmake -S . -B build-cross -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake \
#         -DWBC_CODEGEN_EXECUTABLE=$PWD/build-host-gen/codegen/wbc-codegen
#
# Test binaries run under qemu-user through CMAKE_CROSSCOMPILING_EMULATOR, so
# `ctest` works in the cross build directory (toolchain/cross-test.sh does all
# of it). Override the compiler prefix with -DWBC_CROSS_PREFIX=... and the
# emulator with -DWBC_CROSS_EMULATOR=... if yours differ.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(WBC_CROSS_PREFIX "aarch64-linux-gnu" CACHE STRING "GNU triplet of the cross compiler")
set(WBC_CROSS_SYSROOT "/usr/${WBC_CROSS_PREFIX}" CACHE PATH
    "Target root for the emulator's -L (Debian: /usr/aarch64-linux-gnu)")

set(CMAKE_C_COMPILER ${WBC_CROSS_PREFIX}-gcc)
set(CMAKE_CXX_COMPILER ${WBC_CROSS_PREFIX}-g++)

# Libraries and packages come from arm64 locations only: the private target root
# that toolchain/cross-deps.sh unpacks yaml-cpp and ALGLIB into, the multiarch
# /usr/lib/aarch64-linux-gnu (GoogleTest), and /usr/aarch64-linux-gnu (libc,
# libstdc++); programs from the host. Header-only, architecture-independent packages
# (Eigen: /usr/include/eigen3, /usr/share/eigen3/cmake) come from the host tree,
# which is correct for them.
set(WBC_CROSS_DEPS_DIR "/opt/wbc-cross/${WBC_CROSS_PREFIX}" CACHE PATH
    "Target root with the unpacked arm64 -dev packages (toolchain/cross-deps.sh)")
if(DEFINED ENV{WBC_CROSS_DEPS_DIR})
  set(WBC_CROSS_DEPS_DIR "$ENV{WBC_CROSS_DEPS_DIR}" CACHE PATH "" FORCE)
endif()
set(CMAKE_LIBRARY_ARCHITECTURE ${WBC_CROSS_PREFIX})
set(CMAKE_FIND_ROOT_PATH ${WBC_CROSS_DEPS_DIR} /usr/${WBC_CROSS_PREFIX})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# pkg-config (if anything uses it) must look at the arm64 .pc files only.
set(ENV{PKG_CONFIG_LIBDIR}
    "${WBC_CROSS_DEPS_DIR}/usr/lib/${WBC_CROSS_PREFIX}/pkgconfig:/usr/lib/${WBC_CROSS_PREFIX}/pkgconfig:/usr/share/pkgconfig")

# Run target binaries (tests, gtest_discover_tests) under qemu-user.
find_program(WBC_CROSS_EMULATOR NAMES qemu-aarch64 qemu-aarch64-static)
if(WBC_CROSS_EMULATOR)
  # -E LD_LIBRARY_PATH: the guest's ld.so is the cross sysroot's (libc6-arm64-cross), but
  # without it libc.so.6 resolves through the ld.so.cache to the multiarch libc6:arm64
  # (another 2.36 build, installed for libgtest-dev:arm64): with that mix every
  # pthread_create of a dynamically linked binary hangs (seen with a 5-line std::thread
  # program; static binaries and the sysroot's own libc work).
  set(CMAKE_CROSSCOMPILING_EMULATOR ${WBC_CROSS_EMULATOR} -E
      LD_LIBRARY_PATH=${WBC_CROSS_SYSROOT}/lib -L ${WBC_CROSS_SYSROOT})
endif()
