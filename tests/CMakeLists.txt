# Tests mirror the source folders. Labels: unit, integration, smoke, regression, reports; fuzz
# (the fuzz targets' corpus replayed, tests/fuzz/); python (the interceptsim package, pytest).
include(GoogleTest)
foreach(dir base sim control render policy policy_builtin policy_plugins scenarios flight campaign cli
            regression reports fuzz python)
  add_subdirectory(${dir})
endforeach()
