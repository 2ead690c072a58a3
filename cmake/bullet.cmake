# Which Bullet millsim links, as the target millsim_bullet.
#   MILLSIM_BULLET=source (default): Debian 12's Bullet 3.24 built from its source package with BT_THREADSAFE by
#     .ci/build-bullet (the README's set-up runs it), static, in MILLSIM_BULLET_PREFIX; Bullet can use threads.
#   MILLSIM_BULLET=system: the libbullet-dev binary package (pkg-config bullet / bullet-float64); one thread.
# MILLSIM_BULLET_PRECISION (float or double) picks the build of either.
set(MILLSIM_BULLET "source" CACHE STRING "Bullet to link: source (Debian's sources built with threading by .ci/build-bullet) or system (libbullet-dev, one thread)")
set_property(CACHE MILLSIM_BULLET PROPERTY STRINGS source system)
set(MILLSIM_BULLET_VERSION "3.24+dfsg-2")
set(MILLSIM_BULLET_PREFIX "" CACHE PATH
    "Prefix of the threaded Bullet when MILLSIM_BULLET=source (empty: .ci/build-bullet's, /opt/millsim/bullet/<version>-mt-<precision>)")

add_library(millsim_bullet INTERFACE)
if(MILLSIM_BULLET STREQUAL "source")
  set(_suffix "")
  if(MILLSIM_BULLET_PRECISION STREQUAL "double")
    set(_suffix "-float64")  # Debian's patch names the double-precision libraries apart
  endif()
  set(_prefix "${MILLSIM_BULLET_PREFIX}")
  if(NOT _prefix)
    set(_prefix "/opt/millsim/bullet/${MILLSIM_BULLET_VERSION}-mt-${MILLSIM_BULLET_PRECISION}")
  endif()
  set(_libs "")
  foreach(_lib BulletDynamics BulletCollision LinearMath)
    set(_a "${_prefix}/lib/lib${_lib}${_suffix}.a")
    if(NOT EXISTS "${_a}")
      message(FATAL_ERROR "MILLSIM_BULLET=source: ${_a} is missing. Build Debian's Bullet with threading first: "
                          "'.ci/build-bullet ${MILLSIM_BULLET_PRECISION}' as root (the README's set-up does it), or point "
                          "-DMILLSIM_BULLET_PREFIX at its prefix, or link the Debian package with -DMILLSIM_BULLET=system.")
    endif()
    list(APPEND _libs "${_a}")
  endforeach()
  target_include_directories(millsim_bullet SYSTEM INTERFACE "${_prefix}/include/bullet")
  target_link_libraries(millsim_bullet INTERFACE ${_libs} Threads::Threads)
  target_compile_definitions(millsim_bullet INTERFACE BT_THREADSAFE=1)
  if(MILLSIM_BULLET_PRECISION STREQUAL "double")
    target_compile_definitions(millsim_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
  endif()
  set(MILLSIM_BULLET_BUILD "Debian ${MILLSIM_BULLET_VERSION} from source, BT_THREADSAFE, ${MILLSIM_BULLET_PRECISION}")
  message(STATUS "Bullet: ${MILLSIM_BULLET_BUILD} (${_prefix})")
elseif(MILLSIM_BULLET STREQUAL "system")
  if(MILLSIM_BULLET_PRECISION STREQUAL "double")
    pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
  else()
    pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
  endif()
  target_link_libraries(millsim_bullet INTERFACE PkgConfig::BULLET)
  set(MILLSIM_BULLET_BUILD "Debian ${BULLET_VERSION} package (libbullet-dev), single-threaded, ${MILLSIM_BULLET_PRECISION}")
  message(STATUS "Bullet: ${MILLSIM_BULLET_BUILD}")
else()
  message(FATAL_ERROR "MILLSIM_BULLET must be source or system, not '${MILLSIM_BULLET}'")
endif()
