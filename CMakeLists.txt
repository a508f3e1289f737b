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
set(FSDIFF_CORE_SOURCES
    src/core/version.cpp
    src/core/warp.cpp
    src/geometry/embree_scene.cpp
    src/geometry/edge_adjacency.cpp
    src/geometry/triangle_distance.cpp
    src/geometry/footprint_query.cpp
    src/render/camera.cpp
    src/render/light.cpp
    src/render/light_sampler.cpp
    src/render/scene.cpp
    src/render/diffraction_vertex.cpp
    src/render/integrator.cpp
    src/render/irradiance_plane.cpp
    src/render/light_tracer.cpp
    src/render/renderer.cpp
    src/io/scene_schema.cpp
    src/io/gltf_loader.cpp
    src/io/image_io.cpp
    src/io/db_preview.cpp
    src/io/render_stats_json.cpp
    shaders/lambert.cpp
    shaders/conductor.cpp
    shaders/dielectric.cpp
    shaders/mix.cpp
    shaders/registry.cpp
    src/diffraction/edge_wave.cpp
    src/diffraction/aperture.cpp
    src/diffraction/beam_moments.cpp
    src/diffraction/lobe_simd.cpp
    src/diffraction/canonical_distribution.cpp
    src/diffraction/lobe.cpp
    src/analysis/pattern_footprint.cpp
    src/analysis/pattern.cpp
    src/analysis/pattern_json.cpp
    src/analysis/disk_integral.cpp
    src/analysis/scene_report.cpp
    src/analysis/scene_report_text.cpp
    src/analysis/scene_report_json.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/generated/lobe_tables_data.cpp
)

# The lobe's sampling tables: generated at build time by a host tool that
# links the same edge-wave code as the library (tools/make_lobe_tables.cpp).
add_executable(fsdiff_make_lobe_tables tools/make_lobe_tables.cpp src/diffraction/edge_wave.cpp)
target_include_directories(fsdiff_make_lobe_tables PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fsdiff_make_lobe_tables PRIVATE glm::glm)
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

# One object library compiled once, packaged as the shared and the static
# libfsdiff; the CLI and the tests link the static one.
add_library(fsdiff_objects OBJECT ${FSDIFF_CORE_SOURCES})
set_target_properties(fsdiff_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(fsdiff_objects
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
           $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(fsdiff_objects PUBLIC embree TBB::tbb glm::glm fsdiff_oiio
                                            fsdiff_tinygltf Threads::Threads)
# Highway: public for the tests, which run the SIMD kernel on every target
# (hwy::SetSupportedTargetsForTest); the include/ headers use no hwy type.
target_link_libraries(fsdiff_objects PUBLIC fsdiff_hwy)
target_compile_definitions(fsdiff_objects PRIVATE FSDIFF_VERSION="${PROJECT_VERSION}")
fsdiff_set_warnings(fsdiff_objects)

add_library(fsdiff_core STATIC $<TARGET_OBJECTS:fsdiff_objects>)
target_link_libraries(fsdiff_core PUBLIC fsdiff_objects)
# The shared library is what other programs link (find_package(fsdiff) ->
# fsdiff::fsdiff). Its public headers use no third-party types, so its
# dependencies stay private.
add_library(fsdiff_shared SHARED $<TARGET_OBJECTS:fsdiff_objects>)
target_link_libraries(fsdiff_shared PRIVATE embree TBB::tbb fsdiff_oiio fsdiff_tinygltf Threads::Threads)
target_link_libraries(fsdiff_shared PRIVATE fsdiff_hwy)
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
      tests/unit/rng_test.cpp
      tests/unit/warp_test.cpp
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
      tests/render/slit_test.cpp
  )
  target_link_libraries(fsdiff_tests PRIVATE fsdiff_core Catch2::Catch2)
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
  target_link_libraries(fsdiff_bench PRIVATE fsdiff_core)
  fsdiff_set_warnings(fsdiff_bench)
  # Edge-wave evaluation (double reference, float scalar, SIMD) and aperture construction.
  add_executable(fsdiff_lobe_bench tools/bench/lobe_bench.cpp)
  target_link_libraries(fsdiff_lobe_bench PRIVATE fsdiff_core)
  fsdiff_set_warnings(fsdiff_lobe_bench)
endif()
