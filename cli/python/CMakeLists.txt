# The Python module `demcal` (pybind11 from Debian, the system Python /usr/bin/python3): the CLI's
# commands with keyword arguments (cli/app.hpp), dicts and numpy arrays back.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the demcal module (the system one)")
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)
# NO_EXTRAS: no LTO (slow links on a 2-core machine; the physics lives in the static libraries anyway).
pybind11_add_module(demcal_python MODULE NO_EXTRAS module.cpp convert.cpp batch.cpp)
set_target_properties(demcal_python PROPERTIES OUTPUT_NAME demcal LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(demcal_python PRIVATE demcal_cli_commands demcal_warnings)
