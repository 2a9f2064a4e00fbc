# Tests mirror the source folders. Labels: unit, integration, smoke, regression, reports; fuzz
# (the fuzz targets' corpus replayed, tests/fuzz/); python (the interceptsim package and policy/rl's
# isim_rl, pytest: tests/python, tests/rl).
include(GoogleTest)
foreach(dir base sim control render policy policy_builtin policy_plugins scenarios flight campaign cli
            regression reports fuzz python rl)
  add_subdirectory(${dir})
endforeach()
