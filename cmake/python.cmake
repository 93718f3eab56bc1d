# The Python module (python/, README "Python"), when pybind11 and Python's
# headers are found: LIMBMATCH_HAVE_PYTHON says whether it is built.
# Debian's interpreter is the default (numpy, pandas and pytest come from
# apt for it), not whichever python3 is first on PATH; -DPython_EXECUTABLE=
# chooses another.
set(LIMBMATCH_HAVE_PYTHON OFF)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(LIMBMATCH_HAVE_PYTHON ON)
  add_subdirectory(python)
else()
  message(STATUS "limbmatch: no pybind11 or Python headers (Debian: pybind11-dev python3-dev);"
                 " building without the Python module")
endif()
message(STATUS "limbmatch: Python module ${LIMBMATCH_HAVE_PYTHON}")
