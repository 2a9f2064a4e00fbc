# Tests mirror the source folders. Labels: unit, integration, smoke, regression, reports.
include(GoogleTest)
foreach(dir base sim control render policy policy_builtin policy_plugins scenarios flight campaign cli
            regression reports)
  add_subdirectory(${dir})
endforeach()
