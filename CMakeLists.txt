cmake_minimum_required(VERSION 3.22)
project(millsim VERSION 0.1.0 LANGUAGES CXX)

# ---- Options ---------------------------------------------------------------
# Single precision: 14 % faster on the paper slice than double with no measured loss (docs/bullet.md, "Every
# setting at a glance"); torque, energy and statistics are summed in double either way.
set(MILLSIM_BULLET_PRECISION "float" CACHE STRING "Bullet build to link: float or double")
set_property(CACHE MILLSIM_BULLET_PRECISION PROPERTY STRINGS float double)
option(MILLSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MILLSIM_RENDER "Build the OSMesa renderer (render/); off when OSMesa is missing" ON)
option(MILLSIM_TRUETYPE "Text in pictures in DejaVu Sans through FreeType; off, or without libfreetype-dev and fonts-dejavu-core: the built-in bitmap font" ON)
option(MILLSIM_TESTS "Build the doctest suite" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(MILLSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- Dependencies (Debian 12 packages, listed in .ci/packages.txt) ---------
find_package(PkgConfig REQUIRED)
if(NOT MILLSIM_BULLET_PRECISION MATCHES "^(float|double)$")
  message(FATAL_ERROR "MILLSIM_BULLET_PRECISION must be float or double, not '${MILLSIM_BULLET_PRECISION}'")
endif()
find_package(Threads REQUIRED)
include(cmake/bullet.cmake)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
find_path(CXXOPTS_INCLUDE_DIR cxxopts.hpp REQUIRED)

# ---- Core library ----------------------------------------------------------
file(GLOB_RECURSE MILLSIM_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER MILLSIM_CORE_SOURCES EXCLUDE REGEX ".*/src/app/.*")
# The git commit for manifest.json, regenerated (only when it changes) at every build.
set(MILLSIM_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp)
add_custom_target(millsim_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${MILLSIM_BUILD_INFO} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${MILLSIM_BUILD_INFO} COMMENT "git commit for manifest.json")
add_library(millsim_core STATIC ${MILLSIM_CORE_SOURCES} ${MILLSIM_BUILD_INFO})
add_dependencies(millsim_core millsim_build_info)
target_include_directories(millsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(millsim_core PUBLIC millsim_bullet Eigen3::Eigen tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Threads::Threads)
target_compile_definitions(millsim_core PUBLIC
  MILLSIM_VERSION="${PROJECT_VERSION}"
  MILLSIM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  MILLSIM_BULLET_PRECISION="${MILLSIM_BULLET_PRECISION}"
  MILLSIM_BULLET_BUILD="${MILLSIM_BULLET_BUILD}"
  MILLSIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# ---- Renderer (render/: sees frames only) ----------------------------------
set(MILLSIM_HAVE_RENDER OFF)
if(MILLSIM_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  find_package(PNG)
  if(OSMESA_FOUND AND PNG_FOUND)
    add_subdirectory(render)
    set(MILLSIM_HAVE_RENDER ON)
  else()
    message(WARNING "OSMesa or libpng not found: millsim builds without the renderer. "
                    "Install libosmesa6-dev and libpng-dev and reconfigure to enable snapshots.")
  endif()
endif()

# ---- Program ---------------------------------------------------------------
file(GLOB MILLSIM_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(millsim ${MILLSIM_APP_SOURCES})
target_include_directories(millsim PRIVATE ${CXXOPTS_INCLUDE_DIR})
target_link_libraries(millsim PRIVATE millsim_core)
if(MILLSIM_HAVE_RENDER)
  target_link_libraries(millsim PRIVATE millsim_render)
  target_compile_definitions(millsim PRIVATE MILLSIM_HAVE_RENDER=1)
endif()

# ---- Tests -----------------------------------------------------------------
if(MILLSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
