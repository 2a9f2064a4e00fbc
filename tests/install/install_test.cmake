cmake_minimum_required(VERSION 3.20)
# InterceptSim as a dependency (docs/library.md): install the build
# tree into a fresh prefix, then, from outside the source and build trees,
#   1. build policy/examples/example_plugin.c (the installed copy) as an outside project that
#      finds the package with COMPONENTS plugin_abi and links InterceptSim::plugin_abi;
#   2. fly a scenario written here with that plug-in through the installed interceptsim;
#   3. fly an installed shipped scenario with the installed interceptsim (its vehicle file and
#      network file resolve inside the install), and run `batch` + `report` on it (the installed
#      isim_reports package);
#   4. build and run an outside C++ program that links the exported C++ libraries
#      (tests/install/outside_cxx) and flies an installed shipped scenario;
#   5. import the installed Python packages (isim_detect, isim_reports, and with
#      WITH_INTERCEPTSIM interceptsim and isim_rl) from PYTHON_DIR, and fly with interceptsim.
# Every step must succeed; the first failure ends the test with its output.
# Run as: cmake -DBUILD_DIR=<build> -DSOURCE_DIR=<source> -DWORK=<scratch dir>
#   -DGENERATOR=<generator> -DC_COMPILER=<cc> -DCXX_COMPILER=<c++> [-DC_LAUNCHER=..]
#   [-DCXX_LAUNCHER=..] [-DPYTHON_DIR=<ISIM_INSTALL_PYTHONDIR> [-DWITH_INTERCEPTSIM=ON]]
#   -P install_test.cmake
foreach(v BUILD_DIR SOURCE_DIR WORK GENERATOR C_COMPILER CXX_COMPILER)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: ${v} not set")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(prefix ${WORK}/prefix)
set(data ${prefix}/share/interceptsim)
set(cli ${prefix}/bin/interceptsim)
string(TIMESTAMP t0 "%s")

