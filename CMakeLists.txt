cmake_minimum_required(VERSION 3.22)
project(swarmbuild VERSION 0.1.0 DESCRIPTION "Decentralized robotic construction simulator"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SWARMBUILD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SWARMBUILD_BUILD_BENCHMARKS "Build the Google Benchmark targets (bench/)" ON)
option(SWARMBUILD_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(SWARMBUILD_WERROR "Treat compiler warnings as errors" OFF)

# ccache, where it is installed and no launcher was given: a rebuild, or a fresh checkout's
# build on a machine that built this code before, compiles only what changed. Paths are taken
# relative to the checkout and the build folder is left out of the hash, so checkouts in other
# folders share the cache.
find_program(SWARMBUILD_CCACHE ccache)
if(SWARMBUILD_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
                                  CCACHE_NOHASHDIR=1 ${SWARMBUILD_CCACHE})
endif()

# --- The five packages swarmbuild stands on (DESIGN.md section 4 says what each is for) ---
# Eigen: lattice and geometry maths.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Box2D: the physical 2-D transport model (agitated modules, sinks at promoted sites).
find_package(box2d CONFIG REQUIRED)
# OMPL: robot motion plans over the climbable surface. No imported target in 1.5.2.
find_package(ompl REQUIRED)
# MRPT: poses, 3-D scenes and rendered pictures. Per module, not the meta-package.
find_package(mrpt-poses REQUIRED)
find_package(mrpt-opengl REQUIRED)
find_package(mrpt-img REQUIRED)  # CImage: the PNG figures of `tank`
# LCM: the message bus and event logs. No CMake package in 1.3.1: pkg-config, plus lcm-gen.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)
# Python 3 (standard library only): scripts/generate_wire_shapes.py, run at build time.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# --- Well-kept helpers from Debian ---
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math distributions
find_package(Threads REQUIRED)

message(STATUS "swarmbuild stands on: Eigen ${Eigen3_VERSION}, Box2D ${box2d_VERSION}, "
               "OMPL ${OMPL_VERSION}, MRPT ${mrpt-poses_VERSION}, LCM ${LCM_VERSION}")

# The LCM message types and their wire shapes, generated at build time (swarmbuild::lcmtypes).
add_subdirectory(lcmtypes)

if(SWARMBUILD_SANITIZE)
  # -O1 -g1 (line tables only: enough for the reports' file:line) after the build type's flags:
  # the instrumented code compiles in half the time of -O2 -g, and runs fast enough.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets (never for third-party code).
function(swarmbuild_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(SWARMBUILD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SWARMBUILD_SANITIZE)
    # GCC 12's flow analysis on ASan-instrumented code reports uninitialised reads inside
    # libstdc++ (std::regex's automaton) that are not there; the Release build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

add_subdirectory(maps)
add_subdirectory(planner)
add_subdirectory(world)
add_subdirectory(agents)
add_subdirectory(apps)

if(SWARMBUILD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SWARMBUILD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
