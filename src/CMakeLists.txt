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
  LAYERS model
  PUBLIC Eigen3::Eigen)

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
  LAYERS model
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
  PUBLIC nlohmann_json::nlohmann_json)

limbmatch_layer(app
  SOURCES app/run.cpp app/results.cpp app/validation.cpp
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

add_executable(limbmatch
  cli/main.cpp cli/coeffs.cpp cli/simulate.cpp cli/search.cpp cli/run.cpp cli/interrupt.cpp
  cli/serve.cpp)
target_compile_options(limbmatch PRIVATE ${LIMBMATCH_WARNINGS})
target_link_libraries(limbmatch PRIVATE limbmatch::service CLI11::CLI11)
# build/limbmatch, as the scripts and the documents call it.
set_target_properties(limbmatch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