# step(NAME cmd...): runs cmd in WORK; a non-zero exit or a failure to start fails the test,
# printing the command's output. The output is kept in step_out for checks.
function(step name)
  string(TIMESTAMP t "%s")
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  math(EXPR dt "${t1} - ${t}")
  if(NOT rc STREQUAL "0")
    list(JOIN ARGN " " cmd)
    message(FATAL_ERROR "step '${name}' failed (exit ${rc}): ${cmd}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  message(STATUS "ok (${dt} s): ${name}")
  set(step_out "${out}" PARENT_SCOPE)
endfunction()

# expect_miss(FILE): FILE (a result.json) has a finite miss distance (nlohmann writes NaN as null).
function(expect_miss file)
  file(READ ${file} j)
  string(JSON type ERROR_VARIABLE e TYPE "${j}" miss_distance_m)
  if(NOT type STREQUAL "NUMBER")
    message(FATAL_ERROR "${file}: miss_distance_m is not a finite number (${type} ${e}):\n${j}")
  endif()
  string(JSON miss GET "${j}" miss_distance_m)
  string(JSON term GET "${j}" termination)
  message(STATUS "  ${file}: termination ${term}, miss_distance_m ${miss}")
  set(termination "${term}" PARENT_SCOPE)
endfunction()

# (what the outside projects are configured with: this build's compilers, Release)
set(configure_args -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(C_LAUNCHER)
  list(APPEND configure_args -DCMAKE_C_COMPILER_LAUNCHER=${C_LAUNCHER})
endif()
if(CXX_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
# found_in_prefix(BUILD): the outside build found the package in the fresh prefix, not elsewhere.
function(found_in_prefix build)
  file(STRINGS ${build}/CMakeCache.txt dir REGEX "^InterceptSim_DIR:")
  string(FIND "${dir}" "=${prefix}/" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${build} found InterceptSim elsewhere than ${prefix}: ${dir}")
  endif()
endfunction()

# 0. Install; the package files name neither the source nor the build tree.
step("install into ${prefix}" ${CMAKE_COMMAND} -E env --unset=DESTDIR
     ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/interceptsim include/isim/policy/plugin_abi.h include/isim/scenarios/scenario.hpp
          lib/cmake/InterceptSim/InterceptSimConfig.cmake
          lib/cmake/InterceptSim/InterceptSimConfigVersion.cmake
          share/interceptsim/scenarios/paper_balloon_15ms.yaml
          share/interceptsim/scenarios/vehicles/paper_quad.yaml
          share/interceptsim/policy/networks/paper_ibvs.json
          share/interceptsim/policy/examples/example_plugin.c
          share/interceptsim/reports/isim_reports/campaign_report.py)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
file(GLOB package_files ${prefix}/lib/cmake/InterceptSim/*.cmake)
foreach(f ${package_files})
  file(READ ${f} text)
  foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} names ${tree}: the installed package depends on the tree it was built in")
    endif()
  endforeach()
endforeach()

# 1. The example plug-in as an outside project, from the installed source file.
set(pbuild ${WORK}/outside_plugin-build)
step("configure outside_plugin" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/outside_plugin -B ${pbuild}
     ${configure_args} -DPLUGIN_SOURCE=${data}/policy/examples/example_plugin.c)
found_in_prefix(${pbuild})
step("build outside_plugin" ${CMAKE_COMMAND} --build ${pbuild})
set(plugin ${pbuild}/liboutside_plugin.so)
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "the outside plug-in build made no ${plugin}")
endif()

# 2. The paper's flight with that plug-in, by the installed interceptsim. The vehicle file is
# not beside this scenario: it resolves to the installed scenarios/vehicles/.
file(WRITE ${WORK}/outside_plugin.yaml "name: outside_plugin
description: the paper flight, policy from a plug-in built outside against the install
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {rate_hz: 10, latency_s: 0.0}
sensor: {source: oracle, conversion: exact, oracle: {pixel_noise_px: 1.0, dropout_probability: 0.02}}
policy:
  type: plugin
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  distance: {source: fixed, fixed_m: 10}
  params: {path: \"${plugin}\", config: \"k=0.002\"}
")
step("fly the outside plug-in" ${cli} fly ${WORK}/outside_plugin.yaml --out ${WORK}/fly_plugin)
expect_miss(${WORK}/fly_plugin/result.json)
if(NOT termination STREQUAL "hit")
  message(FATAL_ERROR "the outside plug-in's flight ended with '${termination}', not 'hit'")
endif()

# 3. A shipped scenario from the install (network file policy/networks/paper_ibvs.json and the
# vehicle file resolve inside it), a small campaign of it and its report.
step("fly the installed paper scenario" ${cli} fly ${data}/scenarios/paper_balloon_15ms.yaml --out ${WORK}/fly_shipped)
expect_miss(${WORK}/fly_shipped/result.json)
step("batch on the installed paper scenario" ${cli} batch ${data}/scenarios/paper_balloon_15ms.yaml --runs 4
     --out ${WORK}/campaign --no-progress)
step("report from the install" ${cli} report ${WORK}/campaign)
if(NOT EXISTS ${WORK}/campaign/report.html)
  message(FATAL_ERROR "interceptsim report wrote no ${WORK}/campaign/report.html")
endif()

# 4. An outside C++ program on the exported C++ targets; the library looks in the installed
# data folder (ISIM_DATA_DIR: it is not the configured prefix, nor beside the program).
set(cbuild ${WORK}/outside_cxx-build)
step("configure outside_cxx" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/outside_cxx -B ${cbuild} ${configure_args})
found_in_prefix(${cbuild})
step("build outside_cxx" ${CMAKE_COMMAND} --build ${cbuild})
step("run outside_cxx" ${CMAKE_COMMAND} -E env ISIM_DATA_DIR=${data} ${cbuild}/outside_cxx)
message(STATUS "  outside_cxx: ${step_out}")
string(FIND "${step_out}" "name paper_balloon_15ms\n" at_name)
string(FIND "${step_out}" "data_dir ${data}\n" at_data)
if(at_name EQUAL -1 OR at_data EQUAL -1)
  message(FATAL_ERROR "outside_cxx printed something else:\n${step_out}")
endif()

# 5. The Python packages from the install: each imports from PYTHON_DIR (isim_rl needs
# interceptsim). (The code has newlines, not semicolons: step() passes its arguments on as a
# CMake list.)
if(PYTHON_DIR)
  set(modules isim_detect isim_reports)
  if(WITH_INTERCEPTSIM)
    list(APPEND modules interceptsim isim_rl)
  endif()
  list(JOIN modules ", " imports)
  step("import ${imports} from the install" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR}
       ISIM_DATA_DIR=${data} /usr/bin/python3 -c "import ${imports}
for m in (${imports}): print(m.__file__)")
  foreach(m ${modules})
    string(FIND "${step_out}" "${prefix}/${PYTHON_DIR}/${m}/__init__.py\n" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${m} was not imported from ${prefix}/${PYTHON_DIR}:\n${step_out}")
    endif()
  endforeach()
  if(NOT EXISTS ${prefix}/${PYTHON_DIR}/isim_reports/templates/campaign_report.html.j2)
    message(FATAL_ERROR "not installed: ${prefix}/${PYTHON_DIR}/isim_reports/templates/campaign_report.html.j2")
  endif()
endif()
# interceptsim flies the installed scenario with the installed data, as the installed CLI did
# in step 3.
if(PYTHON_DIR AND WITH_INTERCEPTSIM)
  step("python from the install" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ISIM_DATA_DIR=${data}
       /usr/bin/python3 -c "import interceptsim, json
r, _ = interceptsim.fly('${data}/scenarios/paper_balloon_15ms.yaml')
cli = json.load(open('${WORK}/fly_shipped/result.json'))
print(interceptsim.__file__)
print('same miss' if r['miss_distance_m'] == cli['miss_distance_m'] else 'miss %r != %r' % (r['miss_distance_m'], cli['miss_distance_m']))")
  string(FIND "${step_out}" "${prefix}/${PYTHON_DIR}/interceptsim/__init__.py" at_py)
  string(FIND "${step_out}" "same miss" at_same)
  if(at_py EQUAL -1 OR at_same EQUAL -1)
    message(FATAL_ERROR "the installed Python package (imported from the install, flying as the installed CLI):\n${step_out}")
  endif()
endif()

string(TIMESTAMP t1 "%s")
math(EXPR dt "${t1} - ${t0}")
message(STATUS "install test ok in ${dt} s")
