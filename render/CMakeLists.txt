# millsim_render: the off-screen renderer. It sees frames and the drum's geometry only (never an engine):
# OSMesa (llvmpipe, GL 3.3 core) draws, libpng writes. The top-level CMakeLists.txt adds this folder
# when MILLSIM_RENDER=ON and pkg-config finds osmesa and CMake finds PNG (targets PkgConfig::OSMESA, PNG::PNG).
file(GLOB MILLSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(millsim_render STATIC ${MILLSIM_RENDER_SOURCES})
# Headers are included as "render/frame_renderer.h", next to the core's "engine/frame.h".
target_include_directories(millsim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(millsim_render PUBLIC millsim_core PRIVATE PkgConfig::OSMESA PNG::PNG)

# Text in DejaVu Sans through FreeType (Debian: libfreetype-dev, fonts-dejavu-core) when both are found and
# MILLSIM_TRUETYPE is on; otherwise the built-in bitmap font (render/text.h). The font is read at run time
# from the path found here.
set(MILLSIM_HAVE_TRUETYPE OFF PARENT_SCOPE)
if(MILLSIM_TRUETYPE)
  find_package(Freetype)
  find_file(MILLSIM_FONT_FILE DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/TTF /usr/share/fonts/dejavu
            DOC "DejaVu Sans TrueType file for the text in pictures")
  if(FREETYPE_FOUND AND MILLSIM_FONT_FILE)
    target_link_libraries(millsim_render PRIVATE Freetype::Freetype)
    target_compile_definitions(millsim_render PRIVATE MILLSIM_HAVE_TRUETYPE=1 MILLSIM_FONT_FILE="${MILLSIM_FONT_FILE}")
    set(MILLSIM_HAVE_TRUETYPE ON PARENT_SCOPE)
    message(STATUS "Text in pictures: DejaVu Sans through FreeType ${FREETYPE_VERSION_STRING} (${MILLSIM_FONT_FILE})")
  else()
    message(STATUS "Text in pictures: the built-in bitmap font (install libfreetype-dev and fonts-dejavu-core for DejaVu Sans)")
  endif()
else()
  message(STATUS "Text in pictures: the built-in bitmap font (MILLSIM_TRUETYPE=OFF)")
endif()
