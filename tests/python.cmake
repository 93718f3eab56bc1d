# The Python module's tests (tests/python/, pytest), with the interpreter the
# module was built for and the module from the build tree; each file is one
# test, so ctest -j runs them side by side. Not in the sanitizer tree
# (scripts/sanitize.sh turns LIMBMATCH_PYTHON off: an extension under ASan
# would need the runtime preloaded into the interpreter).
set(python_test_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "LIMBMATCH_CLI=$<TARGET_FILE:limbmatch>"
  "LIMBMATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "MPLBACKEND=Agg")
foreach(file test_cli_parity test_input_errors test_batch_and_threads)
  add_test(NAME Python.${file}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/${file}.py)
  set_tests_properties(Python.${file} PROPERTIES ENVIRONMENT "${python_test_env}" TIMEOUT 300)
endforeach()

# The example of docs/ runs as it stands, writing its plot to the build tree.
add_test(NAME Python.example
         COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/python_example.py
                 --out ${CMAKE_CURRENT_BINARY_DIR}/python_example)
set_tests_properties(Python.example PROPERTIES ENVIRONMENT "${python_test_env}" TIMEOUT 300)

# `cmake --install --component python` into a prefix, then imported from there.
add_test(NAME Python.install
         COMMAND ${CMAKE_COMMAND}
           -DBUILD_DIR=${PROJECT_BINARY_DIR}
           -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/python_install
           -DPYTHON=${Python_EXECUTABLE}
           -DPACKAGE_DIR=${LIMBMATCH_PYTHON_INSTALL_DIR}
           -DPROBLEM=${PROJECT_SOURCE_DIR}/problems/sys_h.json
           -P ${CMAKE_CURRENT_SOURCE_DIR}/python/install_test.cmake)
set_tests_properties(Python.install PROPERTIES TIMEOUT 120)
