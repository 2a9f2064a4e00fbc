# Tests mirror the source folders, plus install/ (cmake --install and outside projects on it).
# Labels: unit, integration, smoke, regression, reports; fuzz (the fuzz targets' corpus replayed,
# tests/fuzz/); python (the interceptsim package and learning/rl's isim_rl, pytest: tests/python,
# tests/rl); detect (learning/detect's isim_detect, pytest: tests/detect). Every Python test runs
# the build venv's python (cmake/Venv.cmake), which has the packages installed.
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/Pytest.cmake)
foreach(dir base sim control render policy policy_builtin policy_plugins scenarios flight campaign perception cli
            regression reports fuzz python rl detect install)
  add_subdirectory(${dir})
endforeach()
