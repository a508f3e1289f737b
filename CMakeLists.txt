cmake_minimum_required(VERSION 3.22)
project(fsdiff VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FSDIFF_WERROR "Treat warnings as errors" OFF)
option(FSDIFF_BUILD_TESTS "Build the test binary" ON)
option(FSDIFF_BUILD_BENCHMARKS "Build the benchmark binary" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Sanitizers)
include(Warnings)
include(Dependencies)

# ---------------------------------------------------------------- libfsdiff
# The library is built in layers, one CMake target each (docs/ARCHITECTURE.md):
#   core; diffraction, shaders and geometry, each on core alone; render on
#   those; io and analysis, side by side, on render.
# A layer sees the headers of the layers it links and of include/fsdiff/,
# and no others: each layer's folder is reachable only through an include
# root of its own in the build tree (layers/<name>/<name> -> its folder),
# which only the targets that link the layer get. An include of a layer
# above (or beside) fails to compile: "No such file or directory".
include(Layers)

fsdiff_add_layer(core src/core
    SOURCES src/core/version.cpp src/core/warp.cpp
    PUBLIC_LINKS glm::glm)
target_compile_definitions(fsdiff_layer_core PRIVATE FSDIFF_VERSION="${PROJECT_VERSION}")

# Pure: triangles in, lobes out; no Embree, no scene.
fsdiff_add_layer(diffraction src/diffraction
    SOURCES src/diffraction/edge_wave.cpp
            src/diffraction/aperture.cpp
            src/diffraction/beam_moments.cpp
            src/diffraction/lobe_simd.cpp
            src/diffraction/canonical_distribution.cpp
            src/diffraction/lobe.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/generated/lobe_tables_data.cpp
    # Highway: public for the tests, which run the SIMD kernel on every
    # target (hwy::SetSupportedTargetsForTest); include/ uses no hwy type.
    PUBLIC_LINKS fsdiff_layer_core fsdiff_hwy)

fsdiff_add_layer(shaders shaders
    SOURCES shaders/lambert.cpp
            shaders/conductor.cpp
            shaders/dielectric.cpp
            shaders/mix.cpp
            shaders/registry.cpp
    PUBLIC_LINKS fsdiff_layer_core)

# Owns Embree: its headers name Embree's handles only as opaque pointers.
fsdiff_add_layer(geometry src/geometry
    SOURCES src/geometry/embree_scene.cpp
            src/geometry/edge_adjacency.cpp
            src/geometry/triangle_distance.cpp
            src/geometry/footprint_query.cpp
            src/geometry/diffracting_edges.cpp
            src/geometry/resting_edges.cpp
    PUBLIC_LINKS fsdiff_layer_core
    PRIVATE_LINKS embree)

fsdiff_add_layer(render src/render
    SOURCES src/render/camera.cpp
            src/render/light.cpp
            src/render/light_sampler.cpp
            src/render/scene.cpp
            src/render/diffraction_vertex.cpp
            src/render/scatter.cpp
            src/render/edge_connection.cpp
            src/render/integrator.cpp
            src/render/irradiance_plane.cpp
            src/render/pixel_connections.cpp
            src/render/sensor.cpp
            src/render/film.cpp
            src/render/tile_scheduler.cpp
            src/render/light_tracer.cpp
            src/render/camera_light_paths.cpp
            src/render/renderer.cpp
    PUBLIC_LINKS fsdiff_layer_diffraction fsdiff_layer_shaders fsdiff_layer_geometry
    PRIVATE_LINKS TBB::tbb Threads::Threads)

fsdiff_add_layer(io src/io
    SOURCES src/io/scene_schema.cpp
            src/io/gltf_loader.cpp
            src/io/image_io.cpp
            src/io/db_preview.cpp
            src/io/render_stats_json.cpp
    PUBLIC_LINKS fsdiff_layer_render
    PRIVATE_LINKS fsdiff_oiio fsdiff_tinygltf nlohmann_json::nlohmann_json)

# What the library computes about a scene without rendering it: the lobe of
# one beam (fsdiff/pattern.h) and the scene report (fsdiff/inspect.h).
fsdiff_add_layer(analysis src/analysis
    SOURCES src/analysis/pattern_footprint.cpp
            src/analysis/pattern.cpp
            src/analysis/pattern_json.cpp
            src/analysis/disk_integral.cpp
            src/analysis/scene_report.cpp
            src/analysis/scene_report_text.cpp
            src/analysis/scene_report_json.cpp
    PUBLIC_LINKS fsdiff_layer_render
    PRIVATE_LINKS TBB::tbb nlohmann_json::nlohmann_json)

set(FSDIFF_LAYERS core diffraction shaders geometry render io analysis)
set(FSDIFF_LAYER_OBJECTS)
foreach(layer IN LISTS FSDIFF_LAYERS)
  list(APPEND FSDIFF_LAYER_OBJECTS $<TARGET_OBJECTS:fsdiff_layer_${layer}>)
