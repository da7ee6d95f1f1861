# Every dependency comes from a Debian package through find_package (see README, Dependencies).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# zlib: the deflate and CRC-32 of the PNG image a map too fine for vector cells is drawn as.
find_package(ZLIB REQUIRED)
# Boost.Odeint (header-only, libboost-dev): the accurate template mode's Runge-Kutta-Fehlberg 7(8).
find_package(Boost 1.74 REQUIRED CONFIG COMPONENTS headers)

# Bullet: Debian ships a float and a float64 build. BulletConfig-float64.cmake only sets
# variables, so we make an imported target here. BT_USE_DOUBLE_PRECISION is defined in this one
# place, on the target, so every translation unit that sees a Bullet header agrees with the
# library; tests/bullet_anchor/precision_test.cpp checks sizeof(btScalar) == 8.
find_file(SELFRIGHT_BULLET_FLOAT64_CONFIG BulletConfig-float64.cmake
  PATHS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/bullet" /usr/lib/cmake/bullet
  PATH_SUFFIXES cmake/bullet REQUIRED)
include("${SELFRIGHT_BULLET_FLOAT64_CONFIG}")
add_library(selfright_bullet INTERFACE)
target_include_directories(selfright_bullet SYSTEM INTERFACE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
target_compile_definitions(selfright_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
foreach(lib BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
  find_library(SELFRIGHT_${lib}_PATH NAMES ${lib} PATHS "${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS}" REQUIRED)
  target_link_libraries(selfright_bullet INTERFACE "${SELFRIGHT_${lib}_PATH}")
endforeach()

if(PROJECT_IS_TOP_LEVEL)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()

# MPI for one big sweep over many ranks (`mpirun -np P selfright run`): optional, off by default;
# Debian's libopenmpi-dev and openmpi-bin. Without it, shards (`run --shard K/N`) still scale out.
if(SELFRIGHT_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# MuJoCo 2.2.2 (libmujoco-dev), the second anchor engine. Debian's mujocoConfig.cmake
# puts /usr/include/libqhull_r/ on the imported target's include path, a folder no installed
# package provides, and CMake rejects an imported target with a missing include folder; so, as
# for Bullet, we make the target here from the header and the library.
find_path(SELFRIGHT_MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
find_library(SELFRIGHT_MUJOCO_LIBRARY NAMES mujoco REQUIRED)
add_library(selfright_mujoco INTERFACE)
target_include_directories(selfright_mujoco SYSTEM INTERFACE "${SELFRIGHT_MUJOCO_INCLUDE}")
target_link_libraries(selfright_mujoco INTERFACE "${SELFRIGHT_MUJOCO_LIBRARY}")

# librsvg + cairo (librsvg2-dev, libcairo2-dev): PNG and PDF copies of every SVG figure, rendered
# in-process by the same library rsvg-convert uses, through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SELFRIGHT_RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo cairo-pdf cairo-png)
