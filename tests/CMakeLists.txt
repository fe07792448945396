find_package(GTest REQUIRED)
include(GoogleTest)

# swarmbuild_test(NAME SOURCE LABEL LIBS... [SLOW TEST...]): one GoogleTest executable, its tests
# labelled (unit / scenario) for `ctest -L`. The tests named after SLOW (GoogleTest filter
# patterns, Suite.Name) take several seconds: they are labelled `slow` as well, and
# scripts/test.sh leaves them out of the sanitizer pass (`ctest -LE slow`).
function(swarmbuild_test name source label)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "SLOW")
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SWARMBUILD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWARMBUILD_BINARY="$<TARGET_FILE:swarmbuild>")
  swarmbuild_warnings(${name})
  if(NOT arg_SLOW)
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
    return()
  endif()
  list(JOIN arg_SLOW ":" slow)
  gtest_discover_tests(${name} TEST_FILTER "-${slow}" PROPERTIES LABELS ${label}
                       DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${name} TEST_FILTER "${slow}" TEST_LIST ${name}_slow_tests
                       PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  # Two labels cannot pass through PROPERTIES (the list is split on the way), so a script that
  # ctest reads after the discovered tests adds the second one. A pattern that matches nothing
  # in a built executable is an error, so that a renamed test cannot lose its label unseen.
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${name}_slow.cmake CONTENT "\
if(${name}_slow_tests)
  set_tests_properties(\${${name}_slow_tests} PROPERTIES LABELS \"${label};slow\")
elseif(EXISTS \"$<TARGET_FILE:${name}>\")
  message(FATAL_ERROR \"${name}: no test matches the SLOW patterns ${slow}\")
endif()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_BINARY_DIR}/${name}_slow.cmake)
endfunction()

swarmbuild_test(shape_io_test maps/shape_io_test.cpp unit swarmbuild::maps)
swarmbuild_test(voxel_io_test maps/voxel_io_test.cpp unit swarmbuild::maps)
swarmbuild_test(random_test planner/random_test.cpp unit swarmbuild::planner Boost::headers)
swarmbuild_test(rules_test planner/rules_test.cpp unit swarmbuild::planner)
swarmbuild_test(config_fields_test planner/config_fields_test.cpp unit swarmbuild::planner)
swarmbuild_test(sequence_generator_test planner/sequence_generator_test.cpp unit
                swarmbuild::planner Boost::headers
                SLOW SequenceGeneratorTest.MatchesTheReferenceSamplerOnMediumShapes)
swarmbuild_test(sampling_planner_test planner/sampling_planner_test.cpp unit
                swarmbuild::planner Boost::headers)
swarmbuild_test(site_safety_test planner/site_safety_test.cpp unit swarmbuild::planner)
swarmbuild_test(planar_world_test planner/planar_world_test.cpp unit swarmbuild::planner
                Boost::headers SLOW PlanarWorldTest.MatchesTheReferenceSamplerOnMediumPlanarShapes)
swarmbuild_test(async_assembly_test world/async_assembly_test.cpp scenario swarmbuild::world)
swarmbuild_test(site_protocol_model_test world/site_protocol_model_test.cpp scenario
                swarmbuild::planner)
swarmbuild_test(online_assembly_test world/online_assembly_test.cpp scenario
                swarmbuild::world Boost::headers
                SLOW OnlineAssemblyTest.HeuristicsOrderAsInThePaperWhenOneConfigurationIsExpensive)
swarmbuild_test(calibrated_estimate_test world/calibrated_estimate_test.cpp scenario
                swarmbuild::world Boost::headers
                SLOW CalibratedEstimateTest.IntervalHoldsTheTruthNinetyFivePercentOfTheTime)
swarmbuild_test(view_test world/view/view_test.cpp scenario swarmbuild::view swarmbuild::render_core
                swarmbuild::world)
add_dependencies(view_test swarmbuild)
# The program itself links no MRPT (only its renderer plugin does): its start stays short.
add_test(NAME ProgramTest.LinksNoMrptOnlyItsRendererPluginDoes
         COMMAND sh -c "ldd \"$1\" | grep -q libmrpt && exit 1; ldd \"$2\" | grep -q libmrpt-opengl"
                 sh $<TARGET_FILE:swarmbuild> $<TARGET_FILE:swarmbuild_render>)
set_tests_properties(ProgramTest.LinksNoMrptOnlyItsRendererPluginDoes PROPERTIES LABELS unit)
# `swarmbuild export` (world/view/log_export) and scripts/plot_run.py on real runs.
swarmbuild_test(export_test apps/export_test.cpp scenario swarmbuild::view swarmbuild::world
                nlohmann_json::nlohmann_json)
add_dependencies(export_test swarmbuild)
add_test(NAME plot_run COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_plot_run.sh
                               $<TARGET_FILE:swarmbuild>)
set_tests_properties(plot_run PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS scenario)
swarmbuild_test(cli_test apps/cli_test.cpp scenario nlohmann_json::nlohmann_json)
add_dependencies(cli_test swarmbuild)
swarmbuild_test(planar_cli_test apps/planar_cli_test.cpp scenario nlohmann_json::nlohmann_json)
add_dependencies(planar_cli_test swarmbuild)
swarmbuild_test(paper_preset_test apps/paper_preset_test.cpp scenario nlohmann_json::nlohmann_json)
add_dependencies(paper_preset_test swarmbuild)
# Run directories: manifest, refusal and --force, --validate-only, `flags --json`, --threads 0.
swarmbuild_test(run_directory_test apps/run_directory_test.cpp scenario
                nlohmann_json::nlohmann_json)
add_dependencies(run_directory_test swarmbuild)
target_compile_definitions(run_directory_test PRIVATE SWARMBUILD_VERSION_TEXT="${PROJECT_VERSION}")
# Golden hashes of one run of each simulator (OpenSSL's SHA-256).
find_package(OpenSSL REQUIRED)
swarmbuild_test(golden_test apps/golden_test.cpp scenario OpenSSL::Crypto)
add_dependencies(golden_test swarmbuild)
# Every flag the README and docs/ name is accepted by its command.
swarmbuild_test(docs_flags_test apps/docs_flags_test.cpp scenario swarmbuild::agents swarmbuild::view
                swarmbuild::tank)
add_dependencies(docs_flags_test swarmbuild)
# The message bus, event logs and the planner as a service (LCM, memq:// in-process).
swarmbuild_test(message_codec_test world/bus/message_codec_test.cpp unit swarmbuild::bus)
swarmbuild_test(event_log_test world/bus/event_log_test.cpp unit swarmbuild::bus PkgConfig::LCM)
swarmbuild_test(message_bus_test world/bus/message_bus_test.cpp unit swarmbuild::bus)
# The wire shapes generated from .lcm files: those of lcmtypes/, and test types with nested
# structs of varying size (the generator and the check on what lcmtypes/ does not use yet).
file(GLOB SWARMBUILD_WIRE_TEST_TYPES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/world/bus/wire_shape_types/*.lcm)
swarmbuild_lcm_types(swarmbuild_wire_test_lcmtypes swarmbuild_wire_test
                     ${SWARMBUILD_WIRE_TEST_TYPES})
swarmbuild_test(wire_shape_test world/bus/wire_shape_test.cpp unit swarmbuild::bus
                swarmbuild::lcmtypes swarmbuild_wire_test_lcmtypes)
target_compile_definitions(wire_shape_test PRIVATE SWARMBUILD_PYTHON="${Python3_EXECUTABLE}")
swarmbuild_test(planner_node_test world/bus/planner_node_test.cpp scenario swarmbuild::world)
swarmbuild_test(log_replay_test world/bus/log_replay_test.cpp scenario swarmbuild::world)
swarmbuild_test(robot_traffic_test world/bus/robot_traffic_test.cpp unit swarmbuild::bus)
# Planner node and reporter as processes over udpm://, inside a network namespace of its own.
swarmbuild_test(planner_process_test apps/planner_process_test.cpp scenario
                nlohmann_json::nlohmann_json)
add_dependencies(planner_process_test swarmbuild)
swarmbuild_test(worker_pool_test planner/worker_pool_test.cpp unit swarmbuild::planner)
swarmbuild_test(shape_generators_test maps/shape_generators_test.cpp unit swarmbuild::maps)
# The built-in maps are exactly what scripts/generate_builtin_maps.py writes, each admissible by
# the program's own rules (`swarmbuild check`): the maps and the script cannot drift apart.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME BuiltinMaps.AreWhatTheGeneratorWrites
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/generate_builtin_maps.py
                 --swarmbuild $<TARGET_FILE:swarmbuild> --check ${PROJECT_SOURCE_DIR}/maps)
set_tests_properties(BuiltinMaps.AreWhatTheGeneratorWrites PROPERTIES LABELS scenario)
# The robots' motion layer: work area, climbable space, exact motion checks, OMPL plans.
swarmbuild_test(climbable_space_test agents/climbable_space_test.cpp unit swarmbuild::agents)
swarmbuild_test(cell_traversal_test agents/cell_traversal_test.cpp unit swarmbuild::agents)
swarmbuild_test(motion_planner_test agents/motion_planner_test.cpp unit swarmbuild::agents)
swarmbuild_test(swarm_test agents/swarm_test.cpp scenario swarmbuild::agents)
swarmbuild_test(stall_test agents/stall_test.cpp scenario swarmbuild::agents)
swarmbuild_test(robot_log_test agents/robot_log_test.cpp scenario swarmbuild::agents)
add_dependencies(robot_log_test swarmbuild)
swarmbuild_test(depot_patch_test agents/depot_patch_test.cpp unit swarmbuild::agents)
swarmbuild_test(touched_caches_test agents/touched_caches_test.cpp unit swarmbuild::agents)
# The sweep (scripts/sweep.sh, scripts/test_sweep.sh): bad experiment files (no run starts),
# CI's tiny sweep, and the workflow (killed and resumed, the file changed, a failed check).
# Skipped (77) where Snakemake or Debian's python3 packages are missing.
foreach(part files tiny workflow)
  add_test(NAME sweep_${part}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_sweep.sh ${part} $<TARGET_FILE:swarmbuild>)
  set_tests_properties(sweep_${part} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS scenario)
endforeach()
set_tests_properties(sweep_workflow PROPERTIES LABELS "scenario;slow")
# The paper's section 6 (scripts/reproduce_paper.sh --tiny): every claim's section written.
add_test(NAME paper_tiny
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/paper/test_reproduce.sh $<TARGET_FILE:swarmbuild>)
set_tests_properties(paper_tiny PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS "scenario;slow")
# scripts/check_docs.sh on temporary Markdown files (scripts/test_check_docs.sh; no build needed):
# matching, stale and whole-page blocks, and each bad marker.
add_test(NAME check_docs COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_check_docs.sh)
set_tests_properties(check_docs PROPERTIES TIMEOUT 300 LABELS unit)
# The physical tank (Box2D): the sinks' flow, captures, the Fig. 8 fit and the `tank` command.
swarmbuild_test(flow_field_test world/tank/flow_field_test.cpp unit swarmbuild::tank)
swarmbuild_test(tank_test world/tank/tank_test.cpp unit swarmbuild::tank)
swarmbuild_test(exponential_fit_test world/tank/exponential_fit_test.cpp unit swarmbuild::tank)
swarmbuild_test(tank_cli_test apps/tank_cli_test.cpp scenario nlohmann_json::nlohmann_json)
add_dependencies(tank_cli_test swarmbuild)
# The fluidic transport model (the planner's sites as the tank's sinks) and its command.
swarmbuild_test(fluidic_assembly_test world/tank/fluidic_assembly_test.cpp scenario
                swarmbuild::tank swarmbuild::bus)
swarmbuild_test(fluidic_cli_test apps/fluidic_cli_test.cpp scenario nlohmann_json::nlohmann_json)
add_dependencies(fluidic_cli_test swarmbuild)
