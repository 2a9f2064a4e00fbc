# Tests of the paper's method (policy/include/isim/policy/method, policy/src/method).
#   test_policy_nn        - isim_nn: MLP JSON form, Eigen evaluator, policy files
#   test_policy_method    - solver, dataset, verification, particle, case study, shipped network
#   test_policy_training  - LibTorch training, Eigen vs LibTorch, the training pipeline
# Only the last one loads LibTorch (the isim_torch module, ~0.5 s per process, and ctest runs one
# process per test).
# Labels: unit (fast), regression (regenerates the shipped network), smoke (CLI + plotting).
add_executable(test_policy_nn nn_test.cpp)
target_link_libraries(test_policy_nn PRIVATE isim_nn GTest::gtest_main)
target_compile_definitions(test_policy_nn PRIVATE ISIM_POLICY_DIR="${PROJECT_SOURCE_DIR}/policy")
gtest_discover_tests(test_policy_nn TEST_PREFIX "policy." PROPERTIES LABELS unit)

file(GLOB ISIM_POLICY_METHOD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/method_*_test.cpp)
add_executable(test_policy_method ${ISIM_POLICY_METHOD_TESTS})
target_link_libraries(test_policy_method PRIVATE isim_method GTest::gtest_main Threads::Threads)
target_compile_definitions(test_policy_method PRIVATE
  ISIM_POLICY_DIR="${PROJECT_SOURCE_DIR}/policy")
gtest_discover_tests(test_policy_method TEST_PREFIX "policy." PROPERTIES LABELS unit)

file(GLOB ISIM_POLICY_TRAINING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/train_*_test.cpp)
add_executable(test_policy_training ${ISIM_POLICY_TRAINING_TESTS})
target_link_libraries(test_policy_training PRIVATE isim_method GTest::gtest_main)
target_compile_definitions(test_policy_training PRIVATE
  ISIM_POLICY_DIR="${PROJECT_SOURCE_DIR}/policy")
gtest_discover_tests(test_policy_training TEST_PREFIX "policy." PROPERTIES LABELS unit)

