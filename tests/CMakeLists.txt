find_package(GTest REQUIRED)
include(GoogleTest)

# Host unit tests of the header library and the loader.
add_executable(dmc_tests test_spatial.cpp test_model_loading.cpp test_dynamics_properties.cpp test_wholebody.cpp
                         test_estimator.cpp test_qp.cpp test_loader_tolerance.cpp test_contact_odometry.cpp test_bad_input.cpp)
target_link_libraries(dmc_tests PRIVATE dmc dmc_urdf GTest::gtest_main dmc_warnings)
target_compile_definitions(dmc_tests PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(dmc_tests PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)

# Allocation counting: asserts are kept on (-UNDEBUG) so Eigen's runtime malloc check is live in every preset.
add_executable(dmc_noalloc_tests test_no_allocation.cpp)
target_link_libraries(dmc_noalloc_tests PRIVATE dmc dmc_urdf GTest::gtest_main dmc_warnings)
target_compile_definitions(dmc_noalloc_tests PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EIGEN_RUNTIME_NO_MALLOC)
# The replaced operator new/delete pair malloc/free on purpose; GCC cannot see that they match.
target_compile_options(dmc_noalloc_tests PRIVATE -UNDEBUG -Wno-mismatched-new-delete)
gtest_discover_tests(dmc_noalloc_tests PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)

if(DMC_BUILD_SIM)
  add_executable(dmc_simbody_tests test_dynamics_simbody.cpp test_plant.cpp test_cosim.cpp test_scenario.cpp
                                   test_sensors.cpp test_plan.cpp test_replay.cpp test_contact_force.cpp
                                   test_gaussian.cpp test_plant_errors.cpp test_contact_detection.cpp test_number_format.cpp test_bad_input_sim.cpp)
  target_link_libraries(dmc_simbody_tests PRIVATE dmc dmc_urdf dmc_sim dmc_cosim_lib dmc_replay yaml-cpp GTest::gtest_main dmc_warnings)
  target_compile_definitions(dmc_simbody_tests PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(dmc_simbody_tests PROPERTIES LABELS "core;simbody" DISCOVERY_TIMEOUT 60)

  # The co-simulation step's heap allocations, under the counting allocator of the benchmarks. That allocator
  # replaces malloc, which AddressSanitizer intercepts itself: the test is built without sanitizers only (the
  # release preset runs it; the sanitize preset leaves it out).
  if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    add_executable(dmc_step_alloc_tests test_step_allocations.cpp ${PROJECT_SOURCE_DIR}/bench/heap_counter.cpp)
    target_include_directories(dmc_step_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
    target_link_libraries(dmc_step_alloc_tests PRIVATE dmc_cosim_lib GTest::gtest_main dmc_warnings)
    target_compile_definitions(dmc_step_alloc_tests PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(dmc_step_alloc_tests PROPERTIES LABELS "core;simbody" DISCOVERY_TIMEOUT 60)
  endif()

  # The planner: its search engine on analytic problems, and dmc-plan end to end (threads, MPI, resume).
  add_executable(dmc_planner_tests test_search.cpp test_planner.cpp test_planning_file.cpp)
  target_link_libraries(dmc_planner_tests PRIVATE dmc_planner GTest::gtest_main dmc_warnings)
  target_compile_definitions(dmc_planner_tests PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(dmc_planner_tests PROPERTIES LABELS "core;planner" DISCOVERY_TIMEOUT 60)
  add_test(NAME planner.cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "planner OK" bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/planner.sh
                   $<TARGET_FILE:dmc-plan> $<TARGET_FILE:dmc-cosim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/planner_check)
  set_tests_properties(planner.cli PROPERTIES LABELS "planner;cli" TIMEOUT 900)

  # The inspector on every broken URDF: a non-zero exit (not a crash) and a message naming the file.
  file(GLOB broken_urdfs ${CMAKE_CURRENT_SOURCE_DIR}/data/broken/*.urdf)
  foreach(f ${broken_urdfs})
    get_filename_component(n ${f} NAME_WE)
    get_filename_component(fn ${f} NAME)
    add_test(NAME inspector.rejects.${n}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 1 "error: .*${fn}" $<TARGET_FILE:dmc-model> info ${f})
    set_tests_properties(inspector.rejects.${n} PROPERTIES LABELS "core;cli")
  endforeach()
  add_test(NAME inspector.info.dmc_jaxon
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "total mass 119" $<TARGET_FILE:dmc-model> info
                   ${PROJECT_SOURCE_DIR}/robots/dmc_jaxon/robot.yaml)
  add_test(NAME inspector.check_dynamics.dmc_jaxon
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "PASS" $<TARGET_FILE:dmc-model> check-dynamics
                   ${PROJECT_SOURCE_DIR}/robots/dmc_jaxon/robot.yaml --samples 100)
  # dmc-model check / check --strict / init on the loader's quirk fixtures (tests/data/quirks/README.md).
  add_test(NAME inspector.check.massless_moving_body
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "warning \\[massless_moving_body\\] .*massless_moving_body.urdf: link 'link1'"
                   $<TARGET_FILE:dmc-model> check ${CMAKE_CURRENT_SOURCE_DIR}/data/quirks/massless_moving_body.urdf)
  add_test(NAME inspector.check_strict.massless_moving_body
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 1 "error: .*massless_moving_body.urdf: strict: 1 warning"
                   $<TARGET_FILE:dmc-model> check ${CMAKE_CURRENT_SOURCE_DIR}/data/quirks/massless_moving_body.urdf --strict)
  add_test(NAME inspector.check.no_warning
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "0 warning"
                   $<TARGET_FILE:dmc-model> check ${CMAKE_CURRENT_SOURCE_DIR}/data/quirks/gazebo_transmission.urdf --strict)
  add_test(NAME inspector.init.refused_until_filled
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 1 "skeleton.yaml: motors.motor_a.torque_constant: fill in this value"
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/init.sh $<TARGET_FILE:dmc-model> ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_arm.urdf
                   ${CMAKE_CURRENT_BINARY_DIR}/skeleton.yaml)
  set_tests_properties(inspector.check.massless_moving_body inspector.check_strict.massless_moving_body
                       inspector.check.no_warning inspector.init.refused_until_filled PROPERTIES LABELS "core;cli")
  add_test(NAME inspector.usage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "usage" $<TARGET_FILE:dmc-model> check-dynamics)
  add_test(NAME inspector.bad_option
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "samples" $<TARGET_FILE:dmc-model> check-dynamics
                   ${PROJECT_SOURCE_DIR}/robots/dmc_jaxon/robot.yaml --samples 0)
  set_tests_properties(inspector.info.dmc_jaxon inspector.check_dynamics.dmc_jaxon inspector.usage inspector.bad_option
                       PROPERTIES LABELS "core;cli")

  # dmc-cosim: a short run of the default scenario, and its command-line errors.
  add_test(NAME cosim.default_short
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "did not fall, 0 frames rejected, firmware faults 0x0"
                   $<TARGET_FILE:dmc-cosim> --duration 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/cosim_default_short)
  add_test(NAME cosim.help COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "usage" $<TARGET_FILE:dmc-cosim> --help)
  add_test(NAME cosim.bad_option
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "unknown option" $<TARGET_FILE:dmc-cosim> --fast)
  add_test(NAME cosim.missing_scenario
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 1 "error: .*nowhere.yaml" $<TARGET_FILE:dmc-cosim> nowhere.yaml)
  # Numbers are whole arguments (std::stod took "0.05abc" as 0.05), and a run is at least one step long.
  add_test(NAME cosim.bad_number
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "bad value for --duration: '0.05abc'" $<TARGET_FILE:dmc-cosim>
                   --duration 0.05abc)
  add_test(NAME cosim.shorter_than_a_step
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 1 "error: duration: .* a run needs 1 to 1e10 of them"
                   $<TARGET_FILE:dmc-cosim> --duration 1e-5 --no-replay --out ${CMAKE_CURRENT_BINARY_DIR}/cosim_too_short)
  add_test(NAME inspector.bad_seed
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "bad value for --seed: '-1'" $<TARGET_FILE:dmc-model>
                   check-dynamics ${PROJECT_SOURCE_DIR}/robots/dmc_jaxon/robot.yaml --seed -1)
  set_tests_properties(cosim.default_short cosim.help cosim.bad_option cosim.missing_scenario cosim.bad_number
                       cosim.shorter_than_a_step inspector.bad_seed PROPERTIES LABELS "cosim;cli")

  # The replay page in headless Chromium (Debian's), no network: loads, renders the robot, follows the
  # slider, poses the robot where the log has it; bad run folders are errors naming the file; snapshots.
  add_test(NAME replay.browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "replay OK" /usr/bin/python3
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_check.py $<TARGET_FILE:dmc-cosim> $<TARGET_FILE:dmc-replay>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/replay_check)
  add_test(NAME replay.usage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "usage" $<TARGET_FILE:dmc-replay>)
  add_test(NAME replay.bad_fps  # a frame rate of 1e-300 once gave an endless frame loop
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "bad value for --fps" $<TARGET_FILE:dmc-replay> run --fps 1e-300)
  add_test(NAME replay.label_count
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "--labels gives 2 labels for 1 run folders" $<TARGET_FILE:dmc-replay>
                   run --labels a,b)
  set_tests_properties(replay.browser replay.usage replay.bad_fps replay.label_count PROPERTIES LABELS "replay;cli" TIMEOUT 300)
endif()

# The measured figures (issue 13): every target as data, checked with negative controls (a lowered budget, a
# raised bound, a missing figure, bad targets files); the README's tables against the committed snapshot
# docs/measured/summary.json (readme.py --check, and a README with one figure changed must fail); summarize.py
# on a fake results folder. Debian's python3 with PyYAML; scratch folders in the build tree.
set(dmc_figures_test /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/experiments/test_targets.py)
add_test(NAME targets.negative_control
         COMMAND ${dmc_figures_test} --work ${CMAKE_CURRENT_BINARY_DIR}/targets_check TargetsTest)
add_test(NAME readme.figures_match_snapshot
         COMMAND ${dmc_figures_test} --work ${CMAKE_CURRENT_BINARY_DIR}/readme_check ReadmeTest)
add_test(NAME figures.summarize_fake_results
         COMMAND ${dmc_figures_test} --work ${CMAKE_CURRENT_BINARY_DIR}/summarize_check SummarizeTest FeedbackSweepTest DetectionTest
                 ContactCheckTest PushSettlingTest MachineTest RobotsTest CtestCoverageTest)
set_tests_properties(targets.negative_control readme.figures_match_snapshot figures.summarize_fake_results
                     PROPERTIES LABELS "figures;python" TIMEOUT 120)

# Code shape (issue 14): no function in the production code over 80 lines unless the README's exception list
# says why (Universal Ctags finds the functions); the check's own negative controls run on fixture trees.
set(dmc_shape_test /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/test_code_shape.py)
add_test(NAME code.function_length COMMAND ${dmc_shape_test} --work ${CMAKE_CURRENT_BINARY_DIR}/shape_check FunctionLengthTree)
add_test(NAME code.function_length_controls
         COMMAND ${dmc_shape_test} --work ${CMAKE_CURRENT_BINARY_DIR}/shape_check FunctionLengthControls)
# No robot in the code (issue 15): no robot's joint or link name in the C++ of include/ src/ sim/ tools/ bench/.
add_test(NAME code.robot_names COMMAND ${dmc_shape_test} --work ${CMAKE_CURRENT_BINARY_DIR}/shape_check RobotNamesTree)
add_test(NAME code.robot_names_controls
         COMMAND ${dmc_shape_test} --work ${CMAKE_CURRENT_BINARY_DIR}/shape_check RobotNamesControls)
set_tests_properties(code.function_length code.function_length_controls code.robot_names code.robot_names_controls
                     PROPERTIES LABELS "code;python" TIMEOUT 120)

# Install the package into a scratch prefix and build a small consumer against find_package(dmc).
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DDMC_BUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_check -DROBOT=${PROJECT_SOURCE_DIR}/robots/dmc_jaxon/robot.yaml
                 "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DCONSUMER_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(package.consumer PROPERTIES LABELS "package" TIMEOUT 600)

if(DMC_BUILD_SIM)
  # The experiments' figures and summary keys on a short run (Debian's python3-matplotlib).
  add_test(NAME figures.data_path
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "figures data path OK" bash
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/figures.sh $<TARGET_FILE:dmc-cosim> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/figures_check)
  set_tests_properties(figures.data_path PROPERTIES LABELS "figures;cli" TIMEOUT 900)
endif()