endforeach()

# The lobe's sampling tables: generated at build time by a host tool that
# links the same edge-wave code as the library (tools/make_lobe_tables.cpp).
add_executable(fsdiff_make_lobe_tables tools/make_lobe_tables.cpp src/diffraction/edge_wave.cpp)
target_include_directories(fsdiff_make_lobe_tables PRIVATE ${FSDIFF_LAYER_ROOT}/diffraction)
target_link_libraries(fsdiff_make_lobe_tables PRIVATE fsdiff_layer_core)
fsdiff_set_warnings(fsdiff_make_lobe_tables)
add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/lobe_tables_data.cpp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND fsdiff_make_lobe_tables > ${CMAKE_CURRENT_BINARY_DIR}/generated/lobe_tables_data.cpp.tmp
    COMMAND ${CMAKE_COMMAND} -E rename ${CMAKE_CURRENT_BINARY_DIR}/generated/lobe_tables_data.cpp.tmp
            ${CMAKE_CURRENT_BINARY_DIR}/generated/lobe_tables_data.cpp
    DEPENDS fsdiff_make_lobe_tables
    COMMENT "Generating the lobe sampling tables"
    VERBATIM)

# Every layer's objects, packaged as the shared and the static libfsdiff;
# the CLI and the tests link the static one.
add_library(fsdiff_core STATIC ${FSDIFF_LAYER_OBJECTS})
target_link_libraries(fsdiff_core PUBLIC fsdiff_public_headers
    PRIVATE embree TBB::tbb glm::glm fsdiff_oiio fsdiff_tinygltf fsdiff_hwy Threads::Threads)
# What the test binary and the benchmarks see besides the public API: every
# layer's headers (they test the layers themselves).
add_library(fsdiff_internal INTERFACE)
target_link_libraries(fsdiff_internal INTERFACE fsdiff_core fsdiff_layer_io fsdiff_layer_analysis
    embree TBB::tbb glm::glm fsdiff_hwy Threads::Threads)
# The shared library is what other programs link (find_package(fsdiff) ->
# fsdiff::fsdiff). Its public headers use no third-party types, so its
# dependencies stay private.
add_library(fsdiff_shared SHARED ${FSDIFF_LAYER_OBJECTS})
target_link_libraries(fsdiff_shared PRIVATE embree TBB::tbb fsdiff_oiio fsdiff_tinygltf
                                            fsdiff_hwy Threads::Threads)
target_include_directories(fsdiff_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:include>)
target_compile_features(fsdiff_shared PUBLIC cxx_std_17)
set_target_properties(fsdiff_shared PROPERTIES OUTPUT_NAME fsdiff VERSION ${PROJECT_VERSION}
                                               SOVERSION ${PROJECT_VERSION_MAJOR}
                                               EXPORT_NAME fsdiff)
set_target_properties(fsdiff_core PROPERTIES OUTPUT_NAME fsdiff)

include(Package)

