# The flags of a picture (ViewConfig): their own small library, position-independent, since
# both the program (to check flags before anything runs) and the plugin use them.
add_library(swarmbuild_view_config STATIC view_config.cpp)
set_target_properties(swarmbuild_view_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(swarmbuild_view_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmbuild_view_config PRIVATE fmt::fmt)
swarmbuild_warnings(swarmbuild_view_config)

# swarmbuild::view — pictures of a run from its event log alone: the moment rebuilt by replay
# (run_snapshot), the export of a log (log_export), and
# the interface of the renderer (renderer.hpp), which loads the renderer plugin when a command
# first draws. None of it links MRPT.
add_library(swarmbuild_view
  run_snapshot.cpp
  log_export.cpp
  renderer.cpp)
add_library(swarmbuild::view ALIAS swarmbuild_view)
target_link_libraries(swarmbuild_view PUBLIC swarmbuild::bus swarmbuild_view_config
                      PRIVATE nlohmann_json::nlohmann_json fmt::fmt ${CMAKE_DL_LIBS})
swarmbuild_warnings(swarmbuild_view)

# swarmbuild::render_core — MRPT is wrapped here, in one place: the MRPT scene of a moment and
# its offscreen rendering through EGL (scene_builder), videos through ffmpeg (video_writer), the
# tank's Fig. 8 (attraction_figure). Position-independent, for the plugin; the tests link it
# directly. It calls nothing of the project's compiled libraries (their headers' inline code
# only), so the plugin takes no copy of them.
add_library(swarmbuild_render_core STATIC
  scene_builder.cpp
  video_writer.cpp
  attraction_figure.cpp)
add_library(swarmbuild::render_core ALIAS swarmbuild_render_core)
set_target_properties(swarmbuild_render_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(swarmbuild_render_core PUBLIC swarmbuild_view_config swarmbuild::bus swarmbuild::tank mrpt::opengl
                      mrpt::img PRIVATE fmt::fmt)
swarmbuild_warnings(swarmbuild_render_core)

# The renderer plugin, libswarmbuild_render.so, beside the program in bin/ (renderer.cpp looks
# for it there). Only its entry point is exported; --no-undefined makes sure it needs nothing
# from the program, and --as-needed that it records only the libraries it uses.
add_library(swarmbuild_render MODULE render_plugin.cpp)
target_link_libraries(swarmbuild_render PRIVATE swarmbuild::render_core fmt::fmt)
set_target_properties(swarmbuild_render PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(swarmbuild_render PRIVATE -Wl,--no-undefined -Wl,--as-needed
                    -Wl,--exclude-libs,ALL)
swarmbuild_warnings(swarmbuild_render)
