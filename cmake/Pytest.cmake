# pytest suites run by the build venv's python (cmake/Venv.cmake: Debian's /usr/bin/python3 with
# the project's packages installed): tests/python, tests/rl, tests/detect, tests/reports.

# Stops the configuration when /usr/bin/python3 cannot import the given modules, naming the
# Debian packages that provide them and the option that leaves the suite out.
function(isim_require_python_modules suite modules packages option)
  string(REPLACE ";" ", " listed "${modules}")
  string(REPLACE ";" " " pkgs "${packages}")
  execute_process(COMMAND /usr/bin/python3 -c "import ${listed}"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${suite}: /usr/bin/python3 cannot import ${listed} (${err}); "
                        "apt-get install ${pkgs}, or configure with -D${option}=OFF")
  endif()
endfunction()

# One ctest PREFIX.NAME per test_NAME.py of the calling folder, with the given labels and
# environment (lists, ';'-separated as set_tests_properties takes them); @NAME@ in the
# environment becomes the test's NAME.
function(isim_add_pytests prefix)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "NAMES;LABELS;ENVIRONMENT")
  foreach(name ${arg_NAMES})
    add_test(NAME ${prefix}.${name}
             COMMAND ${ISIM_VENV_RUN} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
    string(REPLACE "@NAME@" "${name}" env "${arg_ENVIRONMENT}")
    set_tests_properties(${prefix}.${name} PROPERTIES LABELS "${arg_LABELS}" ENVIRONMENT "${env}")
  endforeach()
endfunction()