# ---------------------------------------------------------------- the CLI
add_executable(fsdiff
    src/cli/main.cpp
    src/cli/render_command.cpp
    src/cli/progress.cpp
    src/cli/parse.cpp
    src/cli/output_paths.cpp
    src/cli/pattern_command.cpp
    src/cli/inspect_command.cpp
)
# The CLI sees include/fsdiff/ and its own folder only.
target_include_directories(fsdiff PRIVATE ${FSDIFF_LAYER_ROOT}/cli)
target_link_libraries(fsdiff PRIVATE fsdiff_core CLI11::CLI11)
fsdiff_set_warnings(fsdiff)
install(TARGETS fsdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---------------------------------------------------------------- tests
if(FSDIFF_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_executable(fsdiff_tests
      tests/main.cpp
      tests/support/chi2.cpp
      tests/support/stats.cpp
      tests/support/plane_quadrature.cpp
      tests/support/scene_builder.cpp
      tests/support/cli_runner.cpp
      tests/support/fraunhofer_reference.cpp
      tests/support/gauss_legendre.cpp
      tests/unit/pixel_positions_test.cpp
      tests/unit/pixel_connections_test.cpp
      tests/unit/rng_test.cpp
      tests/unit/warp_test.cpp
      tests/unit/targeted_exit_test.cpp
      tests/unit/shader_test.cpp
      tests/unit/ray_offset_test.cpp
      tests/unit/edge_adjacency_test.cpp
      tests/unit/footprint_query_test.cpp
      tests/unit/gltf_loader_test.cpp
      tests/unit/diffraction_settings_test.cpp
      tests/unit/cli_test.cpp
      tests/unit/pattern_cli_test.cpp
      tests/unit/inspect_cli_test.cpp
      tests/unit/pattern_api_test.cpp
      tests/unit/inspect_api_test.cpp
      tests/unit/bad_input_test.cpp
      tests/unit/image_io_test.cpp
      tests/unit/determinism_test.cpp
      tests/unit/render_stats_test.cpp
      tests/unit/edge_connection_test.cpp
      tests/unit/resting_edges_test.cpp
      tests/unit/edge_wave_test.cpp
      tests/unit/aperture_test.cpp
      tests/unit/beam_moments_test.cpp
      tests/unit/fraunhofer_reference_test.cpp
      tests/unit/lobe_accuracy_test.cpp
      tests/unit/lobe_simd_test.cpp
      tests/unit/lobe_test.cpp
      tests/unit/lobe_reciprocity_test.cpp
      tests/unit/lobe_hard_cases_test.cpp
      tests/stat/chi2_support_test.cpp
      tests/stat/shader_chi2_test.cpp
      tests/stat/lobe_sampling_test.cpp
      tests/render/furnace_test.cpp
      tests/render/point_light_plane_test.cpp
      tests/render/strategies_test.cpp
      tests/render/diffraction_render_test.cpp
      tests/render/light_tracing_test.cpp
      tests/render/camera_light_paths_test.cpp
      tests/render/slit_test.cpp
      tests/render/edge_connection_render_test.cpp
  )
  target_include_directories(fsdiff_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fsdiff_tests PRIVATE fsdiff_internal Catch2::Catch2)
  target_compile_definitions(fsdiff_tests PRIVATE
      FSDIFF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      FSDIFF_CLI_PATH="$<TARGET_FILE:fsdiff>")
  add_dependencies(fsdiff_tests fsdiff)
  fsdiff_set_warnings(fsdiff_tests)
  # Fast tests carry the label "unit"; statistical ones (tag [stat]) "stat",
  # so `ctest -L unit` gives a quick run and CI runs both.
  # "-w NoTests": a registered test whose name matches no test case fails
  # instead of passing silently. (Test names must not contain ';' or
  # brackets: CMake's list parsing would merge or split them. Catch 2.13
  # accepts only one -w option.)
  catch_discover_tests(fsdiff_tests TEST_SPEC "~[stat]" EXTRA_ARGS -w NoTests PROPERTIES LABELS unit)
  catch_discover_tests(fsdiff_tests TEST_SPEC "[stat]" EXTRA_ARGS -w NoTests PROPERTIES LABELS stat)

  # The layers are enforced by the build (cmake/CheckLayers.cmake): two probe
  # sources, built only by that test.
  add_library(fsdiff_probe_forbidden OBJECT EXCLUDE_FROM_ALL tests/layers/diffraction_includes_render.cpp)
  target_link_libraries(fsdiff_probe_forbidden PRIVATE fsdiff_layer_diffraction)
  add_library(fsdiff_probe_allowed OBJECT EXCLUDE_FROM_ALL tests/layers/render_includes_diffraction.cpp)
  target_link_libraries(fsdiff_probe_allowed PRIVATE fsdiff_layer_render)
  add_library(fsdiff_probe_cli OBJECT EXCLUDE_FROM_ALL tests/layers/cli_includes_render.cpp)
  target_include_directories(fsdiff_probe_cli PRIVATE ${FSDIFF_LAYER_ROOT}/cli)
  target_link_libraries(fsdiff_probe_cli PRIVATE fsdiff_core)
  add_test(NAME layers.a_layer_cannot_include_a_layer_above
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/CheckLayers.cmake)
  # Every function in src/ and shaders/ within 120 lines (docs/ARCHITECTURE.md).
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME lint.functions_within_120_lines
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/tools/lint/function_lengths.py
                   --limit 120 ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
  # No test name CTest's runs of it cannot match (tools/lint/test_names.py).
  add_test(NAME lint.test_names_without_brackets
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/tools/lint/test_names.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(layers.a_layer_cannot_include_a_layer_above lint.functions_within_120_lines
                       lint.test_names_without_brackets PROPERTIES LABELS unit)

  # A program outside this tree finds the installed library with
  # find_package(fsdiff) and renders with it (examples/minimal). Not in the
  # sanitizer build, whose library needs the sanitizer runtime linked in.
  if(NOT FSDIFF_SANITIZE)
  add_test(NAME package.find_package_and_link
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/TestPackage.cmake)
  set_tests_properties(package.find_package_and_link PROPERTIES LABELS unit)
  endif()
endif()

# ---------------------------------------------------------------- benchmarks
if(FSDIFF_BUILD_BENCHMARKS)
  add_executable(fsdiff_bench tools/bench/render_bench.cpp)
  target_include_directories(fsdiff_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fsdiff_bench PRIVATE fsdiff_internal)
  fsdiff_set_warnings(fsdiff_bench)
  # Edge-wave evaluation (double reference, float scalar, SIMD) and aperture construction.
  add_executable(fsdiff_lobe_bench tools/bench/lobe_bench.cpp)
  target_include_directories(fsdiff_lobe_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fsdiff_lobe_bench PRIVATE fsdiff_internal)
  fsdiff_set_warnings(fsdiff_lobe_bench)
endif()
