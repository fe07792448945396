# swarmbuild::view — pictures of a run from its event log alone: the moment rebuilt by replay
# (run_snapshot), the MRPT scene of it and its offscreen rendering through EGL (scene_builder).
# MRPT is wrapped here, in one place.
add_library(swarmbuild_view
  run_snapshot.cpp
  scene_builder.cpp
  video_writer.cpp
  log_export.cpp)
add_library(swarmbuild::view ALIAS swarmbuild_view)
target_link_libraries(swarmbuild_view PUBLIC swarmbuild::bus mrpt::opengl
                      PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
swarmbuild_warnings(swarmbuild_view)