# CLI: exit codes and messages for bad configs and policies, then train -> verify -> particle ->
# certify with plots.
if(TARGET interceptsim)
  set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
  set(_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  foreach(case unknown_key:problem.roi.speed empty_roi:problem.roi.c_z_m eta:problem.eta
               w_gain:problem.w_gain grid_size:dataset.grid)
    string(REPLACE ":" ";" parts ${case})
    list(GET parts 0 name)
    list(GET parts 1 key)
    add_test(NAME policy.cli.TrainRejects_${name}
             COMMAND sh ${_expect} 2 "${key}" $<TARGET_FILE:interceptsim> train
                     ${_data}/bad_${name}.yaml --out ${_out}/never_written_${name}.json)
    set_tests_properties(policy.cli.TrainRejects_${name} PROPERTIES LABELS smoke)
  endforeach()
  # The shipped network is what the documented command makes from the shipped config, byte for
  # byte (a full-size training run: a few seconds, label regression).
  add_test(NAME policy.cli.ShippedNetworkRegeneratesIdentically
           COMMAND sh -c "\"$0\" train \"$1\" --out \"$2\" --quiet && cmp \"$2\" \"$3\""
                   $<TARGET_FILE:interceptsim> ${PROJECT_SOURCE_DIR}/policy/configs/paper_ibvs_train.yaml
                   ${_out}/regenerated_paper_ibvs.json ${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json)
  set_tests_properties(policy.cli.ShippedNetworkRegeneratesIdentically PROPERTIES LABELS regression)
  add_test(NAME policy.cli.VerifyRejectsMissingPolicy
           COMMAND sh ${_expect} 2 "cannot open policy file" $<TARGET_FILE:interceptsim> verify
                   ${_out}/does_not_exist.json --out ${_out}/v_missing)
  add_test(NAME policy.cli.TrainSmoke
           COMMAND sh ${_expect} 0 "wrote" $<TARGET_FILE:interceptsim> train ${_data}/small_train.yaml
                   --out ${_out}/small.json --datasets ${_out}/datasets)
  set_tests_properties(policy.cli.TrainSmoke PROPERTIES FIXTURES_SETUP policy_small)
  add_test(NAME policy.cli.VerifySmokeWithPlots
           COMMAND sh ${_expect} 0 "violation fraction" $<TARGET_FILE:interceptsim> verify
                   ${_out}/small.json --out ${_out}/verify --config ${_data}/small_train.yaml)
  set_tests_properties(policy.cli.VerifySmokeWithPlots PROPERTIES FIXTURES_REQUIRED policy_small
                       FIXTURES_SETUP policy_verify)
  add_test(NAME policy.cli.ParticleSmokeWithPlots
           COMMAND sh ${_expect} 0 "max final" $<TARGET_FILE:interceptsim> particle
                   ${_out}/small.json --out ${_out}/particle --config ${_data}/small_train.yaml)
  set_tests_properties(policy.cli.ParticleSmokeWithPlots PROPERTIES FIXTURES_REQUIRED policy_small
                       FIXTURES_SETUP policy_particle)
  # The output folders hold what the commands promise (checked by a script reading the files).
  add_test(NAME policy.cli.OutputsComplete
           COMMAND ${ISIM_VENV_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py ${_out})
  set_tests_properties(policy.cli.OutputsComplete PROPERTIES
                       FIXTURES_REQUIRED "policy_verify;policy_particle;policy_certify")
  # certify: bad input exits 2 naming the file and the key or option, and a small run with plots.
  set(_bad ${_out}/bad_policies)
  add_test(NAME policy.cli.CertifyBadPolicies
           COMMAND ${ISIM_VENV_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/make_bad_policies.py
                   ${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json ${_bad})
  set_tests_properties(policy.cli.CertifyBadPolicies PROPERTIES FIXTURES_SETUP policy_bad_policies)
  set(_shipped ${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json)
  foreach(case
      "NonFiniteWeight|nonfinite_weight.json: key 'networks\\.x\\.layers\\[1\\]\\.weight\\[3\\]\\[2\\]'.*null|${_bad}/nonfinite_weight.json"
      "NaNWeight|nan_weight.json: key 'networks\\.y\\.layers\\[0\\]\\.bias\\[5\\]'.*NaN or infinity|${_bad}/nan_weight.json"
      "ProblemWithoutBounding|other_problem.json: key 'problem\\.name'.*bounding|${_bad}/other_problem.json"
      "Scenario|paper_balloon_15ms.yaml: this is a scenario file|${PROJECT_SOURCE_DIR}/scenarios/paper_balloon_15ms.yaml")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 pattern)
    list(GET parts 2 file)
    add_test(NAME policy.cli.CertifyRejects${name}
             COMMAND sh ${_expect} 2 "${pattern}" $<TARGET_FILE:interceptsim> certify ${file}
                     --out ${_out}/certify_never_${name} --no-plots)
    set_tests_properties(policy.cli.CertifyRejects${name} PROPERTIES FIXTURES_REQUIRED policy_bad_policies
                         LABELS smoke)
  endforeach()
  add_test(NAME policy.cli.CertifyRejectsEpsilonOutsideTheRoi
           COMMAND sh ${_expect} 2 "paper_ibvs.json: epsilon 2 is outside the RoI" $<TARGET_FILE:interceptsim> certify
                   ${_shipped} --out ${_out}/certify_never_eps --epsilon 2 --no-plots)
  add_test(NAME policy.cli.CertifyRejectsNegativeEpsilon
           COMMAND sh ${_expect} 2 "--epsilon" $<TARGET_FILE:interceptsim> certify ${_shipped}
                   --out ${_out}/certify_never_neg --epsilon -0.1 --no-plots)
  add_test(NAME policy.cli.CertifySmokeWithPlots
           COMMAND sh ${_expect} 0 "x: safe .*y: safe" $<TARGET_FILE:interceptsim> certify
                   ${_out}/small.json --out ${_out}/certify --config ${_data}/small_train.yaml --max-depth 10)
  set_tests_properties(policy.cli.CertifySmokeWithPlots PROPERTIES FIXTURES_REQUIRED policy_small
                       FIXTURES_SETUP policy_certify)
  set_tests_properties(policy.cli.VerifyRejectsMissingPolicy policy.cli.TrainSmoke
                       policy.cli.VerifySmokeWithPlots policy.cli.ParticleSmokeWithPlots
                       policy.cli.OutputsComplete policy.cli.CertifyBadPolicies
                       policy.cli.CertifyRejectsEpsilonOutsideTheRoi policy.cli.CertifyRejectsNegativeEpsilon
                       policy.cli.CertifySmokeWithPlots PROPERTIES LABELS smoke)
endif()

# reports/: the plotting module (the build venv's isim_reports) refuses bad input with exit
# status 2 (never a traceback).
add_test(NAME policy.reports.MethodMapsRejectsMissingFolder
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh 2 "verify.json"
                 ${ISIM_VENV_RUN} -m isim_reports.method_maps verify ${CMAKE_CURRENT_BINARY_DIR}/no_such_dir)
set_tests_properties(policy.reports.MethodMapsRejectsMissingFolder PROPERTIES LABELS smoke)
