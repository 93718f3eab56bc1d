# The library, layer by layer from the bottom (cmake/layers.cmake), and the
# command line on top. A layer may include only the layers below it that it
# names (and theirs).

limbmatch_layer(core
  SOURCES core/format.cpp core/threads.cpp core/input_error.cpp core/checks.cpp
  PRIVATE TBB::tbb)

limbmatch_layer(model
  SOURCES model/limb.cpp model/coefficients.cpp model/anthropometry.cpp model/validate.cpp
  LAYERS core)

limbmatch_layer(dynamics
  SOURCES dynamics/dynamics.cpp dynamics/body_dynamics.cpp dynamics/modes.cpp
          dynamics/link_trig.cpp
  LAYERS model
  PUBLIC Eigen3::Eigen
  PRIVATE sleef)

limbmatch_layer(sim
  SOURCES sim/scenario.cpp sim/simulate.cpp sim/impact.cpp sim/stop_rules.cpp sim/validate.cpp
  LAYERS dynamics
  PRIVATE $<BUILD_INTERFACE:Boost::headers>)

limbmatch_layer(search
  SOURCES search/design_space.cpp search/validate.cpp search/enumerate.cpp search/count.cpp search/search.cpp
          search/enumerate_grid.cpp search/enumerate_eliminate.cpp search/enumerate_positions.cpp
          search/link_algebra.cpp
          search/design_problem.cpp search/refine.cpp search/refine_nlopt.cpp
          search/ipopt_module.cpp search/multistart.cpp search/feasibility.cpp
          search/nearest.cpp
  LAYERS model sim
  PRIVATE TBB::tbb NLopt::nlopt ${CMAKE_DL_LIBS})
include(${PROJECT_SOURCE_DIR}/cmake/ipopt_module.cmake)

limbmatch_layer(verify
  SOURCES verify/verify.cpp verify/validate.cpp
  LAYERS sim
  PRIVATE TBB::tbb)

limbmatch_layer(io
  SOURCES io/json_input.cpp io/limb_json.cpp io/scenario_json.cpp io/search_json.cpp io/job.cpp
          io/output_files.cpp io/json_writer.cpp io/simulation_json.cpp io/design_json.cpp
          io/coefficients_json.cpp
  LAYERS search verify
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE ZLIB::ZLIB)

# The Vega and Vega-Lite scripts that report.html inlines, from
# report/node_modules (versions pinned by report/package-lock.json; `npm ci`
# in report/, which scripts/setup.sh runs), compiled into the library so
# that the program writes self-contained reports wherever it is installed.
set(LIMBMATCH_REPORT_MODULES ${PROJECT_SOURCE_DIR}/report/node_modules CACHE PATH
    "node_modules holding vega and vega-lite (npm ci in report/)")
set(report_scripts "")
foreach(entry vega=vega/build/vega.min.js vega_lite=vega-lite/build/vega-lite.min.js)
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 name)
  list(GET pair 1 file)
  if(NOT EXISTS ${LIMBMATCH_REPORT_MODULES}/${file})
    message(FATAL_ERROR "limbmatch: ${LIMBMATCH_REPORT_MODULES}/${file} is missing: run "
                        "`npm ci --prefix ${PROJECT_SOURCE_DIR}/report` (scripts/setup.sh does)")
  endif()
  list(APPEND report_script_files ${LIMBMATCH_REPORT_MODULES}/${file})
  string(APPEND report_scripts "${name}=${LIMBMATCH_REPORT_MODULES}/${file}|")
endforeach()
set(report_scripts_source ${CMAKE_CURRENT_BINARY_DIR}/generated/report_scripts.cpp)
add_custom_command(
  OUTPUT ${report_scripts_source}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${report_scripts_source} -DSCRIPTS=${report_scripts}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_scripts.cmake
  DEPENDS ${report_script_files} ${PROJECT_SOURCE_DIR}/cmake/embed_scripts.cmake
  COMMENT "Embedding the report's Vega-Lite scripts" VERBATIM)

# The scripts are one long string each: nothing to share with a batch, and
# compiled on their own they build beside it.
set_source_files_properties(${report_scripts_source} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
limbmatch_layer(app
  SOURCES app/run.cpp app/results.cpp app/validation.cpp app/report.cpp app/report_nearest.cpp ${report_scripts_source}
  LAYERS io
  PRIVATE TBB::tbb)

# The solver service (limbmatch serve): HTTP by cpp-httplib (Debian builds it
# as a shared library; its flags come from pkg-config), job records in
# SQLite. Not part of limbmatch::limbmatch, whose users need neither: it is
# limbmatch::service, a target of its own (installed too, as the package's
# component `service`, which finds the two for its users).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(SQLite3 REQUIRED)
limbmatch_layer(service
  SOURCES service/job_store.cpp service/service.cpp
  LAYERS app
  PRIVATE TBB::tbb PkgConfig::HTTPLIB SQLite::SQLite3)

# The one library target users link (limbmatch::limbmatch, also when
# installed): every layer, and the public headers.
add_library(limbmatch_library INTERFACE)
add_library(limbmatch::limbmatch ALIAS limbmatch_library)
set_target_properties(limbmatch_library PROPERTIES EXPORT_NAME limbmatch)
target_link_libraries(limbmatch_library INTERFACE limbmatch_app)
target_include_directories(limbmatch_library INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${LIMBMATCH_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# The service as a library (limbmatch::service, also when installed):
# service/service.hpp over the whole of limbmatch::limbmatch.
add_library(limbmatch_service_library INTERFACE)
add_library(limbmatch::service ALIAS limbmatch_service_library)
set_target_properties(limbmatch_service_library PROPERTIES EXPORT_NAME service)
target_link_libraries(limbmatch_service_library INTERFACE limbmatch_library limbmatch_service)

# The program. The service is a program of its own, limbmatch-serve, beside
# it (`limbmatch serve` runs it): every other command then loads none of the
# service's libraries (cpp-httplib, SQLite, OpenSSL, brotli), which were most
# of the program's start-up.
add_executable(limbmatch
  cli/main.cpp cli/coeffs.cpp cli/simulate.cpp cli/search.cpp cli/run.cpp cli/interrupt.cpp
  cli/serve_exec.cpp cli/report.cpp)
target_compile_options(limbmatch PRIVATE ${LIMBMATCH_WARNINGS})
target_link_libraries(limbmatch PRIVATE limbmatch::limbmatch CLI11::CLI11)
add_executable(limbmatch-serve cli/serve_main.cpp cli/serve.cpp)
target_compile_options(limbmatch-serve PRIVATE ${LIMBMATCH_WARNINGS})
target_link_libraries(limbmatch-serve PRIVATE limbmatch::service CLI11::CLI11)
# `limbmatch serve` works wherever limbmatch is built.
add_dependencies(limbmatch limbmatch-serve)
# build/limbmatch and build/limbmatch-serve, as the scripts and the documents call them.
set_target_properties(limbmatch limbmatch-serve PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
