# millsim_render: the off-screen renderer. It sees frames and the drum's geometry only (never an engine):
# OSMesa (llvmpipe, GL 3.3 core) draws, libpng writes. The top-level CMakeLists.txt adds this folder
# when MILLSIM_RENDER=ON and pkg-config finds osmesa and CMake finds PNG (targets PkgConfig::OSMESA, PNG::PNG).
file(GLOB MILLSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(millsim_render STATIC ${MILLSIM_RENDER_SOURCES})
# Headers are included as "render/frame_renderer.h", next to the core's "engine/frame.h".
target_include_directories(millsim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(millsim_render PUBLIC millsim_core PRIVATE PkgConfig::OSMESA PNG::PNG)
